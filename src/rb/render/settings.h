#pragma once
// Settings shared by every method, filled from the CLI or from tests.

#include "rb/core/option_table.h"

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
    /// Which chain of a run of several this is (its MPI rank, or --rank):
    /// the integrator draws from streams::rankSeed(seed, rank) (createIntegrator).
    int64_t rank = 0;
    /// Worker threads; 0 = all hardware threads.
    int threads = 0;
    bool quiet = false;
    /// Iterations discarded before averaging starts (burn-in, SK98 §2).
    int64_t burnIn = 0;
    /// Write the image every this many iterations / seconds (0 = only at the end).
    int64_t writeEveryIterations = 0;
    double writeEverySeconds = 0;
    /// Refuse a render whose estimated memory exceeds this many GiB; 0: the
    /// memory this process can still take (core/memory.h).
    double maxMemoryGiB = 0;

    std::string describe() const;
};

/// The run's parameters, the same for every method (CLI --NAME, the scene's
/// render block, keywords). The method's name is checked by the method table
/// (transport/methods.h).
inline const OptionTable<RenderSettings>& runParameters() {
    using O = RenderSettings;
    static const OptionTable<O> table = {
        textOption<O>("method", &O::method, "rendering method (raybundle render --help-method NAME lists its parameters)"),
        numberOption<O>("iterations", &O::iterations, 1, 0x1p62,
                        "iterations to run (samples per pixel for path; not given: the method's default)"),
        numberOption<O>("time", &O::timeSeconds, 0, 1e9, "stop after this many seconds"),
        numberOption<O>("seed", &O::seed, 0, 0x1p62, "random seed; the same seed and thread count give the same image"),
        numberOption<O>("rank", &O::rank, 0, 0x1p30,
                        "run chain R of a run of several (an MPI rank's, alone; merge the pieces with raybundle merge)"),
        numberOption<O>("threads", &O::threads, 0, 4096, "worker threads (0 = all cores)"),
        numberOption<O>("burn-in", &O::burnIn, 0, 0x1p62, "discard the first K iterations (stochastic iteration)"),
        numberOption<O>("max-memory", &O::maxMemoryGiB, 0, 1e9,
                        "refuse a render estimated to need more than this many GiB (0 = the memory available)"),
    };
    return table;
}

}  // namespace rb
