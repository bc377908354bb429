#include "rb/bsdf/fresnel.h"
#include "rb/bsdf/materials.h"

#include <gtest/gtest.h>

#include <complex>

namespace rb {
namespace {

// Reference: the complex Fresnel equations in double precision [Born & Wolf §14.2].
double complexFresnel(double cosI, double eta, double k) {
    std::complex<double> n(eta, k);
    double sin2 = 1.0 - cosI * cosI;
    std::complex<double> cosT = std::sqrt(1.0 - sin2 / (n * n));
    std::complex<double> rs = (cosI - n * cosT) / (cosI + n * cosT);
    std::complex<double> rp = (n * cosI - cosT) / (n * cosI + cosT);
    return 0.5 * (std::norm(rs) + std::norm(rp));
}

// The real-arithmetic formula is algebraically exact; what remains is float
// rounding, a few ulps per operation: 1e-5 relative covers ~100 ulps.
TEST(FresnelConductor, MatchesComplexFresnelEquations) {
    for (const std::string& name : conductorPresetNames()) {
        ConductorPreset p = conductorPreset(name).value();
        for (int c = 0; c < 3; ++c) {
            for (int i = 0; i <= 100; ++i) {
                float cosI = float(i) / 100.0f;
                double ref = complexFresnel(double(cosI), double(p.eta[c]), double(p.k[c]));
                float got = fresnelConductor(cosI, p.eta[c], p.k[c]);
                EXPECT_NEAR(double(got), ref, 1e-5 * ref + 1e-7) << name << " c=" << c << " cos=" << cosI;
            }
        }
    }
}

TEST(FresnelConductor, VectorizedFormMatchesScalar) {
    for (const std::string& name : conductorPresetNames()) {
        ConductorPreset p = conductorPreset(name).value();
        ConductorFresnel f(p.eta, p.k);
        for (int i = 0; i <= 100; ++i) {
            float cosI = float(i) / 100.0f;
            Rgb ref = fresnelConductor(cosI, p.eta, p.k), got = f(cosI);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], ref[c], 1e-6f * ref[c]) << name;
        }
    }
}

TEST(FresnelConductor, ReducesToDielectricWhenAbsorptionVanishes) {
    for (int i = 1; i <= 100; ++i) {
        float cosI = float(i) / 100.0f;
        EXPECT_NEAR(fresnelConductor(cosI, 1.5f, 0.0f), fresnelDielectric(cosI, 1.5f), 1e-5f);
    }
}

TEST(FresnelDielectric, NormalIncidenceIsSquaredIndexRatio) {
    for (float eta : {1.33f, 1.5f, 2.4f}) {
        float expected = sqr((eta - 1) / (eta + 1));
        EXPECT_NEAR(fresnelDielectric(1.0f, eta), expected, 1e-6f);
        EXPECT_NEAR(fresnelDielectric(-1.0f, eta), expected, 1e-6f);  // from inside
    }
}

TEST(FresnelDielectric, TotalInternalReflectionBeyondCriticalAngle) {
    float eta = 1.5f;
    float cosCritical = std::sqrt(1.0f - 1.0f / (eta * eta));
    EXPECT_EQ(fresnelDielectric(-(cosCritical - 1e-3f), eta), 1.0f);
    EXPECT_LT(fresnelDielectric(-(cosCritical + 1e-3f), eta), 1.0f);
    EXPECT_NEAR(fresnelDielectric(1e-6f, eta), 1.0f, 1e-4f);  // grazing from outside
}

// Stokes relation: reflectance is the same for the reversed path, so the
// transmitted side sees the same F; required for a reciprocal BTDF. Below
// cos θi = 0.1 the interior angle is near critical and recomputing cos θi
// from a rounded cos θt amplifies its rounding by cos θt η²/cos θi (> 50),
// so the one-cosine form is compared only where that factor is < 20; the
// two-cosine form is checked everywhere.
TEST(FresnelDielectric, SameReflectanceForReversedPath) {
    float eta = 1.5f;
    for (int i = 1; i <= 999; ++i) {
        float cosI = float(i) / 1000.0f;
        float cosT = float(std::sqrt(1.0 - (1.0 - double(cosI) * double(cosI)) / (double(eta) * double(eta))));
        float f = fresnelDielectric(cosI, eta);
        EXPECT_NEAR(fresnelDielectricPair(cosI, cosT, eta), f, 1e-6f) << "cos=" << cosI;
        if (cosI >= 0.1f) {
            EXPECT_NEAR(fresnelDielectric(-cosT, eta), f, 1e-5f) << "cos=" << cosI;
        }
    }
}

}  // namespace
}  // namespace rb
