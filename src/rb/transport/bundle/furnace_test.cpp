// Furnace (docs/algorithms.md): a closed tessellated sphere, uniform Le and diffuse
// albedo ρ, has L = Le/(1-ρ) everywhere — for the patch-projected operator too,
// since a constant L is exactly representable. Both engines, both transfers.

#include "rb/bsdf/materials.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"
#include "rb/scene/loader.h"
#include "rb/testing/statistics.h"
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

/// What a furnace test is named after, whose power it states: the radiance
/// the transfer leaves on the patches, or the image the eye estimates from it.
enum class Named { Transfer, Image };

/// `batches` of 40 estimates: 10 where ρ leaves the chains' variance small;
/// near the edge of finite variance (below) the batch means spread so much
/// more that 5σ needs about three times as many for ±5%.
void checkFurnace(const FurnaceCase& c, Named named = Named::Transfer, int batches = 10) {
    auto scene = test::wideFurnace(double(c.albedo), double(c.emission));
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
    const bool shadowServed = c.direct == BundleOptions::Direct::Shadow && c.shadowAreaFraction >= 1.0f;
    EXPECT_EQ(it.directLight() != nullptr, shadowServed) << caseName(c);

    // Burn-in K and batches: correlation between iterations decays like ρ^k, so
    // batches of 40 (ρ^40 ≤ 1.4e-4) are independent for practical purposes.
    const int K = 40, length = 40, M = batches * length;
    test::BatchMeans bm = test::runBatches(it, K, batches, length);
    const double rho = double(c.albedo), Le = double(c.emission);
    // Energy defect of normal iteration [SK98 §2]: iteration n (1-based)
    // carries bounces 0..n, so averaging n = K+1..K+M misses on average
    // Le/(1-ρ) · ρ^{K+2}(1-ρ^M)/((1-ρ)M) — below 1e-6 here, kept for honesty.
    const double expected = Le / (1 - rho) - Le / (1 - rho) * std::pow(rho, K + 2) * (1 - std::pow(rho, M)) / ((1 - rho) * M);
    // k = 5 batch standard errors (t with 9 d.o.f.: two-sided p ≈ 7e-4) for
    // every check. The patches send on all but the emission that shadow rays
    // serve, which the eye adds where it looks.
    const test::MeanAndError leaving = test::meanAndError(bm.leaving);
    const double expectedLeaving = shadowServed ? expected - Le : expected;
    EXPECT_NEAR(leaving.mean, expectedLeaving, 5 * leaving.stdError) << caseName(c) << " leaving radiance";
    std::vector<test::Comparison> channels;
    for (int ch = 0; ch < 3; ++ch) {
        double mean, se;
        bm.imageMean(ch, mean, se);
        EXPECT_NEAR(mean, expected, 5 * se) << caseName(c) << " channel " << ch;
        EXPECT_GT(se, 0.0);
        channels.push_back({caseName(c) + " image channel " + std::to_string(ch), expected, se});
    }
    // Power: a weight w halved would give Le/(1-ρ/2), 33% low at ρ = 0.5.
    // The image's noise is mostly the direction's, which the few patches it
    // sees share; over the whole sphere it cancels.
    if (named == Named::Transfer)
        test::expectResolves({caseName(c) + " leaving radiance", expectedLeaving, leaving.stdError}, 5);
    else
        test::expectResolves(test::weakest(channels), 5);
    // Every pixel (k = 8 for 144 pixels × 3 channels: t9 two-sided p ≈ 2e-5 each).
    const Film& f = bm.batches[0];
    for (size_t p = 0; p < f.size(); ++p)
        EXPECT_NEAR(bm.mean(p, 1), expected, 8 * bm.standardError(p, 1) + 1e-6) << caseName(c) << " pixel " << p;
}

TEST(Furnace, BundleTransferMatchesLeOverOneMinusRho) {
    // Two values of ρ each: an estimator with a wrong (1-ρ) dependence (a
    // missing or doubled bounce) cannot match both. One two-way iteration
    // multiplies a furnace patch's radiance by 2ρ|cos θ| (second moment
    // 4ρ²/3), one one-way iteration by 4ρ|cos θ| for half the directions and
    // 0 for the rest (8ρ²/3): the chain's variance is infinite from ρ = 0.87
    // two-way and ρ = √(3/8) ≈ 0.61 one-way, where a batch standard error
    // estimates nothing (docs/algorithms.md), and grows fast toward them. So
    // two-way runs at 0.5 and 0.7, one-way at 0.3 and 0.2; at 0.8 two-way
    // and 0.5 one-way 400 estimates resolved only ±18% and ±14%.
    for (auto engine : {BundleOptions::Engine::Exact, BundleOptions::Engine::Painter}) {
        checkFurnace({0.5f, 0.5f, engine, true});
        checkFurnace({0.7f, 0.3f, engine, true}, Named::Transfer, 28);
        checkFurnace({0.3f, 0.7f, engine, false});
        checkFurnace({0.2f, 0.8f, engine, false});
    }
}

TEST(Furnace, EyeEstimatesMatchLeOverOneMinusRho) {
    // Vertex smoothing averages equal values, so the per-patch estimate is exact
    // here too; and evaluating all item-buffer samples every iteration.
    checkFurnace({0.5f, 0.5f, BundleOptions::Engine::Exact, true, BundleOptions::EyeEstimate::PerPatch, 1},
                 Named::Image);
    checkFurnace({0.5f, 0.5f, BundleOptions::Engine::Exact, true, BundleOptions::EyeEstimate::Phong, 0}, Named::Image);
}

// Direct light by shadow rays with every patch an emitter: D is then the light
// of the whole sphere, ρ Le, and the bundles must carry only the rest. Counting
// Le twice would give (Le + ρ Le)/(1-ρ); dropping the emitters' reflected light,
// Le(1+ρ). Both lie far outside the tolerance. The patches cast their shadow
// rays in every 8th iteration only (the default patch-direct-every): an
// average divided by the iterations instead of its estimates is 8x too dark.
TEST(Furnace, ShadowRayDirectLightMatchesLeOverOneMinusRho) {
    const auto shadow = BundleOptions::Direct::Shadow;
    const auto exact = BundleOptions::Engine::Exact;
    checkFurnace({0.5f, 0.5f, exact, true, BundleOptions::EyeEstimate::Phong, 1, shadow, 1.0f});
    checkFurnace({0.7f, 0.3f, exact, true, BundleOptions::EyeEstimate::Phong, 1, shadow, 1.0f}, Named::Transfer, 28);
    checkFurnace({0.3f, 0.7f, exact, false, BundleOptions::EyeEstimate::Phong, 1, shadow, 1.0f});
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
    checkFurnace({0.5f, 0.5f, exact, true, phong, 1, bundle, 0.2f, true}, Named::Image);
    checkFurnace({0.5f, 0.5f, exact, true, phong, 1, shadow, 1.0f, true}, Named::Image);
    // 14 batches: with 10 the case resolved ±5.0003% once the item buffer's
    // points were traced again, at the power limit itself.
    checkFurnace({0.8f, 0.2f, exact, true, phong, 1, shadow, 1.0f, true}, Named::Image, 14);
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
