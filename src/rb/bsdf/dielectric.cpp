// Rough dielectric: GGX microfacet reflection and refraction [Walter et al.
// 2007, "Microfacet Models for Refraction through Rough Surfaces"], in the
// generalized-half-vector form of pbrt-v4 §9.7. ior = η_inside/η_outside; the
// outside is the +z side of the shading frame. wo.z < 0 means wo is inside.
//
// Radiance mode includes the (η_o/η_i)² compression of radiance on refraction;
// Importance mode is the adjoint f*(wi, wo) = f(wo, wi), which omits it
// [Veach 1997, §5.2]. albedo() is the Importance-mode integral, i.e. the
// fraction of power arriving from wo that is scattered; it is ≤ 1, whereas the
// Radiance-mode integral exceeds 1 inside the denser medium.

#include "rb/bsdf/albedo_table.h"
#include "rb/bsdf/fresnel.h"
#include "rb/bsdf/materials.h"
#include "rb/bsdf/microfacet.h"
#include "rb/core/check.h"

#include <sstream>

namespace rb {
namespace {


/// Refracts w (pointing away) through a facet with normal m; eta = η_inside/η_outside
/// with m pointing outside. Returns false under total internal reflection.
inline bool refract(Vec3 w, Vec3 m, float eta, Vec3& wt) {
    float cosI = dot(w, m);
    if (cosI < 0) {
        eta = 1.0f / eta;
        cosI = -cosI;
        m = -m;
    }
    float sin2T = (1.0f - cosI * cosI) / (eta * eta);
    if (sin2T >= 1.0f) return false;
    float cosT = safeSqrt(1.0f - sin2T);
    wt = -w / eta + m * (cosI / eta - cosT);
    return true;
}

class RoughDielectric final : public Bsdf {
public:
    RoughDielectric(float eta, float alpha, Rgb tint) : m_eta(eta), m_ggx(alpha), m_tint(tint) {
        // Inside, the total-internal-reflection boundary crosses the sample
        // square, and 1-F has a square-root edge there: twice the azimuthal
        // cells keep the table within 0.5% (alpha 0.01-0.7, against 512×128).
        m_albedoOutside = AlbedoTable([&](float c) { return importanceAlbedo(c, kVndfAzimuthCells); });
        m_albedoInside = AlbedoTable([&](float c) { return importanceAlbedo(-c, 2 * kVndfAzimuthCells); });
        m_maxAlbedo = std::max(m_albedoOutside.maxValue(), m_albedoInside.maxValue());
    }

    Rgb eval(Vec3 wi, Vec3 wo, TransportMode mode) const override {
        Geometry g;
        if (!geometry(wi, wo, g)) return Rgb(0.0f);
        float d = m_ggx.d(g.wm) * m_ggx.g2(wo, wi);
        if (g.reflect) return Rgb(g.fresnel * d / std::fabs(4.0f * wi.z * wo.z));
        // Importance form |i·m||o·m| (1-F) D G / (|cos i||cos o| (i·m + o·m/η')²),
        // η' = η_i/η_o; Walter's eq. 21 (Radiance) is this divided by η'².
        float denom = sqr(g.dotI + g.dotO / g.etap) * wi.z * wo.z;
        float ft = (1.0f - g.fresnel) * d * std::fabs(g.dotI * g.dotO / denom);
        if (mode == TransportMode::Radiance) ft /= sqr(g.etap);
        return m_tint * ft;
    }

    float pdfW(Vec3 wi, Vec3 wo) const override {
        Geometry g;
        if (!geometry(wi, wo, g)) return 0.0f;
        // Lobe chosen with probability F (reflect) or 1-F (refract), then the
        // Jacobian from the sampled visible normal to wi [Walter 2007, eqs. 14, 17].
        float dm = m_ggx.visibleD(wo, g.wm);
        if (g.reflect) return g.fresnel * dm / (4.0f * std::fabs(g.dotO));
        float dwmDwi = std::fabs(g.dotI) / sqr(g.dotI + g.dotO / g.etap);
        return (1.0f - g.fresnel) * dm * dwmDwi;
    }

    std::optional<Vec3> sampleDirection(Vec3 wo, float uLobe, Vec2 u) const override {
        if (wo.z == 0) return std::nullopt;
        Vec3 m = m_ggx.sampleVisible(wo, u);
        float fr = fresnelDielectric(dot(wo, m), m_eta);
        Vec3 wi;
        if (uLobe < fr) {
            wi = reflect(wo, m);
            if (wi.z * wo.z <= 0) return std::nullopt;
        } else {
            if (!refract(wo, m, m_eta, wi) || wi.z * wo.z >= 0) return std::nullopt;
        }
        return wi;
    }

