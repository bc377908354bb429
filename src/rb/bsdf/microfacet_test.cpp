#include "rb/bsdf/microfacet.h"
#include "rb/bsdf/test_cases.h"
#include "rb/sampling/rng.h"

#include <gtest/gtest.h>

namespace rb {
namespace {

// Midpoint rule over the hemisphere of m in (cos θm, φ), at res and res/2;
// returns the fine value and the difference as the error estimate (the
// midpoint rule's error falls 4x per halving, so |I_res - I_res/2| bounds it).
template <class F>
std::pair<double, double> integrateHemisphere(int resCos, int resPhi, F&& f) {
    auto run = [&](int nc, int np) {
        double sum = 0;
        for (int i = 0; i < nc; ++i) {
            float mu = (float(i) + 0.5f) / float(nc);
            for (int j = 0; j < np; ++j) {
                float phi = kTwoPi * (float(j) + 0.5f) / float(np);
                sum += double(f(test::sphericalDirection(mu, phi)));
            }
        }
        return sum * double(kTwoPi) / (double(nc) * double(np));
    };
    double fine = run(resCos, resPhi), coarse = run(resCos / 2, resPhi / 2);
    return {fine, std::fabs(fine - coarse)};
}

// ∫ D(m) cos θm dm = 1: the projected microfacet area equals the macro area.
// Tolerance: the quadrature error estimate plus 1e-5 for float evaluation.
TEST(Ggx, DistributionIsNormalizedOverProjectedArea) {
    for (float alpha : {0.1f, 0.4f, 1.0f}) {
        Ggx ggx(alpha);
        auto [value, err] = integrateHemisphere(20000, 4, [&](Vec3 m) { return ggx.d(m) * m.z; });
        EXPECT_NEAR(value, 1.0, 4 * err + 1e-5) << "alpha=" << alpha;
    }
}

// ∫ D_w(m) dm = 1 from either side: equivalent to the Smith projected-area
// identity cos θ = G1(w) ∫ max(0, w·m) D(m) dm [Heitz 2014, eq. 19].
TEST(Ggx, VisibleNormalDensityIntegratesToOneFromBothSides) {
    Ggx ggx(0.3f);
    for (float cosTheta : {0.9f, 0.4f, 0.1f, -0.6f}) {
        Vec3 w = test::sphericalDirection(cosTheta, 0.5f);
        auto [value, err] = integrateHemisphere(1024, 512, [&](Vec3 m) {
            return dot(w, m) * w.z > 0 ? ggx.visibleD(w, m) : 0.0f;
        });
        EXPECT_NEAR(value, 1.0, 4 * err + 1e-4) << "cos=" << cosTheta;
    }
}

TEST(Ggx, SampledVisibleNormalsFaceTheViewer) {
    Ggx ggx(0.5f);
    Rng rng(7);
    for (float cosTheta : {0.8f, 0.05f, -0.3f}) {
        Vec3 w = test::sphericalDirection(cosTheta, 1.0f);
        for (int i = 0; i < 2000; ++i) {
            Vec3 m = ggx.sampleVisible(w, rng.next2D());
            ASSERT_GT(m.z, 0.0f);
            ASSERT_NEAR(length(m), 1.0f, 1e-5f);
            ASSERT_GE(dot(w, m) * w.z, 0.0f);
        }
    }
}

TEST(Ggx, MaskingIsOneAtNormalIncidenceAndG2Symmetric) {
    Ggx ggx(0.7f);
    EXPECT_EQ(ggx.g1(Vec3(0, 0, 1)), 1.0f);
    Vec3 a = test::sphericalDirection(0.3f, 0.2f), b = test::sphericalDirection(0.8f, 2.0f);
    EXPECT_FLOAT_EQ(ggx.g2(a, b), ggx.g2(b, a));
    EXPECT_LT(ggx.g2(a, b), std::min(ggx.g1(a), ggx.g1(b)));
}

TEST(Ggx, AlphaIsClampedToMinimum) {
    EXPECT_EQ(Ggx(0.0f).alpha(), kMinAlpha);
    EXPECT_EQ(Ggx(0.5f).alpha(), 0.5f);
}

}  // namespace
}  // namespace rb
