#include "commands.h"

#include "rb/core/error.h"
#include "rb/core/version.h"
#include "rb/image/image_io.h"
#include "rb/image/provenance.h"
#include "rb/render/display_server.h"
#include "rb/render/interrupt.h"
#include "rb/render/progress.h"
#include "rb/render/ranks.h"
#include "rb/render/render_loop.h"
#include "rb/scene/scene_hash.h"
#include "rb/transport/resume.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <unistd.h>

namespace rb::cli {

int RenderCommand::run() {
    // Validate every flag before loading anything.
    requireFinite("--exposure", exposure, -64);
    requireFinite("--write-every-seconds", writeEverySeconds, 0);
    if (writeEveryIterations < 0) throw InputError("--write-every: must be >= 0");
    if (flagGiven(app, "--spp") && spp < 1) throw InputError("--spp: must be >= 1, got " + std::to_string(spp));
    if (flagGiven(app, "--output") && output.empty()) throw InputError("--output: the file name is empty");
    if (flagGiven(app, "--display-server")) parseHostPort("--display-server", displayServer);
    checkpointFlags.check();
    // Under mpirun a resumed run joins MPI first: rank 0 alone reads the
    // checkpoint and hands each rank its state (docs/cluster.md).
    std::optional<MpiSession> mpi;
    if (checkpointFlags.resuming() && launchedByMpirun()) mpi.emplace();
    std::optional<Checkpoint> resumed = checkpointFlags.open(mpi ? &mpi->ranks() : nullptr);
    ParameterSet commandLine = parameterFlags.given();
    if (spp > 0) {
        const ParameterSpec& iterations = specNamed(runParameters(), "iterations");
        if (commandLine.has("iterations") && std::get<int64_t>(*commandLine.read(iterations)) != spp)
            throw InputError("--spp and --iterations disagree; give one");
        commandLine.set("iterations", spp, ParameterOrigin::commandLine());
    }
    RunParameters run = resumed ? resolveResumedRun(std::move(commandLine), parameterFlags.quiet, sceneFlags.scene, *resumed)
                                : resolveRun(std::move(commandLine), parameterFlags.quiet, sceneFlags.scene);
    RenderSettings& settings = run.settings;
    settings.writeEveryIterations = writeEveryIterations;
    settings.writeEverySeconds = writeEverySeconds;
    const Method& method = findMethod(settings.method);
    completeBudget(run);
    if (resumed) checkResumedBudget(run, *resumed);

    std::string sceneName = std::filesystem::path(sceneFlags.scene.substr(0, sceneFlags.scene.find(':'))).stem().string();
    if (output.empty()) output = sceneName + "-" + settings.method + ".exr";
    checkOutputPath("--output", output, ".exr");
    if (!png.empty()) checkOutputPath("--png", png, ".png");

    std::optional<tbb::global_control> threadLimit;
    if (settings.threads > 0)
        threadLimit.emplace(tbb::global_control::max_allowed_parallelism, size_t(settings.threads));

    LoadOptions loadOptions = sceneFlags.loadOptionsFor(method);
    limitMemory(loadOptions, method, run);
    auto scene = sceneFlags.load(loadOptions);
    if (resumed) checkResumedScene(*scene, *resumed);
    // After everything every rank checks alike, so that bad input fails
    // before MPI starts (but for a resumed run's checkpoint, above). Rank 0
    // alone speaks and writes (docs/cluster.md).
    if (!mpi) mpi.emplace();
    Ranks& ranks = mpi->ranks();
    if (launchedByMpirun()) {
        if (run.parameters.has("rank")) run.parameters.fail("rank", "not under mpirun, where each process is a rank");
        settings.rank = ranks.rank();
        settings.quiet = settings.quiet || !ranks.root();
    }
    auto integrator = createIntegrator(*scene, settings, run.parameters);
    if (resumed) resumed->restore(*integrator);
    if (!settings.quiet) {
        std::fprintf(stderr, "raybundle: %s: %zu patches, %dx%d\n", sceneFlags.scene.c_str(), scene->patches().size(),
                     scene->camera().width(), scene->camera().height());
        std::fprintf(stderr, "raybundle: %s\nraybundle: %s\n", settings.describe().c_str(),
                     integrator->describe().c_str());
        if (method.estimateMemory)
            std::fprintf(stderr, "raybundle: memory estimate %s\n",
                         method.estimateMemory(sceneSize(*scene), run.parameters).describe().c_str());
        if (ranks.size() > 1) std::fprintf(stderr, "raybundle: %d MPI ranks, one chain each\n", ranks.size());
    }
    const RunCheckpoints state = checkpointFlags.start(resumed ? &*resumed : nullptr, run, *scene, *integrator, ranks);
    resumed.reset();  // its copy of the state is loaded
    // The image's provenance (image/provenance.h): one chain per rank, with
    // its counts at the last combine; the seconds of a resumed run's
    // checkpoint included, as in its budget.
    const std::string sceneHash = sceneHashHex(*scene);
    const auto started = std::chrono::steady_clock::now();
    auto provenance = [&] {
        Provenance p{projectVersion(), settings.method, sceneFlags.scene, sceneHash, invocation,
                     run.parameters.toJson().dump(),
                     state.seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
                     {}, {}};
        for (size_t r = 0; r < ranks.combined().size(); ++r)
            p.chains.push_back({settings.seed, ranks.size() > 1 ? int64_t(r) : settings.rank,
                                ranks.combined()[r].iterations, ranks.combined()[r].estimates});
        return p;
    };
    // The EXR and the PNG appear together or not at all; at the run's end,
    // or a signal's, with the checkpoint of the same iteration.
    auto writeOutputs = [&](const Film* image, const RenderStats* end) {
        AtomicFileSet outputs;
        if (image) writeExr(output, *image, &outputs, provenanceAttributes(provenance()));
        if (image && !png.empty()) writePng(png, *image, float(exposure), &outputs);
        if (end) checkpointFlags.stage(*end, &outputs);
        outputs.commit();
    };
    // Live view: the image after the first iteration, about once a second,
    // and the final one; named as the output file. Any failure is one
    // warning and the render goes on; the image sent is only read.
    // On a terminal the warning replaces the progress line drawn in place;
    // the next redraw starts below it.
    const bool redrawn = progressMode(settings.quiet) == ProgressMode::Terminal;
    DisplayServer display("--display-server", [redrawn](const std::string& line) {
        std::fprintf(stderr, "%s%s\n", redrawn ? "\r\033[K" : "", line.c_str());
    });
    std::function<void(const Film&, int64_t)> sendToDisplay;
    const std::string displayName = std::filesystem::path(output).filename().string();
    if (flagGiven(app, "--display-server") && ranks.root() && display.connect(displayServer))
        sendToDisplay = [&](const Film& image, int64_t) { display.send(image, displayName); };
    const InterruptGuard interrupts;
    RenderStats stats = runProgressive(
        *integrator, settings, [&](const Film& image, int64_t) { writeOutputs(&image, nullptr); }, sendToDisplay, 1,
        &ranks, state);
    const Film image = ranks.combine(integrator->image(), {stats.iterations, integrator->estimateCount()});
    if (!ranks.root()) {
        checkpointFlags.stage(stats, nullptr);  // its state, into rank 0's checkpoint
        return stats.signal != 0 ? 128 + stats.signal : 0;
    }
    if (sendToDisplay) sendToDisplay(image, stats.iterations);
    if (stats.signal != 0) {
        // Stopped between iterations: with progressive output the image so far
        // is as valid as any progressive write; without, no image is written.
        // The checkpoint is, either way.
        const bool progressive = settings.writeEveryIterations > 0 || settings.writeEverySeconds > 0;
        writeOutputs(progressive ? &image : nullptr, &stats);
        std::string wrote = progressive ? output : "";
        if (!checkpointFlags.file().empty() && checkpointFlags.written())
            wrote += (wrote.empty() ? "" : " and ") + checkpointFlags.file();
        std::string what = wrote.empty() ? "nothing written" : "wrote " + wrote;
        if (!progressive) what += std::string(wrote.empty() ? " " : "; no image ") + "(--write-every-seconds keeps partial images)";
        std::fprintf(stderr, "raybundle: interrupted by %s after %lld %s; %s\n",
                     interruptName(stats.signal), (long long)stats.iterations,
                     integrator->unitName().c_str(), what.c_str());
        return 128 + stats.signal;
    }
    writeOutputs(&image, &stats);
    int64_t iterations = 0;  // of all ranks
    for (const RankCounts& c : ranks.combined()) iterations += c.iterations;
    if (!settings.quiet)
        std::fprintf(stderr, "raybundle: %lld %s%s in %.2f s (%.2f/s); wrote %s%s%s%s%s\n", (long long)iterations,
                     integrator->unitName().c_str(),
                     ranks.size() > 1 ? (" on " + std::to_string(ranks.size()) + " ranks (rank 0: " +
                                         std::to_string(stats.iterations) + ")").c_str()
                                      : "",
                     stats.seconds, double(iterations) / stats.seconds, output.c_str(), png.empty() ? "" : " and ",
                     png.c_str(), checkpointFlags.written() && !checkpointFlags.file().empty() ? " and " : "",
                     checkpointFlags.written() ? checkpointFlags.file().c_str() : "");
    return 0;
}

}  // namespace rb::cli
