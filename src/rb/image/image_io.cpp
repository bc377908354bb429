#include "rb/image/image_io.h"

#include "rb/core/atomic_file.h"
#include "rb/core/error.h"
#include "rb/image/io_detail.h"

#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

namespace rb {

namespace detail {

void writeBytes(const std::string& tmpPath, const std::string& targetPath, const std::vector<char>& bytes) {
    auto fail = [&](int err) {
        throw InputError(FileLoc{targetPath}, std::string("cannot write output: ") + std::strerror(err));
    };
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(tmpPath.c_str(), "wb"), &std::fclose);
    if (!file) fail(errno);
    if (std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size()) fail(errno);
    if (std::fflush(file.get()) != 0) fail(errno);
    // fclose can report the last deferred write error (NFS, quota).
    if (std::fclose(file.release()) != 0) fail(errno);
}

}  // namespace detail

namespace {

void writeBytesAtomically(const std::string& path, const std::vector<char>& bytes, AtomicFileSet* together) {
    const auto write = [&](const std::string& tmp) { detail::writeBytes(tmp, path, bytes); };
    if (together) together->stage(path, write);
    else writeAtomically(path, write);
}

}  // namespace

void writeExr(const std::string& path, const Film& film, AtomicFileSet* together, const ImageAttributes& attributes) {
    writeBytesAtomically(path, detail::encodeExr(film, attributes), together);
}

void writePng(const std::string& path, const Film& film, float exposureStops, AtomicFileSet* together) {
    writeBytesAtomically(path, detail::encodePng(film, exposureStops), together);
}

