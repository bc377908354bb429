// Furnace [docs/algorithms.md]: a closed sphere with uniform emission Le and Lambertian
// albedo ρ has L = Le/(1-ρ) everywhere. This checks the splat normalisation
// (pinhole importance, cosines, 1/d²), the emitter weights and the chain's
// Russian roulette of both light methods at once. A wide 90° camera makes a
// cos³/cos⁴ mistake visible as a centre/border difference.
#include "rb/sampling/sequences.h"
#include "rb/scene/loader.h"
#include "rb/testing/centre_view.h"
#include "rb/transport/light/light_test_util.h"
#include "rb/transport/light/single_ray.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rb {

namespace {

constexpr int kRes = 16;
// K independent seeds; their spread gives the standard error (K-1 = 7 degrees
// of freedom). k = 5: P(|t_7| > 5) ≈ 0.0016 per comparison.
constexpr int kSeeds = 8;
constexpr double kSigmas = 5.0;
/// 10: at 20 the weakest region resolved ±0.5–1.2%.
constexpr int kIterations = 10;

struct FurnaceCase {
    double albedo, emission;
};

std::unique_ptr<Scene> furnace(const FurnaceCase& c) {
    std::string name = "furnace:albedo=" + std::to_string(c.albedo) + ",emission=" + std::to_string(c.emission);
    auto scene = loadScene(name);
    scene->setCamera(test::centreView(*scene, 90.0f, kRes));
    return scene;
}

bool centre(int x, int y) { return std::abs(2 * x + 1 - kRes) < kRes / 2 && std::abs(2 * y + 1 - kRes) < kRes / 2; }

/// walkLength D > 1: D-step iteration of operator A (single ray only).
void expectFurnace(test::LightMethod method, const FurnaceCase& c, int raysPerIteration, int walkLength = 1) {
    auto scene = furnace(c);
    LightOptions options;
    options.chains = 8;
    options.raysPerIteration = raysPerIteration;
    options.walkLength = walkLength;
    std::vector<double> all, inner, outer;
    for (int s = 0; s < kSeeds; ++s) {
        Film film = test::renderLight(method, *scene, 1000 + uint64_t(s), options, kIterations);
        ASSERT_TRUE(film.allFinite());
        all.push_back(test::regionMean(film, [](int, int) { return true; }));
        inner.push_back(test::regionMean(film, centre));
        outer.push_back(test::regionMean(film, [](int x, int y) { return !centre(x, y); }));
    }
    double rho = c.albedo, le = c.emission;
    double expected = le / (1 - rho);
    const double steps = double(raysPerIteration) * kIterations;
    if (method == test::LightMethod::SingleRay && walkLength == 1) {
        // Normal iteration over M steps per chain misses (k-1)/M of bounce k:
        // Σ_k (k-1) ρ^k Le / M = Le ρ²/((1-ρ)² M) [SK98 §2, energy defect].
        expected -= le * rho * rho / ((1 - rho) * (1 - rho) * steps);
    } else if (method == test::LightMethod::SingleRay) {
        // D-step: walk w (0-based) holds bounces 0..(w+1)D, so the average over
        // the W = M/D walks misses ρ^{(w+1)D+1}/(1-ρ)·Le on average.
        const int walks = int(steps) / walkLength;
        for (int w = 0; w < walks; ++w)
            expected -= std::pow(rho, (w + 1) * walkLength + 1) / (1 - rho) * le / walks;
    }
    struct Region {
        const char* name;
        test::MeanAndError e;
    };
    std::vector<test::Comparison> regions;
    for (const Region& r : {Region{"all", test::meanAndError(all)}, Region{"centre", test::meanAndError(inner)},
                            Region{"border", test::meanAndError(outer)}}) {
        SCOPED_TRACE(r.name);
        std::printf("  %-6s mean %.5f ± %.5f (expected %.5f)\n", r.name, r.e.mean, r.e.stdError, expected);
        EXPECT_NEAR(r.e.mean, expected, kSigmas * r.e.stdError);
        regions.push_back({std::string("furnace ") + r.name, expected, r.e.stdError});
    }
    test::expectResolves(test::weakest(regions), kSigmas);
}

}  // namespace

