// Cross-method (docs/algorithms.md): the ray-bundle method against the
// independent path tracer on tessellated Cornell boxes, wall by wall and over
// the whole image, within the noise both methods show over independent
// chains (seeds): any bias (wrong weights, missing bounces, finite-element
// bias larger than the noise) fails it. Heavy: the slow binary, one process
// per box (CMakeLists.txt), whose path-traced reference is made once.
//
// Which boxes. The Cornell box's light is small (≈0.05 sr seen from the
// floor): a uniformly random direction finds it rarely, so where the bundles
// carry its light (the pure method, Direct::Bundle, and one-way transfer) a
// wall's mean fluctuates by ~12% per chain at 2500 iterations, and 6 chains
// resolved only ±15–21% of the worst wall (at 4.5σ). Those are run in the
// glowing box instead: the same geometry, tessellation and materials with
// every surface emitting Le = 0.1 (its own light off), where every direction
// finds light and the same code resolves ±2–4% at a fraction of the cost.
// The small light stays for the default method (direct light by shadow
// rays), whose noise is low enough to assert the fixed targets too. The
// glossy box (Phong floor, rough gold block) glows as well: under its small
// light the gold block's mean, read by one direction per iteration through a
// narrow lobe, held ±10% at 6 × 800 iterations, and its final gather ±5% at
// 6 × 1000 (100 s).

#include "rb/image/image_io.h"
#include "rb/scene/loader.h"
#include "rb/testing/statistics.h"
#include "rb/transport/bundle/bundle_test_util.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

