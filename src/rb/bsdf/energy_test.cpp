// Energy: the directional albedo a(wo) = ∫ f(wi, wo) |cos θi| dwi is ≤ 1, and
// albedo() agrees with it, for 32 values of cos θo on each side.
//
// Integration, independent of the albedo tables: one-sample-per-stratum
// estimates with two techniques, uniform sphere directions and the BSDF's own
// sampler, combined by the balance heuristic (the uniform technique covers
// every direction, so the estimator is unbiased even where sample() fails).
// 16 independent replicas give the mean and its standard error σ.
// Dielectrics are integrated in Importance mode: their albedo() is the
// fraction of power scattered (see dielectric.cpp).

#include "rb/bsdf/test_cases.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"
#include "rb/testing/statistics.h"

#include <gtest/gtest.h>

namespace rb {
namespace {

constexpr int kReplicas = 16;
constexpr int kStrataX = 16, kStrataY = 16;  // per technique and replica
// With 16 replicas the t statistic has 15 dof: P(|t| > 6) ≈ 2.4e-5, small
// next to the ~1300 checks below (expected false alarms ≈ 0.03).
constexpr double kSigmas = 6.0;
// Accuracy promised for the tabulated albedo (microfacet and Phong tables).
constexpr double kTableRelTol = 0.01;

struct Estimate {
    double mean[3], se[3];
};

Estimate integrateAlbedo(const Bsdf& bsdf, Vec3 wo, TransportMode mode, Rng& rng) {
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    const int n = kStrataX * kStrataY;
    for (int r = 0; r < kReplicas; ++r) {
        double acc[3] = {0, 0, 0};
        // Lobe choices stratified too (a shuffled 1-D stratification, Latin-
        // hypercube style), else their randomness dominates the variance.
        std::vector<int> lobeStrata(n);
        for (int k = 0; k < n; ++k) lobeStrata[k] = k;
        for (int k = n - 1; k > 0; --k) std::swap(lobeStrata[k], lobeStrata[rng.nextBelow(uint32_t(k + 1))]);
        for (int i = 0; i < kStrataX; ++i) {
            for (int j = 0; j < kStrataY; ++j) {
                auto jitter = [&] {
                    return Vec2((float(i) + rng.next1D()) / kStrataX, (float(j) + rng.next1D()) / kStrataY);
                };
                // Technique 1: uniform sphere.
                Vec3 wi = uniformSphere(jitter());
                double pu = double(uniformSpherePdf()), pb = double(bsdf.pdfW(wi, wo));
                Rgb f = bsdf.eval(wi, wo, mode) * std::fabs(wi.z);
                for (int c = 0; c < 3; ++c) acc[c] += double(f[c]) / (pu + pb);
                // Technique 2: the BSDF sampler (f recomputed with eval()).
                float uLobe = (float(lobeStrata[i * kStrataY + j]) + rng.next1D()) / float(n);
                if (auto s = bsdf.sample(wo, uLobe, jitter(), mode)) {
                    pb = double(s->pdfW);
                    f = bsdf.eval(s->wi, wo, mode) * std::fabs(s->wi.z);
                    for (int c = 0; c < 3; ++c) acc[c] += double(f[c]) / (pu + pb);
                }
            }
        }
        for (int c = 0; c < 3; ++c) {
            double est = acc[c] / n;
            sum[c] += est;
            sum2[c] += est * est;
        }
    }
    Estimate e;
    for (int c = 0; c < 3; ++c) {
        e.mean[c] = sum[c] / kReplicas;
        double var = std::max(0.0, (sum2[c] - kReplicas * e.mean[c] * e.mean[c]) / (kReplicas - 1));
        e.se[c] = std::sqrt(var / kReplicas);
    }
    return e;
}

TEST(Energy, AlbedoIsAtMostOneAndMatchesNumericalIntegration) {
    Rng rng(2024);
    for (const auto& c : test::allBsdfCases()) {
        TransportMode mode = c.bsdf->transmits() ? TransportMode::Importance : TransportMode::Radiance;
        double worst = 0, worstZ = 0;
        std::vector<test::Comparison> checks;
        for (float side : {1.0f, -1.0f}) {
            for (int k = 0; k < 32; ++k) {
                float cosO = side * (float(k) + 0.5f) / 32.0f;
                Vec3 wo = test::sphericalDirection(cosO, 0.7f * float(k));
                Estimate e = integrateAlbedo(*c.bsdf, wo, mode, rng);
                Rgb a = c.bsdf->albedo(wo);
                for (int ch = 0; ch < 3; ++ch) {
                    double tol = kSigmas * e.se[ch];
                    EXPECT_LE(e.mean[ch], 1.0 + tol) << c.name << " cos=" << cosO << " ch=" << ch;
                    EXPECT_NEAR(double(a[ch]), e.mean[ch], kTableRelTol * e.mean[ch] + tol)
                        << c.name << " cos=" << cosO << " ch=" << ch << " se=" << e.se[ch];
                    EXPECT_LE(a[ch], c.bsdf->maxAlbedo()) << c.name;
                    worst = std::max(worst, std::fabs(double(a[ch]) - e.mean[ch]) / e.mean[ch]);
                    worstZ = std::max(worstZ, std::fabs(double(a[ch]) - e.mean[ch]) / e.se[ch]);
                    checks.push_back({c.name + " cos=" + std::to_string(cosO) + " ch=" + std::to_string(ch),
                                      e.mean[ch], e.se[ch]});
                }
            }
        }
        RecordProperty(c.name + "_worst_rel_error", std::to_string(worst));
        std::printf("[ energy ] %-10s max |albedo()-integral|/integral = %.4f, max |z| = %.1f\n",
                    c.name.c_str(), worst, worstZ);
        // Power, beside the table's 1%: albedos under 1% (a dark channel) are not asserted.
        test::expectResolves(test::weakest(checks, 0.01), kSigmas);
    }
}

}  // namespace
}  // namespace rb