    Rgb albedo(Vec3 wo) const override {
        return wo.z >= 0 ? m_albedoOutside.lookup(wo.z) : m_albedoInside.lookup(-wo.z);
    }
    float maxAlbedo() const override { return m_maxAlbedo; }
    bool transmits() const override { return true; }

    std::string describe() const override {
        std::ostringstream os;
        os << "dielectric ior=" << m_eta << " alpha=" << m_ggx.alpha() << " tint=" << m_tint;
        return os.str();
    }

private:
    /// The microfacet configuration shared by eval() and pdfW().
    struct Geometry {
        Vec3 wm;          ///< generalized half vector, wm.z > 0
        float dotI, dotO;  ///< wi·wm, wo·wm
        float etap;       ///< η(wi side)/η(wo side); 1 for reflection
        float fresnel;    ///< F(wo·wm)
        bool reflect;
    };

    bool geometry(Vec3 wi, Vec3 wo, Geometry& g) const {
        float cosI = wi.z, cosO = wo.z;
        if (cosI == 0 || cosO == 0) return false;
        g.reflect = cosI * cosO > 0;
        g.etap = g.reflect ? 1.0f : (cosO > 0 ? m_eta : 1.0f / m_eta);
        // Generalized half vector η_i wi + η_o wo [Walter 2007, eq. 16], facing +z.
        Vec3 wm = wi * g.etap + wo;
        float len2 = lengthSquared(wm);
        if (!(len2 > 0)) return false;
        wm = wm * (std::copysign(1.0f, wm.z) / std::sqrt(len2));
        g.dotI = dot(wi, wm);
        g.dotO = dot(wo, wm);
        // Both directions must see the facet from their own side.
        if (g.dotI * cosI <= 0 || g.dotO * cosO <= 0) return false;
        g.wm = wm;
        if (g.reflect) {
            // wi·wm = wo·wm up to rounding; their mean is exactly symmetric in
            // (wi, wo), which matters next to the critical angle, where F has
            // a square-root kink and one ulp changes it by ~1e-4.
            g.fresnel = fresnelDielectric(0.5f * (g.dotO + g.dotI), m_eta);
        } else {
            // Both facet cosines are known: use the symmetric two-cosine form.
            float dOut = cosO > 0 ? g.dotO : g.dotI, dIn = cosO > 0 ? g.dotI : g.dotO;
            g.fresnel = fresnelDielectricPair(dOut, -dIn, m_eta);
        }
        return true;
    }

    /// Importance-mode albedo for wo at signed cos θo (negative: inside), by the
    /// graded quadrature over the VNDF sample square (integrateVndfSquare). Per visible normal the
    /// Importance weights are F G2/G1 (reflection) and (1-F) tint G2/G1
    /// (refraction) [Heitz 2018; pbrt-v4 §9.7.5]; both lobes are summed.
    Rgb importanceAlbedo(float cosO, int azimuthCells) const {
        Vec3 wo(safeSqrt(1.0f - cosO * cosO), 0.0f, cosO);
        float g1o = m_ggx.g1(wo);
        return integrateVndfSquare(kVndfRadialCells, azimuthCells, m_ggx.alpha(), [&](Vec2 u) {
            Vec3 m = m_ggx.sampleVisible(wo, u);
            float fr = fresnelDielectric(dot(wo, m), m_eta);
            Rgb sum(0.0f);
            Vec3 wr = reflect(wo, m);
            if (wr.z * wo.z > 0) sum += Rgb(fr * m_ggx.g2(wo, wr) / g1o);
            Vec3 wt;
            if (fr < 1.0f && refract(wo, m, m_eta, wt) && wt.z * wo.z < 0)
                sum += m_tint * ((1.0f - fr) * m_ggx.g2(wo, wt) / g1o);
            return sum;
        });
    }

    float m_eta;
    Ggx m_ggx;
    Rgb m_tint;
    AlbedoTable m_albedoOutside, m_albedoInside;
    float m_maxAlbedo = 0;
};

}  // namespace

std::unique_ptr<Bsdf> makeRoughDielectric(float ior, float roughness, Rgb tint) {
    // ior = 1 makes refraction a delta (wi = -wo), which eval() cannot represent.
    RB_CHECK(ior > 0 && std::isfinite(ior) && std::fabs(ior - 1.0f) > 1e-4f);
    RB_CHECK(roughness >= 0 && std::isfinite(roughness));
    for (int c = 0; c < 3; ++c) RB_CHECK(tint[c] >= 0 && tint[c] <= 1.0f);
    return std::make_unique<RoughDielectric>(ior, roughness, tint);
}

}  // namespace rb
