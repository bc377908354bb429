#include "rb/bsdf/fresnel.h"
#include "rb/bsdf/materials.h"
#include "rb/bsdf/test_cases.h"
#include "rb/sampling/rng.h"

#include <gtest/gtest.h>

namespace rb {
namespace {

using test::sphericalDirection;

TEST(Materials, OnlyLambertIsDiffuseAndOnlyDielectricTransmits) {
    for (const auto& c : test::allBsdfCases()) {
        bool isLambert = c.name == "lambert";
        bool isGlass = c.name.rfind("glass", 0) == 0;
        EXPECT_EQ(c.bsdf->isDiffuse(), isLambert) << c.name;
        EXPECT_EQ(c.bsdf->transmits(), isGlass) << c.name;
        EXPECT_GT(c.bsdf->maxAlbedo(), 0.0f) << c.name;
        EXPECT_LE(c.bsdf->maxAlbedo(), 1.0f) << c.name;
        EXPECT_EQ(c.bsdf->describe().find('\n'), std::string::npos) << c.name;
    }
}

TEST(Materials, DescribeNamesTypeAndParameters) {
    EXPECT_EQ(makePhong(Rgb(0.3f), Rgb(0.6f), 20)->describe(),
              "phong kd=[0.3, 0.3, 0.3] ks=[0.6, 0.6, 0.6] n=20");
    EXPECT_EQ(makeLambert(Rgb(0.5f))->describe(), "lambert reflectance=[0.5, 0.5, 0.5]");
    EXPECT_EQ(makeRoughDielectric(1.5f, 0.2f)->describe(), "dielectric ior=1.5 alpha=0.2 tint=[1, 1, 1]");
    auto gold = conductorPreset("gold").value();
    EXPECT_EQ(makeRoughConductor(gold.eta, gold.k, 0.0f)->describe().rfind("conductor eta=", 0), 0u);
}

TEST(Lambert, AlbedoIsReflectanceExactly) {
    Rgb rho(0.8f, 0.5f, 0.2f);
    auto b = makeLambert(rho);
    for (float c : {1.0f, 0.5f, 0.01f, -0.7f}) EXPECT_EQ(b->albedo(sphericalDirection(c, 0.3f)), rho);
    EXPECT_EQ(b->maxAlbedo(), 0.8f);
    EXPECT_EQ(b->eval(Vec3(0, 0, 1), Vec3(0, 0, -1)), Rgb(0.0f));  // two-sided, not transmissive
}

// S_n(1) = 1 exactly (the whole lobe lies above the horizon), so the
// tabulated albedo at normal incidence is kd + ks up to the 1-D quadrature.
TEST(Phong, AlbedoAtNormalIncidenceIsKdPlusKs) {
    auto b = makePhong(Rgb(0.3f, 0.2f, 0.1f), Rgb(0.6f, 0.5f, 0.4f), 20);
    Rgb a = b->albedo(Vec3(0, 0, 1));
    EXPECT_NEAR(a.r, 0.9f, 1e-4f);
    EXPECT_NEAR(a.g, 0.7f, 1e-4f);
    EXPECT_NEAR(a.b, 0.5f, 1e-4f);
    EXPECT_FLOAT_EQ(b->maxAlbedo(), 0.9f);
    // The specular lobe loses energy below the horizon at grazing angles.
    EXPECT_LT(b->albedo(sphericalDirection(0.05f, 0)).r, 0.85f);
}

TEST(ConductorPresets, FourMetalsWithPhysicalReflectance) {
    auto names = conductorPresetNames();
    EXPECT_EQ(names, (std::vector<std::string>{"gold", "silver", "copper", "aluminium"}));
    EXPECT_FALSE(conductorPreset("unobtainium").has_value());
    EXPECT_TRUE(conductorPreset("aluminum").has_value());
    auto r0 = [](const std::string& n) {
        auto p = conductorPreset(n).value();
        return fresnelConductor(1.0f, p.eta, p.k);
    };
    Rgb gold = r0("gold"), copper = r0("copper"), silver = r0("silver"), al = r0("aluminium");
    EXPECT_GT(gold.r, gold.g);   // yellow: blue absorbed
    EXPECT_GT(gold.g, gold.b);
    EXPECT_GT(copper.r, copper.b);
    EXPECT_GT(silver.b, 0.9f);   // silver and aluminium are bright and nearly neutral
    EXPECT_GT(al.b, 0.9f);
}

TEST(RoughConductor, ZeroRoughnessIsClampedAndStaysFinite) {
    auto gold = conductorPreset("gold").value();
    auto b = makeRoughConductor(gold.eta, gold.k, 0.0f);
    EXPECT_NE(b->describe().find("alpha=0.001"), std::string::npos);
    Vec3 wo = sphericalDirection(0.6f, 0.0f);
    Vec3 mirror(-wo.x, -wo.y, wo.z);
    EXPECT_TRUE(b->eval(mirror, wo).isFinite());
    EXPECT_GT(b->eval(mirror, wo).r, 1000.0f);  // a very sharp but finite lobe
}

// Radiance mode carries the (η_o/η_i)² factor on refraction, Importance mode does not.
TEST(RoughDielectric, RadianceModeScalesRefractionByInverseEtaSquared) {
    auto b = makeRoughDielectric(1.5f, 0.3f);
    Vec3 wo = sphericalDirection(0.8f, 0.0f), wi = sphericalDirection(-0.9f, 3.0f);
    Rgb rad = b->eval(wi, wo, TransportMode::Radiance), imp = b->eval(wi, wo, TransportMode::Importance);
    ASSERT_GT(imp.r, 0.0f);
    EXPECT_NEAR(rad.r / imp.r, 1.0f / 2.25f, 1e-5f);  // wo outside, wi inside
    rad = b->eval(wo, wi, TransportMode::Radiance);
    imp = b->eval(wo, wi, TransportMode::Importance);
    EXPECT_NEAR(rad.r / imp.r, 2.25f, 1e-4f);          // wo inside
    Vec3 wr = sphericalDirection(0.7f, 2.8f);          // reflection: modes agree
    EXPECT_EQ(b->eval(wr, wo, TransportMode::Radiance), b->eval(wr, wo, TransportMode::Importance));
}

TEST(RoughDielectric, TintScalesTransmissionOnly) {
    Rgb tint(0.5f, 0.25f, 1.0f);
    auto clear = makeRoughDielectric(1.5f, 0.3f), tinted = makeRoughDielectric(1.5f, 0.3f, tint);
    Vec3 wo = sphericalDirection(0.8f, 0.0f), wt = sphericalDirection(-0.9f, 3.0f),
         wr = sphericalDirection(0.7f, 2.8f);
    EXPECT_EQ(tinted->eval(wt, wo), clear->eval(wt, wo) * tint);
    EXPECT_EQ(tinted->eval(wr, wo), clear->eval(wr, wo));
    // Albedo: transmission dominates at normal incidence, so the tinted
    // albedo is close to R + tint·T with R ≈ 0.04.
    Rgb a = tinted->albedo(Vec3(0, 0, 1));
    EXPECT_LT(a.g, 0.35f);
    EXPECT_GT(a.b, 0.9f);
}

// Beyond the critical angle a nearly smooth interface seen from inside
// reflects everything.
TEST(RoughDielectric, TotalInternalReflectionFromInside) {
    auto b = makeRoughDielectric(1.5f, 0.001f);
    Vec3 wo = sphericalDirection(-0.3f, 1.0f);  // sin θ = 0.95 > 1/1.5
    Rng rng(3);
    for (int i = 0; i < 1000; ++i) {
        auto s = b->sample(wo, rng.next1D(), rng.next2D());
        ASSERT_TRUE(s.has_value());
        EXPECT_LT(s->wi.z, 0.0f);
    }
    EXPECT_NEAR(b->albedo(wo).r, 1.0f, 2e-3f);
}

}  // namespace
}  // namespace rb
