// Helmholtz reciprocity for every BSDF. Opaque BSDFs: f(wi, wo) = f(wo, wi).
// Dielectric transmission (non-symmetric in Radiance mode) is checked in two
// equivalent forms: the adjoint identity f_Radiance(wi, wo) = f_Importance(wo, wi)
// and the generalized reciprocity f(wi, wo)/η_o² = f(wo, wi)/η_i² of the
// Radiance BTDF [Veach 1997, §5.2 and eq. 5.14].

#include "rb/bsdf/test_cases.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"

#include <gtest/gtest.h>

#include <cstring>

namespace rb {
namespace {

// Float evaluation differs between the two argument orders only by rounding
// (operands are added in a different order, the half vector is normalized from
// a differently scaled sum): a few ulps per operation, well within 1e-4.
constexpr float kRelTol = 1e-4f;

::testing::AssertionResult nearlyEqual(Rgb a, Rgb b) {
    for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(a[c]) || !std::isfinite(b[c]) || a[c] < 0 || b[c] < 0)
            return ::testing::AssertionFailure() << "invalid value " << a << " vs " << b;
        if (std::fabs(a[c] - b[c]) > kRelTol * std::max(a[c], b[c]))
            return ::testing::AssertionFailure() << a << " vs " << b;
    }
    return ::testing::AssertionSuccess();
}

/// Pairs: half uniform on the sphere, half with wi sampled from the BSDF so the
/// lobes, where f is large, are well covered.
std::vector<std::pair<Vec3, Vec3>> testPairs(const Bsdf& bsdf, uint64_t seed) {
    Rng rng(seed);
    std::vector<std::pair<Vec3, Vec3>> pairs;
    for (int i = 0; i < 2000; ++i) pairs.push_back({uniformSphere(rng.next2D()), uniformSphere(rng.next2D())});
    while (pairs.size() < 4000) {
        Vec3 wo = uniformSphere(rng.next2D());
        if (auto s = bsdf.sample(wo, rng.next1D(), rng.next2D())) pairs.push_back({s->wi, wo});
    }
    return pairs;
}

TEST(Reciprocity, EveryBsdfIsReciprocal) {
    for (const auto& c : test::allBsdfCases()) {
        int nonzero = 0;
        for (auto [wi, wo] : testPairs(*c.bsdf, 11)) {
            bool transmission = wi.z * wo.z < 0;
            if (!c.bsdf->transmits() || !transmission) {
                for (TransportMode mode : {TransportMode::Radiance, TransportMode::Importance})
                    ASSERT_TRUE(nearlyEqual(c.bsdf->eval(wi, wo, mode), c.bsdf->eval(wo, wi, mode)))
                        << c.name << " wi=" << wi << " wo=" << wo;
            } else {
                Rgb fRad = c.bsdf->eval(wi, wo, TransportMode::Radiance);
                ASSERT_TRUE(nearlyEqual(fRad, c.bsdf->eval(wo, wi, TransportMode::Importance)))
                    << c.name << " adjoint, wi=" << wi << " wo=" << wo;
                float etaO = wo.z > 0 ? 1.0f : 1.5f, etaI = wi.z > 0 ? 1.0f : 1.5f;
                Rgb fRev = c.bsdf->eval(wo, wi, TransportMode::Radiance);
                ASSERT_TRUE(nearlyEqual(fRad / sqr(etaO), fRev / sqr(etaI)))
                    << c.name << " generalized, wi=" << wi << " wo=" << wo;
            }
            nonzero += !c.bsdf->eval(wi, wo).isBlack();
        }
        EXPECT_GT(nonzero, 2000) << c.name;  // the test must exercise the lobes
    }
}

// Opaque BSDFs are two-sided: mirroring both directions about the tangent
// plane leaves f unchanged, and opposite sides give zero.
TEST(Reciprocity, OpaqueBsdfsAreTwoSided) {
    for (const auto& c : test::allBsdfCases()) {
        if (c.bsdf->transmits()) continue;
        for (auto [wi, wo] : testPairs(*c.bsdf, 12)) {
            Vec3 wiM(wi.x, wi.y, -wi.z), woM(wo.x, wo.y, -wo.z);
            ASSERT_TRUE(nearlyEqual(c.bsdf->eval(wi, wo), c.bsdf->eval(wiM, woM))) << c.name;
            if (wi.z * wo.z > 0) {
                ASSERT_TRUE(c.bsdf->eval(wiM, wo).isBlack()) << c.name;
            }
        }
    }
}

// What pointSymmetric() promises, to the bit: the bundle reflection relies on
// it to evaluate f once for both sides of a patch and keep the images' bits.
TEST(Reciprocity, PointSymmetricBsdfsAreSoToTheBit) {
    int symmetric = 0;
    for (const auto& c : test::allBsdfCases()) {
        if (!c.bsdf->pointSymmetric()) continue;
        ++symmetric;
        EXPECT_FALSE(c.bsdf->transmits()) << c.name;
        int nonzero = 0;
        for (auto [wi, wo] : testPairs(*c.bsdf, 13)) {
            const Rgb f = c.bsdf->eval(wi, wo), g = c.bsdf->eval(-wi, -wo);
            ASSERT_EQ(std::memcmp(&f, &g, sizeof(Rgb)), 0) << c.name << " wi=" << wi << " wo=" << wo;
            nonzero += !f.isBlack();
        }
        EXPECT_GT(nonzero, 1000) << c.name;
    }
    EXPECT_EQ(symmetric, 5);  // Lambert, both Phongs, both golds
}

// evalMany() promises eval()'s bits for every pair, in a batch of any length
// (the conductor's evaluates four at a time and a partial four at the end).
TEST(Reciprocity, EvalManyGivesEvalsBits) {
    for (const auto& c : test::allBsdfCases()) {
        std::vector<Vec3> wi, wo;
        for (auto [i, o] : testPairs(*c.bsdf, 14)) {
            wi.push_back(i);
            wo.push_back(o);
        }
        wi.pop_back();  // no multiple of 4
        wo.pop_back();
        std::vector<Rgb> many(wi.size());
        c.bsdf->evalMany(wi, wo, many);
        int mismatches = 0, nonzero = 0;
        for (size_t k = 0; k < wi.size(); ++k) {
            const Rgb f = c.bsdf->eval(wi[k], wo[k]);
            mismatches += std::memcmp(&f, &many[k], sizeof(Rgb)) != 0;
            nonzero += !f.isBlack();
        }
        EXPECT_EQ(mismatches, 0) << c.name;
        EXPECT_GT(nonzero, 1000) << c.name;
        ASSERT_EQ(wi.size() % 4, 3u);
    }
}

}  // namespace
}  // namespace rb