namespace rb {
namespace {

constexpr int kChains = 6;  ///< independent seeds per method
constexpr int kBurnIn = 20;
constexpr int kPathSpp = 256;  ///< per chain
/// A wall fails beyond this many standard errors of the difference: with
/// 6 chains per method (≈ 10 d.o.f. Welch) p ≈ 0.001 per wall.
constexpr double kSigmas = 4.5;
/// Item-buffer samples per pixel. With 4, a fixed set of 4 points per pixel
/// stands for the pixel: at the light's edges (radiance 11 next to
/// 0.05) that aliasing alone holds the relative L1 near 9% whatever the
/// iteration count. 64 samples, one evaluated per iteration, cost the same per
/// iteration and let the L1 fall to 3.4% at 32k iterations (diffuse box).
constexpr int kEyeSamples = 64;

/// A scene and its path-traced chains, made once per process.
struct Box {
    std::unique_ptr<Scene> scene;
    std::vector<Film> path;
};

const Box& box(const std::string& name) {
    static std::map<std::string, Box> boxes;
    auto found = boxes.find(name);
    if (found != boxes.end()) return found->second;
    // The small-light box at 64² and 10k patches (its fixed 2% targets need
    // the finer patches: at 2500 the tall block came out 2.9% dark); the
    // glowing ones at 32² and 2500, which their power does not need more than.
    LoadOptions lo;
    const bool glows = name.rfind("glowing ", 0) == 0;
    lo.targetPatches = glows ? 2500 : 10000;
    lo.width = lo.height = glows ? 32 : 64;
    Box b;
    b.scene = glows ? test::glowingBox(name.substr(8), lo) : loadScene(name, lo);
    const auto t0 = std::chrono::steady_clock::now();
    for (int c = 0; c < kChains; ++c) {
        RenderSettings settings;
        settings.seed = uint64_t(200 + c);
        auto p = makePathTracer(*b.scene, settings);
        for (int i = 0; i < kPathSpp; ++i) p->iterate(i);
        b.path.push_back(p->image());
    }
    std::printf("%s: %zu patches; path %d×%d spp (%.1f s)\n", name.c_str(), b.scene->patches().size(), kChains,
                kPathSpp, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return boxes.emplace(name, std::move(b)).first->second;
}

/// One cross-method comparison: the direct-light mode, the final gather, the
/// transfer, how long the bundle chains run.
struct CompareCase {
    BundleOptions::Direct direct = BundleOptions::Direct::Shadow;
    int bundleIterations = 800;
    bool finalGather = false;  ///< the final gather alone (final_gather.h)
    bool twoWay = true;
};

/// The relative L1 and the largest |relative wall-mean difference|.
struct Agreement {
    double l1 = 0, worstWall = 0;
};

Agreement compareWithPathTracer(const std::string& boxName, const CompareCase& cc) {
    const Box& b = box(boxName);
    const Scene& scene = *b.scene;
    std::vector<Film> bundle;
    const auto t0 = std::chrono::steady_clock::now();
    for (int c = 0; c < kChains; ++c) {
        RenderSettings settings;
        settings.seed = uint64_t(100 + c);
        settings.burnIn = kBurnIn;
        BundleOptions options;
        options.eyeSamplesPerPixel = kEyeSamples;
        options.direct = cc.direct;
        options.finalGather = cc.finalGather ? BundleOptions::FinalGatherMode::On : BundleOptions::FinalGatherMode::Off;
        options.twoWay = cc.twoWay;
        options.finalGatherFrom = 0;
        options.finalGatherShrink = 0;
        auto it = makeBundleIntegrator(scene, settings, options);
        for (int i = 0; i < cc.bundleIterations + kBurnIn; ++i) it->iterate(i);
        bundle.push_back(it->image());
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Film mean = test::average(bundle, 0, kChains), path = test::average(b.path, 0, kChains);
    if (const char* dir = std::getenv("RB_TEST_OUTPUT")) {
        std::string tag = std::string(cc.direct == BundleOptions::Direct::Shadow ? "-shadow" : "") +
                          (cc.finalGather ? "-final" : "") + (cc.twoWay ? "" : "-oneway");
        writeExr(std::string(dir) + "/" + scene.name() + "-bundle" + tag + ".exr", mean);
        writeExr(std::string(dir) + "/" + scene.name() + "-path.exr", path);
    }

    // L1 noise floor: for two independent half-averages A, B of the same chains,
    // E|mean − truth| = ½ E|A − B| per pixel (Gaussian per-pixel noise, which
    // hundreds of iterations per chain make a good model). So without bias
    // L1(b, p) ≈ ½ L1(A_b, B_b) + ½ L1(A_p, B_p) at most (triangle inequality).
    const size_t half = kChains / 2;
    const double noiseB = compareImages(test::average(bundle, 0, half), test::average(bundle, half, kChains)).relativeL1;
    const double noiseP = compareImages(test::average(b.path, 0, half), test::average(b.path, half, kChains)).relativeL1;
    Agreement a;
    a.l1 = compareImages(mean, path).relativeL1;
    const double l1Bound = 0.5 * noiseB + 0.5 * noiseP;
    std::printf("%s direct=%s%s%s: bundle %d×%d iterations (%.1f s)\n", boxName.c_str(),
                cc.direct == BundleOptions::Direct::Shadow ? "shadow" : "bundle", cc.finalGather ? " final-gather" : "",
                cc.twoWay ? "" : " one-way", kChains, cc.bundleIterations, seconds);
    std::printf("  relative L1 %.4f (noise-only expectation ≤ %.4f: bundle %.4f, path %.4f)\n", a.l1, l1Bound,
                0.5 * noiseB, 0.5 * noiseP);
    // 10% margin: the noise-floor estimate is itself an average over the
    // pixels of two half-averages and fluctuates by a few percent.
    EXPECT_LE(a.l1, 1.1 * l1Bound) << boxName << ": bias beyond the noise";

    const std::vector<int> obj = test::pixelObjects(scene);
    std::vector<test::Comparison> walls;
    for (size_t o = 0; o < scene.objects().size(); ++o) {
        int pixels = 0;
        for (int x : obj) pixels += x == int(o);
        if (pixels < 20) continue;  // too few whole pixels for a mean
        const test::WallStats wb = test::wallStats(bundle, obj, int(o)), wp = test::wallStats(b.path, obj, int(o));
        const double se = std::hypot(wb.standardError, wp.standardError);
        const std::string& name = scene.objects()[o].name;
        std::printf("  %-12s %5d px  bundle %.5f ± %.5f  path %.5f ± %.5f  (%+.2f%%, %.1f σ)\n", name.c_str(), pixels,
                    wb.mean, wb.standardError, wp.mean, wp.standardError, 100 * (wb.mean / wp.mean - 1),
                    (wb.mean - wp.mean) / se);
        EXPECT_LE(std::fabs(wb.mean - wp.mean), kSigmas * se) << boxName << " " << name;
        walls.push_back({boxName + " " + name, wp.mean, se});
        a.worstWall = std::max(a.worstWall, std::fabs(wb.mean / wp.mean - 1));
    }
    // Every wall seen whole by 20 pixels is lit well enough to be asserted.
    test::expectResolves(test::weakest(walls), kSigmas);
    return a;
}

// Direct light by shadow rays (direct_light.h), the default: the noise
// criteria, and the fixed targets (relative L1 ≤ 5%, every wall mean
// within 2%). The L1 here is against a path tracer of kChains × kPathSpp
// spp, whose own noise is part of it (printed as "path").
// 800: at 400 the short block's chain spread (±1.6%) was close to the 2% target itself.
TEST(CornellSlow, ShadowDirectMatchesPathTracerOnTessellatedBox) {
    const Agreement a = compareWithPathTracer("cornell", {});
    EXPECT_LE(a.l1, 0.05);
    EXPECT_LE(a.worstWall, 0.02);
}

// The final gather (final_gather.h) with its image alone: the same criteria
// and fixed targets. 300 iterations: at 800 it resolved ±2.4%, at 400 ±3.4%.
TEST(CornellSlow, FinalGatherMatchesPathTracerOnTessellatedBox) {
    const Agreement a = compareWithPathTracer("cornell", {BundleOptions::Direct::Shadow, 300, true});
    EXPECT_LE(a.l1, 0.05);
    EXPECT_LE(a.worstWall, 0.02);
}

// The paper's pure method: every emitter's light carried by the bundles.
// 400 iterations: at 800 it resolved ±2.2%.
TEST(GlowingBoxSlow, PureBundleMatchesPathTracer) {
    compareWithPathTracer("glowing cornell", {BundleOptions::Direct::Bundle, 400});
}

// One-way transfer (w = 4π, light along +d only) outside the furnace; its
// noise is about twice two-way's, hence twice the iterations. A wrong weight
// or a lost side would take a third or more of the reflected light.
TEST(GlowingBoxSlow, OneWayTransferMatchesPathTracer) {
    compareWithPathTracer("glowing cornell", {BundleOptions::Direct::Bundle, 1600, false, false});
}

// Phong floor and rough gold block, with the default direct light: the
// emitters of at most a fifth of the area (all but the white walls) by shadow
// rays with MIS, the bundles' light read through the glossy lobes.
TEST(GlowingBoxSlow, ShadowDirectMatchesPathTracerOnGlossyBox) {
    compareWithPathTracer("glowing cornell-glossy", {});
}

// The final gather's rays from the floor and the gold block go on past the
// non-diffuse vertices by BSDF sampling: that continuation against the path
// tracer. 400 iterations: at 800 it resolved ±2.3%.
TEST(GlowingBoxSlow, FinalGatherMatchesPathTracerOnGlossyBox) {
    compareWithPathTracer("glowing cornell-glossy", {BundleOptions::Direct::Shadow, 400, true});
}

}  // namespace
}  // namespace rb
