// The packed radiance of packed_rgb.h: exact where 8 bits hold the value,
// never more than one quantum off, and unbiased over its dither.
#include "rb/core/packed_rgb.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace rb {
namespace {

/// The same 10-bit field for all three channels.
uint32_t dither(uint32_t d) { return d | d << 10 | d << 20; }

/// The quantum of x's packing: 2^(K - 134), one step of its mantissas.
double quantum(Rgb x) { return std::ldexp(1.0, int(pack(x, 0).bits >> 24) - 134); }

std::vector<Rgb> cases() {
    return {{1.0f, 0.5f, 0.25f},        {0.3f, 0.02f, 0.007f},    {17.0f, 12.0f, 4.0f},
            {1e-3f, 1e-6f, 0.0f},       {3.9e5f, 1.0f, 2e4f},     {0.1f, 0.1f, 0.1f},
            // a brightest channel whose 8-bit significand would pass 255 (the next binade)
            {std::nextafter(2.0f, 0.0f), 1.0f, 0.3f}, {1.996f, 1.99f, 0.0f}, {255.7f, 255.9f, 1.0f}};
}

TEST(PackedRgb, BlackIsZeroBitsAndPlusZero) {
    EXPECT_EQ(pack(Rgb(), 12345).bits, 0u);
    const Rgb b = unpack(PackedRgb());
    EXPECT_EQ(std::bit_cast<uint32_t>(b.r) | std::bit_cast<uint32_t>(b.g) | std::bit_cast<uint32_t>(b.b), 0u);
    // Below the range (2^-119) the brightest channel packs to black.
    EXPECT_EQ(pack(Rgb(0x1p-120f, 0.0f, 0x1p-121f), 1023).bits, 0u);
    EXPECT_NE(pack(Rgb(0x1p-118f), 0).bits, 0u);
    // Up to 2^127 the values keep their binade, rounded up as well; from
    // there on (where rounding up could make an infinity) they are outside the range.
    const float big = std::nextafter(0x1p127f, 0.0f);
    EXPECT_LE(std::fabs(unpack(pack(Rgb(big, 0.0f, 1.0f), 1023)).r - big), big / 127.5f);
    EXPECT_EQ(pack(Rgb(0x1p127f, 1.0f, 1.0f), 0).bits, 0u);
    EXPECT_EQ(pack(Rgb(std::numeric_limits<float>::infinity(), 1.0f, 1.0f), 0).bits, 0u);
}

TEST(PackedRgb, ValuesOfEightBitsComeBackExactlyForEveryDither) {
    for (uint32_t d = 0; d < 1024; ++d) {
        EXPECT_EQ(unpack(pack(Rgb(1.0f, 0.5f, 0.25f), dither(d))), Rgb(1.0f, 0.5f, 0.25f));
        EXPECT_EQ(unpack(pack(Rgb(255.0f, 3.0f, 0.0f), dither(d))), Rgb(255.0f, 3.0f, 0.0f));
        EXPECT_EQ(unpack(pack(Rgb(0x1p-100f, 0x1p-107f, 0x1p-101f), dither(d))),
                  Rgb(0x1p-100f, 0x1p-107f, 0x1p-101f));
    }
}

TEST(PackedRgb, EachChannelIsWithinOneQuantum) {
    for (const Rgb& x : cases()) {
        const double q = quantum(x);
        // The brightest channel keeps at least 7 significant bits.
        EXPECT_LE(q, double(x.maxComponent()) / 127.5) << x;
        for (uint32_t d = 0; d < 1024; ++d) {
            const Rgb y = unpack(pack(x, dither(d)));
            for (int c = 0; c < 3; ++c) {
                EXPECT_LT(std::fabs(double(y[c]) - double(x[c])), q) << x << " channel " << c << " dither " << d;
                EXPECT_GE(y[c], 0.0f);
            }
        }
    }
}

TEST(PackedRgb, TheMeanOverTheDitherIsTheValue) {
    // Over the 1024 dithers, a channel m quanta above a multiple rounds up in
    // round(1024 frac(m)) of them: the mean is within 1/2048 of a quantum of
    // x (exact where frac(m) is a multiple of 1/1024). Rounding to nearest
    // instead would leave up to half a quantum.
    for (const Rgb& x : cases()) {
        const double q = quantum(x);
        double sum[3] = {0, 0, 0};
        for (uint32_t d = 0; d < 1024; ++d) {
            const Rgb y = unpack(pack(x, dither(d)));
            for (int c = 0; c < 3; ++c) sum[c] += double(y[c]);
        }
        for (int c = 0; c < 3; ++c)
            EXPECT_LE(std::fabs(sum[c] / 1024.0 - double(x[c])), q / 2048.0 * (1 + 1e-3)) << x << " channel " << c;
    }
}

TEST(PackedRgb, TheChannelsReadTheirOwnDitherFields) {
    // Channel c rounds by bits 10c..10c+9 alone: half a quantum rounds up from d = 512 on.
    const Rgb x(192 * 0x1p-14f, 64.5f * 0x1p-14f, 64.5f * 0x1p-14f);  // quanta of 2^-14
    ASSERT_EQ(quantum(x), 0x1p-14);
    const uint32_t up = 512, down = 511;
    const Rgb y = unpack(pack(x, up | down << 10 | up << 20));
    EXPECT_EQ(y.r, x.r);
    EXPECT_EQ(y.g, 64 * 0x1p-14f);
    EXPECT_EQ(y.b, 65 * 0x1p-14f);
}

}  // namespace
}  // namespace rb
