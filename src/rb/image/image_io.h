#pragma once
// Reading and writing films. Every writer is atomic (temporary file + rename)
// and throws InputError naming the path when it cannot write.

#include "rb/image/film.h"

#include <string>

namespace rb {

/// Linear 32-bit float RGB OpenEXR.
void writeExr(const std::string& path, const Film& film);
/// 8-bit sRGB PNG after scaling by 2^exposureStops and clamping to [0,1].
void writePng(const std::string& path, const Film& film, float exposureStops = 0.0f);
/// Reads an OpenEXR (RGB channels) or a PFM (colour "PF" or grey "Pf"), chosen by content.
Film readImage(const std::string& path);

/// Error metrics of `test` against `reference`, over all pixels and channels.
struct ImageErrors {
    double relativeL1 = 0;  ///< Σ|t - r| / Σ|r|, the paper's L1 error
    double rmse = 0;        ///< sqrt(mean (t - r)^2)
    double relMse = 0;      ///< mean (t - r)^2 / (r^2 + 1e-2)
};
/// Throws InputError if the sizes differ.
ImageErrors compareImages(const Film& test, const Film& reference);

}  // namespace rb
