// Energy-normalized Phong: f = kd/π + ks (n+2)/(2π) cos^n α [Lafortune & Willems
// 1994]. α is the angle between wi and the mirror direction of wo; the lobe is
// symmetric in (wi, wo), so the BRDF is reciprocal. Two-sided like Lambert.

#include "rb/bsdf/albedo_table.h"
#include "rb/bsdf/materials.h"
#include "rb/core/check.h"
#include "rb/core/frame.h"
#include "rb/sampling/warp.h"

#include <sstream>

namespace rb {
namespace {

/// Specular-lobe albedo S_n(μ) = ∫_{wi.z>0} (n+2)/(2π) cos^n α cos θi dwi for
/// cos θo = μ. In the lobe frame, t = cos^(n+1) α makes the lobe measure
/// uniform: S = (n+2)/(n+1) ∫₀¹ g(t) dt, where g is the azimuthal mean of
/// max(0, wi.z) = max(0, a + b cos φ), a = cos α μ, b = sin α √(1-μ²), which
/// is (a φ₀ + b sin φ₀)/π with cos φ₀ = -a/b. The remaining 1-D integral uses
/// a 2048-point midpoint rule (error ≪ 1e-4: g is continuous and bounded).
float phongLobeAlbedo(float n, float mu) {
    const int kSteps = 2048;
    double sinR = std::sqrt(std::max(0.0, 1.0 - double(mu) * double(mu)));
    double sum = 0;
    for (int i = 0; i < kSteps; ++i) {
        double t = (i + 0.5) / kSteps;
        double cosA = std::pow(t, 1.0 / (double(n) + 1.0));
        double sinA = std::sqrt(std::max(0.0, 1.0 - cosA * cosA));
        double a = cosA * double(mu), b = sinA * sinR;
        double g;
        if (a >= b) {
            g = a;
        } else if (a <= -b) {
            g = 0;
        } else {
            double phi0 = std::acos(-a / b);
            g = (a * phi0 + b * std::sin(phi0)) / 3.14159265358979323846;
        }
        sum += g;
    }
    return float((double(n) + 2.0) / (double(n) + 1.0) * sum / kSteps);
}

class Phong final : public Bsdf {
public:
    Phong(Rgb kd, Rgb ks, float n)
        : m_kd(kd), m_ks(ks), m_n(n), m_fd(kd * kInvPi),
          m_fsNorm((n + 2.0f) * kInvTwoPi), m_pdfNorm((n + 1.0f) * kInvTwoPi),
          m_exponentInv(1.0f / (n + 1.0f)) {
        float wd = kd.average(), ws = ks.average();
        m_pSpec = wd + ws > 0 ? ws / (wd + ws) : 0.0f;
        m_table = AlbedoTable([&](float mu) {
            float s = phongLobeAlbedo(m_n, mu);
            return m_kd + m_ks * s;
        });
    }

    Rgb eval(Vec3 wi, Vec3 wo, TransportMode) const override { return f(wi, wo); }

    // One virtual call for the batch (the bundle method's glossy floor).
    void evalMany(std::span<const Vec3> wi, std::span<const Vec3> wo, std::span<Rgb> out) const override {
        for (size_t k = 0; k < out.size(); ++k) out[k] = f(wi[k], wo[k]);
    }

    float pdfW(Vec3 wi, Vec3 wo) const override {
        if (wi.z * wo.z <= 0) return 0.0f;
        float cosA = wi.z * wo.z - wi.x * wo.x - wi.y * wo.y;
        float spec = cosA > 0 ? m_pdfNorm * std::pow(cosA, m_n) : 0.0f;
        return (1.0f - m_pSpec) * std::fabs(wi.z) * kInvPi + m_pSpec * spec;
    }

    std::optional<Vec3> sampleDirection(Vec3 wo, float uLobe, Vec2 u) const override {
        if (wo.z == 0) return std::nullopt;
        Vec3 wi;
        if (uLobe < m_pSpec) {
            // cos^n lobe around the mirror direction: pdf (n+1)/(2π) cos^n α.
            float cosA = std::pow(u.x, m_exponentInv);
            float sinA = safeSqrt(1.0f - cosA * cosA);
            float phi = kTwoPi * u.y;
            Frame lobe(Vec3(-wo.x, -wo.y, wo.z));
            wi = lobe.toWorld(Vec3(sinA * std::cos(phi), sinA * std::sin(phi), cosA));
            // Lobe directions below the horizon are lost: pdfW() counts only the
            // returned ones, so the sampled mass is < 1 at grazing wo.
            if (wi.z * wo.z <= 0) return std::nullopt;
        } else {
            wi = cosineHemisphere(u);
            if (wi.z <= 0) return std::nullopt;
            wi.z = std::copysign(wi.z, wo.z);
        }
        return wi;
    }

    // cos α and the side test are sums of products of pairs of components.
    bool pointSymmetric() const override { return true; }

    Rgb albedo(Vec3 wo) const override { return m_table.lookup(std::fabs(wo.z)); }
    // S_n peaks at normal incidence with S_n(1) = 1, so the bound is kd + ks.
    float maxAlbedo() const override { return (m_kd + m_ks).maxComponent(); }

    std::string describe() const override {
        std::ostringstream os;
        os << "phong kd=" << m_kd << " ks=" << m_ks << " n=" << m_n;
        return os.str();
    }

private:
    Rgb f(Vec3 wi, Vec3 wo) const {
        if (wi.z * wo.z <= 0) return Rgb(0.0f);
        // cos α = wi · mirror(wo), mirror(wo) = (-wo.x, -wo.y, wo.z); symmetric.
        float cosA = wi.z * wo.z - wi.x * wo.x - wi.y * wo.y;
        float lobe = cosA > 0 ? m_fsNorm * std::pow(cosA, m_n) : 0.0f;
        return m_fd + m_ks * lobe;
    }

    Rgb m_kd, m_ks;
    float m_n;
    Rgb m_fd;
    float m_fsNorm, m_pdfNorm, m_exponentInv;
    float m_pSpec = 0;
    AlbedoTable m_table;
};

}  // namespace

std::unique_ptr<Bsdf> makePhong(Rgb kd, Rgb ks, float exponent) {
    RB_CHECK(exponent >= 0 && std::isfinite(exponent));
    for (int c = 0; c < 3; ++c) {
        RB_CHECK(kd[c] >= 0 && ks[c] >= 0);
        RB_CHECK(kd[c] + ks[c] <= 1.0f + 1e-6f);  // albedo ≤ 1 [Lafortune & Willems 1994]
    }
    return std::make_unique<Phong>(kd, ks, exponent);
}

}  // namespace rb