TEST(LightFurnace, SingleRayMatchesLeOverOneMinusRhoHalf) {
    expectFurnace(test::LightMethod::SingleRay, {0.5, 0.5}, 2000);
}
TEST(LightFurnace, SingleRayMatchesLeOverOneMinusRhoBright) {
    expectFurnace(test::LightMethod::SingleRay, {0.8, 0.2}, 2000);
}
TEST(LightFurnace, LightTracerMatchesLeOverOneMinusRhoHalf) {
    expectFurnace(test::LightMethod::LightTrace, {0.5, 0.5}, 1000);
}
TEST(LightFurnace, LightTracerMatchesLeOverOneMinusRhoBright) {
    expectFurnace(test::LightMethod::LightTrace, {0.8, 0.2}, 400);
}

// D-step iteration of operator A [SK98 §2.1.2]: emission enters only every D
// steps and the image weights each splat by D; a missing factor D would give
// Le + (L-Le)/D. Its energy defect is a few 1e-6 of the answer here.
TEST(LightFurnace, SingleRayDStepMatchesLeOverOneMinusRhoHalf) {
    expectFurnace(test::LightMethod::SingleRay, {0.5, 0.5}, 2000, 4);
}
TEST(LightFurnace, SingleRayDStepMatchesLeOverOneMinusRhoBright) {
    expectFurnace(test::LightMethod::SingleRay, {0.8, 0.2}, 2000, 4);
}

TEST(LightChain, DStepCountsFromTheFirstWalkStartAfterBurnIn) {
    auto scene = furnace({0.5, 0.5});
    SingleRayChain chain(*scene, 1, 0, 4);
    for (int i = 0; i < 5; ++i) {
        EXPECT_FALSE(chain.countsNextStep(false));
        chain.step();
    }
    for (int i = 5; i < 8; ++i) {  // steps 5..7 are inside the second walk
        EXPECT_FALSE(chain.countsNextStep(true)) << i;
        chain.step();
    }
    EXPECT_TRUE(chain.atWalkStart());
    EXPECT_TRUE(chain.countsNextStep(true));  // step 8 starts the third walk
    chain.step();
    EXPECT_TRUE(chain.countsNextStep(true));
}

// The sequence experiment's form of operator A: one chain whose 6-D
// randomization points come from a PointSequence. With random sequences it is
// the same unbiased estimator, and the furnace's answer must not move (a
// coordinate shared by the branch choice and the Russian-roulette weight, for
// one, would bias it). The furnace is blind to mix-ups that only correlate
// where on an emitter and in which direction, being uniform.
TEST(LightFurnace, SingleRayFromRandomSequencesMatchesLeOverOneMinusRho) {
    const FurnaceCase c{0.5, 0.5};
    auto scene = furnace(c);
    const int rays = 4000;  // 16000 resolved ±0.4–0.6%
    for (const char* name : {"pcg", "drand48"}) {
        SCOPED_TRACE(name);
        std::vector<double> all;
        for (int s = 0; s < kSeeds; ++s) {
            RenderSettings settings;
            settings.seed = 700 + uint64_t(s);
            LightOptions options;
            options.raysPerIteration = rays;
            auto integrator = makeSingleRayIntegrator(*scene, settings, options, makeSequence(name, settings.seed));
            for (int i = 0; i < kIterations; ++i) integrator->iterate(i);
            EXPECT_NE(integrator->describe().find(std::string("1 chain x 4000")), std::string::npos)
                << integrator->describe();
            all.push_back(test::regionMean(integrator->image(), [](int, int) { return true; }));
        }
        const double rho = c.albedo, le = c.emission;
        const double steps = double(rays) * kIterations;
        const double expected = le / (1 - rho) - le * rho * rho / ((1 - rho) * (1 - rho) * steps);
        test::MeanAndError e = test::meanAndError(all);
        std::printf("  %-8s mean %.5f ± %.5f (expected %.5f)\n", name, e.mean, e.stdError, expected);
        EXPECT_NEAR(e.mean, expected, kSigmas * e.stdError);
        test::expectResolves({std::string("furnace from ") + name, expected, e.stdError}, kSigmas);
    }
}

