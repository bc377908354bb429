#include "rb/render/render_loop.h"

#include "rb/render/budget.h"
#include "rb/render/interrupt.h"
#include "rb/render/progress.h"

#include <chrono>

namespace rb {

RenderStats runProgressive(Integrator& integrator, const RenderSettings& settings,
                           const std::function<void(const Film&, int64_t)>& checkpoint,
                           const std::function<void(const Film&, int64_t)>& display, double displayPeriodSeconds,
                           const RunCheckpoints& state) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    auto elapsed = [&] { return state.seconds + std::chrono::duration<double>(Clock::now() - start).count(); };

    Progress progress(integrator.unitName(), settings.iterations, settings.timeSeconds,
                      progressMode(settings.quiet), state.seconds);
    double lastWrite = state.seconds, lastDisplay = state.seconds, lastSave = state.seconds;
    int64_t done = state.done;
    int signal = 0;
    if (done > 0 && budgetReached(settings, done, elapsed())) {
        progress.finish(done);
        return {done, elapsed(), 0};
    }
    // At least one iteration, so a tiny --time still produces an image.
    while (true) {
        integrator.iterate(done);
        ++done;
        progress.update(done);
        if ((signal = interruptSignal()) != 0) break;
        if (budgetReached(settings, done, elapsed())) break;
        if (state.save && state.everySeconds > 0 && elapsed() - lastSave >= state.everySeconds) {
            state.save(done, elapsed());
            lastSave = elapsed();
        }
        if (checkpoint) {
            bool byCount = settings.writeEveryIterations > 0 && done % settings.writeEveryIterations == 0;
            bool byTime = settings.writeEverySeconds > 0 && elapsed() - lastWrite >= settings.writeEverySeconds;
            if (byCount || byTime) {
                checkpoint(integrator.image(), done);
                lastWrite = elapsed();
            }
        }
        // From the end of the previous send, so a slow link to the viewer
        // leaves the render at least displayPeriodSeconds between sends.
        if (display && (done == state.done + 1 || elapsed() - lastDisplay >= displayPeriodSeconds)) {
            display(integrator.image(), done);
            lastDisplay = elapsed();
        }
    }
    progress.finish(done);
    return {done, elapsed(), signal};
}

}  // namespace rb
