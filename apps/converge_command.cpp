#include "commands.h"

#include "rb/core/error.h"
#include "rb/experiments/convergence.h"
#include "rb/image/image_io.h"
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
constexpr uint64_t kReferenceSequenceSeed = 0x9e3779b97f4a7c15ull;

std::vector<std::string> splitList(const std::string& list) {
    std::vector<std::string> items;
    std::stringstream ss(list);
    for (std::string item; std::getline(ss, item, ',');)
        if (!item.empty()) items.push_back(item);
    return items;
}
}  // namespace

ConvergeCommand::ConvergeCommand(CLI::App& parent) {
    app = parent.add_subcommand("converge", "Relative L1 error against iterations for several sequences of "
                                            "randomization points (the paper's Figure 7) or iteration schemes, with "
                                            "--method bundle or light: writes PREFIX.csv and PREFIX.svg");
    sceneFlags.add(*app);
    methodFlags.add(*app);
    app->add_option("--sequences", sequences, "Comma-separated: pcg, rand, drand48, halton, hammersley, pin, "
                                              "sobol-owen, halton-cp");
    app->add_option("--schemes", schemes, "Comma-separated iteration schemes to compare (normal, semi, dstep): "
                                          "one curve per sequence and scheme, labelled SEQUENCE/SCHEME (dstep: SEQUENCE/dstep:D)");
    app->add_option("--iterations", iterations, "Iterations per sequence");
    app->add_option("--reference", reference, "Reference EXR; default: a long pcg run (see --reference-iterations)");
    app->add_option("--reference-iterations", referenceIterations,
                    "Iterations of the reference run made without --reference (default 16 x --iterations)");
    app->add_option("-o,--output", prefix, "Output prefix: writes PREFIX.csv and PREFIX.svg");
}

int ConvergeCommand::run() {
    RenderSettings& settings = methodFlags.settings;
    methodFlags.resolve();
    const bool light = settings.method == "light";
    if (!methodFlags.options.sequence.empty())
        throw InputError("--sequence: converge compares a list, give it as --sequences");
    if (settings.method != "bundle" && !light)
        throw InputError("--method: converge takes bundle or light, not \"" + settings.method + "\"");
    if (iterations < 1) throw InputError("--iterations: must be >= 1");
    if (referenceIterations < 0) throw InputError("--reference-iterations: must be >= 0");
    std::vector<std::string> names = splitList(sequences);
    if (names.empty()) throw InputError("--sequences: give at least one sequence");
    for (const std::string& n : names) makeSequence(n, 0);  // InputError naming the valid ones
    if (!schemes.empty() && app->count("--scheme") > 0) throw InputError("--schemes: give --scheme or --schemes, not both");
    std::vector<std::string> schemeNames = schemes.empty() ? std::vector<std::string>{methodFlags.scheme}
                                                           : splitList(schemes);
    if (schemeNames.empty()) throw InputError("--schemes: give at least one scheme");
    for (const std::string& scheme : schemeNames)
        if (light && scheme == "semi")
            throw InputError("--schemes: semi-iteration is implemented for --method bundle only (it needs the "
                             "complete radiance, which the light method's chain of points never has)");
    // One series per (sequence, scheme); the label alone names it in the CSV and the plot.
    struct Series {
        std::string sequence;
        BundleOptions::Scheme scheme;
    };
    std::map<std::string, Series> series;
    std::vector<std::string> labels;
    for (const std::string& sequence : names)
        for (const std::string& scheme : schemeNames) {
            std::string label = sequence;
            if (schemeNames.size() > 1) label += "/" + scheme;
            if (schemeNames.size() > 1 && scheme == "dstep")
                label += ":" + std::to_string(methodFlags.options.bundle.walkLength);
            if (series.emplace(label, Series{sequence, parseScheme(scheme)}).second) labels.push_back(label);
        }
    checkOutputPath("--output", prefix + ".csv", ".csv");

    std::optional<tbb::global_control> threadLimit;
    if (settings.threads > 0)
        threadLimit.emplace(tbb::global_control::max_allowed_parallelism, size_t(settings.threads));
    const LoadOptions loadOptions = sceneFlags.loadOptionsFor(!light);
    auto scene = loadScene(sceneFlags.scene, loadOptions);
    for (const auto& [label, s] : series)
        if (s.scheme == BundleOptions::Scheme::Semi) requireDiffuseForSemi(*scene);  // before the reference run
    // The reference is a long normal-iteration run whatever the schemes compared.
    BundleOptions bundle = methodFlags.options.bundle;
    bundle.scheme = BundleOptions::Scheme::Normal;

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
        // light: the usual independent chains (Rng streams 0..63, none of them the
        // pcg sequence's), which also run in parallel.
        LightOptions referenceLight = methodFlags.options.light;
        referenceLight.walkLength = 1;
        auto integrator = light ? makeSingleRayIntegrator(*scene, refSettings, referenceLight)
                                : makeBundleIntegrator(*scene, refSettings, bundle,
                                                       makeSequence("pcg", kReferenceSequenceSeed));
        RenderStats stats = runProgressive(*integrator, refSettings);
        ref = integrator->image();
        writeExr(prefix + "-reference.exr", ref);
        if (!settings.quiet)
            std::fprintf(stderr, "raybundle: reference took %.1f s; wrote %s-reference.exr\n", stats.seconds,
                         prefix.c_str());
    }

    ConvergenceOptions copt;
    copt.quiet = settings.quiet;
    ConvergenceResult result = runConvergence(labels, iterations, ref, [&](const std::string& label) {
        const Series& s = series.at(label);
        if (light) {
            LightOptions options = methodFlags.options.light;
            options.walkLength = s.scheme == BundleOptions::Scheme::DStep ? methodFlags.options.bundle.walkLength : 1;
            return makeSingleRayIntegrator(*scene, settings, options, makeSequence(s.sequence, settings.seed));
        }
        BundleOptions options = methodFlags.options.bundle;
        options.scheme = s.scheme;
        return makeBundleIntegrator(*scene, settings, options, makeSequence(s.sequence, settings.seed));
    }, copt);
    writeConvergenceCsv(prefix + ".csv", result);
    writeConvergenceSvg(prefix + ".svg", result, "Relative L1 error vs iterations: " + sceneFlags.scene);
    if (!settings.quiet) std::fprintf(stderr, "raybundle: wrote %s.csv and %s.svg\n", prefix.c_str(), prefix.c_str());
    return 0;
}

}  // namespace rb::cli
