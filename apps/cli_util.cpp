#include "cli_util.h"

#include "rb/core/error.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace rb::cli {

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

namespace {
std::string builtinList() {
    std::string list;
    for (const std::string& n : builtinSceneNames()) list += (list.empty() ? "" : ", ") + n;
    return list;
}
}  // namespace

void SceneFlags::add(CLI::App& app) {
    app.add_option("scene", scene, "A built-in scene (" + builtinList() + "; parameters as "
                                   "furnace:albedo=0.5,emission=0.5), or a .json, .obj, .ply or .bpt file")
        ->required();
    app.add_option("--resolution", resolution, "Image size WxH, overriding the camera's");
    app.add_option("--patches", patches, "Subdivide uniformly to about N patches");
    app.add_option("--max-edge", maxEdge, "Subdivide until no patch edge is longer than this (scene units)");
    app.add_option("--max-edge-fraction", maxEdgeFraction,
                   "Cap patch edges at this fraction of the scene's bounding diameter unless --max-edge is given "
                   "(bundle default 1/16; 0 = off)");
    app.add_option("--split-contacts", splitContacts,
                   "bundle: cut patches where they run under another object (on, default) or keep them whole (off)");
}

void requireFinite(const std::string& flag, double value, double lo) {
    if (!std::isfinite(value) || value < lo) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%g", value);
        throw InputError(flag + ": " + buf + " is not a finite number >= " + std::to_string(int(lo)));
    }
}

