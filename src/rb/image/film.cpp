#include "rb/image/film.h"

namespace rb {

Rgb Film::mean() const {
    // Double accumulation: a float sum over ~10^6 pixels loses ~3 digits.
    double sum[3] = {0, 0, 0};
    for (const Rgb& p : m_pixels)
        for (int c = 0; c < 3; ++c) sum[c] += double(p[c]);
    if (m_pixels.empty()) return Rgb(0.0f);
    double n = double(m_pixels.size());
    return Rgb(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
}

bool Film::allFinite() const {
    for (const Rgb& p : m_pixels)
        if (!p.isFinite()) return false;
    return true;
}

}  // namespace rb
