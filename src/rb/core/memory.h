#pragma once
// What a render will need in memory, estimated before anything large is
// allocated, and how much this process may have. A render that would not fit
// is refused with one line that says what takes the room, instead of ending
// in std::bad_alloc (or the kernel's OOM killer) after minutes of work.

#include <string>
#include <vector>

namespace rb {

struct MemoryEstimate {
    struct Part {
        std::string what;  ///< "item buffer (67108864 samples x 41 B)"
        double bytes = 0;
    };
    std::vector<Part> parts;

    void add(std::string what, double bytes) { parts.push_back({std::move(what), bytes}); }
    double total() const;
    /// "2.6 GiB: item buffer (...) 2.5 GiB, patches (...) 90 MiB", largest first.
    std::string describe() const;
};

/// The memory this process can still take: the least of the system's
/// MemAvailable, the cgroup's memory.max less its use, and RLIMIT_AS / RLIMIT_DATA
/// less what the process has mapped. Infinity when none can be read.
double availableMemoryBytes();

/// The limit a render is held to: `maxMemoryGiB` when it is > 0 (--max-memory),
/// else availableMemoryBytes().
double memoryLimitBytes(double maxMemoryGiB);

/// "<context> needs about X (...); more than the Y <source>" when
/// estimate.total() > limitBytes, else "": the caller throws it as an
/// InputError with its own location. `limitSource` says where the limit
/// comes from, e.g. "--max-memory allows" or "available to this process".
std::string memoryShortfall(const MemoryEstimate& estimate, double limitBytes, const std::string& limitSource,
                            const std::string& context);

/// "512 B", "3.4 MiB", "2.5 GiB".
std::string formatBytes(double bytes);

}  // namespace rb
