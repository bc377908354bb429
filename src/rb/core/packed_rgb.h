#pragma once
// Radiance in 32 bits: three 8-bit mantissas and one shared 8-bit exponent,
// the layout of Ward's RGBE pixels (Graphics Gems II, "Real pixels") that
// Jensen's photon map also keeps photon power in. The bundle method stores
// L(±d) so (patch_state.h): a third of the 12 bytes of an Rgb, for a value
// that lives one iteration and is only read as a sender's radiance.
//
// The mantissas are rounded stochastically, with a dither the caller gives:
// each channel rounds up with probability equal to its fraction, so that
// E[unpack(pack(x, u))] = x for every x when the dither is uniform. A
// rounding to nearest would instead bias a dim channel next to a bright one
// (the green of a red wall) by up to half its quantum, 1/512 of the bright
// channel, in every iteration and the same way. Unbiased rounding only adds
// noise, at most half a quantum per channel, far below the noise of one
// random global direction; packed_rgb_test.cpp bounds both.

#include "rb/core/rgb.h"

#include <bit>
#include <cstdint>

namespace rb {

struct PackedRgb {
    /// Mantissas r, g, b in bits 0-7, 8-15, 16-23; the exponent K in bits
    /// 24-31: channel c is m_c 2^(K - 134). K = 0 (all bits 0) is black.
    uint32_t bits = 0;
    constexpr bool operator==(const PackedRgb&) const = default;
};

/// x rounded at random to 8 significant bits per channel shared with its
/// brightest one: each of the dither's three 10-bit fields (bits 0-9, 10-19,
/// 20-29) picks the rounding of one channel. x must be finite and not
/// negative (radiance is); a brightest channel below 2^-119 (about 1.5e-36)
/// packs to black, and so does one from 2^127 (1.7e38) up, infinite or NaN,
/// whose rounding up could overflow the float.
inline PackedRgb pack(Rgb x, uint32_t dither) {
    const float M = std::max(x.r, std::max(x.g, x.b));
    const uint32_t Mbits = std::bit_cast<uint32_t>(M);
    if ((Mbits >> 23) > 253) return {};  // outside the contract (negative: the sign bit)
    // M's binade 2^(K-127) with the significand of M 2^(7-(K-127)) in [128, 256);
    // where that significand passes 255 the next binade is used instead,
    // so that no rounding up can reach 256.
    const uint32_t K = (Mbits >> 23) + ((Mbits & 0x7fffffu) > 0x7f0000u ? 1u : 0u);
    if (K < 8) return {};
    const float scale = std::bit_cast<float>((261u - K) << 23);  // 2^(134 - K), exact
    const auto round = [&](float c, uint32_t d) {
        // floor(c scale + u), u = (d + 1/2) 2^-10 uniform on (0, 1): rounds up with probability frac(c scale).
        return uint32_t(c * scale + (float(d & 1023u) + 0.5f) * 0x1p-10f);
    };
    return {round(x.r, dither) | round(x.g, dither >> 10) << 8 | round(x.b, dither >> 20) << 16 | K << 24};
}

inline Rgb unpack(PackedRgb p) {
    const uint32_t K = p.bits >> 24;
    // 2^(K - 134) has the float exponent field K - 7; black (K = 0) takes any
    // finite scale, since its mantissas are 0.
    const float scale = std::bit_cast<float>((K > 7 ? K - 7 : 1u) << 23);
    return {float(p.bits & 255u) * scale, float((p.bits >> 8) & 255u) * scale, float((p.bits >> 16) & 255u) * scale};
}

}  // namespace rb
