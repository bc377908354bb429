#include "rb/image/image_io.h"

#include "rb/core/error.h"
#include "rb/image/io_detail.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <png.h>

#include <gtest/gtest.h>

#include <bit>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace rb {
namespace {

namespace fs = std::filesystem;

/// A fresh, empty folder per test, removed afterwards.
class TempDir {
public:
    explicit TempDir(const std::string& name)
        : m_path(fs::temp_directory_path() / ("rb_image_test_" + name + "_" + std::to_string(::getpid()))) {
        fs::remove_all(m_path);
        fs::create_directories(m_path);
    }
    ~TempDir() { fs::remove_all(m_path); }
    std::string file(const std::string& name) const { return (m_path / name).string(); }
    bool empty() const { return fs::is_empty(m_path); }

private:
    fs::path m_path;
};

void writeBytesToFile(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

std::string floatBytes(float v, bool littleEndian) {
    uint32_t bits = std::bit_cast<uint32_t>(v);
    std::string s(4, '\0');
    for (int i = 0; i < 4; ++i) s[size_t(i)] = char((bits >> (8 * (littleEndian ? i : 3 - i))) & 0xFF);
    return s;
}

Film noiseFilm(int w, int h, uint32_t seed, float lo = -10.0f, float hi = 10.0f) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<float> dist(lo, hi);
    Film film(w, h);
    for (Rgb& p : film.pixels()) p = Rgb(dist(gen), dist(gen), dist(gen));
    return film;
}

/// Expects `call` to throw InputError whose message names `path`.
template <class F>
void expectInputErrorNaming(F call, const std::string& path) {
    try {
        call();
        ADD_FAILURE() << "no InputError for " << path;
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
}

TEST(Film, MeanAccumulatesInDoubleAndAllFiniteFindsNanAndInf) {
    // 1e8 followed by 10^6 ones: a float running sum never moves off 1e8.
    Film film(1000, 1001);
    film[0] = Rgb(1e8f);
    for (size_t i = 1; i < film.size(); ++i) film[i] = Rgb(1.0f);
    double expected = (1e8 + double(film.size() - 1)) / double(film.size());
    EXPECT_NEAR(double(film.mean().g), expected, 1e-5 * expected);
    EXPECT_TRUE(film.allFinite());
    film.at(3, 7).b = NAN;
    EXPECT_FALSE(film.allFinite());
    film.at(3, 7).b = INFINITY;
    EXPECT_FALSE(film.allFinite());
}

TEST(Exr, WriteThenReadIsBitExact) {
    TempDir dir("exr_roundtrip");
    Film film = noiseFilm(7, 5, 1);
    film.at(0, 0) = Rgb(-0.0f, 1e-40f, 3e38f);  // negative zero, subnormal, near FLT_MAX
    film.at(6, 4) = Rgb(INFINITY, -INFINITY, 1.0f / 3.0f);
    std::string path = dir.file("a.exr");
    writeExr(path, film);
    Film back = readImage(path);
    ASSERT_EQ(back.width(), 7);
    ASSERT_EQ(back.height(), 5);
    EXPECT_EQ(std::memcmp(back.pixels().data(), film.pixels().data(), film.size() * sizeof(Rgb)), 0);
}

/// Writes an EXR with the given HALF channels, each filled from `value(c, x, y)`.
template <class F>
void writeHalfExr(const std::string& path, int w, int h, std::vector<std::string> names, F value) {
    Imf::Header header(w, h);
    std::vector<std::vector<half>> planes(names.size(), std::vector<half>(size_t(w) * size_t(h)));
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < names.size(); ++c) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) planes[c][size_t(y * w + x)] = half(value(int(c), x, y));
        header.channels().insert(names[c], Imf::Channel(Imf::HALF));
        fb.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(planes[c].data()), sizeof(half),
                                       sizeof(half) * size_t(w)));
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(h);
}

TEST(Exr, ReadsHalfRgbAndGreyY) {
    TempDir dir("exr_half");
    // Values exact in half precision, so the expected floats are exact.
    auto value = [](int c, int x, int y) { return 0.25f * float(c + 1) + float(x) - 2.0f * float(y); };
    writeHalfExr(dir.file("rgb.exr"), 3, 2, {"R", "G", "B"}, value);
    Film rgb = readImage(dir.file("rgb.exr"));
    ASSERT_EQ(rgb.width(), 3);
    ASSERT_EQ(rgb.height(), 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) EXPECT_EQ(rgb.at(x, y), Rgb(value(0, x, y), value(1, x, y), value(2, x, y)));
    writeHalfExr(dir.file("y.exr"), 3, 2, {"Y"}, value);
    Film grey = readImage(dir.file("y.exr"));
    EXPECT_EQ(grey.at(2, 1), Rgb(value(0, 2, 1)));
}

