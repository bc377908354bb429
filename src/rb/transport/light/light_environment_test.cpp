// Environment light in the light methods: a uniform sky Le enters through the
// disk of the scene's bounding sphere (environmentPower). Analytic check: a
// diffuse plane of albedo ρ that sees only the sky (and is seen filling the
// image) reflects L = ρ Le; the path tracer, which meets the sky at the end of
// its escaped rays, must agree. Then an open box, where the sky's light also
// bounces between the walls, against the path tracer.

#include "rb/scene/builder.h"
#include "rb/scene/formats/json_scene.h"
#include "rb/testing/sky_scenes.h"
#include "rb/transport/light/light_test_util.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace rb {
namespace {

constexpr int kSeeds = 8;
constexpr double kSigmas = 5.0;  // t with 7 d.o.f.: two-sided p ≈ 1.6e-3 per comparison

std::unique_ptr<Scene> sceneFrom(const std::string& text) {
    return buildScene(parseJsonScene("sky.json", text), LoadOptions{});
}

double imageMean(const Film& f) { return test::regionMean(f, [](int, int) { return true; }); }

test::MeanAndError lightMean(test::LightMethod method, const Scene& scene, int iterations) {
    LightOptions options;
    options.chains = 8;
    options.raysPerIteration = 2000;
    std::vector<double> v;
    for (int s = 0; s < kSeeds; ++s) v.push_back(imageMean(test::renderLight(method, scene, 40 + s, options, iterations)));
    return test::meanAndError(v);
}

test::MeanAndError pathMean(const Scene& scene, int spp) {
    std::vector<double> v;
    for (int s = 0; s < kSeeds; ++s) {
        RenderSettings settings;
        settings.seed = 80 + uint64_t(s);
        auto pt = makePathTracer(scene, settings);
        for (int i = 0; i < spp; ++i) pt->iterate(i);
        v.push_back(imageMean(pt->image()));
    }
    return test::meanAndError(v);
}

TEST(LightEnvironment, PlaneUnderTheSkyReflectsRhoTimesLe) {
    auto scene = sceneFrom(test::kPlaneUnderTheSky);
    const double expected = 0.5;  // ρ Le: the plane sees nothing but the sky
    for (auto method : {test::LightMethod::SingleRay, test::LightMethod::LightTrace}) {
        test::MeanAndError m = lightMean(method, *scene, 20);
        std::printf("  %s: %.5f ± %.5f (expected %.5f)\n",
                    method == test::LightMethod::SingleRay ? "light" : "lighttrace", m.mean, m.stdError, expected);
        EXPECT_NEAR(m.mean, expected, kSigmas * m.stdError);
        test::expectResolves({std::string(method == test::LightMethod::SingleRay ? "light" : "lighttrace") +
                                  " under the sky",
                              expected, m.stdError},
                             kSigmas);
    }
    test::MeanAndError p = pathMean(*scene, 16);
    // Cosine sampling makes the path tracer's estimate here exact (zero variance).
    EXPECT_NEAR(p.mean, expected, kSigmas * p.stdError + 1e-6);
}

TEST(LightEnvironment, OpenBoxUnderTheSkyAgreesWithPathTracer) {
    auto scene = sceneFrom(test::kOpenBoxUnderTheSky);
    test::MeanAndError p = pathMean(*scene, 256);
    for (auto method : {test::LightMethod::SingleRay, test::LightMethod::LightTrace}) {
        test::MeanAndError l = lightMean(method, *scene, 20);
        const double se = std::hypot(l.stdError, p.stdError);
        std::printf("  %s: %.5f ± %.5f, path %.5f ± %.5f\n",
                    method == test::LightMethod::SingleRay ? "light" : "lighttrace", l.mean, l.stdError, p.mean,
                    p.stdError);
        // Power: missing the bounced sky light (about a third here) or the sky
        // altogether would be far outside.
        EXPECT_NEAR(l.mean, p.mean, kSigmas * se);
        test::expectResolves({std::string(method == test::LightMethod::SingleRay ? "light" : "lighttrace") +
                                  " against the path tracer in the open box",
                              p.mean, se},
                             kSigmas);
    }
}

}  // namespace
}  // namespace rb
