#pragma once
// Outputs appear whole or not at all: write to a temporary file beside the
// target, then rename it over the target. Several outputs of one command
// (an EXR and its PNG, a CSV and its SVG) appear together: all are written
// first, and only then renamed. While a set lives, SIGINT and SIGTERM wait
// until its outputs are renamed or removed, so a signal leaves no temporary.

#include "rb/core/stop_signals.h"

#include <atomic>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rb {

/// Outputs written now and renamed into place together by commit(). A set
/// destroyed before commit() (an exception, a later output that failed)
/// removes its temporaries, so none of its outputs appears. A SIGINT or
/// SIGTERM that comes while the set lives is raised again when it ends, after
/// the renames or the removals: then it acts as it would have (the default ends
/// the process; the render loop's InterruptGuard stops between iterations).
class AtomicFileSet {
public:
    AtomicFileSet();
    AtomicFileSet(const AtomicFileSet&) = delete;
    AtomicFileSet& operator=(const AtomicFileSet&) = delete;
    ~AtomicFileSet();

    /// Calls write(tmpPath) for a temporary beside `path`. Throws InputError
    /// naming `path` if its folder is missing or not writable; on any
    /// exception that temporary is removed (the others stay staged).
    void stage(const std::string& path, const std::function<void(const std::string& tmpPath)>& write);
    /// Renames every staged temporary over its target, in order.
    void commit();

private:
    std::vector<std::pair<std::string, std::string>> m_staged;   // temporary, target
    std::atomic<int> m_signal{0};
    std::optional<StopSignalCatch> m_holdSignals;
};

/// One output on its own: stage, then commit.
void writeAtomically(const std::string& path, const std::function<void(const std::string& tmpPath)>& write);

/// `write(out)` into a binary stream on a temporary beside `path`, then the
/// rename; a stream that fails is an InputError naming `path`. Staged into
/// `together` instead when given.
void writeStreamAtomically(const std::string& path, const std::function<void(std::ostream& out)>& write,
                           AtomicFileSet* together = nullptr);

/// `text` to `path` the same way; staged into `together` instead when given.
void writeTextAtomically(const std::string& path, const std::string& text, AtomicFileSet* together = nullptr);

}  // namespace rb
