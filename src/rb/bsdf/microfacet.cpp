#include "rb/bsdf/microfacet.h"

#include <cmath>

namespace rb {

Vec3 Ggx::sampleVisible(Vec3 w, Vec2 u) const {
    if (w.z < 0) w = -w;
    // Stretch to the hemisphere configuration (alpha = 1) [Heitz 2018, listing 1].
    Vec3 vh = normalize(Vec3(m_alpha * w.x, m_alpha * w.y, w.z));
    float lensq = vh.x * vh.x + vh.y * vh.y;
    Vec3 t1 = lensq > 0 ? Vec3(-vh.y, vh.x, 0) * (1.0f / std::sqrt(lensq)) : Vec3(1, 0, 0);
    Vec3 t2 = cross(vh, t1);
    // Uniform point on the projected disk, warped onto its visible half.
    float r = std::sqrt(u.x);
    float phi = kTwoPi * u.y;
    float p1 = r * std::cos(phi);
    float p2 = r * std::sin(phi);
    float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * safeSqrt(1.0f - p1 * p1) + s * p2;
    Vec3 nh = t1 * p1 + t2 * p2 + vh * safeSqrt(1.0f - p1 * p1 - p2 * p2);
    // Unstretch back to the ellipsoid configuration.
    return normalize(Vec3(m_alpha * nh.x, m_alpha * nh.y, std::max(1e-6f, nh.z)));
}

}  // namespace rb
