#pragma once
// A float RGB image: linear radiance per pixel, row-major, y down.

#include "rb/core/rgb.h"

#include <vector>

namespace rb {

class Film {
public:
    Film() = default;
    Film(int width, int height) : m_width(width), m_height(height), m_pixels(size_t(width) * height) {}

    int width() const { return m_width; }
    int height() const { return m_height; }
    size_t size() const { return m_pixels.size(); }
    Rgb& at(int x, int y) { return m_pixels[size_t(y) * m_width + x]; }
    const Rgb& at(int x, int y) const { return m_pixels[size_t(y) * m_width + x]; }
    Rgb& operator[](size_t i) { return m_pixels[i]; }
    const Rgb& operator[](size_t i) const { return m_pixels[i]; }
    std::vector<Rgb>& pixels() { return m_pixels; }
    const std::vector<Rgb>& pixels() const { return m_pixels; }
    /// Mean over all pixels, in double.
    Rgb mean() const;
    /// True if no pixel holds NaN or Inf.
    bool allFinite() const;

private:
    int m_width = 0, m_height = 0;
    std::vector<Rgb> m_pixels;
};

}  // namespace rb
