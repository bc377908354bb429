// Furnace (docs/algorithms.md): a closed tessellated sphere, uniform Le and diffuse
// albedo ρ, has L = Le/(1-ρ) everywhere — for the patch-projected operator too,
// since a constant L is exactly representable. Both engines, both transfers.

#include "rb/bsdf/materials.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"
#include "rb/scene/loader.h"
#include "rb/transport/bundle/bundle_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rb {
namespace {

struct FurnaceCase {
    float albedo, emission;
    BundleOptions::Engine engine;
    bool twoWay;
    BundleOptions::EyeEstimate eye = BundleOptions::EyeEstimate::Phong;
    int eyeSamplesPerIteration = 1;
    /// Direct::Shadow with fraction 1 sends every emitter to the shadow rays.
    BundleOptions::Direct direct = BundleOptions::Direct::Bundle;
    float shadowAreaFraction = 0.2f;
    /// The final gather alone (weight 1 from the start).
    bool finalGather = false;
};

std::string caseName(const FurnaceCase& c) {
    return std::string(c.engine == BundleOptions::Engine::Exact ? "exact" : "painter") +
           (c.twoWay ? " two-way" : " one-way") + " rho=" + std::to_string(c.albedo) +
           (c.eye == BundleOptions::EyeEstimate::Phong ? " phong" : " per-patch") + " spi=" +
           std::to_string(c.eyeSamplesPerIteration) +
           (c.direct == BundleOptions::Direct::Shadow ? " direct=shadow" : " direct=bundle") +
           (c.finalGather ? " final-gather" : "");
}

void checkFurnace(const FurnaceCase& c) {
    std::string spec = "furnace:albedo=" + std::to_string(c.albedo) + ",emission=" + std::to_string(c.emission);
    LoadOptions lo;
    lo.width = lo.height = 12;
    auto scene = loadScene(spec, lo);
    RenderSettings settings;
    settings.seed = 17;
    BundleOptions options;
    options.engine = c.engine;
    options.twoWay = c.twoWay;
    options.eye = c.eye;
    options.eyeSamplesPerIteration = c.eyeSamplesPerIteration;
    options.direct = c.direct;
    options.shadowAreaFraction = c.shadowAreaFraction;
    options.finalGather = c.finalGather ? BundleOptions::FinalGatherMode::On : BundleOptions::FinalGatherMode::Off;
    options.finalGatherFrom = 0;
    options.finalGatherShrink = 0;
    BundleIteration it(*scene, settings, options);
    // Every patch emits (area fraction 1): shadow rays only when forced.
    EXPECT_EQ(it.directLight() != nullptr,
              c.direct == BundleOptions::Direct::Shadow && c.shadowAreaFraction >= 1.0f) << caseName(c);

    // Burn-in K and batches: correlation between iterations decays like ρ^k, so
    // batches of 40 (ρ^40 ≤ 1.4e-4) are independent for practical purposes.
    const int K = 40, batches = 10, length = 40, M = batches * length;
    test::BatchMeans bm = test::runBatches(it, K, batches, length);
    const double rho = double(c.albedo), Le = double(c.emission);
    // Energy defect of normal iteration [SK98 §2]: iteration n (1-based)
    // carries bounces 0..n, so averaging n = K+1..K+M misses on average
    // Le/(1-ρ) · ρ^{K+2}(1-ρ^M)/((1-ρ)M) — below 1e-6 here, kept for honesty.
    const double expected = Le / (1 - rho) - Le / (1 - rho) * std::pow(rho, K + 2) * (1 - std::pow(rho, M)) / ((1 - rho) * M);
    for (int ch = 0; ch < 3; ++ch) {
        double mean, se;
        bm.imageMean(ch, mean, se);
        // k = 5 batch standard errors (t with 9 d.o.f.: two-sided p ≈ 7e-4).
        EXPECT_NEAR(mean, expected, 5 * se) << caseName(c) << " channel " << ch;
        EXPECT_GT(se, 0.0);
        // Power: with w halved the answer would be Le/(1-ρ/2) (w doubled diverges for
        // ρ ≥ 0.5); the test must resolve that gap at the same k.
        const double halved = Le / (1 - rho / 2);
        EXPECT_LT(5 * se, expected - halved) << caseName(c);
    }
    // Every pixel (k = 8 for 144 pixels × 3 channels: t9 two-sided p ≈ 2e-5 each).
    const Film& f = bm.batches[0];
    for (size_t p = 0; p < f.size(); ++p)
        EXPECT_NEAR(bm.mean(p, 1), expected, 8 * bm.standardError(p, 1) + 1e-6) << caseName(c) << " pixel " << p;
}

TEST(Furnace, BundleTransferMatchesLeOverOneMinusRho) {
    for (auto engine : {BundleOptions::Engine::Exact, BundleOptions::Engine::Painter})
        for (bool twoWay : {true, false}) {
            checkFurnace({0.5f, 0.5f, engine, twoWay});
            // One one-way iteration multiplies a furnace patch's radiance by
            // 4ρ|cos θ| for half the directions and 0 for the rest: second
            // moment 8ρ²/3, above 1 from ρ = √(3/8) ≈ 0.61, where the chain's
            // variance is infinite and a batch standard error estimates
            // nothing (two-way: 4ρ²/3, up to 0.87; docs/algorithms.md). So
            // one-way's second case is ρ = 0.4, two-way's 0.8.
            if (twoWay) checkFurnace({0.8f, 0.2f, engine, twoWay});
            else checkFurnace({0.4f, 0.6f, engine, twoWay});
        }
}

TEST(Furnace, EyeEstimatesMatchLeOverOneMinusRho) {
    // Vertex smoothing averages equal values, so the per-patch estimate is exact
    // here too; and evaluating all item-buffer samples every iteration.
    checkFurnace({0.5f, 0.5f, BundleOptions::Engine::Exact, true, BundleOptions::EyeEstimate::PerPatch, 1});
    checkFurnace({0.5f, 0.5f, BundleOptions::Engine::Exact, true, BundleOptions::EyeEstimate::Phong, 0});
}

// Direct light by shadow rays with every patch an emitter: D is then the light
// of the whole sphere, ρ Le, and the bundles must carry only the rest. Counting
// Le twice would give (Le + ρ Le)/(1-ρ); dropping the emitters' reflected light,
// Le(1+ρ). Both lie far outside the tolerance.
TEST(Furnace, ShadowRayDirectLightMatchesLeOverOneMinusRho) {
    const auto shadow = BundleOptions::Direct::Shadow;
    const auto exact = BundleOptions::Engine::Exact;
    checkFurnace({0.5f, 0.5f, exact, true, BundleOptions::EyeEstimate::Phong, 1, shadow, 1.0f});
    checkFurnace({0.8f, 0.2f, exact, true, BundleOptions::EyeEstimate::Phong, 1, shadow, 1.0f});
    checkFurnace({0.5f, 0.5f, exact, false, BundleOptions::EyeEstimate::Phong, 1, shadow, 1.0f});
    checkFurnace({0.5f, 0.5f, exact, true, BundleOptions::EyeEstimate::PerPatch, 1, shadow, 1.0f});
    // Default fraction: the furnace's emitter is large, so the bundles keep it.
    checkFurnace({0.5f, 0.5f, exact, true, BundleOptions::EyeEstimate::Phong, 1, shadow, 0.2f});
}

// The final gather reads Le at the first hit, the emitters' direct light there
// (by a shadow ray) and the bundles' averaged irradiance.
// Counting the hit's direct light twice would give Le(1 + ρ + ρ/(1-ρ)) ≈ 2.5 Le
// at ρ = 0.5 instead of 2 Le; leaving the cache out, Le(1 + ρ).
TEST(Furnace, FinalGatherMatchesLeOverOneMinusRho) {
    const auto shadow = BundleOptions::Direct::Shadow, bundle = BundleOptions::Direct::Bundle;
    const auto exact = BundleOptions::Engine::Exact;
    const auto phong = BundleOptions::EyeEstimate::Phong;
    checkFurnace({0.5f, 0.5f, exact, true, phong, 1, bundle, 0.2f, true});
    checkFurnace({0.5f, 0.5f, exact, true, phong, 1, shadow, 1.0f, true});
    checkFurnace({0.8f, 0.2f, exact, true, phong, 1, shadow, 1.0f, true});
}

TEST(BundleMaterial, DiffuseShortcutMatchesLambertEval) {
    auto lambert = makeLambert(Rgb(0.2f, 0.5f, 0.8f));
    ASSERT_TRUE(lambert->isDiffuse());
    BundleMaterial fast{lambert.get(), Rgb(), true, lambert->eval({0, 0, 1}, {0, 0, 1}), Rgb()};
    BundleMaterial slow{lambert.get(), Rgb(), false, Rgb(), Rgb()};
    Rng rng(3, 4);
    for (int i = 0; i < 1000; ++i) {
        Vec3 wi = uniformSphere(rng.next2D()), wo = uniformSphere(rng.next2D());
        Rgb a = evalBsdf(fast, wi, wo), b = evalBsdf(slow, wi, wo);
        for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(a[c], b[c]);
    }
}

}  // namespace
}  // namespace rb
