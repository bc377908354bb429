// Bounded resources through the CLI: a render that would not fit in memory
// is refused before anything large is allocated (core/memory.h), with one
// line that names what takes the room and the limit it exceeds.

#include "cli_fixture.h"
#include "rb/image/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <sys/resource.h>

using namespace rb_cli_test;

namespace {

TEST_F(CliTest, AnImageTooLargeForMemoryIsRefusedWithWhatTakesTheRoom) {
    // 16384² × 64 item-buffer samples of 41 B (the sample, its cell, its deferred slot): 656 GiB.
    expectInputError("render cornell --resolution 16384x16384 --eye-samples 64 -q -o " + (dir / "a.exr").string(),
                     {"item buffer", "available to this process"});
}

TEST_F(CliTest, MaxMemoryRefusesARenderThatWouldExceedIt) {
    // The Cornell box at 512², 10k patches: about 210 MiB, most of it the item buffer.
    expectInputError("render cornell --max-memory 0.05 -q -o " + (dir / "a.exr").string(),
                     {"cornell", "the render needs about", "item buffer", "--max-memory allows"});
    expectInputError("render cornell --max-memory nan -q -o " + (dir / "a.exr").string(), {"--max-memory", "nan"});
    RunResult fits = runCli("render cornell --max-memory 4 --iterations 1 --resolution 32x32 -q -o " +
                            (dir / "b.exr").string());
    EXPECT_EQ(fits.exitCode, 0) << fits.err;
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RB_ADDRESS_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define RB_ADDRESS_SANITIZER 1
#endif

TEST_F(CliTest, TenThousandCoincidentTrianglesRenderInBoundedMemory) {
    // Every global line through the stack crosses all 10,000 triangles: up
    // to 10^8 fragments in one direction, 3.4 GiB for the whole map at once.
    // The exact engine keeps 256 MiB of them at a time (--map-memory), so
    // one iteration must run in under 1 GiB. The stack is a black emitter facing
    // down onto a grey triangle below it, whose light therefore crosses every
    // line's 10,000 hits. Without tessellation (--max-edge-fraction 0) the
    // scene is 10,001 patches; the default cuts every triangle into 256,
    // whose patch data alone would take 1.1 GiB.
    std::ofstream stack(dir / "stack.obj");
    stack << "v 0 0 0\nv 3 0 0\nv 0 3 0\n";
    for (int i = 0; i < 10000; ++i) stack << "f 1 3 2\n";  // front side -z
    stack.close();
    // Twice the stack's size, 0.3 below it, its centroid below the
    // stack's: centroid order is depth order on every line, so the painter's
    // engine is exact here. The eye looks out from between the two.
    const std::string scene = write("s.json", R"({
  "camera": { "position": [1, 1, -0.15], "look_at": [7, 7, -0.15], "up": [0, 0, 1], "vfov": 90 },
  "materials": [
    { "name": "lamp", "type": "lambert", "reflectance": 0, "emission": 1 },
    { "name": "grey", "type": "lambert", "reflectance": 0.6 }
  ],
  "objects": [
    { "type": "mesh", "file": "stack.obj", "material": "lamp" },
    { "type": "mesh", "material": "grey", "positions": [[-1, -1, -0.3], [5, -1, -0.3], [-1, 5, -0.3]],
      "faces": [[0, 1, 2]] }
  ]
})");
    const std::string common = "render " + scene +
                               " --max-edge-fraction 0 --split-contacts off --iterations 1 --resolution 32x32 "
                               "--eye-samples 1 --direct bundle --gather patch -q -o ";
    const fs::path exact = dir / "exact.exr", spans = dir / "spans.exr", painter = dir / "painter.exr";
    RunResult r = runCli(common + exact.string());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    rusage usage{};
    ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
#ifndef RB_ADDRESS_SANITIZER  // its shadow memory and quarantine are not the program's
    EXPECT_LT(double(usage.ru_maxrss) * 1024.0, 1024.0 * 1024.0 * 1024.0) << "peak RSS " << usage.ru_maxrss << " KiB";
#endif
    // 1 MiB cuts every row into spans of pixels: the same image to the bit.
    r = runCli(common + spans.string() + " --map-memory 1");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = runCli(common + painter.string() + " --engine painter");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const rb::Film a = rb::readImage(exact.string()), b = rb::readImage(spans.string()),
                   p = rb::readImage(painter.string());
    EXPECT_EQ(a.pixels(), b.pixels());
    // Where the eye sees the stack's underside the image is its emission,
    // exactly (black: nothing reflected); the grey triangle is lit through
    // the lines; the two engines make the same pairs, so they differ only
    // in the order of their sums.
    int lamp = 0, lit = 0;
    for (size_t i = 0; i < a.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(a[i][c], p[i][c], 1e-4f * (1 + std::fabs(p[i][c]))) << "pixel " << i;
            ASSERT_TRUE(std::isfinite(a[i][c]));
        }
    for (size_t i = 0; i < a.size(); ++i) {
        lamp += a[i] == rb::Rgb(1.0f);
        lit += a[i].r > 0 && !(a[i] == rb::Rgb(1.0f));
    }
    // The upper half of the view is the stack, the lower the grey triangle,
    // lit where the stack's shadow along d falls on it (for three quarters of
    // the directions; seed 1's first is one).
    EXPECT_GT(lamp, 300);
    EXPECT_GT(lit, 300);
}

TEST_F(CliTest, AnAddressSpaceLimitIsTheMemoryAvailable) {
#ifdef RB_ADDRESS_SANITIZER
    GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space for its shadow: ulimit -v kills it";
#endif
    // ulimit -v caps the address space; 2048² × 16 samples needs about 3 GiB.
    const std::string cmd = "ulimit -v 1500000 && " + std::string(RB_CLI_PATH) +
                            " render cornell --resolution 2048x2048 -q -o " + (dir / "a.exr").string() + " 2>" +
                            (dir / "err.txt").string();
    const int status = std::system(("sh -c '" + cmd + "'").c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    std::ifstream in(dir / "err.txt");
    const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(lineCount(err), 1) << err;
    EXPECT_NE(err.find("available to this process"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir / "a.exr"));
}

}  // namespace
