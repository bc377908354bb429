#include "rb/image/image_sum.h"

#include "rb/core/check.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace rb {

void ImageSum::merge(const ImageSum& other) {
    RB_CHECK(other.sums.size() == sums.size());
    for (size_t i = 0; i < sums.size(); ++i) sums[i] += other.sums[i];
    count += other.count;
}

void ImageSum::saveState(StateWriter& out) const {
    out.value("count", count);
    out.values("sums", sums);
}

void ImageSum::loadState(StateReader& in) {
    const int64_t n = in.value<int64_t>("count");
    if (n < 0) in.fail("count", "is negative");
    in.values("sums", sums);
    count = n;
}

Film weightedImage(int width, int height, const std::vector<WeightedSum>& parts, const Film* base) {
    Film film = base ? *base : Film(width, height);
    RB_CHECK(film.width() == width && film.height() == height);
    for (const WeightedSum& part : parts) RB_CHECK(part.scale == 0 || part.sum->sums.size() == 3 * film.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, film.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t p = r.begin(); p != r.end(); ++p) {
            double c[3] = {0, 0, 0};
            for (const WeightedSum& part : parts)
                if (part.scale > 0)
                    for (int k = 0; k < 3; ++k) c[k] += part.sum->sums[3 * p + size_t(k)] * part.scale;
            film[p] += Rgb(float(c[0]), float(c[1]), float(c[2]));
        }
    }, tbb::simple_partitioner());
    return film;
}

void ImageMerge::add(const Film& image, int64_t estimates) {
    RB_CHECK(estimates >= 0);
    if (m_parts++ == 0) {
        m_first = image;
        m_sum = ImageSum(image.size());
    }
    RB_CHECK(image.width() == m_first.width() && image.height() == m_first.height());
    const double n = double(estimates);
    for (size_t p = 0; p < image.size(); ++p)
        for (int k = 0; k < 3; ++k) m_sum.sums[3 * p + size_t(k)] += n * double(image[p][k]);
    m_sum.count += estimates;
}

Film ImageMerge::result() const {
    RB_CHECK(m_parts > 0);
    if (m_sum.count == 0) return m_first;
    Film film(m_first.width(), m_first.height());
    const double n = double(m_sum.count);
    for (size_t p = 0; p < film.size(); ++p)
        film[p] = Rgb(float(m_sum.sums[3 * p] / n), float(m_sum.sums[3 * p + 1] / n), float(m_sum.sums[3 * p + 2] / n));
    return film;
}

}  // namespace rb