TEST(Exr, MissingChannelOrTruncationIsInputErrorNamingTheFile) {
    TempDir dir("exr_bad");
    std::string rg = dir.file("rg.exr");
    writeHalfExr(rg, 4, 4, {"R", "G"}, [](int, int, int) { return 1.0f; });
    expectInputErrorNaming([&] { readImage(rg); }, rg);

    std::string good = dir.file("good.exr"), cut = dir.file("cut.exr");
    writeExr(good, noiseFilm(32, 32, 2));
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (size_t keep : {bytes.size() / 2, size_t(200), size_t(6)}) {
        writeBytesToFile(cut, bytes.substr(0, keep));
        expectInputErrorNaming([&] { readImage(cut); }, cut);
    }
}

TEST(ReadImage, MissingFileAndUnknownMagicAreInputErrors) {
    TempDir dir("read_bad");
    std::string missing = dir.file("nope.exr");
    expectInputErrorNaming([&] { readImage(missing); }, missing);
    std::string text = dir.file("text.pfm");
    writeBytesToFile(text, "P6\n2 2\n255\n");
    expectInputErrorNaming([&] { readImage(text); }, text);
    std::string empty = dir.file("empty.exr");
    writeBytesToFile(empty, "");
    expectInputErrorNaming([&] { readImage(empty); }, empty);
}

TEST(Pfm, ReadsLittleEndianColourWithBottomRowFirst) {
    TempDir dir("pfm_le");
    // 2x2; stored rows: bottom (y=1) then top (y=0).
    std::string bytes = "PF\n2 2\n-1.0\n";
    float stored[12] = {1, 2, 3, 4, 5, 6, /* top row: */ 7, 8, 9, 10, 11, 12};
    for (float v : stored) bytes += floatBytes(v, true);
    std::string path = dir.file("le.pfm");
    writeBytesToFile(path, bytes);
    Film film = readImage(path);
    ASSERT_EQ(film.width(), 2);
    ASSERT_EQ(film.height(), 2);
    EXPECT_EQ(film.at(0, 1), Rgb(1, 2, 3));
    EXPECT_EQ(film.at(1, 1), Rgb(4, 5, 6));
    EXPECT_EQ(film.at(0, 0), Rgb(7, 8, 9));
    EXPECT_EQ(film.at(1, 0), Rgb(10, 11, 12));
}

TEST(Pfm, ReadsBigEndianGreyWithBottomRowFirst) {
    TempDir dir("pfm_be");
    std::string bytes = "Pf\n3 2\n1.0\n";
    for (float v : {0.5f, -1.5f, 2.0f, /* top row: */ 100.0f, 1e-3f, 7.0f}) bytes += floatBytes(v, false);
    std::string path = dir.file("be.pfm");
    writeBytesToFile(path, bytes);
    Film film = readImage(path);
    ASSERT_EQ(film.width(), 3);
    ASSERT_EQ(film.height(), 2);
    EXPECT_EQ(film.at(0, 1), Rgb(0.5f));
    EXPECT_EQ(film.at(1, 1), Rgb(-1.5f));
    EXPECT_EQ(film.at(2, 1), Rgb(2.0f));
    EXPECT_EQ(film.at(0, 0), Rgb(100.0f));
    EXPECT_EQ(film.at(1, 0), Rgb(1e-3f));
    EXPECT_EQ(film.at(2, 0), Rgb(7.0f));
    // One float short of the data is a truncated file.
    writeBytesToFile(path, bytes.substr(0, bytes.size() - 4));
    expectInputErrorNaming([&] { readImage(path); }, path);
}

/// Reads a PNG back through libpng as 8-bit RGB.
std::vector<unsigned char> readPngRgb8(const std::string& path, int& w, int& h) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    EXPECT_NE(png_image_begin_read_from_file(&image, path.c_str()), 0) << image.message;
    image.format = PNG_FORMAT_RGB;
    std::vector<unsigned char> pixels(PNG_IMAGE_SIZE(image));
    EXPECT_NE(png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr), 0) << image.message;
    w = int(image.width);
    h = int(image.height);
    return pixels;
}