LoadOptions SceneFlags::loadOptions() const {
    LoadOptions o;
    if (patches < 0) throw InputError("--patches: must be >= 0, got " + std::to_string(patches));
    requireFinite("--max-edge", maxEdge, 0);
    o.targetPatches = patches;
    o.maxPatchEdge = float(maxEdge);
    if (maxEdgeFraction >= 0 || std::isnan(maxEdgeFraction)) {
        if (!(maxEdgeFraction <= 1)) throw InputError("--max-edge-fraction: must be in [0, 1]");
        o.maxEdgeFraction = float(maxEdgeFraction);
    }
    o.splitContacts = splitContacts;
    if (!resolution.empty()) {
        int w = 0, h = 0;
        char extra = 0;
        if (std::sscanf(resolution.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w <= 0 || h <= 0 || w > 16384 ||
            h > 16384)
            throw InputError("--resolution: \"" + resolution + "\" is not WxH with 1 <= W, H <= 16384");
        o.width = w;
        o.height = h;
    }
    return o;
}

LoadOptions SceneFlags::loadOptionsFor(bool bundle) const {
    LoadOptions o = loadOptions();
    if (bundle) {
        prepareBundleScene(o, /*edgeFractionGiven=*/maxEdgeFraction >= 0);
        o.splitContacts = splitContacts;
    } else {
        o.splitContacts = false;  // only a patch average mixes the buried part in
    }
    return o;
}

void MethodFlags::add(CLI::App& app) {
    app.add_option("--method", settings.method, "bundle (default), path, light or lighttrace");
    app.add_option("--seed", settings.seed, "Random seed; the same seed and thread count give the same image");
    app.add_option("--sequence", options.sequence,
                   "bundle, light: source of randomization points (default strata for bundle, pcg for light; "
                   "rand, drand48, halton, hammersley, pin, sobol-owen, halton-cp); light then runs one chain");
    app.add_option("--threads", settings.threads, "Worker threads (0 = all cores)");
    app.add_option("--burn-in", settings.burnIn, "Discard the first K iterations (stochastic iteration)");
    app.add_flag("-q,--quiet", settings.quiet, "No progress or log lines on stderr");
    // Ray-bundle method.
    app.add_option("--engine", engine, "bundle: visibility engine, exact (default) or painter");
    app.add_option("--transfer", transfer, "bundle: two-way (default, w = 2π) or one-way (w = 4π)");
    app.add_option("--map-resolution", options.bundle.mapResolution,
                   "bundle: visibility map N x N (0 = from the patch count)");
    app.add_option("--eye", eye, "bundle: image estimate, phong (default) or per-patch");
    app.add_option("--gather", gather, "bundle: incoming light of the image estimate, line (default: at each "
                                       "visible point, from the map's lines near it) or patch (the patch's average)");
    app.add_option("--gather-radius", options.bundle.gatherRadius,
                   "bundle: --gather line: radius in map pixels of the first estimate; it shrinks as n^(-1/6)");
    app.add_option("--gather-every", options.bundle.gatherEvery,
                   "bundle: --gather line: gather at the visible points in every K-th iteration only (0, default: "
                   "K from the image and map sizes, 8 for the Cornell box at 256²)");
    app.add_option("--gather-shrink", options.bundle.gatherShrink,
                   "bundle: --gather line: the gather's correction enters with weight N/(N+n0) after N iterations");
    app.add_option("--eye-samples", options.bundle.eyeSamplesPerPixel, "bundle: item-buffer samples per pixel");
    app.add_option("--direct", direct, "bundle: direct light by shadow rays (shadow, default) or by the bundles "
                                       "alone (bundle, the paper's pure method)");
    app.add_option("--eye-direct-every", options.bundle.eyeDirectEvery,
                   "bundle: --direct shadow: the eye's shadow rays run in every K-th iteration only");
    app.add_option("--average-direct", options.bundle.averageDirect,
                   "bundle: --direct shadow: diffuse patches send the average of their shadow-ray estimates (on, "
                   "default) or only this iteration's (off)");
    app.add_option("--scheme", scheme, "bundle: iteration scheme, normal (default), semi (diffuse scenes only) "
                                       "or dstep; light: normal or dstep");
    app.add_option("--walk-length", options.bundle.walkLength, "bundle, light: D of --scheme dstep (default 8)");
    // Path tracer.
    app.add_option("--max-depth", options.path.maxDepth, "path: maximum path length (0 = Russian roulette only)");
    app.add_flag("--no-nee", noNee, "path: BSDF sampling only, no next-event estimation");
    // Light tracers.
    app.add_option("--chains", options.light.chains, "light, lighttrace: independent chains (0 = 64)");
}

void MethodFlags::resolve() {
    if (settings.threads < 0) throw InputError("--threads: must be >= 0");
    if (settings.burnIn < 0) throw InputError("--burn-in: must be >= 0");
    if (options.bundle.mapResolution < 0 || options.bundle.mapResolution > 8192)
        throw InputError("--map-resolution: must be in [0, 8192]");
    if (options.bundle.eyeSamplesPerPixel < 1 || options.bundle.eyeSamplesPerPixel > 256)
        throw InputError("--eye-samples: must be in [1, 256]");
    if (options.bundle.eyeDirectEvery < 1 || options.bundle.eyeDirectEvery > 1000000)
        throw InputError("--eye-direct-every: must be in [1, 1000000]");
    if (options.path.maxDepth < 0) throw InputError("--max-depth: must be >= 0");
    if (options.light.chains < 0) throw InputError("--chains: must be >= 0");
    if (engine == "exact") options.bundle.engine = BundleOptions::Engine::Exact;
    else if (engine == "painter") options.bundle.engine = BundleOptions::Engine::Painter;
    else throw InputError("--engine: unknown engine \"" + engine + "\" (available: exact, painter)");
    if (transfer == "two-way") options.bundle.twoWay = true;
    else if (transfer == "one-way") options.bundle.twoWay = false;
    else throw InputError("--transfer: unknown mode \"" + transfer + "\" (available: two-way, one-way)");
    if (eye == "phong") options.bundle.eye = BundleOptions::EyeEstimate::Phong;
    else if (eye == "per-patch") options.bundle.eye = BundleOptions::EyeEstimate::PerPatch;
    else throw InputError("--eye: unknown estimate \"" + eye + "\" (available: phong, per-patch)");
    if (gather == "line") options.bundle.gather = BundleOptions::Gather::Line;
    else if (gather == "patch") options.bundle.gather = BundleOptions::Gather::Patch;
    else throw InputError("--gather: unknown mode \"" + gather + "\" (available: line, patch)");
    requireFinite("--gather-radius", options.bundle.gatherRadius, 0);
    requireFinite("--gather-shrink", options.bundle.gatherShrink, 0);
    if (options.bundle.gatherEvery < 0 || options.bundle.gatherEvery > 1000000)
        throw InputError("--gather-every: must be in [0, 1000000]");
    if (options.bundle.gatherRadius > 16) throw InputError("--gather-radius: must be in [0, 16]");
    if (direct == "shadow") options.bundle.direct = BundleOptions::Direct::Shadow;
    else if (direct == "bundle") options.bundle.direct = BundleOptions::Direct::Bundle;
    else throw InputError("--direct: unknown mode \"" + direct + "\" (available: shadow, bundle)");
    options.bundle.scheme = parseScheme(scheme);
    if (options.bundle.walkLength < 1 || options.bundle.walkLength > 1000000)
        throw InputError("--walk-length: must be in [1, 1000000]");
    // The light method's chains have D-step iteration; semi-iteration would
    // need its complete radiance, which a chain of single points never has.
    const bool lightDStep = settings.method == "light" && options.bundle.scheme == BundleOptions::Scheme::DStep;
    if (options.bundle.scheme != BundleOptions::Scheme::Normal && settings.method != "bundle" && !lightDStep)
        throw InputError("--scheme: " + scheme + " is implemented for --method bundle" +
                         (scheme == "dstep" ? std::string(" and light") : std::string()) + " only, not " +
                         settings.method);
    if (lightDStep) options.light.walkLength = options.bundle.walkLength;
    options.path.nee = !noNee;
    checkMethodOptions(settings, options);
}

}  // namespace rb::cli
