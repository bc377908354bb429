// Rough conductor: GGX microfacet reflection with the exact conductor Fresnel
// term, f = F(wo·h) D(h) G2(wi, wo) / (4 |cos θi| |cos θo|) [Walter et al. 2007,
// eq. 20]. Two-sided: a wo below the surface is mirrored into the upper
// hemisphere together with wi (the lobe is mirror-symmetric by construction).

#include "rb/bsdf/albedo_table.h"
#include "rb/bsdf/fresnel.h"
#include "rb/bsdf/materials.h"
#include "rb/bsdf/microfacet.h"
#include "rb/core/check.h"

#include <cmath>
#include <sstream>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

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

    // eval() on four pairs at a time, the same operations in the same order in
    // each lane, so the bits are eval()'s: its chain of eight divisions and
    // three square roots is its cost, and the vector units take four at once.
    void evalMany(std::span<const Vec3> wi, std::span<const Vec3> wo, std::span<Rgb> out) const override {
        const size_t n = out.size();
        size_t k = 0;
        for (; k + 4 <= n; k += 4) evalFour(&wi[k], &wo[k], &out[k], 4);
        if (k < n) evalFour(&wi[k], &wo[k], &out[k], n - k);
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

    // sample()'s weight is weigh()'s, from eval()/pdfW() themselves, so the three stay consistent.
    std::optional<Vec3> sampleDirection(Vec3 wo, float, Vec2 u) const override {
        if (wo.z == 0) return std::nullopt;
        float s = std::copysign(1.0f, wo.z);
        Vec3 woUp(wo.x, wo.y, wo.z * s);
        Vec3 m = m_ggx.sampleVisible(woUp, u);
        Vec3 wi = reflect(woUp, m);
        if (wi.z <= 0) return std::nullopt;
        wi.z *= s;
        return wi;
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
    using F4 = float __attribute__((vector_size(16)));
    static F4 sqrt4(F4 x) {
#if defined(__SSE__)
        return _mm_sqrt_ps(x);
#else
        for (int l = 0; l < 4; ++l) x[l] = std::sqrt(x[l]);
        return x;
#endif
    }

    /// eval() of `count` (1 to 4) pairs; the lanes beyond count are left out.
    void evalFour(const Vec3* wi, const Vec3* wo, Rgb* out, size_t count) const {
        F4 ix{}, iy{}, iz{}, ox{}, oy{}, oz{};
        for (size_t l = 0; l < count; ++l) {
            ix[l] = wi[l].x, iy[l] = wi[l].y, iz[l] = wi[l].z;
            ox[l] = wo[l].x, oy[l] = wo[l].y, oz[l] = wo[l].z;
        }
        const auto valid = iz * oz > 0;
        const F4 one = F4{} + 1.0f;
        const F4 s = oz < 0 ? -one : one;  // copysign(1, wo.z) where wo.z ≠ 0, as in the valid lanes
        iz *= s;
        oz *= s;
        F4 hx = ix + ox, hy = iy + oy, hz = iz + oz;
        const F4 len = sqrt4(hx * hx + hy * hy + hz * hz);
        hx = hx / len, hy = hy / len, hz = hz / len;
        const float a2 = m_ggx.alpha() * m_ggx.alpha();
        const F4 t = hz * hz * (a2 - 1.0f) + 1.0f;
        const F4 d = a2 / (kPi * t * t);
        const auto lambda = [&](F4 x, F4 y, F4 z) {
            const F4 tan2 = (x * x + y * y) / (z * z);
            return 0.5f * (sqrt4(1.0f + a2 * tan2) - 1.0f);
        };
        const F4 g2 = 1.0f / (1.0f + lambda(ox, oy, oz) + lambda(ix, iy, iz));
        const F4 scale = d * g2 / (4.0f * iz * oz);
        const F4 c = 0.5f * ((ox * hx + oy * hy + oz * hz) + (ix * hx + iy * hy + iz * hz));
        const F4 cos2 = c * c;
        const F4 sin2 = 1.0f - cos2;
        F4 r[3];
        for (int ch = 0; ch < 3; ++ch) r[ch] = m_fresnel.lanes(ch, c, cos2, sin2, sqrt4);
        for (size_t l = 0; l < count; ++l)
            out[l] = valid[l] ? Rgb(r[0][l], r[1][l], r[2][l]) * scale[l] : Rgb(0.0f);
    }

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
