#include "rb/render/render_loop.h"

#include "rb/render/budget.h"
#include "rb/render/interrupt.h"
#include "rb/render/progress.h"

#include <chrono>

namespace rb {

RenderStats runProgressive(Integrator& integrator, const RenderSettings& settings,
                           const std::function<void(const Film&, int64_t)>& checkpoint,
                           const std::function<void(const Film&, int64_t)>& display, double displayPeriodSeconds,
                           Ranks* ranks, const RunCheckpoints& state) {
    Ranks one;
    Ranks& all = ranks ? *ranks : one;
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    auto elapsed = [&] { return state.seconds + std::chrono::duration<double>(Clock::now() - start).count(); };

    Progress progress(integrator.unitName(), settings.iterations, settings.timeSeconds,
                      progressMode(settings.quiet), state.seconds);
    double lastWrite = state.seconds, lastDisplay = state.seconds, lastSave = state.seconds;
    int64_t done = state.done;
    int signal = 0;
    // A resumed run whose budget is already spent runs no iteration: its
    // iterations, or the time on rank 0, whose clock decides it. A fresh run
    // does at least one, so a tiny --time still produces an image.
    const bool spentAtStart =
        done > 0 && (iterationsSpent(settings, done) || (all.root() && timeSpent(settings, elapsed())));
    // Among ranks, one whose iterations are done goes on joining the others'
    // decisions without iterating, with its clock and signals read afresh
    // each time (Ranks::agree); alone, it stops.
    bool finished = spentAtStart;
    while (true) {
        const bool iterated = !finished;
        if (iterated) {
            integrator.iterate(done);
            ++done;
            progress.update(done);
        }
        LoopState mine;
        mine.iterationsDone = finished = spentAtStart || iterationsSpent(settings, done);
        mine.timeUp = timeSpent(settings, elapsed());
        mine.signal = interruptSignal();
        if (checkpoint && iterated) {
            bool byCount = settings.writeEveryIterations > 0 && done % settings.writeEveryIterations == 0;
            bool byTime = settings.writeEverySeconds > 0 && elapsed() - lastWrite >= settings.writeEverySeconds;
            mine.write = byCount || byTime;
        }
        // A rank that waits for the others still saves with them: its state is
        // part of the checkpoint.
        mine.save = state.save && state.everySeconds > 0 && elapsed() - lastSave >= state.everySeconds;
        // From the end of the previous send, so a slow link to the viewer
        // leaves the render at least displayPeriodSeconds between sends.
        mine.display =
            display && iterated && (done == state.done + 1 || elapsed() - lastDisplay >= displayPeriodSeconds);
        const LoopDecision agreed = all.agree(mine);
        if ((signal = agreed.signal) != 0) break;
        if (agreed.stop) break;
        if (agreed.save && state.save) {
            state.save(done, elapsed());
            lastSave = elapsed();
        }
        const RankCounts counts{done, integrator.estimateCount()};
        if (agreed.write) {
            const Film image = all.combine(integrator.image(), counts);
            if (all.root()) checkpoint(image, done);
            lastWrite = elapsed();
        }
        if (agreed.display) {
            const Film image = all.combine(integrator.image(), counts);
            if (all.root()) display(image, done);
            lastDisplay = elapsed();
        }
    }
    progress.finish(done);
    return {done, elapsed(), signal};
}

}  // namespace rb
