// Reproducibility: RNG streams belong to (seed, iteration, tile), never to a
// thread, so the image is bit-identical for any thread count.
#include "rb/scene/loader.h"
#include "rb/transport/path_tracer/path_test_util.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>

namespace rb {

namespace {

bool bitIdentical(const Film& a, const Film& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.pixels().data(), b.pixels().data(), a.size() * sizeof(Rgb)) == 0;
}

}  // namespace

TEST(Determinism, SameSeedGivesBitIdenticalImage) {
    // 40x24 is not a multiple of the 16-pixel tile: partial tiles are covered.
    auto scene = loadScene("cornell", LoadOptions{.width = 40, .height = 24});
    const int spp = 3;
    Film first = test::renderPath(*scene, 5, spp);
    Film again = test::renderPath(*scene, 5, spp);
    EXPECT_TRUE(bitIdentical(first, again));

    Film oneThread, twoThreads;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        oneThread = test::renderPath(*scene, 5, spp);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        twoThreads = test::renderPath(*scene, 5, spp);
    }
    EXPECT_TRUE(bitIdentical(oneThread, twoThreads));
    EXPECT_TRUE(bitIdentical(first, oneThread));

    Film otherSeed = test::renderPath(*scene, 6, spp);
    EXPECT_FALSE(bitIdentical(first, otherSeed));
}

}  // namespace rb
