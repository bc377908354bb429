#include "rb/bsdf/albedo_table.h"
#include "rb/bsdf/materials.h"
#include "rb/bsdf/test_cases.h"

#include <gtest/gtest.h>

namespace rb {
namespace {

TEST(AlbedoTable, InterpolatesLinearlyInCubeRootOfCosine) {
    AlbedoTable t([](float c) { return Rgb(std::cbrt(c), 1.0f, 0.5f); });
    for (float c : {0.0f, 0.003f, 0.2f, 0.77f, 1.0f}) {
        Rgb v = t.lookup(c);
        // Linear in x = cbrt(c) is reproduced up to rounding, except that the
        // node at 0 holds the value at kMinCos.
        EXPECT_NEAR(v.r, std::cbrt(c), std::cbrt(AlbedoTable::kMinCos) + 1e-6f);
        EXPECT_EQ(v.g, 1.0f);
    }
    EXPECT_EQ(t.maxValue(), 1.0f);
}

// The conductor table against a finer run of the same graded quadrature over
// the sampler's own weights (f|cos|/pdf from eval/pdfW), down to grazing and
// to the smallest alpha, where a uniform grid over the sample square failed by
// several percent. Tolerance: the 1% promised for albedo() plus the reference's
// error estimate |I(256×32) - I(128×16)|.
TEST(AlbedoTable, ConductorTableMatchesFineQuadratureDownToGrazing) {
    auto gold = conductorPreset("gold").value();
    for (float alpha : {0.001f, 0.01f, 0.1f, 0.4f}) {
        auto b = makeRoughConductor(gold.eta, gold.k, alpha);
        for (float mu : {0.0007f, 0.002f, 0.006f, 0.02f, 0.05f, 0.13f, 0.3f, 0.55f, 0.8f, 0.97f}) {
            Vec3 wo = test::sphericalDirection(mu, 0.0f);
            auto weight = [&](Vec2 u) {
                auto s = b->sample(wo, 0.5f, u);
                return s ? s->weight : Rgb(0.0f);
            };
            Rgb fine = integrateVndfSquare(256, 32, alpha, weight);
            Rgb coarse = integrateVndfSquare(128, 16, alpha, weight);
            Rgb a = b->albedo(wo);
            for (int c = 0; c < 3; ++c) {
                float tol = 0.01f * fine[c] + std::fabs(fine[c] - coarse[c]);
                EXPECT_NEAR(a[c], fine[c], tol) << "alpha=" << alpha << " mu=" << mu << " c=" << c;
            }
        }
    }
}

}  // namespace
}  // namespace rb
