#pragma once
// Scalar constants and helpers shared by every module.

#include <algorithm>
#include <cmath>

namespace rb {

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kTwoPi = 2.0f * kPi;
inline constexpr float kFourPi = 4.0f * kPi;
inline constexpr float kInvPi = 1.0f / kPi;
inline constexpr float kInvTwoPi = 1.0f / kTwoPi;
inline constexpr float kInvFourPi = 1.0f / kFourPi;

inline float sqr(float x) { return x * x; }
inline float clamp01(float x) { return std::clamp(x, 0.0f, 1.0f); }
/// sqrt that treats tiny negative rounding residue as zero.
inline float safeSqrt(float x) { return std::sqrt(std::max(x, 0.0f)); }
inline float lerp(float t, float a, float b) { return a + t * (b - a); }

}  // namespace rb
