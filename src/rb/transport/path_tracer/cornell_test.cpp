// Path tracer on the Cornell box: finite images, and agreement of its two
// estimators (BSDF sampling alone vs BSDF sampling + NEE with MIS), which share
// no code for direct light: a wrong pdf conversion or MIS weight shows up here.
#include "rb/scene/builder.h"
#include "rb/scene/builtin/builtin_scenes.h"
#include "rb/scene/loader.h"
#include "rb/scene/shapes.h"
#include "rb/transport/path_tracer/path_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace rb {

namespace {

constexpr int kRes = 32;

// Image means per channel of K renders with independent seeds; their spread
// gives the standard error of each estimator (K - 1 = 15 degrees of freedom).
constexpr int kSeeds = 16;
/// Per seed. BSDF sampling alone has about four times the variance per
/// sample of NEE with MIS here, so it gets the larger share: the standard
/// error of the difference, dominated by it, then resolves ±5% of the dimmest
/// channel (16 spp each resolved ±6%).
constexpr int kNeeSpp = 16, kBsdfSpp = 44;
// k = 4 combined standard errors: with ~30 degrees of freedom P(|t| > 4) < 1e-3.
constexpr double kSigmas = 4.0;

std::array<test::MeanAndError, 4> seedStatistics(const Scene& scene, bool nee, uint64_t firstSeed, int spp) {
    PathTracerOptions options;
    options.nee = nee;
    std::array<std::vector<double>, 4> perSeed;
    for (int s = 0; s < kSeeds; ++s) {
        Film film = test::renderPath(scene, firstSeed + uint64_t(s), spp, options);
        std::array<double, 4> m = test::channelMeans(film);
        for (size_t k = 0; k < 4; ++k) perSeed[k].push_back(m[k]);
    }
    std::array<test::MeanAndError, 4> out;
    for (size_t k = 0; k < 4; ++k) out[k] = test::meanAndError(perSeed[k]);
    return out;
}

void expectNeeAndBsdfAgree(const Scene& scene) {
    auto withNee = seedStatistics(scene, true, 100, kNeeSpp);
    auto bsdfOnly = seedStatistics(scene, false, 200, kBsdfSpp);
    std::vector<test::Comparison> channels;
    for (size_t k = 0; k < 4; ++k) {
        const std::string channel = k < 3 ? "channel " + std::to_string(k) : std::string("channel average");
        SCOPED_TRACE(channel);
        double se = std::hypot(withNee[k].stdError, bsdfOnly[k].stdError);
        channels.push_back({"NEE against BSDF sampling, " + channel, withNee[k].mean, se});
        EXPECT_NEAR(withNee[k].mean, bsdfOnly[k].mean, kSigmas * se);
        // NEE with MIS is the point of the exercise: it must not be noisier per sample.
        EXPECT_LT(withNee[k].stdError * std::sqrt(double(kNeeSpp)), bsdfOnly[k].stdError * std::sqrt(double(kBsdfSpp)));
    }
    test::expectResolves(test::weakest(channels), kSigmas);
}

bool hasBuiltin(const std::string& name) {
    auto names = builtinSceneNames();
    return std::find(names.begin(), names.end(), name) != names.end();
}

/// The Cornell box with a floating rough glass sphere of smooth (interpolated)
/// normals: refraction needs rays spawned on the far side, and the shading
/// normals differ from the geometric ones, so the light-leak guard is exercised.
std::unique_ptr<Scene> cornellWithGlassSphere() {
    SceneDesc d = cornellBoxDesc();
    MaterialDesc glass;
    glass.name = "test_glass";
    glass.type = MaterialType::Dielectric;
    glass.ior = 1.5f;
    glass.roughness = 0.1f;
    d.materials.push_back(glass);
    MeshDesc sphere = makeIcosphere(uint32_t(d.materials.size() - 1), 2, false, true);
    sphere.name = "glass_sphere";
    // Radius 60 mm at (278, 300, 150): clear of both blocks and the walls.
    Transform(Vec3(278, 300, 150), Vec3(0, 1, 0), 0, Vec3(60, 60, 60)).apply(sphere);
    d.meshes.push_back(sphere);
    return buildScene(d, LoadOptions{.width = kRes, .height = kRes});
}

}  // namespace

TEST(CornellBox, PathTracerImageIsFinite) {
    auto scene = loadScene("cornell", LoadOptions{.width = kRes, .height = kRes});
    Film film = test::renderPath(*scene, 1, 4);
    EXPECT_TRUE(film.allFinite());
    std::array<double, 4> m = test::channelMeans(film);
    for (size_t k = 0; k < 3; ++k) EXPECT_GT(m[k], 0.0);
}

// maxDepth counts segments: 1 is the camera ray alone, so only emitters seen
// directly contribute, never more than their Le (box filter over the pixel).
TEST(PathTracer, MaxDepthOneShowsOnlyDirectlyVisibleEmission) {
    auto scene = loadScene("cornell", LoadOptions{.width = kRes, .height = kRes});
    float maxLe = 0;
    for (const Material& m : scene->materials()) maxLe = std::max(maxLe, m.emission.maxComponent());
    PathTracerOptions options;
    options.maxDepth = 1;
    auto integrator = makePathTracer(*scene, RenderSettings{}, options);
    for (int i = 0; i < 2; ++i) integrator->iterate(i);
    Film film = integrator->image();
    size_t lit = 0;
    for (const Rgb& c : film.pixels()) {
        EXPECT_LE(c.maxComponent(), maxLe);
        lit += !c.isBlack();
    }
    // The light is visible but covers only a small part of the view.
    EXPECT_GT(lit, 0u);
    EXPECT_LT(lit, film.size() / 10);
}

TEST(PathTracer, NeeAndBsdfSamplingAgree) {
    auto scene = loadScene("cornell", LoadOptions{.width = kRes, .height = kRes});
    expectNeeAndBsdfAgree(*scene);
}

// Glossy and metallic BSDFs: their sample() and pdfW() must agree for MIS to be
// unbiased, which this comparison checks end to end.
TEST(PathTracer, NeeAndBsdfSamplingAgreeOnGlossyCornell) {
    if (!hasBuiltin("cornell-glossy")) GTEST_SKIP() << "no built-in scene cornell-glossy";
    auto scene = loadScene("cornell-glossy", LoadOptions{.width = kRes, .height = kRes});
    Film film = test::renderPath(*scene, 1, 2);
    EXPECT_TRUE(film.allFinite());
    expectNeeAndBsdfAgree(*scene);
}

TEST(PathTracer, NeeAndBsdfSamplingAgreeThroughSmoothGlass) {
    auto scene = cornellWithGlassSphere();
    expectNeeAndBsdfAgree(*scene);
}

}  // namespace rb
