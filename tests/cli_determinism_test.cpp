// The same seed gives a bit-identical image for any thread count (README):
// results are assigned to tasks by index, never to threads. Checked through
// the CLI, as a user would, for the methods whose work is split among
// threads: ray-bundles (patch chunks, map bands, image rows) and the light
// methods (fixed chains).

#include "cli_fixture.h"
#include "rb/image/image_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

using namespace rb_cli_test;

namespace {

void expectSameImageForThreadCounts(const std::string& dir, const std::string& args) {
    rb::Film first;
    for (int threads : {1, 2, 3}) {
        const std::string out = dir + "/t" + std::to_string(threads) + ".exr";
        RunResult r = runCli("render " + args + " --threads " + std::to_string(threads) + " -q -o " + out);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        rb::Film image = rb::readImage(out);
        if (threads == 1) {
            first = image;
            continue;
        }
        ASSERT_EQ(image.size(), first.size());
        EXPECT_EQ(std::memcmp(image.pixels().data(), first.pixels().data(), image.size() * sizeof(rb::Rgb)), 0)
            << args << ": --threads " << threads << " differs from --threads 1";
    }
}

TEST_F(CliTest, BundleImageIsBitIdenticalForOneTwoAndThreeThreads) {
    // Defaults (shadow rays, per-point gather every pass at this size), then the pure method.
    expectSameImageForThreadCounts(dir.string(), "cornell --resolution 48x48 --patches 3000 --iterations 12 --seed 5");
    expectSameImageForThreadCounts(dir.string(),
                                   "cornell-glossy --resolution 32x32 --patches 2000 --iterations 8 --direct bundle");
}

TEST_F(CliTest, LightMethodsAreBitIdenticalForOneTwoAndThreeThreads) {
    expectSameImageForThreadCounts(dir.string(), "cornell --method light --resolution 32x32 --iterations 6 --seed 3");
    expectSameImageForThreadCounts(dir.string(), "cornell --method lighttrace --resolution 32x32 --iterations 6");
}

}  // namespace
