// Error against wall time on the Cornell box (docs/data/direct_light.csv):
// the ray-bundle method with --direct bundle and --direct shadow, and the path
// tracer, each run for T seconds of iterations (setup — tessellation, BVH,
// item buffer — is reported apart), then compared with a long path-traced
// reference (relative L1, as `raybundle compare`).
//   bench_direct_light REF.exr [--make-ref SPP] [--res 256] [--patches 10000]
//                      [--threads 2] [--eye-samples 16] [--times 0.5,1,2,4,8] [--methods ...]
//                      [--iters 50,100]   (fixed iteration counts instead of times: load-independent)
//                      [--ref-depth 2]    (reference path tracer's maxDepth; 2 = Le + direct light)
// Method "eyedirect": only the eye's shadow-ray part (Le + direct light, the
// bundles' incoming radiance zero), to compare with a --ref-depth 2 reference:
// how much of the error is the direct light's.
// The reference is made (and written to REF.exr) when --make-ref is given.

#include "rb/core/math.h"
#include "rb/image/image_io.h"
#include "rb/scene/loader.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/bundle_iteration.h"
#include "rb/transport/bundle/direct_light.h"
#include "rb/transport/bundle/eye_estimate.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::vector<double> parseList(const std::string& s) {
    std::vector<double> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stod(item));
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace rb;
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s REF.exr [--make-ref SPP] [--res N] [--patches N] [--threads N] "
                             "[--eye-samples N] [--times list] [--methods bundle,shadow,path]\n", argv[0]);
        return 2;
    }
    std::string ref = argv[1], methods = "bundle,shadow,path", times = "0.5,1,2,4,8", iters;
    int res = 256, patches = 10000, threads = 2, eyeSamples = 16, makeRef = 0, refDepth = 0;
    for (int i = 2; i + 1 < argc; i += 2) {
        std::string a = argv[i], v = argv[i + 1];
        if (a == "--make-ref") makeRef = std::atoi(v.c_str());
        else if (a == "--res") res = std::atoi(v.c_str());
        else if (a == "--patches") patches = std::atoi(v.c_str());
        else if (a == "--threads") threads = std::atoi(v.c_str());
        else if (a == "--eye-samples") eyeSamples = std::atoi(v.c_str());
        else if (a == "--times") times = v;
        else if (a == "--methods") methods = v;
        else if (a == "--iters") iters = v;
        else if (a == "--ref-depth") refDepth = std::atoi(v.c_str());
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    LoadOptions lo;
    lo.width = lo.height = res;
    if (makeRef > 0) {
        auto scene = loadScene("cornell", lo);
        RenderSettings s;
        s.seed = 987654321;
        PathTracerOptions po;
        po.maxDepth = refDepth;
        auto pt = makePathTracer(*scene, s, po);
        auto t0 = Clock::now();
        for (int i = 0; i < makeRef; ++i) pt->iterate(i);
        writeExr(ref, pt->image());
        std::fprintf(stderr, "reference: %d spp in %.1f s\n", makeRef, since(t0));
    }
    const Film reference = readImage(ref);
    std::printf("method,direct,patches,eye_samples,threads,time_s,setup_s,iterations,rel_l1\n");
    std::stringstream ms(methods);
    for (std::string method; std::getline(ms, method, ',');) {
        const bool byIterations = !iters.empty();
        for (double T : parseList(byIterations ? iters : times)) {
            auto t0 = Clock::now();
            LoadOptions l = lo;
            l.targetPatches = method == "path" ? 0 : patches;
            auto scene = loadScene("cornell", l);
            RenderSettings s;
            s.seed = 1;
            std::unique_ptr<Integrator> integrator;
            BundleOptions b;
            b.eyeSamplesPerPixel = eyeSamples;
            if (method == "eyedirect") {
                PatchGeometry g = PatchGeometry::build(scene->patches());
                g.materials = bundleMaterials(*scene, shadowMaterials(*scene, b));
                DirectLight direct(*scene, g, shadowMaterials(*scene, b), s.seed);
                EyeEstimator eye(*scene, g, EyeSampling::from(b), s.seed);
                PatchIncoming none;
                none.resize(g.size());
                std::vector<double> sums(3 * size_t(res) * size_t(res), 0.0);
                double setupEye = since(t0);
                auto t1 = Clock::now();
                int64_t n = 0;
                auto more = [&] { return !iters.empty() ? n < int64_t(T) : since(t1) < T; };
                while (more()) {
                    eye.accumulate(none, {0, 0, 1}, kTwoPi, true, n, sums, EyeDirectPass{&direct, n});
                    ++n;
                }
                Film f(res, res);
                for (size_t p = 0; p < f.size(); ++p)
                    for (int c = 0; c < 3; ++c) f[p][c] = float(sums[3 * p + c] / double(n));
                std::printf("eyedirect,shadow,%zu,%d,%d,%.2f,%.2f,%lld,%.5f\n", scene->patches().size(), eyeSamples,
                            threads, since(t1), setupEye, (long long)n, compareImages(f, reference).relativeL1);
                std::fflush(stdout);
                continue;
            }
            if (method == "path") {
                integrator = makePathTracer(*scene, s);
            } else {
                b.direct = method == "shadow" ? BundleOptions::Direct::Shadow : BundleOptions::Direct::Bundle;
                integrator = makeBundleIntegrator(*scene, s, b);
            }
            double setup = since(t0);
            auto t1 = Clock::now();
            int64_t n = 0;
            if (byIterations) {
                while (n < int64_t(T)) integrator->iterate(n++);
            } else {
                while (since(t1) < T) integrator->iterate(n++);
            }
            double l1 = compareImages(integrator->image(), reference).relativeL1;
            std::printf("%s,%s,%zu,%d,%d,%.2f,%.2f,%lld,%.5f\n", method == "path" ? "path" : "bundle",
                        method == "path" ? "-" : method.c_str(), scene->patches().size(),
                        method == "path" ? 0 : eyeSamples, threads, since(t1), setup, (long long)n, l1);
            std::fflush(stdout);
        }
    }
    return 0;
}
