// Cross-method check [docs/algorithms.md]: both light methods agree with the independent
// path tracer on the Cornell box, per wall (pixels grouped by the scene object
// their centre ray hits first) and over the whole image (relative L1).
#include "rb/bsdf/materials.h"
#include "rb/image/image_io.h"
#include "rb/scene/loader.h"
#include "rb/transport/light/light_test_util.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

namespace rb {

namespace {

constexpr int kRes = 48;
// Independent replicas per method; their spread gives each wall mean's standard error.
// 8 replicas: 7 degrees of freedom for each standard error.
constexpr int kReplicas = 8;
// Samples per replica. Auto rays per iteration: 64 chains x 36 = 2304 ≈ kRes²
// transport rays, so the diffuse box's light methods get 8 x 288 x 2304 ≈ 5.3M
// transport rays (+ eye shadow rays). The rough glass block of the materials box
// is noisy for every estimator: there both get four times as many, so that its
// mean too resolves ±5% (with the diffuse box's budget it resolved ±8.8–9.4%).
struct Budget {
    int pathSpp, lightIterations;
};
constexpr Budget kDiffuseBudget{128, 288};
constexpr Budget kMaterialsBudget{512, 1152};
// Stated tolerances of the brief: per-wall means within 2%, relative L1 ≤ 5%.
constexpr double kWallTolerance = 0.02;
constexpr double kL1Tolerance = 0.05;

/// Scene object seen by every pixel, -1 where a 4x4 grid of rays over the pixel
/// sees more than one object (or none): mixed pixels at the light's edge hold a
/// sliver of a 100x brighter emitter, which dominates the noise of a wall mean.
std::vector<int> objectPerPixel(const Scene& scene) {
    const Camera& camera = scene.camera();
    std::vector<int> ids;
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) {
            int id = -2;
            for (int s = 0; s < 16 && id != -1; ++s) {
                Vec2 raster(float(x) + (float(s % 4) + 0.5f) / 4, float(y) + (float(s / 4) + 0.5f) / 4);
                auto hit = scene.rays().intersect(camera.generateRay(raster));
                int here = hit ? int(scene.patch(hit->patch).object) : -1;
                id = (id == -2 || id == here) ? here : -1;
            }
            ids.push_back(id);
        }
    return ids;
}

struct Renders {
    Film average;
    std::vector<Film> replicas;
};

Renders accumulate(const std::vector<Film>& replicas) {
    Renders r{Film(replicas[0].width(), replicas[0].height()), replicas};
    for (const Film& f : replicas)
        for (size_t i = 0; i < f.size(); ++i) r.average[i] += f[i] / float(replicas.size());
    return r;
}

Renders renderPathReplicas(const Scene& scene, int spp) {
    std::vector<Film> films;
    for (int k = 0; k < kReplicas; ++k) {
        RenderSettings settings;
        settings.method = "path";
        settings.seed = 500 + uint64_t(k);
        auto pt = makePathTracer(scene, settings);
        for (int i = 0; i < spp; ++i) pt->iterate(i);
        films.push_back(pt->image());
    }
    return accumulate(films);
}

Renders renderLightReplicas(const Scene& scene, test::LightMethod method, int iterations) {
    std::vector<Film> films;
    for (int k = 0; k < kReplicas; ++k)
        films.push_back(test::renderLight(method, scene, 900 + uint64_t(k), LightOptions{}, iterations));
    return accumulate(films);
}

std::unique_ptr<Scene> cornell() {
    LoadOptions load;
    load.width = load.height = kRes;
    return loadScene("cornell", load);
}

/// cornell-glossy (Phong floor kd 0.3 ks 0.4 n 30, rough gold tall block α 0.2)
/// with the short block turned into rough glass (ior 1.5, α 0.3): every BSDF at once,
/// including transmission and eye connections through the dielectric's far side.
std::unique_ptr<Scene> allMaterials() {
    LoadOptions load;
    load.width = load.height = kRes;
    auto base = loadScene("cornell-glossy", load);
    std::vector<Material> materials = base->materials();
    materials.push_back(Material{"rough_glass", std::shared_ptr<const Bsdf>(makeRoughDielectric(1.5f, 0.3f)), Rgb()});
    std::vector<Patch> patches = base->patches();
    for (Patch& p : patches)
        if (base->objects()[p.object].name == "short_block") p.material = uint32_t(materials.size() - 1);
    return std::make_unique<Scene>("cornell-all-materials", base->camera(), materials, base->objects(), patches,
                                   base->environment());
}

/// Tolerances of one comparison: relative, per wall mean and for the image's
/// relative L1. The weakest wall's 4σ resolves at most test::kPowerLimit in both.
struct Criteria {
    double wall, l1;
};
// Diffuse Cornell box: the brief's criteria. Glossy/metal/glass: the gold block and
// the glass are noisier for both estimators, so the stated tolerances are looser
// there (5% per wall, 7.5% L1).
constexpr Criteria kDiffuse{kWallTolerance, kL1Tolerance};
constexpr Criteria kMaterials{0.05, 0.075};

/// Channel-average relative L1 of (a - b) against `ref`.
double relativeL1(const Film& a, const Film& b, const Film& ref) {
    double num = 0, den = 0;
    for (size_t i = 0; i < ref.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            num += std::fabs(double(a[i][c]) - double(b[i][c]));
            den += std::fabs(double(ref[i][c]));
        }
    return num / den;
}

/// L1 that noise alone gives the difference of the two averages: half the
/// difference of half-averages of each method has the same variance.
double noiseFloorL1(const Renders& light, const Renders& path) {
    Film d(path.average.width(), path.average.height()), zero(d.width(), d.height());
    size_t half = light.replicas.size() / 2;
    float w = 1.0f / float(half);
    for (size_t k = 0; k < light.replicas.size(); ++k) {
        float sign = k < half ? 0.5f : -0.5f;
        for (size_t i = 0; i < d.size(); ++i)
            d[i] += (light.replicas[k][i] - path.replicas[k][i]) * (sign * w);
    }
    return relativeL1(d, zero, path.average);
}

void expectAgreement(const Scene& scene, test::LightMethod method, const Renders& path, const Criteria& criteria,
                     const Budget& budget) {
    std::vector<int> ids = objectPerPixel(scene);
    Renders light = renderLightReplicas(scene, method, budget.lightIterations);
    ASSERT_TRUE(light.average.allFinite());

    std::vector<test::Comparison> walls;
    for (size_t obj = 0; obj < scene.objects().size(); ++obj) {
        auto inObject = [&](int x, int y) { return ids[size_t(y) * kRes + size_t(x)] == int(obj); };
        int64_t count = 0;
        for (int id : ids) count += id == int(obj);
        if (count < 20) continue;  // too few pixels for a stable mean
        SCOPED_TRACE(scene.objects()[obj].name);
        std::vector<double> pm, lm;
        for (const Film& f : path.replicas) pm.push_back(test::regionMean(f, inObject));
        for (const Film& f : light.replicas) lm.push_back(test::regionMean(f, inObject));
        test::MeanAndError p = test::meanAndError(pm), l = test::meanAndError(lm);
        double se = std::sqrt(p.stdError * p.stdError + l.stdError * l.stdError);
        std::printf("  %-12s %5lld px  path %.5f ± %.5f  light %.5f ± %.5f  diff %+.2f%% (%.1f sigma)\n",
                    scene.objects()[obj].name.c_str(), static_cast<long long>(count), p.mean, p.stdError, l.mean,
                    l.stdError, 100 * (l.mean / p.mean - 1), (l.mean - p.mean) / se);
        // Power: a bias of the tolerance must stand at least 2 standard errors of
        // the difference above the noise (the path tracer's ceiling, lit only
        // indirectly, is the limit here), or the criterion would be decided by noise.
        EXPECT_LT(2 * se, criteria.wall * p.mean);
        // The stated criterion, and consistency within k = 4 standard errors
        // (t with ~14 degrees of freedom: P(|t| > 4) ≈ 0.0013).
        EXPECT_NEAR(l.mean, p.mean, criteria.wall * p.mean);
        EXPECT_NEAR(l.mean, p.mean, 4 * se);
        walls.push_back({scene.objects()[obj].name, p.mean, se});
    }
    test::expectResolves(test::weakest(walls), 4);
    double l1 = relativeL1(light.average, path.average, path.average);
    std::printf("  relative L1 light vs path: %.4f (noise floor %.4f)\n", l1, noiseFloorL1(light, path));
    EXPECT_LT(l1, criteria.l1);
}

}  // namespace

