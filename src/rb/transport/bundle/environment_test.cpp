// Environment light in the ray-bundle method: a global line that leaves the
// scene brings the sky's Le to the last patch it crossed (transfer.h). A
// diffuse plane that sees only the sky reflects exactly L = ρ Le; an open box
// adds the sky's light bounced between the walls, against the path tracer.
// The means come from independent seeds, so each test states the smallest
// bias it resolves. Seconds each: they run with the slow tests.

#include "rb/scene/builder.h"
#include "rb/scene/formats/json_scene.h"
#include "rb/testing/sky_scenes.h"
#include "rb/testing/statistics.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/path_tracer/path_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace rb {
namespace {

constexpr int kSeeds = 8;
constexpr double kSigmas = 5.0;  // t with 7 d.o.f.: two-sided p ≈ 1.6e-3 per comparison

std::unique_ptr<Scene> sceneFrom(const char* text, int patches) {
    LoadOptions options;
    prepareBundleScene(options);
    options.targetPatches = patches;
    return buildScene(parseJsonScene("sky.json", text), options);
}

test::MeanAndError bundleMean(const Scene& scene, int iterations, BundleOptions::Direct direct) {
    std::vector<double> v;
    for (int s = 0; s < kSeeds; ++s) {
        RenderSettings settings;
        settings.seed = 60 + uint64_t(s);
        BundleOptions options;
        options.direct = direct;
        auto it = makeBundleIntegrator(scene, settings, options);
        for (int i = 0; i < iterations; ++i) it->iterate(i);
        v.push_back(test::channelMeans(it->image())[3]);
    }
    return test::meanAndError(v);
}

test::MeanAndError pathMean(const Scene& scene, int spp) {
    std::vector<double> v;
    for (int s = 0; s < kSeeds; ++s) v.push_back(test::channelMeans(test::renderPath(scene, 80 + uint64_t(s), spp))[3]);
    return test::meanAndError(v);
}

// One direction per iteration: the plane's estimate is ρ Le · 2|cos θ|, whose
// relative standard deviation is 1/√3, so resolving ±5% at 5σ takes about
// (5 · 0.577 / 0.05)² = 3300 iterations in all.
TEST(BundleEnvironmentSlow, PlaneUnderTheSkyReflectsRhoTimesLe) {
    auto scene = sceneFrom(test::kPlaneUnderTheSky, 128);
    const double expected = 0.5;  // ρ Le: the plane sees nothing but the sky
    // The sky is no emitter with an area: the shadow-ray default carries it by the bundles.
    const test::MeanAndError m = bundleMean(*scene, 450, BundleOptions::Direct::Shadow);
    std::printf("  %.5f ± %.5f (expected %.5f)\n", m.mean, m.stdError, expected);
    EXPECT_NEAR(m.mean, expected, kSigmas * m.stdError + 1e-6);
    test::expectResolves({"the plane's image mean", expected, m.stdError}, kSigmas);
}

// The bounced light adds noise: 3× the iterations of the plane for the same
// resolution. (Not fewer: the final gather, on by default from the 1000th
// estimate, takes most of the noise of the last 400; at 700 iterations the
// test resolved only ±9%.)
TEST(BundleEnvironmentSlow, OpenBoxUnderTheSkyAgreesWithPathTracer) {
    auto scene = sceneFrom(test::kOpenBoxUnderTheSky, 600);
    const test::MeanAndError p = pathMean(*scene, 256);
    const test::MeanAndError b = bundleMean(*scene, 1400, BundleOptions::Direct::Shadow);
    const double se = std::hypot(b.stdError, p.stdError);
    std::printf("  bundle %.5f ± %.5f, path %.5f ± %.5f (%+.2f%%)\n", b.mean, b.stdError, p.mean, p.stdError,
                100 * (b.mean / p.mean - 1));
    // Power: the sky's light bounced between the walls is about a third of the
    // image; the test resolves far less than that.
    EXPECT_NEAR(b.mean, p.mean, kSigmas * se);
    test::expectResolves({"the open box's image mean against the path tracer", p.mean, se}, kSigmas);
}

}  // namespace
}  // namespace rb
