// compare's metrics beyond compareImages, and the PNG and Radiance HDR readers.

#include "rb/image/image_compare.h"

#include "rb/core/error.h"
#include "rb/image/image_io.h"
#include "rb/image/io_detail.h"
#include "rb/testing/temp_dir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace rb {
namespace {

namespace fs = std::filesystem;

class ImageReadTest : public ::testing::Test {
protected:
    std::string write(const std::string& name, const std::string& bytes) { return m_dir.write(name, bytes); }
    std::string pathOf(const std::string& name) const { return m_dir.path(name); }
    /// The InputError message of readImage(path), or "" if it read.
    static std::string readError(const std::string& path) {
        try {
            readImage(path);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    }
    test::TempDir m_dir{"image_read"};
};

Film twoByTwo(Rgb a, Rgb b, Rgb c, Rgb d) {
    Film f(2, 2);
    f.at(0, 0) = a;
    f.at(1, 0) = b;
    f.at(0, 1) = c;
    f.at(1, 1) = d;
    return f;
}

TEST(RelativeErrorImage, MatchesHandComputedValues) {
    // Mean |reference| = (3 + 6 + 0 + 3) / 12 = 1, so ε = 0.01.
    const Film ref = twoByTwo(Rgb(1, 1, 1), Rgb(2, 2, 2), Rgb(0, 0, 0), Rgb(0.5f, 1, 1.5f));
    const Film test = twoByTwo(Rgb(1.5f, 1, 0.5f), Rgb(2, 3, 1), Rgb(0.02f, 0, 0), Rgb(0.5f, 0.5f, 3));
    EXPECT_DOUBLE_EQ(relativeErrorEpsilon(ref), 0.01);
    const Film s = relativeErrorImage(test, ref, ErrorSign::Signed);
    const Film a = relativeErrorImage(test, ref, ErrorSign::Absolute);
    const Rgb expected[4] = {Rgb(0.5f, 0, -0.5f), Rgb(0, 0.5f, -0.5f), Rgb(2, 0, 0), Rgb(0, -0.5f, 1)};
    for (int i = 0; i < 4; ++i) {
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(s[size_t(i)][c], expected[i][c], 1e-6) << i << " " << c;
            EXPECT_NEAR(a[size_t(i)][c], std::fabs(expected[i][c]), 1e-6) << i << " " << c;
        }
    }
    EXPECT_THROW(relativeErrorImage(Film(2, 2), Film(2, 3), ErrorSign::Signed), InputError);
}

TEST(RelativeErrorImage, EpsilonOfABlackReferenceIsOne) {
    Film black(2, 2);
    EXPECT_EQ(relativeErrorEpsilon(black), 1.0);
    Film test(2, 2);
    test.at(1, 1) = Rgb(0.25f);
    EXPECT_FLOAT_EQ(relativeErrorImage(test, black, ErrorSign::Signed).at(1, 1).g, 0.25f);
    // Non-finite reference values do not enter the mean.
    black.at(0, 0) = Rgb(INFINITY);
    black.at(0, 1) = Rgb(3);
    EXPECT_DOUBLE_EQ(relativeErrorEpsilon(black), 0.01 * 9.0 / 9.0);
}

TEST(CompareImages, MeanAndMaxAbsoluteErrors) {
    const Film ref = twoByTwo(Rgb(1, 1, 1), Rgb(2, 2, 2), Rgb(0, 0, 0), Rgb(0.5f, 1, 1.5f));
    const Film test = twoByTwo(Rgb(1.5f, 1, 0.5f), Rgb(2, 3, 1), Rgb(0.02f, 0, 0), Rgb(0.5f, 0.5f, 3));
    const ImageErrors e = compareImages(test, ref);
    EXPECT_NEAR(e.meanAbsError, (0.5 + 0.5 + 1 + 1 + 0.02 + 0.5 + 1.5) / 12.0, 1e-7);
    EXPECT_NEAR(e.maxAbsError, 1.5, 1e-7);
}

TEST(SummarizeBlocks, WorstAndCounts) {
    Film ref(4, 2), test(4, 2);
    for (Rgb& p : ref.pixels()) p = Rgb(1);
    test = ref;
    test.at(2, 0) = Rgb(1.1f);  // the right block: +0.1 × 3 / 12 = +2.5%
    test.at(0, 1) = Rgb(0.97f);  // the left block: -0.75%, not over 1%
    const BlockSummary s = summarizeBlocks(test, ref, 2);
    EXPECT_EQ(s.count, 2u);
    EXPECT_EQ(s.worst.x, 2);
    EXPECT_EQ(s.worst.y, 0);
    EXPECT_NEAR(s.worst.relative, 0.025, 1e-6);
    EXPECT_EQ(s.over1Percent, 1);
    EXPECT_EQ(s.over2Percent, 1);
    EXPECT_THROW(summarizeBlocks(test, ref, 0), InputError);
    EXPECT_THROW(summarizeBlocks(test, ref, 3), InputError);  // no 3x3 block fits a 4x2 image
}

TEST_F(ImageReadTest, PngRoundTripsThroughTheSrgbCurveWithinOneCode) {
    Film film(16, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 16; ++x)
            film.at(x, y) = Rgb(float(x) / 15.0f, float(x * y) / 45.0f, 0.001f * float(x));
    const std::string path = pathOf("a.png");
    writePng(path, film);
    const Film back = readImage(path);
    ASSERT_EQ(back.width(), 16);
    ASSERT_EQ(back.height(), 4);
    for (size_t i = 0; i < film.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            // Same code after re-encoding, and within half a code of the original.
            EXPECT_EQ(detail::toSrgb8(back[i][c]), detail::toSrgb8(film[i][c])) << i << " " << c;
            EXPECT_LE(std::fabs(detail::srgbEncode(back[i][c]) - detail::srgbEncode(film[i][c])), 0.5f / 255.0f + 1e-6f);
        }
    }
    // The exact curve: code 188 is ((188/255 + 0.055) / 1.055)^2.4, not (188/255)^2.2.
    Film half(1, 1);
    half.at(0, 0) = Rgb(0.5f);
    writePng(path, half);
    EXPECT_EQ(detail::toSrgb8(0.5f), 188);
    EXPECT_NEAR(readImage(path).at(0, 0).r, std::pow((188.0 / 255.0 + 0.055) / 1.055, 2.4), 1e-7);
    EXPECT_EQ(detail::srgbDecode(0.04045 / 2), 0.04045 / 2 / 12.92);
}

