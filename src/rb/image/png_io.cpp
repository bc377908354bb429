#include "rb/core/check.h"
#include "rb/core/error.h"
#include "rb/core/math.h"
#include "rb/image/io_detail.h"

#include <png.h>

#include <cmath>
#include <cstdio>

namespace rb::detail {

float srgbEncode(float v) {
    // IEC 61966-2-1: linear segment below 0.0031308, then a 1/2.4 power.
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

unsigned char toSrgb8(float linear) {
    if (std::isnan(linear)) return 0;
    float encoded = srgbEncode(clamp01(linear));
    return static_cast<unsigned char>(std::lround(255.0f * encoded));
}

std::vector<char> encodePng(const Film& film, float exposureStops) {
    RB_CHECK(film.width() > 0 && film.height() > 0);
    // Exposure in photographic stops: +1 stop doubles the linear value.
    float scale = std::exp2(exposureStops);
    std::vector<unsigned char> rgb8(film.size() * 3);
    for (size_t i = 0; i < film.size(); ++i)
        for (int c = 0; c < 3; ++c) rgb8[3 * i + size_t(c)] = toSrgb8(film[i][c] * scale);

    // libpng's simplified API reports errors through its return value, which
    // keeps setjmp/longjmp out of C++ code; 8-bit non-linear data is tagged sRGB.
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(film.width());
    image.height = png_uint_32(film.height());
    image.format = PNG_FORMAT_RGB;
    png_alloc_size_t size = 0;
    bool ok = png_image_write_to_memory(&image, nullptr, &size, 0, rgb8.data(), 0, nullptr) != 0;
    std::vector<char> bytes(ok ? size : 0);
    if (ok) ok = png_image_write_to_memory(&image, bytes.data(), &size, 0, rgb8.data(), 0, nullptr) != 0;
    if (!ok) {
        // Encoding 8-bit RGB in memory can only fail on allocation: a bug or OOM.
        std::fprintf(stderr, "libpng: %s\n", image.message);
        RB_CHECK(ok);
    }
    bytes.resize(size);
    png_image_free(&image);
    return bytes;
}

}  // namespace rb::detail
