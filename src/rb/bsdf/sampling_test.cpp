// sample() against pdfW(): χ² goodness of fit (pbrt-v4 / Mitsuba 3 style), the
// normalization of pdfW, and the consistency of the returned weight.

#include "rb/bsdf/chi2.h"
#include "rb/bsdf/quadrature.h"
#include "rb/bsdf/test_cases.h"
#include "rb/core/math.h"
#include "rb/sampling/rng.h"

#include <gtest/gtest.h>

#include <cstring>
#include <optional>

namespace rb {
namespace {

using test::sphericalDirection;

// Sphere binned in (cos θ, φ): equal-area cells, with cos θ = 0 on a bin edge
// so that the pdf's discontinuity at the horizon never falls inside a cell.
constexpr int kBinsCos = 40, kBinsPhi = 80;
constexpr int kSamples = 200000;
const Vec3 kWos[] = {sphericalDirection(0.8f, 0.3f), sphericalDirection(-0.45f, 2.0f),
                     sphericalDirection(0.15f, 4.0f)};
constexpr int kNumWo = 3;
constexpr int kNumCases = 7;  // test::allBsdfCases().size(), checked below
constexpr double kAlpha = 0.01;

struct ExpectedCounts {
    std::vector<double> perBin;  ///< kSamples · ∫_bin pdfW
    double total = 0;            ///< ∫_sphere pdfW, order-8 Gauss-Legendre per cell
    double totalError = 0;       ///< |order 8 - order 4|: an upper estimate of the error
};

ExpectedCounts integratePdf(const Bsdf& bsdf, Vec3 wo) {
    auto hi = test::gaussLegendre(8), lo = test::gaussLegendre(4);
    ExpectedCounts e;
    e.perBin.resize(kBinsCos * kBinsPhi);
    double totalLo = 0;
    const double dc = 2.0 / kBinsCos, dp = 2.0 * 3.14159265358979323846 / kBinsPhi;
    auto cell = [&](const test::GaussLegendre& q, int i, int j) {
        double s = 0;
        for (size_t a = 0; a < q.nodes.size(); ++a) {
            double c = -1.0 + dc * (i + 0.5 + 0.5 * q.nodes[a]);
            for (size_t b = 0; b < q.nodes.size(); ++b) {
                double p = dp * (j + 0.5 + 0.5 * q.nodes[b]);
                s += q.weights[a] * q.weights[b] * double(bsdf.pdfW(sphericalDirection(float(c), float(p)), wo));
            }
        }
        return s * 0.25 * dc * dp;
    };
    for (int i = 0; i < kBinsCos; ++i) {
        for (int j = 0; j < kBinsPhi; ++j) {
            double v = cell(hi, i, j);
            e.perBin[i * kBinsPhi + j] = v * kSamples;
            e.total += v;
            totalLo += cell(lo, i, j);
        }
    }
    e.totalError = std::fabs(e.total - totalLo);
    return e;
}

int binOf(Vec3 w) {
    int i = std::clamp(int((w.z + 1.0f) * 0.5f * kBinsCos), 0, kBinsCos - 1);
    float phi = std::atan2(w.y, w.x);
    if (phi < 0) phi += kTwoPi;
    int j = std::clamp(int(phi * kInvTwoPi * kBinsPhi), 0, kBinsPhi - 1);
    return i * kBinsPhi + j;
}

// One χ² test per (BSDF, wo); the failed-sample count is an extra cell whose
// expectation is kSamples·(1 - ∫pdfW), so the test also checks that pdfW
// accounts exactly for the samples sample() returns. Significance 0.01 over
// all 21 tests with the Šidák correction.
TEST(Sampling, SampleMatchesPdfChiSquare) {
    auto cases = test::allBsdfCases();
    ASSERT_EQ(int(cases.size()), kNumCases);
    const double alphaEach = test::sidak(kAlpha, kNumCases * kNumWo);
    uint64_t stream = 0;
    for (const auto& c : cases) {
        for (Vec3 wo : kWos) {
            Rng rng(99, stream++);
            std::vector<double> observed(kBinsCos * kBinsPhi + 1, 0.0);
            for (int s = 0; s < kSamples; ++s) {
                auto bs = c.bsdf->sample(wo, rng.next1D(), rng.next2D());
                observed[bs ? binOf(bs->wi) : kBinsCos * kBinsPhi] += 1;
            }
            ExpectedCounts e = integratePdf(*c.bsdf, wo);
            // ∫ pdfW ≤ 1: sample() may fail, never return more than one direction.
            EXPECT_LE(e.total, 1.0 + 4 * e.totalError + 1e-6) << c.name << " wo=" << wo;
            std::vector<double> expected = e.perBin;
            expected.push_back(std::max(0.0, 1.0 - e.total) * kSamples);
            test::Chi2Result r = test::chi2Test(observed, expected);
            EXPECT_GE(r.pValue, alphaEach) << c.name << " wo=" << wo << " chi2=" << r.statistic
                                           << " dof=" << r.dof << " ∫pdf=" << e.total;
            std::printf("[ chi2   ] %-10s wo.z=%+.2f  p=%.3f  dof=%d  pooled=%d  ∫pdf=%.5f  failed=%.0f\n",
                        c.name.c_str(), double(wo.z), r.pValue, r.dof, r.pooledCells, e.total,
                        observed.back());
        }
    }
}

// pdfW integrates to exactly 1 where sample() never fails (Lambert; the
// microfacet samplers lose the directions that leave through the wrong side).
TEST(Sampling, PdfIntegratesToOneWhenSamplingCannotFail) {
    for (const auto& c : test::allBsdfCases()) {
        if (c.name != "lambert") continue;
        for (Vec3 wo : kWos) {
            ExpectedCounts e = integratePdf(*c.bsdf, wo);
            EXPECT_NEAR(e.total, 1.0, 4 * e.totalError + 1e-6) << c.name;
        }
    }
}

// weight = f |cos θi| / pdfW, and pdfW as reported equals pdfW(wi, wo).
// Both are computed by the same float expressions: relative 1e-5 is ~100 ulps.
TEST(Sampling, WeightIsEvalTimesCosineOverPdf) {
    Rng rng(5);
    for (const auto& c : test::allBsdfCases()) {
        for (TransportMode mode : {TransportMode::Radiance, TransportMode::Importance}) {
            int valid = 0;
            for (int i = 0; i < 20000; ++i) {
                Vec3 wo = kWos[i % kNumWo];
                auto s = c.bsdf->sample(wo, rng.next1D(), rng.next2D(), mode);
                if (!s) continue;
                ++valid;
                ASSERT_NEAR(length(s->wi), 1.0f, 1e-4f) << c.name;
                ASSERT_GT(s->pdfW, 0.0f) << c.name;
                if (!c.bsdf->transmits()) {
                    ASSERT_GT(s->wi.z * wo.z, 0.0f) << c.name;
                }
                float pdf = c.bsdf->pdfW(s->wi, wo);
                ASSERT_NEAR(s->pdfW, pdf, 1e-5f * pdf) << c.name;
                Rgb expected = c.bsdf->eval(s->wi, wo, mode) * (std::fabs(s->wi.z) / pdf);
                for (int ch = 0; ch < 3; ++ch) {
                    ASSERT_TRUE(std::isfinite(s->weight[ch]) && s->weight[ch] >= 0) << c.name;
                    ASSERT_NEAR(s->weight[ch], expected[ch], 1e-5f * expected[ch] + 1e-12f) << c.name;
                }
            }
            EXPECT_GT(valid, 10000) << c.name;
        }
    }
}

// The eye's BSDF rays draw the direction first and weigh only those that
// reach an emitter: sample() must be exactly those two steps, its wi, weight
// and density to the bit (Lambert's weight is ρ itself, its direction and
// density the steps'), and none where the direction is none.
TEST(Sampling, SampleIsSampleDirectionThenWeigh) {
    Rng rng(9);
    for (const auto& c : test::allBsdfCases()) {
        for (TransportMode mode : {TransportMode::Radiance, TransportMode::Importance}) {
            int drawn = 0, mismatches = 0;
            for (int i = 0; i < 20000; ++i) {
                const Vec3 wo = kWos[i % kNumWo];
                const float uLobe = rng.next1D();
                const Vec2 u = rng.next2D();
                const std::optional<BsdfSample> whole = c.bsdf->sample(wo, uLobe, u, mode);
                const std::optional<Vec3> wi = c.bsdf->sampleDirection(wo, uLobe, u);
                const std::optional<BsdfSample> steps = wi ? c.bsdf->weigh(*wi, wo, mode) : std::nullopt;
                ASSERT_EQ(whole.has_value(), steps.has_value()) << c.name;
                if (!whole) continue;
                ++drawn;
                const bool lambert = c.bsdf->isDiffuse();
                mismatches += std::memcmp(&whole->wi, &steps->wi, sizeof(Vec3)) != 0 ||
                              std::memcmp(&whole->pdfW, &steps->pdfW, sizeof(float)) != 0 ||
                              (!lambert && std::memcmp(&whole->weight, &steps->weight, sizeof(Rgb)) != 0);
            }
            EXPECT_EQ(mismatches, 0) << c.name;
            EXPECT_GT(drawn, 10000) << c.name;
        }
    }
}

}  // namespace
}  // namespace rb
