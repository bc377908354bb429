#pragma once
// Isotropic GGX / Trowbridge-Reitz microfacet distribution with the
// height-correlated Smith masking-shadowing term [Walter et al. 2007; Heitz
// 2014, "Understanding the Masking-Shadowing Function"]. Microfacet normals m
// live in the upper hemisphere of the local frame. Hot functions are inline.

#include "rb/core/math.h"
#include "rb/core/vec.h"

namespace rb {

/// Smallest supported GGX alpha: eval() must stay finite (no delta lobes).
inline constexpr float kMinAlpha = 1e-3f;

class Ggx {
public:
    explicit Ggx(float alpha) : m_alpha(std::max(alpha, kMinAlpha)), m_alpha2(m_alpha * m_alpha) {}

    float alpha() const { return m_alpha; }

    /// Normal distribution D(m), m.z > 0, normalized so ∫ D(m) cosθm dm = 1.
    float d(Vec3 m) const {
        float t = m.z * m.z * (m_alpha2 - 1.0f) + 1.0f;
        return m_alpha2 / (kPi * t * t);
    }

    /// Smith Λ(w); depends only on tan²θ, so it is the same on both sides.
    float lambda(Vec3 w) const {
        float tan2 = (w.x * w.x + w.y * w.y) / (w.z * w.z);
        return 0.5f * (std::sqrt(1.0f + m_alpha2 * tan2) - 1.0f);
    }

    /// Masking G1(w) = 1 / (1 + Λ(w)).
    float g1(Vec3 w) const { return 1.0f / (1.0f + lambda(w)); }

    /// Height-correlated masking-shadowing G2 = 1 / (1 + Λ(wo) + Λ(wi)); symmetric
    /// in its arguments, which keeps the BSDF reciprocal.
    float g2(Vec3 wo, Vec3 wi) const { return 1.0f / (1.0f + lambda(wo) + lambda(wi)); }

    /// Density of visible normals seen from w, per unit solid angle of m:
    /// D_w(m) = G1(w) max(0, w·m) D(m) / |w.z| [Heitz 2018, eq. 3], taking |w·m|
    /// so that w below the surface sees the microfacets from underneath.
    float visibleD(Vec3 w, Vec3 m) const {
        return g1(w) * std::fabs(dot(w, m)) * d(m) / std::fabs(w.z);
    }

    /// Samples m ∝ visibleD(w, m) [Heitz 2018, "Sampling the GGX Distribution of
    /// Visible Normals", JCGT 7(4)]. w may lie below the surface: it is replaced
    /// by -w, which for this isotropic distribution samples the normals that
    /// face w from underneath (pbrt-v4 convention). The result has m.z > 0.
    Vec3 sampleVisible(Vec3 w, Vec2 u) const;

private:
    float m_alpha;
    float m_alpha2;
};

}  // namespace rb
