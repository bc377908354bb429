#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"

#include <gtest/gtest.h>

namespace rb {

// Each warp must integrate a known function correctly: E[f/pdf] = ∫f.
// With N = 200k samples the standard error of these integrands is < 0.005.
TEST(Warp, CosineHemisphereIntegratesCosineToPi) {
    Rng rng(1);
    const int n = 200000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        Vec3 w = cosineHemisphere(rng.next2D());
        ASSERT_NEAR(length(w), 1.0f, 1e-4f);
        ASSERT_GE(w.z, 0.0f);
        sum += double(w.z / cosineHemispherePdf(w.z));
    }
    EXPECT_NEAR(sum / n, double(kPi), 1e-4);  // f/pdf is constant: zero variance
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
