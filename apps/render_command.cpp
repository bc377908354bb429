#include "commands.h"

#include "rb/core/error.h"
#include "rb/image/image_io.h"
#include "rb/render/render_loop.h"

#include <tbb/global_control.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <unistd.h>

namespace rb::cli {

namespace {
// Fail before rendering, not after an hour of it.
void checkOutputPath(const std::string& flag, const std::string& path, const std::string& extension) {
    namespace fs = std::filesystem;
    fs::path p(path);
    if (p.extension() != extension)
        throw InputError(FileLoc{path}, flag + ": the file name must end in " + extension);
    fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError(FileLoc{path}, flag + ": cannot write output: folder '" + dir.string() + "' does not exist");
    if (::access(dir.c_str(), W_OK) != 0)
        throw InputError(FileLoc{path}, flag + ": cannot write output: folder '" + dir.string() + "' is not writable");
}

int64_t defaultIterations(const std::string& method) {
    if (method == "path") return 64;
    if (method == "bundle") return 500;
    return 200;
}
}  // namespace

RenderCommand::RenderCommand(CLI::App& parent) {
    app = parent.add_subcommand("render", "Render a scene to EXR (and PNG)");
    sceneFlags.add(*app);
    app->add_option("--method", settings.method, "bundle (default), path, light or lighttrace");
    app->add_option("--iterations", settings.iterations, "Iterations to run (samples per pixel for path)");
    app->add_option("--spp", spp, "Samples per pixel; the same as --iterations");
    app->add_option("--time", settings.timeSeconds, "Stop after this many seconds");
    app->add_option("--seed", settings.seed, "Random seed; the same seed and thread count give the same image");
    app->add_option("--threads", settings.threads, "Worker threads (0 = all cores)");
    app->add_option("--burn-in", settings.burnIn, "Discard the first K iterations (stochastic iteration)");
    app->add_option("--write-every", settings.writeEveryIterations, "Also write the image every K iterations");
    app->add_option("--write-every-seconds", settings.writeEverySeconds, "Also write the image every S seconds");
    app->add_option("-o,--output", output, "Output EXR (linear); default <scene>-<method>.exr");
    app->add_option("--png", png, "Also write an sRGB PNG");
    app->add_option("--exposure", exposure, "PNG exposure in stops");
    app->add_flag("-q,--quiet", settings.quiet, "No progress or log lines on stderr");
    // Ray-bundle method.
    app->add_option("--engine", engine, "bundle: visibility engine, exact (default) or painter");
    app->add_option("--transfer", transfer, "bundle: two-way (default, w = 2π) or one-way (w = 4π)");
    app->add_option("--map-resolution", methodOptions.bundle.mapResolution,
                    "bundle: visibility map N x N (0 = from the patch count)");
    app->add_option("--eye", eye, "bundle: image estimate, phong (default) or per-patch");
    app->add_option("--eye-samples", methodOptions.bundle.eyeSamplesPerPixel, "bundle: item-buffer samples per pixel");
    // Path tracer.
    app->add_option("--max-depth", methodOptions.path.maxDepth, "path: maximum path length (0 = Russian roulette only)");
    app->add_flag("--no-nee", noNee, "path: BSDF sampling only, no next-event estimation");
    // Light tracers.
    app->add_option("--chains", methodOptions.light.chains, "light, lighttrace: independent chains (0 = 64)");
}

int RenderCommand::run() {
    // Validate every flag before loading anything.
    requireFinite("--time", settings.timeSeconds, 0);
    requireFinite("--exposure", exposure, -64);
    requireFinite("--write-every-seconds", settings.writeEverySeconds, 0);
    if (settings.iterations < 0) throw InputError("--iterations: must be >= 0");
    if (spp < 0) throw InputError("--spp: must be >= 0");
    if (spp > 0) {
        if (settings.iterations > 0 && settings.iterations != spp)
            throw InputError("--spp and --iterations disagree; give one");
        settings.iterations = spp;
    }
    if (settings.threads < 0) throw InputError("--threads: must be >= 0");
    if (settings.burnIn < 0) throw InputError("--burn-in: must be >= 0");
    if (settings.writeEveryIterations < 0) throw InputError("--write-every: must be >= 0");
    if (methodOptions.bundle.mapResolution < 0 || methodOptions.bundle.mapResolution > 8192)
        throw InputError("--map-resolution: must be in [0, 8192]");
    if (methodOptions.bundle.eyeSamplesPerPixel < 1 || methodOptions.bundle.eyeSamplesPerPixel > 256)
        throw InputError("--eye-samples: must be in [1, 256]");
    if (methodOptions.path.maxDepth < 0) throw InputError("--max-depth: must be >= 0");
    if (methodOptions.light.chains < 0) throw InputError("--chains: must be >= 0");
    if (engine == "exact") methodOptions.bundle.engine = BundleOptions::Engine::Exact;
    else if (engine == "painter") methodOptions.bundle.engine = BundleOptions::Engine::Painter;
    else throw InputError("--engine: unknown engine \"" + engine + "\" (available: exact, painter)");
    if (transfer == "two-way") methodOptions.bundle.twoWay = true;
    else if (transfer == "one-way") methodOptions.bundle.twoWay = false;
    else throw InputError("--transfer: unknown mode \"" + transfer + "\" (available: two-way, one-way)");
    if (eye == "phong") methodOptions.bundle.eye = BundleOptions::EyeEstimate::Phong;
    else if (eye == "per-patch") methodOptions.bundle.eye = BundleOptions::EyeEstimate::PerPatch;
    else throw InputError("--eye: unknown estimate \"" + eye + "\" (available: phong, per-patch)");
    methodOptions.path.nee = !noNee;
    settings.maxDepth = methodOptions.path.maxDepth;
    if (settings.iterations == 0 && settings.timeSeconds == 0) settings.iterations = defaultIterations(settings.method);

    std::string sceneName = std::filesystem::path(sceneFlags.scene.substr(0, sceneFlags.scene.find(':'))).stem().string();
    if (output.empty()) output = sceneName + "-" + settings.method + ".exr";
    checkOutputPath("--output", output, ".exr");
    if (!png.empty()) checkOutputPath("--png", png, ".png");

    std::optional<tbb::global_control> threadLimit;
    if (settings.threads > 0)
        threadLimit.emplace(tbb::global_control::max_allowed_parallelism, size_t(settings.threads));

    auto scene = loadScene(sceneFlags.scene, sceneFlags.loadOptions());
    auto integrator = createIntegrator(*scene, settings, methodOptions);
    if (!settings.quiet) {
        std::fprintf(stderr, "raybundle: %s: %zu patches, %dx%d\n", sceneFlags.scene.c_str(), scene->patches().size(),
                     scene->camera().width(), scene->camera().height());
        std::fprintf(stderr, "raybundle: %s\nraybundle: %s\n", settings.describe().c_str(),
                     integrator->describe().c_str());
    }
    auto writeOutputs = [&](const Film& image) {
        writeExr(output, image);
        if (!png.empty()) writePng(png, image, float(exposure));
    };
    RenderStats stats = runProgressive(*integrator, settings, [&](const Film& image, int64_t) { writeOutputs(image); });
    Film image = integrator->image();
    writeOutputs(image);
    if (!settings.quiet)
        std::fprintf(stderr, "raybundle: %lld %s in %.2f s (%.2f/s); wrote %s%s%s\n", (long long)stats.iterations,
                     integrator->unitName().c_str(), stats.seconds, double(stats.iterations) / stats.seconds,
                     output.c_str(), png.empty() ? "" : " and ", png.c_str());
    return 0;
}

}  // namespace rb::cli
