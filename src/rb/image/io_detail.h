#pragma once
// Internals shared by the image readers and writers; not part of the API.
// Encoders produce bytes in memory and one checked write puts them on disk,
// so a full disk or a size limit surfaces as an InputError instead of a
// silently truncated file (OpenEXR swallows errors in its destructors).

#include "rb/image/film.h"
#include "rb/image/image_io.h"

#include <string>
#include <vector>

namespace rb::detail {

/// Writes `bytes` to tmpPath, checking every step including fclose; throws
/// InputError naming `targetPath` on failure.
void writeBytes(const std::string& tmpPath, const std::string& targetPath, const std::vector<char>& bytes);

/// Encodes a film as an OpenEXR file with FLOAT R, G, B channels and
/// `attributes` as string attributes.
std::vector<char> encodeExr(const Film& film, const ImageAttributes& attributes = {});
/// Decodes OpenEXR bytes (R, G, B, or Y only as grey), and its string
/// attributes into `attributes` when given; throws InputError naming `path`.
Film decodeExr(const std::vector<char>& bytes, const std::string& path, ImageAttributes* attributes = nullptr);

/// Encodes an 8-bit sRGB PNG of film · 2^exposureStops.
std::vector<char> encodePng(const Film& film, float exposureStops);

/// The sRGB OETF (IEC 61966-2-1), exact piecewise form, for linear v in [0, 1].
float srgbEncode(float v);
/// The inverse, sRGB EOTF (IEC 61966-2-1), exact piecewise form, for a code in [0, 1].
double srgbDecode(double code);
/// Decodes PNG bytes (8 or 16 bits, grey or RGB, alpha ignored) with the exact
/// sRGB curve to linear; throws InputError naming `path`.
Film decodePng(const std::vector<char>& bytes, const std::string& path);
/// Decodes Radiance RGBE (.hdr) bytes to linear floats; throws InputError naming `path`.
Film decodeHdr(const std::vector<char>& bytes, const std::string& path);

/// Linear value -> 8-bit sRGB code: clamp to [0, 1], encode, round to nearest.
/// NaN maps to 0 so a broken pixel is visible as black, not undefined behaviour.
unsigned char toSrgb8(float linear);

}  // namespace rb::detail
