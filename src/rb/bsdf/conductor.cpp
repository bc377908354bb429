// Rough conductor: GGX microfacet reflection with the exact conductor Fresnel
// term, f = F(wo·h) D(h) G2(wi, wo) / (4 |cos θi| |cos θo|) [Walter et al. 2007,
// eq. 20]. Two-sided: a wo below the surface is mirrored into the upper
// hemisphere together with wi (the lobe is mirror-symmetric by construction).

#include "rb/bsdf/albedo_table.h"
#include "rb/bsdf/fresnel.h"
#include "rb/bsdf/materials.h"
#include "rb/bsdf/microfacet.h"
#include "rb/core/check.h"

#include <sstream>

namespace rb {
namespace {

class RoughConductor final : public Bsdf {
public:
    RoughConductor(Rgb eta, Rgb k, float alpha) : m_eta(eta), m_k(k), m_fresnel(eta, k), m_ggx(alpha) {
        m_table = AlbedoTable([&](float cosO) {
            Vec3 wo(safeSqrt(1.0f - cosO * cosO), 0.0f, cosO);
            return integrateVndfSquare(kVndfRadialCells, kVndfAzimuthCells, m_ggx.alpha(), [&](Vec2 u) {
                Vec3 m = m_ggx.sampleVisible(wo, u);
                Vec3 wi = reflect(wo, m);
                if (wi.z <= 0) return Rgb(0.0f);
                // VNDF sampling weight f|cos θi|/pdf = F G2/G1 [Heitz 2018, §2].
                float g = m_ggx.g2(wo, wi) / m_ggx.g1(wo);
                return m_fresnel(dot(wo, m)) * g;
            });
        });
    }

    Rgb eval(Vec3 wi, Vec3 wo, TransportMode) const override {
        if (wi.z * wo.z <= 0) return Rgb(0.0f);
        float s = std::copysign(1.0f, wo.z);
        wi.z *= s;
        wo.z *= s;
        Vec3 h = normalize(wi + wo);
        float scale = m_ggx.d(h) * m_ggx.g2(wo, wi) / (4.0f * wi.z * wo.z);
        // Mean of wo·h and wi·h (equal up to rounding): exactly reciprocal.
        return m_fresnel(0.5f * (dot(wo, h) + dot(wi, h))) * scale;
    }

    float pdfW(Vec3 wi, Vec3 wo) const override {
        if (wi.z * wo.z <= 0) return 0.0f;
        float s = std::copysign(1.0f, wo.z);
        wi.z *= s;
        wo.z *= s;
        Vec3 h = normalize(wi + wo);
        // visibleD(wo, h) / (4 wo·h) = G1(wo) D(h) / (4 cos θo).
        return m_ggx.g1(wo) * m_ggx.d(h) / (4.0f * wo.z);
    }

    std::optional<BsdfSample> sample(Vec3 wo, float, Vec2 u, TransportMode mode) const override {
        if (wo.z == 0) return std::nullopt;
        float s = std::copysign(1.0f, wo.z);
        Vec3 woUp(wo.x, wo.y, wo.z * s);
        Vec3 m = m_ggx.sampleVisible(woUp, u);
        Vec3 wi = reflect(woUp, m);
        if (wi.z <= 0) return std::nullopt;
        wi.z *= s;
        // Weight from eval()/pdfW() themselves, so the three stay consistent.
        float pdf = pdfW(wi, wo);
        if (!(pdf > 0)) return std::nullopt;
        return BsdfSample{wi, eval(wi, wo, mode) * (std::fabs(wi.z) / pdf), pdf};
    }

    // Negating both directions negates the tangential parts of wi, wo and h
    // alone, which D, G2 and the dot products see only as products and squares.
    bool pointSymmetric() const override { return true; }

    Rgb albedo(Vec3 wo) const override { return m_table.lookup(std::fabs(wo.z)); }
    float maxAlbedo() const override { return m_table.maxValue(); }

    std::string describe() const override {
        std::ostringstream os;
        os << "conductor eta=" << m_eta << " k=" << m_k << " alpha=" << m_ggx.alpha();
        return os.str();
    }

private:
    Rgb m_eta, m_k;
    ConductorFresnel m_fresnel;
    Ggx m_ggx;
    AlbedoTable m_table;
};

}  // namespace

std::unique_ptr<Bsdf> makeRoughConductor(Rgb eta, Rgb k, float roughness) {
    for (int c = 0; c < 3; ++c) RB_CHECK(eta[c] > 0 && k[c] >= 0);
    RB_CHECK(roughness >= 0 && std::isfinite(roughness));
    // Alpha is clamped to kMinAlpha inside Ggx: the bundle method needs eval().
    return std::make_unique<RoughConductor>(eta, k, roughness);
}

}  // namespace rb
