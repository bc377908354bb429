#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"
#include "rb/testing/statistics.h"

#include <gtest/gtest.h>

namespace rb {

// Each warp must integrate a known function correctly: E[f/pdf] = ∫f, with
// the standard error from the samples' own spread. An integrand proportional
// to the pdf would have zero variance and pass for any distribution, so each
// test integrates one that is not.

/// Mean and standard error of n values of f.
template <class F>
test::MeanAndError sampleMean(int n, F f) {
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        const double x = f();
        sum += x;
        sum2 += x * x;
    }
    const double mean = sum / n;
    return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1))};
}

// ∫ cos²θ dω = 2π/3 over the hemisphere: f/pdf = π cos θ, variance π²/18.
// A uniform hemisphere instead gives π/2 (-25%); pdf ∝ cos²θ gives 3π/4 (+12%).
// And the azimuth: ∫ cos θ (1 + sin θ cos φ) dω = π, which a warp that
// favoured one side of the x axis would miss.
TEST(Warp, CosineHemisphereIntegratesCosineSquaredToTwoPiOverThree) {
    Rng rng(1);
    const int n = 200000;
    const test::MeanAndError cos2 = sampleMean(n, [&] {
        Vec3 w = cosineHemisphere(rng.next2D());
        EXPECT_NEAR(length(w), 1.0f, 1e-4f);
        EXPECT_GE(w.z, 0.0f);
        return double(w.z * w.z / cosineHemispherePdf(w.z));
    });
    const test::MeanAndError side = sampleMean(n, [&] {
        Vec3 w = cosineHemisphere(rng.next2D());
        return double(w.z * (1 + w.x) / cosineHemispherePdf(w.z));
    });
    EXPECT_NEAR(cos2.mean, 2 * double(kPi) / 3, 5 * cos2.stdError);
    EXPECT_NEAR(side.mean, double(kPi), 5 * side.stdError);
    test::expectResolves({"∫cos² dω", 2 * double(kPi) / 3, cos2.stdError}, 5);
    test::expectResolves({"∫cos (1 + x) dω", double(kPi), side.stdError}, 5);
}

TEST(Warp, UniformSphereHasZeroMeanAndCoversBothHemispheres) {
    Rng rng(2);
    const int n = 200000;
    double sx = 0, sz2 = 0;
    int up = 0;
    for (int i = 0; i < n; ++i) {
        Vec3 w = uniformSphere(rng.next2D());
        sx += double(w.x);
        sz2 += double(w.z * w.z);
        up += w.z > 0;
    }
    // E[x] = 0 with sd 1/sqrt(3n); E[z^2] = 1/3 with sd ~ 0.3/sqrt(n); 5 sigma.
    EXPECT_NEAR(sx / n, 0.0, 5 * 0.577 / std::sqrt(n));
    EXPECT_NEAR(sz2 / n, 1.0 / 3.0, 5 * 0.3 / std::sqrt(n));
    EXPECT_NEAR(double(up) / n, 0.5, 5 * 0.5 / std::sqrt(n));
    test::expectResolves({"E[z²]", 1.0 / 3.0, 0.3 / std::sqrt(n)}, 5);
    test::expectResolves({"upper share", 0.5, 0.5 / std::sqrt(n)}, 5);
}

TEST(Warp, UniformTriangleStaysInsideAndHasCentroidMean) {
    Rng rng(3);
    const int n = 200000;
    double s1 = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
        Vec2 b = uniformTriangle(rng.next2D());
        ASSERT_GE(b.x, 0.0f);
        ASSERT_GE(b.y, 0.0f);
        ASSERT_LE(b.x + b.y, 1.0f + 1e-6f);
        s1 += double(b.x);
        s2 += double(b.y);
    }
    // Barycentric coordinate variance on a triangle is 1/18.
    double tol = 5 * std::sqrt(1.0 / 18.0 / n);
    EXPECT_NEAR(s1 / n, 1.0 / 3.0, tol);
    EXPECT_NEAR(s2 / n, 1.0 / 3.0, tol);
    test::expectResolves({"centroid", 1.0 / 3.0, std::sqrt(1.0 / 18.0 / n)}, 5);
}

TEST(Rng, SameSeedAndStreamReproduce) {
    Rng a(42, 7), b(42, 7), c(42, 8);
    for (int i = 0; i < 100; ++i) {
        float x = a.next1D();
        EXPECT_EQ(x, b.next1D());
        EXPECT_LT(x, 1.0f);
        EXPECT_GE(x, 0.0f);
    }
    EXPECT_NE(a.nextU32(), c.nextU32());
}

}  // namespace rb