namespace {

std::vector<char> readAllBytes(const std::string& path) {
    // A directory made the stream fail late, and /dev/zero read until memory
    // ran out: only regular files, of a size an image can have.
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
        throw InputError(FileLoc{path}, "cannot open image: not a regular file");
    constexpr std::uintmax_t kMaxBytes = std::uintmax_t(4) << 30;  // 4 GiB: beyond any 16384² float RGBA EXR
    if (std::filesystem::is_regular_file(st) && std::filesystem::file_size(path, ec) > kMaxBytes)
        throw InputError(FileLoc{path}, "cannot open image: larger than 4 GiB");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(FileLoc{path}, std::string("cannot open image: ") + std::strerror(errno));
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw InputError(FileLoc{path}, "cannot read image");
    return bytes;
}

/// Portable float map: "PF" (RGB) or "Pf" (grey), width, height, scale as
/// ASCII separated by whitespace, one whitespace byte, then 32-bit floats.
/// A negative scale means little endian. Rows are stored bottom to top.
Film decodePfm(const std::vector<char>& bytes, const std::string& path) {
    size_t pos = 2;
    auto token = [&](const char* what) {
        while (pos < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
        size_t start = pos;
        while (pos < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
        if (start == pos) throw InputError(FileLoc{path}, std::string("PFM header is truncated before the ") + what);
        return std::string(bytes.data() + start, pos - start);
    };
    int channels = bytes[1] == 'F' ? 3 : 1;
    long width = 0, height = 0;
    double scale = 0;
    try {
        width = std::stol(token("width"));
        height = std::stol(token("height"));
        scale = std::stod(token("scale"));
    } catch (const std::logic_error&) {  // std::invalid_argument, std::out_of_range
        throw InputError(FileLoc{path}, "PFM header holds a malformed number");
    }
    if (width <= 0 || height <= 0 || width > (1 << 20) || height > (1 << 20))
        throw InputError(FileLoc{path}, "PFM size " + std::to_string(width) + "x" + std::to_string(height) +
                                            " is not usable");
    if (scale == 0 || !std::isfinite(scale)) throw InputError(FileLoc{path}, "PFM scale must be a non-zero number");
    ++pos;  // the single whitespace byte that ends the header
    size_t count = size_t(width) * size_t(height) * size_t(channels);
    if (pos > bytes.size() || bytes.size() - pos < count * 4)
        throw InputError(FileLoc{path}, "PFM pixel data is truncated: need " + std::to_string(count * 4) +
                                            " bytes, have " + std::to_string(bytes.size() > pos ? bytes.size() - pos : 0));
    bool fileLittle = scale < 0;
    bool swap = fileLittle != (std::endian::native == std::endian::little);
    auto floatAt = [&](size_t index) {
        uint32_t bits;
        std::memcpy(&bits, bytes.data() + pos + 4 * index, 4);
        if (swap) bits = (bits >> 24) | ((bits >> 8) & 0xFF00u) | ((bits << 8) & 0xFF0000u) | (bits << 24);
        return std::bit_cast<float>(bits);
    };
    Film film{int(width), int(height)};
    for (int row = 0; row < height; ++row) {
        int y = int(height) - 1 - row;  // the first stored row is the bottom one
        for (int x = 0; x < width; ++x) {
            size_t index = (size_t(row) * size_t(width) + size_t(x)) * size_t(channels);
            film.at(x, y) = channels == 3 ? Rgb(floatAt(index), floatAt(index + 1), floatAt(index + 2))
                                          : Rgb(floatAt(index));
        }
    }
    return film;
}

}  // namespace

Film readImage(const std::string& path, ImageAttributes* attributes) {
    std::vector<char> bytes = readAllBytes(path);
    auto byte = [&](size_t i) { return i < bytes.size() ? static_cast<unsigned char>(bytes[i]) : 0u; };
    if (attributes) attributes->clear();
    if (byte(0) == 0x76 && byte(1) == 0x2f && byte(2) == 0x31 && byte(3) == 0x01)
        return detail::decodeExr(bytes, path, attributes);
    if (byte(0) == 'P' && (byte(1) == 'F' || byte(1) == 'f') && std::isspace(int(byte(2))))
        return decodePfm(bytes, path);
    static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0) return detail::decodePng(bytes, path);
    if (byte(0) == '#' && byte(1) == '?') return detail::decodeHdr(bytes, path);  // #?RADIANCE or #?RGBE
    throw InputError(FileLoc{path}, "not an OpenEXR, PFM, PNG or Radiance HDR image (unrecognised first bytes)");
}

namespace {
void requireSameSize(const Film& test, const Film& reference) {
    if (test.width() != reference.width() || test.height() != reference.height())
        throw InputError("image sizes differ: " + std::to_string(test.width()) + "x" + std::to_string(test.height()) +
                         " vs reference " + std::to_string(reference.width()) + "x" +
                         std::to_string(reference.height()));
}
}  // namespace

std::vector<BlockError> blockErrors(const Film& test, const Film& reference, int size) {
    requireSameSize(test, reference);
    if (size < 1) throw InputError("block size must be >= 1, got " + std::to_string(size));
    std::vector<BlockError> out;
    for (int by = 0; by + size <= test.height(); by += size) {
        for (int bx = 0; bx + size <= test.width(); bx += size) {
            double diff = 0, ref = 0;
            for (int y = by; y < by + size; ++y) {
                for (int x = bx; x < bx + size; ++x) {
                    for (int c = 0; c < 3; ++c) {
                        diff += double(test.at(x, y)[c]) - double(reference.at(x, y)[c]);
                        ref += double(reference.at(x, y)[c]);
                    }
                }
            }
            if (ref > 0) out.push_back({bx, by, diff / ref});
        }
    }
    return out;
}

ImageErrors compareImages(const Film& test, const Film& reference) {
    requireSameSize(test, reference);
    ImageErrors errors;
    if (test.size() == 0) return errors;
    double absDiff = 0, absRef = 0, sqDiff = 0, relSq = 0, maxAbs = 0;
    for (size_t i = 0; i < test.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            double t = double(test[i][c]), r = double(reference[i][c]), d = t - r;
            absDiff += std::fabs(d);
            // NaN-propagating: a NaN pixel makes the maximum NaN, as it does the sums.
            if (!(std::fabs(d) <= maxAbs)) maxAbs = std::fabs(d);
            absRef += std::fabs(r);
            sqDiff += d * d;
            relSq += d * d / (r * r + 1e-2);
        }
    }
    double n = 3.0 * double(test.size());
    // An all-black reference gives 0 for a matching test and +inf otherwise.
    errors.relativeL1 = absRef > 0 ? absDiff / absRef : (absDiff > 0 ? double(INFINITY) : 0.0);
    errors.rmse = std::sqrt(sqDiff / n);
    errors.relMse = relSq / n;
    errors.meanAbsError = absDiff / n;
    errors.maxAbsError = maxAbs;
    return errors;
}

}  // namespace rb
