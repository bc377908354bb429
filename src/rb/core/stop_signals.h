#pragma once
// SIGINT and SIGTERM caught into a flag while a StopSignalCatch lives, the one
// way this code takes them over: the render loop's InterruptGuard (stop between
// iterations) and AtomicFileSet (hold them until its outputs are renamed or
// removed) are both made of it. The first such signal only stores its number;
// the handler is then reset, so a second one acts as it would have before, and
// a stuck process can still be stopped. Catches nest: the innermost one holds
// the signals, and the previous dispositions come back when it ends.

#include <atomic>
#include <csignal>

namespace rb {

class StopSignalCatch {
public:
    /// Stores the first SIGINT or SIGTERM into `signal` from now on.
    explicit StopSignalCatch(std::atomic<int>& signal);
    /// The dispositions from before, the catch that was in force included.
    ~StopSignalCatch();
    StopSignalCatch(const StopSignalCatch&) = delete;
    StopSignalCatch& operator=(const StopSignalCatch&) = delete;

private:
    std::atomic<int>* m_outer;
    struct sigaction m_previousInt {}, m_previousTerm {};
};

}  // namespace rb
