// Cross-method (DESIGN §6): the ray-bundle method against the independent path
// tracer on the same tessellated Cornell boxes (diffuse; and glossy Phong floor
// + rough gold block), 10k patches, 64×64. Heavy: its own binary, label "slow".
//
// The bundle method converges slowly on the Cornell box: its small light
// (≈0.05 sr seen from the floor) is found by a uniformly random direction only
// rarely, so per-wall means fluctuate by ~15% at 1500 iterations and a 2%
// agreement would need ~10⁵ iterations. The test therefore measures the noise
// of both methods from independent chains (seeds) and asks for agreement within
// that noise — any bias (wrong weights, missing bounces, finite-element bias
// larger than the noise) fails it. It prints the relative L1 and per-wall
// differences, the figures the docs quote.

#include "rb/image/image_io.h"
#include "rb/scene/loader.h"
#include "rb/transport/bundle/bundle_iteration.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace rb {
namespace {

constexpr int kChains = 4;              ///< independent seeds per method
constexpr int kBundleIterations = 2500; ///< per chain, after burn-in
constexpr int kBurnIn = 20;
constexpr int kPathSpp = 256;           ///< per chain
/// Item-buffer samples per pixel. With the default 4, a fixed set of 4 points
/// per pixel stands for the pixel: at the light's edges (radiance 11 next to
/// 0.05) that aliasing alone holds the relative L1 near 9% whatever the
/// iteration count. 64 samples, one evaluated per iteration, cost the same per
/// iteration and let the L1 fall to 3.4% at 32k iterations (diffuse box).
constexpr int kEyeSamples = 64;

/// Object of each pixel when all of its corner and centre rays hit the same
/// object (edge pixels mix walls and are left out of the per-wall means).
std::vector<int> pixelObjects(const Scene& scene) {
    const Camera& cam = scene.camera();
    std::vector<int> obj(size_t(cam.width()) * size_t(cam.height()), -1);
    const Vec2 offsets[5] = {{0.5f, 0.5f}, {0.02f, 0.02f}, {0.98f, 0.02f}, {0.02f, 0.98f}, {0.98f, 0.98f}};
    for (int y = 0; y < cam.height(); ++y)
        for (int x = 0; x < cam.width(); ++x) {
            int o = -2;
            for (Vec2 off : offsets) {
                auto hit = scene.rays().intersect(cam.generateRay({float(x) + off.x, float(y) + off.y}));
                int here = hit ? int(scene.patch(hit->patch).object) : -1;
                if (o == -2) o = here;
                else if (o != here) o = -1;
            }
            obj[size_t(y) * size_t(cam.width()) + size_t(x)] = o;
        }
    return obj;
}

Film average(const std::vector<Film>& films, size_t from, size_t to) {
    Film out(films[0].width(), films[0].height());
    for (size_t p = 0; p < out.size(); ++p) {
        Rgb s;
        for (size_t k = from; k < to; ++k) s += films[k][p];
        out[p] = s / float(to - from);
    }
    return out;
}

struct WallStats {
    double mean = 0, standardError = 0;
};
/// Mean over a wall's pixels, and its standard error from the spread of the chains.
WallStats wallStats(const std::vector<Film>& chains, const std::vector<int>& obj, int object) {
    std::vector<double> m;
    for (const Film& f : chains) {
        double s = 0;
        int n = 0;
        for (size_t p = 0; p < obj.size(); ++p)
            if (obj[p] == object) s += double(f[p].average()), ++n;
        m.push_back(s / std::max(1, n));
    }
    WallStats w;
    for (double x : m) w.mean += x / double(m.size());
    double s2 = 0;
    for (double x : m) s2 += (x - w.mean) * (x - w.mean);
    w.standardError = std::sqrt(s2 / double(m.size() - 1) / double(m.size()));
    return w;
}

void compareWithPathTracer(const std::string& sceneName) {
    LoadOptions lo;
    lo.targetPatches = 10000;
    lo.width = lo.height = 64;
    auto scene = loadScene(sceneName, lo);
    std::vector<Film> bundle, path;
    auto t0 = std::chrono::steady_clock::now();
    for (int c = 0; c < kChains; ++c) {
        RenderSettings settings;
        settings.seed = uint64_t(100 + c);
        settings.burnIn = kBurnIn;
        BundleOptions options;
        options.eyeSamplesPerPixel = kEyeSamples;
        auto b = makeBundleIntegrator(*scene, settings, options);
        for (int i = 0; i < kBundleIterations + kBurnIn; ++i) b->iterate(i);
        bundle.push_back(b->image());
    }
    auto t1 = std::chrono::steady_clock::now();
    for (int c = 0; c < kChains; ++c) {
        RenderSettings settings;
        settings.seed = uint64_t(200 + c);
        auto p = makePathTracer(*scene, settings);
        for (int i = 0; i < kPathSpp; ++i) p->iterate(i);
        path.push_back(p->image());
    }
    auto t2 = std::chrono::steady_clock::now();
    Film b = average(bundle, 0, kChains), p = average(path, 0, kChains);
    if (const char* dir = std::getenv("RB_TEST_OUTPUT")) {
        writeExr(std::string(dir) + "/" + sceneName + "-bundle.exr", b);
        writeExr(std::string(dir) + "/" + sceneName + "-path.exr", p);
    }

    // L1 noise floor: for two independent half-averages A, B of the same chains,
    // E|mean − truth| = ½ E|A − B| per pixel (Gaussian per-pixel noise, which
    // thousands of iterations per chain make a good model). So without bias
    // L1(b, p) ≈ ½ L1(A_b, B_b) + ½ L1(A_p, B_p) at most (triangle inequality).
    const size_t half = kChains / 2;
    double noiseB = compareImages(average(bundle, 0, half), average(bundle, half, kChains)).relativeL1;
    double noiseP = compareImages(average(path, 0, half), average(path, half, kChains)).relativeL1;
    double l1 = compareImages(b, p).relativeL1;
    double l1Bound = 0.5 * noiseB + 0.5 * noiseP;
    std::printf("%s: %zu patches; bundle %d×%d iterations (%.1f s), path %d×%d spp (%.1f s)\n", sceneName.c_str(),
                scene->patches().size(), kChains, kBundleIterations, std::chrono::duration<double>(t1 - t0).count(),
                kChains, kPathSpp, std::chrono::duration<double>(t2 - t1).count());
    std::printf("  relative L1 %.4f (noise-only expectation ≤ %.4f: bundle %.4f, path %.4f)\n", l1, l1Bound,
                0.5 * noiseB, 0.5 * noiseP);
    // 10% margin: the noise-floor estimate is itself an average over 4096 pixels
    // of two chains and fluctuates by a few percent.
    EXPECT_LE(l1, 1.1 * l1Bound) << sceneName << ": bias beyond the noise";

    std::vector<int> obj = pixelObjects(*scene);
    for (size_t o = 0; o < scene->objects().size(); ++o) {
        int pixels = 0;
        for (int x : obj) pixels += x == int(o);
        if (pixels < 20) continue;  // too few whole pixels for a mean
        WallStats wb = wallStats(bundle, obj, int(o)), wp = wallStats(path, obj, int(o));
        double se = std::sqrt(wb.standardError * wb.standardError + wp.standardError * wp.standardError);
        std::printf("  %-12s %5d px  bundle %.5f ± %.5f  path %.5f ± %.5f  (%+.2f%%, %.1f σ)\n",
                    scene->objects()[o].name.c_str(), pixels, wb.mean, wb.standardError, wp.mean, wp.standardError,
                    100 * (wb.mean / wp.mean - 1), (wb.mean - wp.mean) / se);
        // k = 4.5 with se from 4 chains per method (≈ 6 d.o.f. Welch): p ≈ 0.004 per wall.
        EXPECT_LE(std::fabs(wb.mean - wp.mean), 4.5 * se) << sceneName << " " << scene->objects()[o].name;
    }
}

TEST(CornellSlow, BundleMatchesPathTracerOnTessellatedBox) { compareWithPathTracer("cornell"); }

TEST(CornellSlow, BundleMatchesPathTracerOnGlossyBox) { compareWithPathTracer("cornell-glossy"); }

}  // namespace
}  // namespace rb
