#pragma once
// What `raybundle compare` reports beyond compareImages (image_io.h): a
// per-pixel relative error image and a summary of the block errors.

#include "rb/image/film.h"
#include "rb/image/image_io.h"

#include <cstddef>

namespace rb {

/// ε of relativeErrorImage: 0.01 × the mean of |reference| over all pixels
/// and channels (finite values only), so that black pixels do not explode;
/// 1 for a reference with no non-zero finite value (the image is then the
/// plain difference).
double relativeErrorEpsilon(const Film& reference);

enum class ErrorSign { Absolute, Signed };
/// Per pixel and channel (t - r) / max(|r|, ε), or its absolute value, with
/// ε = relativeErrorEpsilon(reference). Throws InputError if the sizes differ.
Film relativeErrorImage(const Film& test, const Film& reference, ErrorSign sign);

/// blockErrors() in a few numbers: how many blocks, the one with the largest
/// |relative| error (the first such, row by row), and how many are off by
/// more than 1% and 2%.
struct BlockSummary {
    int size = 0;
    size_t count = 0;
    BlockError worst;
    int over1Percent = 0, over2Percent = 0;
};
/// Throws InputError if size < 1, the sizes differ, or no block fits the
/// image with a non-black reference.
BlockSummary summarizeBlocks(const Film& test, const Film& reference, int size);

}  // namespace rb