TEST_F(ImageReadTest, RadianceHdrIsReadLinear) {
    // Flat (not run-length encoded) RGBE: value = mantissa × 2^(exponent - 136).
    std::string hdr = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n";
    const unsigned char pixels[16] = {128, 64, 32, 129, 0, 0, 0, 0, 255, 255, 255, 128, 128, 128, 128, 140};
    hdr.append(reinterpret_cast<const char*>(pixels), 16);
    const Film f = readImage(write("a.hdr", hdr));
    ASSERT_EQ(f.width(), 2);
    ASSERT_EQ(f.height(), 2);
    EXPECT_EQ(f.at(0, 0).r, 1.0f);
    EXPECT_EQ(f.at(0, 0).g, 0.5f);
    EXPECT_EQ(f.at(0, 0).b, 0.25f);
    EXPECT_EQ(f.at(1, 0).g, 0.0f);
    EXPECT_EQ(f.at(0, 1).b, 255.0f / 256.0f);
    EXPECT_EQ(f.at(1, 1).r, 2048.0f);  // 128 × 2^(140 - 136)
}

TEST_F(ImageReadTest, BrokenPngAndHdrAreOneNamedError) {
    Film film(32, 32);
    for (size_t i = 0; i < film.size(); ++i) film[i] = Rgb(float(i % 7) / 7.0f, float(i % 13) / 13.0f, 0.5f);
    const std::string png = pathOf("a.png");
    writePng(png, film);
    std::ifstream in(png, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (size_t keep : {size_t(10), size_t(40), bytes.size() / 2, bytes.size() - 20}) {
        const std::string cut = write("cut.png", bytes.substr(0, keep));
        const std::string err = readError(cut);
        EXPECT_NE(err.find("cut.png"), std::string::npos) << keep << ": " << err;
        EXPECT_NE(err.find("PNG"), std::string::npos) << keep << ": " << err;
    }
    for (const std::string& garbage : {std::string("#?RADIANCE\ngarbage\n"), std::string("#?RADIANCE\n\n-Y 2 +X 2\nab"),
                                       std::string("#?RGBE\n\n-Y 100000000 +X 3\n"), std::string("#?")}) {
        const std::string err = readError(write("bad.hdr", garbage));
        EXPECT_NE(err.find("bad.hdr"), std::string::npos) << err;
        EXPECT_EQ(err.find('\n'), std::string::npos) << err;
    }
    EXPECT_NE(readError(write("x.bmp", "BM garbage")).find("PNG or Radiance HDR"), std::string::npos);
    // stb_image checks no CRC: a flipped bit in the pixel data is caught by ours.
    std::string flipped = bytes;
    flipped[bytes.size() / 2] = char(flipped[bytes.size() / 2] ^ 1);
    EXPECT_NE(readError(write("flip.png", flipped)).find("CRC"), std::string::npos);
}

TEST_F(ImageReadTest, RunLengthHdrIsReadAndItsTruncationIsAnError) {
    // 8 pixels wide: one run-length scanline, each component a run of 8 equal bytes.
    const std::string header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 8\n";
    const std::string scanline = std::string("\x02\x02\x00\x08", 4) + "\x88\x80" + "\x88\x40" + "\x88\x20" + "\x88\x81";
    const Film f = readImage(write("rle.hdr", header + scanline));
    ASSERT_EQ(f.width(), 8);
    for (int x = 0; x < 8; ++x) EXPECT_EQ(f.at(x, 0), Rgb(1, 0.5f, 0.25f)) << x;
    // Cut inside the runs (stb 2.27 spun forever there) or a zero run length.
    for (size_t keep : {size_t(6), size_t(9), scanline.size() - 1}) {
        const std::string err = readError(write("cut.hdr", header + scanline.substr(0, keep)));
        EXPECT_NE(err.find("truncated"), std::string::npos) << keep << ": " << err;
    }
    std::string zero = scanline;
    zero[8] = '\0';
    EXPECT_NE(readError(write("zero.hdr", header + zero)).find("corrupt"), std::string::npos);
}

}  // namespace
}  // namespace rb