TEST(Png, EncodesSrgbClampsAndAppliesExposureInStops) {
    TempDir dir("png");
    Film film(4, 2);
    // sRGB(0.5) = 1.055·0.5^(1/2.4) − 0.055 = 0.73536 → 187.52 → 188 (by hand);
    // 12.92·0.002·255 = 6.59 → 7 on the linear segment.
    film.at(0, 0) = Rgb(0.5f, 0.0f, 1.0f);
    film.at(1, 0) = Rgb(0.25f, 2.0f, -1.0f);
    film.at(2, 0) = Rgb(0.002f, NAN, INFINITY);
    std::string path = dir.file("a.png");
    writePng(path, film);
    int w = 0, h = 0;
    auto px = readPngRgb8(path, w, h);
    ASSERT_EQ(w, 4);
    ASSERT_EQ(h, 2);
    EXPECT_EQ(px[0], 188);
    EXPECT_EQ(px[1], 0);
    EXPECT_EQ(px[2], 255);
    EXPECT_EQ(px[4], 255);  // 2.0 clamps
    EXPECT_EQ(px[5], 0);    // negative clamps
    EXPECT_EQ(px[6], 7);
    EXPECT_EQ(px[7], 0);    // NaN shows as black
    EXPECT_EQ(px[8], 255);
    // +1 stop doubles: 0.25 becomes 0.5.
    writePng(path, film, 1.0f);
    auto brighter = readPngRgb8(path, w, h);
    EXPECT_EQ(brighter[3], 188);
    EXPECT_EQ(brighter[0], 255);
}

TEST(Png, SrgbCurveMatchesTheStandardAtKnownPoints) {
    EXPECT_EQ(detail::srgbEncode(0.0f), 0.0f);
    EXPECT_NEAR(detail::srgbEncode(1.0f), 1.0f, 1e-6f);
    // Both pieces meet at the breakpoint (0.0031308 -> 0.04045) within 1e-4.
    EXPECT_NEAR(detail::srgbEncode(0.0031308f), 0.040449936f, 1e-6f);
    EXPECT_NEAR(detail::srgbEncode(std::nextafter(0.0031308f, 1.0f)), 0.040449936f, 1e-4f);
    EXPECT_NEAR(detail::srgbEncode(0.18f), 0.46135613f, 1e-6f);
}

TEST(ImageWrite, MissingFolderThrowsInputErrorNamingThePathAndLeavesNoFile) {
    Film film = noiseFilm(2, 2, 3);
    std::string path = "/nonexistent-rb-folder/sub/out.exr";
    expectInputErrorNaming([&] { writeExr(path, film); }, path);
    expectInputErrorNaming([&] { writePng(path + ".png", film); }, path + ".png");
    EXPECT_FALSE(fs::exists("/nonexistent-rb-folder"));
}

TEST(ImageWrite, FailureMidwayLeavesNoTemporaryFile) {
    // A child process whose file-size limit (4 KiB) is far below the image
    // size: its writes fail partway, as on a full disk.
    TempDir dir("midway");
    // Noise in [0, 1): neither ZIP nor PNG's deflate can shrink it below 4 KiB.
    Film film = noiseFilm(64, 64, 4, 0.0f, 1.0f);
    for (bool exr : {true, false}) {
        std::string path = dir.file(exr ? "out.exr" : "out.png");
        pid_t pid = ::fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            rlimit limit{4096, 4096};
            ::setrlimit(RLIMIT_FSIZE, &limit);
            std::signal(SIGXFSZ, SIG_IGN);
            int code = 1;  // 1: the write wrongly succeeded
            try {
                if (exr) writeExr(path, film); else writePng(path, film);
            } catch (const InputError& e) {
                code = std::string(e.what()).find(path) != std::string::npos ? 0 : 2;
            } catch (...) {
                code = 3;
            }
            ::_exit(code);
        }
        int status = 0;
        ASSERT_EQ(::waitpid(pid, &status, 0), pid);
        ASSERT_TRUE(WIFEXITED(status));
        EXPECT_EQ(WEXITSTATUS(status), 0) << (exr ? "exr" : "png");
        EXPECT_TRUE(dir.empty()) << (exr ? "exr" : "png");
    }
}

TEST(CompareImages, MatchesHandComputedErrors) {
    Film ref(2, 1), test(2, 1);
    ref.at(0, 0) = Rgb(1, 2, 3);
    ref.at(1, 0) = Rgb(0, 0.5f, 1);
    test.at(0, 0) = Rgb(1.5f, 2, 2);
    test.at(1, 0) = Rgb(0, 0, 1);
    // Differences 0.5, 0, -1, 0, -0.5, 0; Σ|r| = 7.5.
    ImageErrors e = compareImages(test, ref);
    EXPECT_NEAR(e.relativeL1, 2.0 / 7.5, 1e-12);
    EXPECT_NEAR(e.rmse, std::sqrt(1.5 / 6.0), 1e-12);
    EXPECT_NEAR(e.relMse, (0.25 / 1.01 + 1.0 / 9.01 + 0.25 / 0.26) / 6.0, 1e-9);
    ImageErrors same = compareImages(ref, ref);
    EXPECT_EQ(same.relativeL1, 0.0);
    EXPECT_EQ(same.rmse, 0.0);
}

TEST(CompareImages, SizeMismatchIsInputError) {
    EXPECT_THROW(compareImages(Film(2, 3), Film(3, 2)), InputError);
}

}  // namespace
}  // namespace rb