TEST(LightFurnace, SingleRayFromASequenceIsDeterministic) {
    auto scene = furnace({0.5, 0.5});
    auto render = [&](const char* name) {
        RenderSettings settings;
        settings.seed = 9;
        LightOptions options;
        options.raysPerIteration = 500;
        auto integrator = makeSingleRayIntegrator(*scene, settings, options, makeSequence(name, 9));
        for (int i = 0; i < 3; ++i) integrator->iterate(i);
        return integrator->image();
    };
    for (const char* name : {"halton", "sobol-owen", "pin"}) {
        Film a = render(name), b = render(name);
        ASSERT_EQ(a.size(), b.size());
        for (size_t p = 0; p < a.size(); ++p) ASSERT_EQ(a[p].average(), b[p].average()) << name << " " << p;
        EXPECT_TRUE(a.allFinite()) << name;
    }
}

// Shading normals: the furnace sphere (level 1, 80 patches) with radial vertex
// normals. Energy is no longer conserved (L ≈ 0.99, not 1), but every unbiased
// estimator of the same equation agrees: the path tracer evaluates the BSDF in
// the shading frame (radiance mode), the light methods need Veach's adjoint
// correction for that. Without it both light methods gave 0.9978 ± 0.0004
// against the path tracer's 0.9919 ± 0.0012 (8 seeds each), a 5σ difference.
TEST(LightFurnace, SmoothShadingNormalsAgreeWithPathTracerThroughAdjointCorrection) {
    auto base = loadScene("furnace:albedo=0.5,emission=0.5,level=1");
    Vec3 centre = base->bounds().center();
    std::vector<Patch> patches = base->patches();
    for (Patch& p : patches)
        for (int k = 0; k < 3; ++k) {
            Vec3 radial = normalize(centre - p.p[k]);
            p.n[k] = dot(radial, p.ng) > 0 ? radial : -radial;
        }
    Scene scene("smooth-furnace", test::centreView(*base, 90.0f, kRes), base->materials(), base->objects(), patches,
                base->environment());

    auto mean = [](const Film& f) { return test::regionMean(f, [](int, int) { return true; }); };
    std::vector<double> path, single, trace;
    LightOptions options;
    options.chains = 8;
    options.raysPerIteration = 2000;
    for (int s = 0; s < kSeeds; ++s) {
        RenderSettings settings;
        settings.seed = 300 + uint64_t(s);
        auto pt = makePathTracer(scene, settings);
        for (int i = 0; i < 100; ++i) pt->iterate(i);
        path.push_back(mean(pt->image()));
        single.push_back(mean(test::renderLight(test::LightMethod::SingleRay, scene, settings.seed, options, 30)));
        trace.push_back(mean(test::renderLight(test::LightMethod::LightTrace, scene, settings.seed, options, 16)));
    }
    test::MeanAndError p = test::meanAndError(path);
    for (const auto& [name, values] : {std::pair{"light", single}, std::pair{"lighttrace", trace}}) {
        SCOPED_TRACE(name);
        test::MeanAndError l = test::meanAndError(values);
        double se = std::sqrt(p.stdError * p.stdError + l.stdError * l.stdError);
        std::printf("  %-10s %.5f ± %.5f  path %.5f ± %.5f\n", name, l.mean, l.stdError, p.mean, p.stdError);
        // Power: the 0.006 (0.6%) that a missing correction costs must be resolved at 4σ.
        EXPECT_LT(4 * se, 0.006);
        EXPECT_NEAR(l.mean, p.mean, kSigmas * se);
        test::expectResolves({std::string(name) + " against the path tracer", p.mean, se}, kSigmas);
    }
}

}  // namespace rb
