#pragma once
// Mappings from [0,1)^2 to directions and points, each with its density.

#include "rb/core/math.h"
#include "rb/core/vec.h"

namespace rb {

/// Uniform direction on the unit sphere; pdf 1/(4π) per steradian.
Vec3 uniformSphere(Vec2 u);
inline constexpr float uniformSpherePdf() { return kInvFourPi; }

/// Uniform direction on the z>0 hemisphere; pdf 1/(2π).
Vec3 uniformHemisphere(Vec2 u);
inline constexpr float uniformHemispherePdf() { return kInvTwoPi; }

/// Cosine-weighted direction on the z>0 hemisphere; pdf cosθ/π.
Vec3 cosineHemisphere(Vec2 u);
inline float cosineHemispherePdf(float cosTheta) { return cosTheta > 0 ? cosTheta * kInvPi : 0.0f; }

/// Concentric map of the square onto the unit disk [Shirley & Chiu 1997].
Vec2 concentricDisk(Vec2 u);

/// Uniform barycentrics (b1, b2) on a triangle; the point is (1-b1-b2)p0 + b1 p1 + b2 p2.
Vec2 uniformTriangle(Vec2 u);

}  // namespace rb
