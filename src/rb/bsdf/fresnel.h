#pragma once
// Fresnel reflectance for smooth interfaces (unpolarized light). Inline because
// eval() calls these per channel millions of times per second.

#include "rb/core/math.h"
#include "rb/core/rgb.h"

namespace rb {

/// Dielectric Fresnel reflectance. cosThetaI is the cosine between the incident
/// direction and the normal on the side of eta's numerator convention: eta is
/// interior/exterior and cosThetaI > 0 means the light arrives from the
/// exterior; cosThetaI < 0 arrives from the interior. Returns 1 under total
/// internal reflection [pbrt-v4 §9.3.1].
inline float fresnelDielectric(float cosThetaI, float eta) {
    cosThetaI = std::clamp(cosThetaI, -1.0f, 1.0f);
    if (cosThetaI < 0) {
        eta = 1.0f / eta;
        cosThetaI = -cosThetaI;
    }
    float sin2ThetaT = (1.0f - cosThetaI * cosThetaI) / (eta * eta);
    if (sin2ThetaT >= 1.0f) return 1.0f;
    float cosThetaT = safeSqrt(1.0f - sin2ThetaT);
    float rParl = (eta * cosThetaI - cosThetaT) / (eta * cosThetaI + cosThetaT);
    float rPerp = (cosThetaI - eta * cosThetaT) / (cosThetaI + eta * cosThetaT);
    return 0.5f * (rParl * rParl + rPerp * rPerp);
}

/// Dielectric Fresnel reflectance from both cosines of a refraction pair:
/// cosOutside on the exterior side, cosInside on the interior side (both > 0,
/// related by Snell's law). Symmetric in the path direction, and well
/// conditioned near the critical angle, where recomputing the exterior cosine
/// from the interior one cancels catastrophically. Used by the rough dielectric
/// so that its BTDF stays reciprocal to float precision.
inline float fresnelDielectricPair(float cosOutside, float cosInside, float eta) {
    float rPerp = (cosOutside - eta * cosInside) / (cosOutside + eta * cosInside);
    float rParl = (eta * cosOutside - cosInside) / (eta * cosOutside + cosInside);
    return 0.5f * (rParl * rParl + rPerp * rPerp);
}

/// Exact Fresnel reflectance of a conductor with complex index eta + i k
/// (relative to the exterior medium), cosThetaI in [0, 1]. Real-arithmetic form
/// of the complex Fresnel equations, free of branches [Shirley 1991, "Physically
/// Based Lighting Calculations for Computer Graphics", as used by Mitsuba 0.5].
/// Verified against a std::complex evaluation in fresnel_test.cpp.
inline float fresnelConductor(float cosThetaI, float eta, float k) {
    float cos2 = cosThetaI * cosThetaI;
    float sin2 = 1.0f - cos2;
    float eta2 = eta * eta, k2 = k * k;
    float t0 = eta2 - k2 - sin2;
    float a2PlusB2 = std::sqrt(t0 * t0 + 4.0f * eta2 * k2);
    float t1 = a2PlusB2 + cos2;
    float a = safeSqrt(0.5f * (a2PlusB2 + t0));
    float t2 = 2.0f * cosThetaI * a;
    float rs = (t1 - t2) / (t1 + t2);
    float t3 = cos2 * a2PlusB2 + sin2 * sin2;
    float t4 = t2 * sin2;
    float rp = rs * (t3 - t4) / (t3 + t4);
    return 0.5f * (rp + rs);
}

/// fresnelConductor() per RGB channel.
inline Rgb fresnelConductor(float cosThetaI, Rgb eta, Rgb k) {
    return {fresnelConductor(cosThetaI, eta.r, k.r), fresnelConductor(cosThetaI, eta.g, k.g),
            fresnelConductor(cosThetaI, eta.b, k.b)};
}

/// fresnelConductor() for all three channels at once, with the per-material
/// constants (η² - k², 4η²k²) hoisted. The 4-lane loop compiles to SIMD (one
/// sqrtps/divps per step instead of three scalar ones); same formula.
class ConductorFresnel {
public:
    ConductorFresnel(Rgb eta, Rgb k) {
        for (int c = 0; c < 4; ++c) {
            float e = eta[std::min(c, 2)], kk = k[std::min(c, 2)];
            m_etaMinusK2[c] = e * e - kk * kk;
            m_fourEta2K2[c] = 4.0f * e * e * kk * kk;
        }
    }

    Rgb operator()(float cosThetaI) const {
        float cos2 = cosThetaI * cosThetaI;
        float sin2 = 1.0f - cos2;
        float r[4];
        for (int c = 0; c < 4; ++c) {
            float t0 = m_etaMinusK2[c] - sin2;
            float a2PlusB2 = std::sqrt(t0 * t0 + m_fourEta2K2[c]);
            float t1 = a2PlusB2 + cos2;
            float a = std::sqrt(std::max(0.5f * (a2PlusB2 + t0), 0.0f));
            float t2 = 2.0f * cosThetaI * a;
            float rs = (t1 - t2) / (t1 + t2);
            float t3 = cos2 * a2PlusB2 + sin2 * sin2;
            float t4 = t2 * sin2;
            r[c] = 0.5f * (rs + rs * (t3 - t4) / (t3 + t4));
        }
        return {r[0], r[1], r[2]};
    }

    /// Channel c of operator() for a vector of cosines at once (cos2 = c²,
    /// sin2 = 1 - c²; sqrt: the vector's square root), the same operations in
    /// the same order as operator()'s lanes.
    template <class F, class Sqrt> F lanes(int c, F cosThetaI, F cos2, F sin2, Sqrt sqrt) const {
        const F t0 = m_etaMinusK2[c] - sin2;
        const F a2PlusB2 = sqrt(t0 * t0 + m_fourEta2K2[c]);
        const F t1 = a2PlusB2 + cos2;
        const F half = 0.5f * (a2PlusB2 + t0);
        const F a = sqrt(half < 0 ? F{} : half);  // std::max(half, 0)
        const F t2 = 2.0f * cosThetaI * a;
        const F rs = (t1 - t2) / (t1 + t2);
        const F t3 = cos2 * a2PlusB2 + sin2 * sin2;
        const F t4 = t2 * sin2;
        return 0.5f * (rs + rs * (t3 - t4) / (t3 + t4));
    }

private:
    alignas(16) float m_etaMinusK2[4];
    alignas(16) float m_fourEta2K2[4];
};

}  // namespace rb
