// Cross-method (docs/algorithms.md): the ray-bundle method against the independent path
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
// differences, the figures the docs quote. Those tests run the pure method
// (Direct::Bundle); the Shadow tests below run the default, direct light by
// shadow rays, whose far lower noise lets them assert fixed targets too.

#include "rb/image/image_io.h"
#include "rb/scene/loader.h"
#include "rb/transport/bundle/bundle_test_util.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace rb {
namespace {

constexpr int kChains = 6;              ///< independent seeds per method (4 gave wall σ too uncertain for k = 4.5)
constexpr int kBundleIterations = 2500; ///< per chain, after burn-in
constexpr int kBurnIn = 20;
constexpr int kPathSpp = 256;           ///< per chain
/// Item-buffer samples per pixel. With the default 4, a fixed set of 4 points
/// per pixel stands for the pixel: at the light's edges (radiance 11 next to
/// 0.05) that aliasing alone holds the relative L1 near 9% whatever the
/// iteration count. 64 samples, one evaluated per iteration, cost the same per
/// iteration and let the L1 fall to 3.4% at 32k iterations (diffuse box).
constexpr int kEyeSamples = 64;

/// One cross-method comparison: which direct-light mode, how long the bundle chains run.
struct CompareCase {
    BundleOptions::Direct direct = BundleOptions::Direct::Bundle;
    int bundleIterations = kBundleIterations;
    int eyeSamples = kEyeSamples;
    bool finalGather = false;  ///< the final gather alone (final_gather.h)
    bool twoWay = true;
};

/// Returns the relative L1 and the largest |relative wall-mean difference|.
std::pair<double, double> compareWithPathTracer(const std::string& sceneName, const CompareCase& cc = {}) {
    const int bundleIterations = cc.bundleIterations;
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
        options.eyeSamplesPerPixel = cc.eyeSamples;
        options.direct = cc.direct;
        options.finalGather = cc.finalGather ? BundleOptions::FinalGatherMode::On : BundleOptions::FinalGatherMode::Off;
        options.twoWay = cc.twoWay;
        options.finalGatherFrom = 0;
        options.finalGatherShrink = 0;
        auto b = makeBundleIntegrator(*scene, settings, options);
        for (int i = 0; i < bundleIterations + kBurnIn; ++i) b->iterate(i);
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
    Film b = test::average(bundle, 0, kChains), p = test::average(path, 0, kChains);
    if (const char* dir = std::getenv("RB_TEST_OUTPUT")) {
        std::string tag = std::string(cc.direct == BundleOptions::Direct::Shadow ? "-shadow" : "") +
                          (cc.finalGather ? "-final" : "") + (cc.twoWay ? "" : "-oneway");
        writeExr(std::string(dir) + "/" + sceneName + "-bundle" + tag + ".exr", b);
        writeExr(std::string(dir) + "/" + sceneName + "-path.exr", p);
    }

    // L1 noise floor: for two independent half-averages A, B of the same chains,
    // E|mean − truth| = ½ E|A − B| per pixel (Gaussian per-pixel noise, which
    // thousands of iterations per chain make a good model). So without bias
    // L1(b, p) ≈ ½ L1(A_b, B_b) + ½ L1(A_p, B_p) at most (triangle inequality).
    const size_t half = kChains / 2;
    double noiseB = compareImages(test::average(bundle, 0, half), test::average(bundle, half, kChains)).relativeL1;
    double noiseP = compareImages(test::average(path, 0, half), test::average(path, half, kChains)).relativeL1;
    double l1 = compareImages(b, p).relativeL1;
    double l1Bound = 0.5 * noiseB + 0.5 * noiseP;
    std::printf("%s direct=%s%s%s: %zu patches; bundle %d×%d iterations (%.1f s), path %d×%d spp (%.1f s)\n",
                sceneName.c_str(), cc.direct == BundleOptions::Direct::Shadow ? "shadow" : "bundle",
                cc.finalGather ? " final-gather" : "", cc.twoWay ? "" : " one-way",
                scene->patches().size(), kChains, bundleIterations, std::chrono::duration<double>(t1 - t0).count(),
                kChains, kPathSpp, std::chrono::duration<double>(t2 - t1).count());
    std::printf("  relative L1 %.4f (noise-only expectation ≤ %.4f: bundle %.4f, path %.4f)\n", l1, l1Bound,
                0.5 * noiseB, 0.5 * noiseP);
    // 10% margin: the noise-floor estimate is itself an average over 4096 pixels
    // of two chains and fluctuates by a few percent.
    EXPECT_LE(l1, 1.1 * l1Bound) << sceneName << ": bias beyond the noise";

    double worstWall = 0;
    std::vector<int> obj = test::pixelObjects(*scene);
    for (size_t o = 0; o < scene->objects().size(); ++o) {
        int pixels = 0;
        for (int x : obj) pixels += x == int(o);
        if (pixels < 20) continue;  // too few whole pixels for a mean
        test::WallStats wb = test::wallStats(bundle, obj, int(o)), wp = test::wallStats(path, obj, int(o));
        double se = std::sqrt(wb.standardError * wb.standardError + wp.standardError * wp.standardError);
        std::printf("  %-12s %5d px  bundle %.5f ± %.5f  path %.5f ± %.5f  (%+.2f%%, %.1f σ)\n",
                    scene->objects()[o].name.c_str(), pixels, wb.mean, wb.standardError, wp.mean, wp.standardError,
                    100 * (wb.mean / wp.mean - 1), (wb.mean - wp.mean) / se);
        // k = 4.5 with se from 6 chains per method (≈ 10 d.o.f. Welch): p ≈ 0.001 per wall.
        EXPECT_LE(std::fabs(wb.mean - wp.mean), 4.5 * se) << sceneName << " " << scene->objects()[o].name;
        worstWall = std::max(worstWall, std::fabs(wb.mean / wp.mean - 1));
    }
    return {l1, worstWall};
}

TEST(CornellSlow, BundleMatchesPathTracerOnTessellatedBox) { compareWithPathTracer("cornell"); }

TEST(CornellSlow, BundleMatchesPathTracerOnGlossyBox) { compareWithPathTracer("cornell-glossy"); }

// Direct light by shadow rays (direct_light.h): the same noise-derived criteria,
// and the fixed targets (relative L1 ≤ 5%, every wall mean within 2%).
// The L1 here is against a path tracer of kChains × kPathSpp spp, whose own
// noise is part of it (printed as "path").
// 800: at 400 the short block's chain spread (±1.6%) was close to the 2% target itself.
constexpr int kShadowIterations = 800;

TEST(CornellSlow, ShadowDirectMatchesPathTracerOnTessellatedBox) {
    auto [l1, wall] = compareWithPathTracer("cornell", {BundleOptions::Direct::Shadow, kShadowIterations});
    EXPECT_LE(l1, 0.05);
    EXPECT_LE(wall, 0.02);
}

TEST(CornellSlow, ShadowDirectMatchesPathTracerOnGlossyBox) {
    // Only the L1 target: the glossy floor's reflection of the light reaches the
    // ceiling and the left wall through the bundles (a lobe toward a random d'),
    // and their means still carry 2–5% standard error at this cost (measured
    // 4×400 iterations: ceiling ±4.5%, left wall ±2.8%); the noise criterion
    // above still applies to every wall.
    auto [l1, wall] = compareWithPathTracer("cornell-glossy", {BundleOptions::Direct::Shadow, kShadowIterations});
    EXPECT_LE(l1, 0.05);
    std::printf("  worst wall %.2f%% (fixed 2%% target not asserted here)\n", 100 * wall);
}

// The final gather (final_gather.h) with its image alone: the same criteria
// and fixed targets as the default. On the glossy box its rays from the floor
// and the gold block go on past the non-diffuse vertices by BSDF sampling, so
// this also checks that continuation against the path tracer.
TEST(CornellSlow, FinalGatherMatchesPathTracerOnTessellatedBox) {
    auto [l1, wall] = compareWithPathTracer("cornell", {BundleOptions::Direct::Shadow, kShadowIterations,
                                                        kEyeSamples, true});
    EXPECT_LE(l1, 0.05);
    EXPECT_LE(wall, 0.02);
}

TEST(CornellSlow, FinalGatherMatchesPathTracerOnGlossyBox) {
    auto [l1, wall] = compareWithPathTracer("cornell-glossy", {BundleOptions::Direct::Shadow, kShadowIterations,
                                                               kEyeSamples, true});
    EXPECT_LE(l1, 0.05);
    EXPECT_LE(wall, 0.02);
}

// One-way transfer (w = 4π, light along +d only) outside the furnace: the
// noise-derived criteria of the tests above, whose wall criterion (4.5 σ of
// the chains' spread) fails a wrong weight or a lost side; its noise is
// larger than two-way's, so no fixed target. Measured: worst wall −2.4%
// (2.6 σ); 4.5 σ is 2–12% of the walls' means (ceiling the widest), where
// the two-way weight 2π would take about a third of the indirect light.
TEST(CornellSlow, OneWayTransferMatchesPathTracerOnTessellatedBox) {
    CompareCase oneWay{BundleOptions::Direct::Shadow, kShadowIterations};
    oneWay.twoWay = false;
    auto [l1, wall] = compareWithPathTracer("cornell", oneWay);
    std::printf("  one-way: relative L1 %.4f, worst wall %.2f%%\n", l1, 100 * wall);
}

}  // namespace
}  // namespace rb
