#include "rb/sampling/warp.h"

#include <cmath>

namespace rb {

Vec3 uniformSphere(Vec2 u) {
    float z = 1.0f - 2.0f * u.x;
    float r = safeSqrt(1.0f - z * z);
    float phi = kTwoPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

Vec3 uniformHemisphere(Vec2 u) {
    float z = u.x;
    float r = safeSqrt(1.0f - z * z);
    float phi = kTwoPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

Vec2 concentricDisk(Vec2 u) {
    float ox = 2.0f * u.x - 1.0f, oy = 2.0f * u.y - 1.0f;
    if (ox == 0 && oy == 0) return {0, 0};
    float r, theta;
    if (std::fabs(ox) > std::fabs(oy)) {
        r = ox;
        theta = (kPi / 4) * (oy / ox);
    } else {
        r = oy;
        theta = kPi / 2 - (kPi / 4) * (ox / oy);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}

Vec3 cosineHemisphere(Vec2 u) {
    Vec2 d = concentricDisk(u);
    return {d.x, d.y, safeSqrt(1.0f - d.x * d.x - d.y * d.y)};
}

Vec2 uniformTriangle(Vec2 u) {
    // Heitz 2019, "A Low-Distortion Map Between Triangle and Square".
    float b0, b1;
    if (u.x < u.y) {
        b0 = u.x / 2;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2;
        b0 = u.x - b1;
    }
    return {b0, b1};
}

}  // namespace rb
