#pragma once
// Runs an integrator for the requested iterations or time, shows progress on
// stderr (when it is a terminal and not quiet) and hands out intermediate images.

#include "rb/render/integrator.h"
#include "rb/render/ranks.h"
#include "rb/render/settings.h"

#include <functional>

namespace rb {

struct RenderStats {
    int64_t iterations = 0;  ///< a resumed run's included
    double seconds = 0;      ///< likewise
    int signal = 0;  ///< SIGINT or SIGTERM that stopped the run early (interrupt.h), else 0
};

/// Where a run starts and when it saves its state (render/checkpoint.h):
/// a resumed run starts with the iterations and the time of its checkpoint,
/// and the budget (settings.iterations, settings.timeSeconds) counts them.
struct RunCheckpoints {
    int64_t done = 0;    ///< iterations already folded into the integrator
    double seconds = 0;  ///< the time they took
    /// Called with the iterations and seconds so far every `everySeconds` (0:
    /// never), after an iteration, never for the final state: the caller saves
    /// that, after a signal too. Among ranks it is called on every rank after
    /// the same agreement (rank 0's clock decides), each with its own counts.
    std::function<void(int64_t done, double seconds)> save;
    double everySeconds = 0;
};

/// `checkpoint(image, iterationsDone)` is called every writeEvery* and never
/// for the final image, which the caller takes from integrator.image().
/// `state` starts a resumed run: when its budget is already spent, no
/// iteration runs (a fresh run does at least one).
/// Under an InterruptGuard, a SIGINT or SIGTERM ends the run after the
/// iteration in progress (RenderStats::signal).
/// `display(image, iterationsDone)`, for a live viewer (display_server.h), is
/// called after the first iteration and then after the first iteration that
/// ends `displayPeriodSeconds` or more after the previous call returned;
/// like checkpoint, never for the final image.
/// Among `ranks` (ranks.h; none: one rank) every rank runs this loop with
/// its own chain and they stop together (Ranks::agree): each rank does its
/// iterations, rank 0's clock decides the time, the writes, the saves and the
/// display, a signal on any rank stops all, and checkpoint and display get
/// the ranks' combined image on rank 0 alone.
RenderStats runProgressive(Integrator& integrator, const RenderSettings& settings,
                           const std::function<void(const Film&, int64_t)>& checkpoint = {},
                           const std::function<void(const Film&, int64_t)>& display = {},
                           double displayPeriodSeconds = 1, Ranks* ranks = nullptr,
                           const RunCheckpoints& state = {});

}  // namespace rb
