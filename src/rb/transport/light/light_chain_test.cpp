// The chain itself: bounded carried power on a real scene (SK98 §4: "the
// carried power never explodes"), unbiased emitter weights, and determinism
// across runs and thread counts.
#include "rb/scene/loader.h"
#include "rb/transport/light/light_test_util.h"
#include "rb/transport/light/single_ray.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>

namespace rb {

namespace {

std::unique_ptr<Scene> smallCornell(int res) {
    LoadOptions load;
    load.width = load.height = res;
    return loadScene("cornell", load);
}

bool bitIdentical(const Film& a, const Film& b) {
    return a.size() == b.size() && std::memcmp(a.pixels().data(), b.pixels().data(), a.size() * sizeof(Rgb)) == 0;
}

}  // namespace

TEST(LightChain, CarriedPowerStaysBelowEmittedOverOneMinusMaxAlbedo) {
    auto scene = smallCornell(16);
    double emitted = double(scene->emittedPower().luminance());
    double aMax = double(scene->maxAlbedo());
    ASSERT_GT(emitted, 0);
    ASSERT_LT(aMax, 1);
    double bound = emitted / (1 - aMax);
    SingleRayChain chain(*scene, 7, 0);
    double maxSeen = 0;
    for (int i = 0; i < 200000; ++i) {
        chain.step();
        maxSeen = std::max(maxSeen, double(chain.carriedPower().luminance()));
    }
    EXPECT_DOUBLE_EQ(maxSeen, chain.stats().maxCarriedLuminance);
    // Float rounding of the recursion is the only slack (relative 1e-5).
    EXPECT_LE(maxSeen, bound * (1 + 1e-5));
    // Not vacuous: walks of several bounces push the power well above Φe.
    EXPECT_GT(maxSeen, emitted * (1 + 0.5 * aMax));
    EXPECT_GT(chain.stats().walks, 0);
    EXPECT_LT(chain.stats().walks, chain.stats().rays);

    // The same bound over all chains of the integrator, through lightChainStats().
    LightOptions options;
    options.raysPerIteration = 1000;
    auto integrator = test::makeLight(test::LightMethod::SingleRay, *scene, 9, options);
    for (int i = 0; i < 3; ++i) integrator->iterate(i);
    ChainStats stats = lightChainStats(*integrator);
    EXPECT_LE(stats.rays, int64_t(64) * 3 * 1000);  // one transport ray per step at most
    EXPECT_LE(stats.maxCarriedLuminance, bound * (1 + 1e-5));
    EXPECT_GT(stats.maxCarriedLuminance, emitted);
}

TEST(LightChain, EmitterRayWeightsAverageToEmittedPower) {
    auto scene = smallCornell(8);
    Rng rng(3, 0);
    const int n = 20000;
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i) {
        auto e = sampleEmitterRay(*scene, rng);
        ASSERT_TRUE(e.has_value());
        for (int c = 0; c < 3; ++c) sum[c] += double(e->weight[c]);
    }
    Rgb phi = scene->emittedPower();
    // The weight π Le/pdfA is constant on one-colour emitters; allow float rounding
    // plus the spread between emitters of different colour (none in the Cornell box).
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c] / n, double(phi[c]), 1e-3 * double(phi[c]));
}

class LightDeterminism : public ::testing::TestWithParam<test::LightMethod> {};

TEST_P(LightDeterminism, SameSeedGivesBitIdenticalImages) {
    auto scene = smallCornell(24);
    LightOptions options;
    options.raysPerIteration = 50;
    Film a = test::renderLight(GetParam(), *scene, 5, options, 3);
    Film b = test::renderLight(GetParam(), *scene, 5, options, 3);
    Film c = test::renderLight(GetParam(), *scene, 6, options, 3);
    EXPECT_TRUE(bitIdentical(a, b));
    EXPECT_FALSE(bitIdentical(a, c));
}

TEST_P(LightDeterminism, OneAndTwoThreadsGiveBitIdenticalImages) {
    auto scene = smallCornell(24);
    LightOptions options;
    options.raysPerIteration = 50;
    Film one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = test::renderLight(GetParam(), *scene, 5, options, 3);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = test::renderLight(GetParam(), *scene, 5, options, 3);
    }
    EXPECT_TRUE(bitIdentical(one, two));
}

INSTANTIATE_TEST_SUITE_P(BothMethods, LightDeterminism,
                         ::testing::Values(test::LightMethod::SingleRay, test::LightMethod::LightTrace),
                         [](const ::testing::TestParamInfo<test::LightMethod>& p) {
                             return p.param == test::LightMethod::SingleRay ? "SingleRay" : "LightTrace";
                         });

}  // namespace rb
