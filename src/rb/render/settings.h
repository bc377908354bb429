#pragma once
// Settings shared by every method, filled from the CLI or from tests.

#include <cstdint>
#include <string>

namespace rb {

struct RenderSettings {
    std::string method = "bundle";
    /// Iterations to run (spp for the path tracer); 0 = until timeSeconds.
    int64_t iterations = 0;
    /// Wall-clock limit in seconds; 0 = none. With both set, whichever comes first.
    double timeSeconds = 0;
    uint64_t seed = 1;
    /// Worker threads; 0 = all hardware threads.
    int threads = 0;
    bool quiet = false;
    /// Iterations discarded before averaging starts (burn-in, SK98 §2).
    int64_t burnIn = 0;
    /// Write the image every this many iterations / seconds (0 = only at the end).
    int64_t writeEveryIterations = 0;
    double writeEverySeconds = 0;

    std::string describe() const;
};

}  // namespace rb
