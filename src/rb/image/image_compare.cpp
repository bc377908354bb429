#include "rb/image/image_compare.h"

#include "rb/core/error.h"

#include <cmath>
#include <string>

namespace rb {

double relativeErrorEpsilon(const Film& reference) {
    double sum = 0;
    size_t n = 0;
    for (const Rgb& p : reference.pixels()) {
        for (int c = 0; c < 3; ++c) {
            if (!std::isfinite(p[c])) continue;
            sum += std::fabs(double(p[c]));
            ++n;
        }
    }
    const double mean = n > 0 ? sum / double(n) : 0.0;
    return mean > 0 ? 0.01 * mean : 1.0;
}

Film relativeErrorImage(const Film& test, const Film& reference, ErrorSign sign) {
    if (test.width() != reference.width() || test.height() != reference.height())
        throw InputError("image sizes differ: " + std::to_string(test.width()) + "x" + std::to_string(test.height()) +
                         " vs reference " + std::to_string(reference.width()) + "x" +
                         std::to_string(reference.height()));
    const double epsilon = relativeErrorEpsilon(reference);
    Film out{test.width(), test.height()};
    for (size_t i = 0; i < test.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            const double t = double(test[i][c]), r = double(reference[i][c]);
            const double e = (t - r) / std::fmax(std::fabs(r), epsilon);
            out[i][c] = float(sign == ErrorSign::Absolute ? std::fabs(e) : e);
        }
    }
    return out;
}

BlockSummary summarizeBlocks(const Film& test, const Film& reference, int size) {
    if (size < 1) throw InputError("--blocks: must be >= 1, got " + std::to_string(size));
    const std::vector<BlockError> errors = blockErrors(test, reference, size);
    if (errors.empty())
        throw InputError("--blocks: no " + std::to_string(size) + "x" + std::to_string(size) +
                         " block fits the image with a non-black reference");
    BlockSummary s;
    s.size = size;
    s.count = errors.size();
    s.worst = errors.front();
    for (const BlockError& be : errors) {
        if (std::fabs(be.relative) > std::fabs(s.worst.relative)) s.worst = be;
        s.over1Percent += std::fabs(be.relative) > 0.01;
        s.over2Percent += std::fabs(be.relative) > 0.02;
    }
    return s;
}

}  // namespace rb
