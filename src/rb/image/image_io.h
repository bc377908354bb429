#pragma once
// Reading and writing films. Every writer is atomic (temporary file + rename)
// and throws InputError naming the path when it cannot write.

#include "rb/core/atomic_file.h"
#include "rb/image/film.h"

#include <map>
#include <string>
#include <vector>

namespace rb {

/// Text attributes of an image file by name: an OpenEXR's string attributes,
/// such as the provenance raybundle writes (image/provenance.h).
using ImageAttributes = std::map<std::string, std::string>;

/// Linear 32-bit float RGB OpenEXR (read back bit for bit) with `attributes`
/// as string attributes of its header; staged into `together`
/// (atomic_file.h) when given, to appear with the command's other outputs.
void writeExr(const std::string& path, const Film& film, AtomicFileSet* together = nullptr,
              const ImageAttributes& attributes = {});
/// 8-bit sRGB PNG after scaling by 2^exposureStops and clamping to [0,1].
void writePng(const std::string& path, const Film& film, float exposureStops = 0.0f, AtomicFileSet* together = nullptr);
/// Reads an OpenEXR (RGB channels), a PFM (colour "PF" or grey "Pf"), a PNG
/// (8 or 16 bits, decoded from sRGB to linear with the exact curve, alpha
/// ignored) or a Radiance HDR (RGBE), chosen by content. Throws InputError
/// naming the path for anything else: a missing, truncated or garbled file.
/// An OpenEXR's string attributes go to `attributes` when given (the other
/// formats have none).
Film readImage(const std::string& path, ImageAttributes* attributes = nullptr);

/// Error metrics of `test` against `reference`, over all pixels and channels.
struct ImageErrors {
    double relativeL1 = 0;  ///< Σ|t - r| / Σ|r|, the paper's L1 error
    double rmse = 0;        ///< sqrt(mean (t - r)^2)
    double relMse = 0;      ///< mean (t - r)^2 / (r^2 + 1e-2)
    double meanAbsError = 0;  ///< mean |t - r|, idiff's "Mean error"
    double maxAbsError = 0;   ///< max |t - r|, idiff's "Max error"
};
/// Throws InputError if the sizes differ.
ImageErrors compareImages(const Film& test, const Film& reference);

/// Signed relative error Σ(t - r) / Σr (all channels) of one block of pixels.
struct BlockError {
    int x = 0, y = 0;       ///< the block's top-left pixel
    double relative = 0;
};
/// The error of every size×size block that lies wholly inside the image and
/// whose reference is not black, row by row. Throws InputError if the sizes differ.
std::vector<BlockError> blockErrors(const Film& test, const Film& reference, int size);

}  // namespace rb
