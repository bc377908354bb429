#include "commands.h"

#include "rb/core/error.h"
#include "rb/experiments/convergence.h"
#include "rb/image/image_io.h"
#include "rb/render/interrupt.h"
#include "rb/render/render_loop.h"
#include "rb/sampling/sequences.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/semi_iteration.h"
#include "rb/transport/light/light.h"

#include <tbb/global_control.h>

#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

namespace rb::cli {

namespace {
// The reference's directions come from pcg under a different seed than any
// measured run, so it shares no direction with them. The item buffer and the
// raster jitter keep settings.seed: the image estimate's fixed sub-pixel
// samples are part of what is being converged to, not of the error.
// (Below 2^62, the range of a parameter.)
constexpr int64_t kReferenceSequenceSeed = 0x1e3779b97f4a7c15ll;

std::vector<std::string> splitList(const std::string& list) {
    std::vector<std::string> items;
    std::stringstream ss(list);
    for (std::string item; std::getline(ss, item, ',');)
        if (!item.empty()) items.push_back(item);
    return items;
}
}  // namespace

int ConvergeCommand::run() {
    ParameterSet commandLine = parameterFlags.given();
    if (commandLine.has("sequence")) throw InputError("--sequence: converge compares a list, give it as --sequences");
    if (commandLine.has("time")) throw InputError("--time: converge runs a fixed number of iterations");
    const ParameterSpec& iterationsSpec = specNamed(runParameters(), "iterations");
    const int64_t iterations = commandLine.has("iterations")
                                   ? std::get<int64_t>(*commandLine.read(iterationsSpec))
                                   : kDefaultIterations;
    commandLine.erase("iterations");
    RunParameters run = resolveRun(std::move(commandLine), parameterFlags.quiet, sceneFlags.scene);
    RenderSettings& settings = run.settings;
    ParameterSet& parameters = run.parameters;
    parameters.erase("iterations");  // the scene's budget, if any: converge sets its own
    const bool light = settings.method == "light";
    if (settings.method != "bundle" && !light)
        throw InputError("--method: converge takes bundle or light, not \"" + settings.method + "\"");
    if (referenceIterations < 0) throw InputError("--reference-iterations: must be >= 0");
    std::vector<std::string> names = splitList(sequences);
    if (names.empty()) throw InputError("--sequences: give at least one sequence");
    for (const std::string& n : names) makeSequence(n, 0);  // InputError naming the valid ones
    if (!schemes.empty() && parameters.has("scheme")) throw InputError("--schemes: give --scheme or --schemes, not both");
    const SchemeChoice choice = readOptions(schemeParameters(), parameters);
    const std::string scheme = schemeName(choice.scheme);
    const int walkLength = choice.walkLength;
    std::vector<std::string> schemeNames = schemes.empty() ? std::vector<std::string>{scheme} : splitList(schemes);
    if (schemeNames.empty()) throw InputError("--schemes: give at least one scheme");
    for (const std::string& s : schemeNames) {
        if (light && s == "semi")
            throw InputError("--schemes: semi-iteration is implemented for --method bundle only (it needs the "
                             "complete radiance, which the light method's chain of points never has)");
        try {
            parseScheme(s);
        } catch (const ParameterError& e) {
            throw InputError("--schemes: " + e.problem());
        }
    }
    // One series per (sequence, scheme); the label alone names it in the CSV
    // and the plot, and the series' parameters are the run's plus these two.
    std::map<std::string, ParameterSet> series;
    std::vector<std::string> labels;
    for (const std::string& sequence : names)
        for (const std::string& s : schemeNames) {
            std::string label = sequence;
            if (schemeNames.size() > 1) label += "/" + s;
            if (schemeNames.size() > 1 && s == "dstep") label += ":" + std::to_string(walkLength);
            ParameterSet p = parameters;
            p.set("sequence", sequence, ParameterOrigin::commandLine());
            p.set("scheme", s, ParameterOrigin::commandLine());
            if (series.emplace(label, std::move(p)).second) labels.push_back(label);
        }
    checkOutputPath("--output", prefix + ".csv", ".csv");

    std::optional<tbb::global_control> threadLimit;
    if (settings.threads > 0)
        threadLimit.emplace(tbb::global_control::max_allowed_parallelism, size_t(settings.threads));
    const Method& method = findMethod(settings.method);
    LoadOptions loadOptions = sceneFlags.loadOptionsFor(method);
    limitMemory(loadOptions, method, run);
    auto scene = sceneFlags.load(loadOptions);
    for (const std::string& s : schemeNames)
        if (s == "semi") {  // before the reference run
            try {
                requireDiffuseForSemi(*scene);
            } catch (const ParameterError& e) {
                throw InputError("--schemes: " + e.problem());
            }
        }

    // SIGINT or SIGTERM stops the runs between iterations and writes nothing
    // more: an experiment cut short has no complete curve to show.
    const InterruptGuard interrupts;
    auto interrupted = [&](int signal, const char* during) {
        std::fprintf(stderr, "raybundle: interrupted by %s during %s; nothing more written\n",
                     interruptName(signal), during);
        return 128 + signal;
    };
    Film ref;
    if (!reference.empty()) {
        ref = readImage(reference);
    } else {
        RenderSettings refSettings = settings;
        refSettings.iterations = referenceIterations > 0 ? referenceIterations : 16 * iterations;
        refSettings.timeSeconds = 0;
        if (!settings.quiet)
            std::fprintf(stderr, "raybundle: reference: %lld %s iterations\n", (long long)refSettings.iterations,
                         light ? "light (independent Rng chains)" : "pcg");
        // A long normal-iteration run whatever the schemes compared. light:
        // the usual independent chains (Rng streams 0..63, none of them the
        // pcg sequence's), which also run in parallel.
        ParameterSet p = parameters;
        p.set("scheme", std::string("normal"), ParameterOrigin::commandLine());
        if (!light) {
            p.set("sequence", std::string("pcg"), ParameterOrigin::commandLine());
            p.set("sequence-seed", kReferenceSequenceSeed, ParameterOrigin::commandLine());
        }
        auto integrator = createIntegrator(*scene, refSettings, p);
        RenderStats stats = runProgressive(*integrator, refSettings);
        if (stats.signal != 0) return interrupted(stats.signal, "the reference run");
        ref = integrator->image();
        writeExr(prefix + "-reference.exr", ref);
        if (!settings.quiet)
            std::fprintf(stderr, "raybundle: reference took %.1f s; wrote %s-reference.exr\n", stats.seconds,
                         prefix.c_str());
    }

    ConvergenceOptions copt;
    copt.quiet = settings.quiet;
    ConvergenceResult result = runConvergence(labels, iterations, ref, [&](const std::string& label) {
        return createIntegrator(*scene, settings, series.at(label));
    }, copt);
    if (result.signal != 0) return interrupted(result.signal, "the measured runs");
    AtomicFileSet outputs;   // the CSV and its plot appear together
    writeConvergenceCsv(prefix + ".csv", result, &outputs);
    writeConvergenceSvg(prefix + ".svg", result, "Relative L1 error vs iterations: " + sceneFlags.scene, &outputs);
    outputs.commit();
    if (!settings.quiet) std::fprintf(stderr, "raybundle: wrote %s.csv and %s.svg\n", prefix.c_str(), prefix.c_str());
    return 0;
}

}  // namespace rb::cli