// Scenes and path-traced replicas are shared by the tests of both methods.
const Scene& diffuseScene() {
    static const std::unique_ptr<Scene> scene = cornell();
    return *scene;
}
const Renders& diffusePath() {
    static const Renders r = renderPathReplicas(diffuseScene(), kDiffuseBudget.pathSpp);
    return r;
}
const Scene& materialsScene() {
    static const std::unique_ptr<Scene> scene = allMaterials();
    return *scene;
}
const Renders& materialsPath() {
    static const Renders r = renderPathReplicas(materialsScene(), kMaterialsBudget.pathSpp);
    return r;
}

TEST(LightCornell, SingleRayAgreesWithPathTracerPerWall) {
    expectAgreement(diffuseScene(), test::LightMethod::SingleRay, diffusePath(), kDiffuse, kDiffuseBudget);
}
TEST(LightCornell, LightTracerAgreesWithPathTracerPerWall) {
    expectAgreement(diffuseScene(), test::LightMethod::LightTrace, diffusePath(), kDiffuse, kDiffuseBudget);
}
TEST(LightCornellMaterials, SingleRayAgreesWithPathTracerOnPhongGoldGlass) {
    expectAgreement(materialsScene(), test::LightMethod::SingleRay, materialsPath(), kMaterials, kMaterialsBudget);
}
TEST(LightCornellMaterials, LightTracerAgreesWithPathTracerOnPhongGoldGlass) {
    expectAgreement(materialsScene(), test::LightMethod::LightTrace, materialsPath(), kMaterials, kMaterialsBudget);
}

}  // namespace rb
