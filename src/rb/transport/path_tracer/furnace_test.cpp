// Furnace: a closed sphere with uniform emission Le and diffuse albedo ρ has
// L = Le/(1-ρ) everywhere, for every tessellation [docs/algorithms.md].
#include "rb/scene/loader.h"
#include "rb/transport/path_tracer/path_test_util.h"

#include <gtest/gtest.h>

#include <string>

namespace rb {

namespace {

// Every pixel of a furnace image has the same expectation Le/(1-ρ), and the
// pixels are estimated from disjoint random numbers, so the spread of the pixel
// values around their mean gives the standard error of the image mean directly
// (1024 pixels: the error estimate itself is good to ~2%). k = 4 standard errors.
constexpr double kSigmas = 4.0;
constexpr int kRes = 32;
/// 16: at 32 the weakest channel resolved ±0.7–1.8%.
constexpr int kSpp = 16;

void expectFurnace(float albedo, float emission, bool nee) {
    SCOPED_TRACE("albedo=" + std::to_string(albedo) + " emission=" + std::to_string(emission) +
                 (nee ? " nee" : " bsdf-only"));
    auto scene = loadScene("furnace:albedo=" + std::to_string(albedo) + ",emission=" + std::to_string(emission),
                           LoadOptions{.width = kRes, .height = kRes});
    PathTracerOptions options;
    options.nee = nee;
    Film film = test::renderPath(*scene, 7, kSpp, options);
    ASSERT_TRUE(film.allFinite());
    const double expected = double(emission) / (1.0 - double(albedo));
    std::vector<test::Comparison> channels;
    for (int k = 0; k < 4; ++k) {
        std::vector<double> values;
        values.reserve(film.size());
        for (const Rgb& c : film.pixels()) values.push_back(k < 3 ? double(c[k]) : double(c.average()));
        test::MeanAndError m = test::meanAndError(values);
        SCOPED_TRACE(k < 3 ? "channel " + std::to_string(k) : std::string("channel average"));
        EXPECT_NEAR(m.mean, expected, kSigmas * m.stdError);
        channels.push_back({"albedo " + std::to_string(albedo) + (nee ? " nee" : " bsdf-only") +
                                (k < 3 ? " channel " + std::to_string(k) : std::string(" channel average")),
                            expected, m.stdError});
    }
    test::expectResolves(test::weakest(channels), kSigmas);
}

}  // namespace

TEST(Furnace, PathTracerMatchesLeOverOneMinusRho) {
    expectFurnace(0.5f, 0.5f, true);
    expectFurnace(0.5f, 0.5f, false);
}

// ρ = 0.8, Le = 0.2 also gives 1: an estimator with a wrong (1-ρ) dependence
// (e.g. a missing or doubled bounce) cannot match both furnaces.
TEST(Furnace, PathTracerMatchesLeOverOneMinusRhoAtHighAlbedo) {
    expectFurnace(0.8f, 0.2f, true);
    expectFurnace(0.8f, 0.2f, false);
}

}  // namespace rb
