// Iteration schemes [SK98 §2.1]: normal, semi- and D-step iteration
// reach the same answer, and each one's energy defect is what its definition
// predicts and shrinks with burn-in.
//
// Expectations. In the furnace every E[L_n] is uniform (E[L_0] = Le is, and the
// transport operator maps a uniform L to ρL exactly, the enclosure being closed),
// and T*_n is independent of L_{n-1}, so E[T*_n L_{n-1}] = ρ E[L_{n-1}]: the
// expected image of a scheme follows from its definition with T*_n replaced by
// the number ρ. The estimates are means over independent chains (seeds), since
// semi-iteration's state remembers every iteration and leaves no short
// correlation length for batch means.

#include "rb/core/error.h"
#include "rb/scene/loader.h"
#include "rb/testing/statistics.h"
#include "rb/transport/bundle/bundle_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rb {
namespace {

using Scheme = BundleOptions::Scheme;

std::unique_ptr<Scene> furnace(double rho, double le) { return test::wideFurnace(rho, le); }

BundleOptions withScheme(Scheme scheme, int walkLength = 8) {
    BundleOptions o;
    o.scheme = scheme;
    o.walkLength = walkLength;
    return o;
}

double imageMean(const Film& f) {
    double s = 0;
    for (size_t p = 0; p < f.size(); ++p) s += double(f[p].average());
    return s / double(f.size());
}

/// Mean and standard error over `chains` independent chains of the image mean.
test::MeanAndError chainsMean(const Scene& scene, const BundleOptions& options, int chains, int burnIn,
                              int estimated) {
    std::vector<double> m;
    for (int c = 0; c < chains; ++c) m.push_back(imageMean(test::runChain(scene, options, 101 + 7 * c, burnIn, estimated)));
    return test::meanAndError(m);
}

// --- The schemes' expected images in the furnace (K burn-in, M estimates). ---

/// Normal: the estimate of iteration i (0-based) holds bounces 0..i+1.
double expectedNormal(double rho, double le, int K, int M) {
    return le / (1 - rho) - le * std::pow(rho, K + 2) * (1 - std::pow(rho, M)) / ((1 - rho) * (1 - rho) * M);
}

/// D-step: walk w (0-based) holds bounces 0..(w+1)D; burn-in rounds up to a walk.
double expectedDStep(double rho, double le, int K, int M, int D) {
    const int first = (K + D - 1) / D, walks = M / D;
    double s = 0;
    for (int w = first; w < first + walks; ++w) s += le * (1 - std::pow(rho, (w + 1) * D + 1)) / (1 - rho);
    return s / walks;
}

/// Semi: x_{i+1} = α l' + (1-α) x_i with l' = Le + ρ x_i, α = 1 in burn-in and
/// 1/n for the n-th estimate; the image is the mean of the estimated l'.
double expectedSemi(double rho, double le, int K, int M) {
    double x = le, sum = 0;
    for (int i = 0; i < K + M; ++i) {
        double l = le + rho * x;
        double alpha = i < K ? 1.0 : 1.0 / double(i - K + 1);
        if (i >= K) sum += l;
        x = alpha * l + (1 - alpha) * x;
    }
    return sum / M;
}

double expected(Scheme s, double rho, double le, int K, int M, int D) {
    switch (s) {
        case Scheme::Normal: return expectedNormal(rho, le, K, M);
        case Scheme::DStep: return expectedDStep(rho, le, K, M, D);
        case Scheme::Semi: return expectedSemi(rho, le, K, M);
    }
    return 0;
}

// The energy defect [SK98 §2]: with K = 0 each scheme misses a share of the
// higher bounces that its definition predicts (at ρ = 0.7 and M = 8: 19% of
// L for normal iteration, 17% for D-step with D = 2, 29% for semi-iteration,
// whose running average keeps the first, darkest states forever: its defect
// decays like n^(ρ-1), not 1/n); a burn-in of K iterations multiplies it by
// about ρ^K. The prediction is each definition's expected image (expected()
// above), which the chains must match: the quantity whose resolution the
// test states. (The closed forms are checked against each other first: they
// are the test's own.)
//
// Why ρ = 0.7: in the furnace one two-way iteration multiplies a patch's
// radiance by ρX, X = 2|cos θ| (mean 1, E[X²] = 4/3), so the stationary
// variance of L_n is infinite for ρ²·4/3 ≥ 1, i.e. ρ ≥ 0.866; at 0.8
// (ρ²·4/3 = 0.85) 48 chains resolved the image to only ±6–12%.
TEST(Schemes, EnergyDefectIsAsPredictedAndShrinksWithBurnIn) {
    const double rho = 0.7, le = 1.0, L = le / (1 - rho);
    const int M = 8, D = 2, chains = 48, K = 16;
    // D = 1 is normal iteration, and every scheme tends to Le/(1-ρ) with a long burn-in.
    for (int k : {0, 5, 24})
        ASSERT_NEAR(expectedDStep(rho, le, k, 64, 1), expectedNormal(rho, le, k, 64), 1e-12);
    for (Scheme s : {Scheme::Normal, Scheme::Semi, Scheme::DStep})
        ASSERT_NEAR(expected(s, rho, le, 400, 64, 8), L, 1e-9) << schemeName(s);
    auto scene = furnace(rho, le);
    for (Scheme s : {Scheme::Normal, Scheme::Semi, Scheme::DStep}) {
        const BundleOptions o = withScheme(s, D);
        test::MeanAndError cold = chainsMean(*scene, o, chains, 0, M);
        test::MeanAndError warm = chainsMean(*scene, o, chains, K, M);
        const double e0 = expected(s, rho, le, 0, M, D), eK = expected(s, rho, le, K, M, D);
        // k = 5 standard errors from 48 chains (t with 47 d.o.f.: two-sided p ≈ 1e-5).
        EXPECT_NEAR(cold.mean, e0, 5 * cold.stdError) << schemeName(s);
        EXPECT_NEAR(warm.mean, eK, 5 * warm.stdError) << schemeName(s);
        // The test resolves the cold defect, and burn-in measurably removes most of it.
        EXPECT_GT(L - e0, 8 * cold.stdError) << schemeName(s);
        const double shrink = warm.mean - cold.mean;
        EXPECT_GT(shrink, 5 * std::hypot(cold.stdError, warm.stdError)) << schemeName(s);
        EXPECT_LT(L - eK, 0.2 * (L - e0)) << schemeName(s);
        std::printf("%-6s defect K=0: %.4f ± %.4f (predicted %.4f, %.0f%% of L)  K=%d: %.4f ± %.4f (predicted %.4f)\n",
                    schemeName(s).c_str(), L - cold.mean, cold.stdError, L - e0, 100 * (L - e0) / L, K,
                    L - warm.mean, warm.stdError, L - eK);
        test::expectResolves({schemeName(s) + " expected image at K = 0", e0, cold.stdError}, 5);
    }
    // SK98 §2's bound for normal iteration: (1/M) λ²/(1-λ)² ‖Le‖.
    EXPECT_LE(L - expectedNormal(rho, le, 0, M), rho * rho / ((1 - rho) * (1 - rho)) * le / M);
}

// Le/(1-ρ) for every scheme, both transfers, and with the source split between
// the bundles and shadow rays (every patch an emitter served by shadow rays, so
// D-step must add D only at walk starts and semi-iteration both sides of it).
//
// One-way at ρ = 0.3 (Le = 0.7, L = 1 as well): its second moment per
// iteration is 8ρ²/3 (furnace_test.cpp), 0.67 at ρ = 0.5, where D-step's
// one-way chains resolved L to only ±19%; at 0.3 (0.24) about as wide as
// two-way's at 0.5 (0.33).
TEST(Schemes, EverySchemeMatchesTheFurnace) {
    const double L = 1;
    const int K = 40, chains = 12;  // 12: the gather correction widens the chains (D-step one-way)
    for (Scheme s : {Scheme::Semi, Scheme::DStep})
        for (bool twoWay : {true, false})
            for (bool shadow : {false, true}) {
                const double rho = twoWay ? 0.5 : 0.3, le = 1 - rho;
                // 80 estimates where 5σ was ±4.6% (D-step one-way without
                // shadow rays), 40 for the rest, which 80 resolved to ±0.6–3.9%.
                const int M = s == Scheme::DStep && !twoWay && !shadow ? 80 : 40;
                auto scene = furnace(rho, le);
                BundleOptions o = withScheme(s, 5);
                o.twoWay = twoWay;
                o.direct = shadow ? BundleOptions::Direct::Shadow : BundleOptions::Direct::Bundle;
                o.shadowAreaFraction = 1.0f;
                test::MeanAndError m = chainsMean(*scene, o, chains, K, M);
                const double e = expected(s, rho, le, K, M, 5);
                ASSERT_NEAR(e, L, 1e-9);  // the defect is far below the noise here
                std::string name = schemeName(s) + (twoWay ? " two-way" : " one-way") + (shadow ? " shadow" : "");
                // k = 5 (t with 11 d.o.f.: two-sided p ≈ 4e-4); a wrong weight
                // (w/2) gives Le/(1-ρ/2): -33% two-way, -18% one-way.
                EXPECT_NEAR(m.mean, L, 5 * m.stdError) << name;
                test::expectResolves({name, L, m.stdError}, 5);
            }
}

// The final gather's cache averages the iterations' I as each scheme's eye
// estimate weighs them (D·w under D-step): the furnace, with the final gather
// alone. With the cache weighed by w alone under D-step (walks of 5), the
// answer would be Le(1 + ρ + ρ²/(5(1-ρ))) = 0.80 instead of 1.
TEST(Schemes, TheFinalGatherMatchesTheFurnaceUnderEveryScheme) {
    // 8 chains of 40 estimates (with 12 of 80 the final gather resolved ±0.5–1%).
    const double rho = 0.5, le = 0.5, L = le / (1 - rho);
    const int K = 40, M = 40, chains = 8;
    auto scene = furnace(rho, le);
    for (Scheme s : {Scheme::Semi, Scheme::DStep})
        for (bool shadow : {false, true}) {
            BundleOptions o = withScheme(s, 5);
            o.direct = shadow ? BundleOptions::Direct::Shadow : BundleOptions::Direct::Bundle;
            o.shadowAreaFraction = 1.0f;
            o.finalGather = BundleOptions::FinalGatherMode::On;
            o.finalGatherFrom = 0;
            o.finalGatherShrink = 0;
            test::MeanAndError m = chainsMean(*scene, o, chains, K, M);
            std::string name = schemeName(s) + (shadow ? " shadow" : "") + " final gather";
            EXPECT_NEAR(m.mean, L, 5 * m.stdError) << name;
            test::expectResolves({name, L, m.stdError}, 5);
        }
}

TEST(Schemes, DStepWithWalkLengthOneIsNormalIteration) {
    auto scene = furnace(0.5, 0.5);
    for (bool shadow : {false, true}) {
        BundleOptions normal = withScheme(Scheme::Normal), dstep = withScheme(Scheme::DStep, 1);
        for (BundleOptions* o : {&normal, &dstep}) {
            o->direct = shadow ? BundleOptions::Direct::Shadow : BundleOptions::Direct::Bundle;
            o->shadowAreaFraction = 1.0f;
        }
        RenderSettings settings;
        settings.seed = 5;
        BundleIteration a(*scene, settings, normal), b(*scene, settings, dstep);
        for (int i = 0; i < 12; ++i) {
            a.step(i >= 3);
            b.step(i >= 3);
        }
        EXPECT_EQ(a.image().pixels(), b.image().pixels()) << (shadow ? "shadow" : "bundle");
        EXPECT_EQ(a.radiance().plus, b.radiance().plus);
    }
}

TEST(Schemes, DStepBurnInStartsAtAWalkStart) {
    auto scene = furnace(0.5, 0.5);
    RenderSettings settings;
    BundleIteration it(*scene, settings, withScheme(Scheme::DStep, 4));
    for (int i = 0; i < 5; ++i) it.step(false);
    it.step(true);  // iterations 5, 6, 7 are inside the second walk
    it.step(true);
    it.step(true);
    EXPECT_EQ(it.estimates(), 0);
    it.step(true);  // iteration 8 starts the third
    EXPECT_EQ(it.estimates(), 1);
}

TEST(Schemes, SemiIterationRefusesNonDiffuseScenes) {
    LoadOptions lo;
    lo.width = lo.height = 8;
    auto glossy = loadScene("cornell-glossy", lo);
    RenderSettings settings;
    EXPECT_THROW(BundleIteration(*glossy, settings, withScheme(Scheme::Semi)), InputError);
    EXPECT_NO_THROW(BundleIteration(*glossy, settings, withScheme(Scheme::DStep)));
    EXPECT_THROW(parseScheme("semi-iteration"), InputError);
    EXPECT_EQ(parseScheme("dstep"), Scheme::DStep);
}

}  // namespace
}  // namespace rb
