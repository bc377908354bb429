#include "rb/transport/bundle/item_buffer.h"

#include "rb/scene/loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <utility>

namespace rb {
namespace {

/// Pixels off the image's border: a point of a border pixel may round to just
/// outside the film, where Camera::project() returns none.
bool interior(size_t p, int width, int height) {
    const int x = int(p % size_t(width)), y = int(p / size_t(width));
    return x > 0 && y > 0 && x < width - 1 && y < height - 1;
}

/// The raster point that a sample's primary ray went through.
Vec2 rasterOf(const Scene& scene, const ItemSample& s) {
    std::optional<Vec2> p = scene.camera().project(scene.camera().position() - s.toEye);
    EXPECT_TRUE(p.has_value());
    return p.value_or(Vec2{-1, -1});
}

bool sameBits(const ItemSample& a, const ItemSample& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(ItemBuffer, ARetraceMovesOneLayerWithinItsCellsAndDependsOnItsNumberAlone) {
    // 13×7: the retrace traces bands of 4 rows in tiles of 4×4 pixels, and
    // neither side is a multiple of 4 (a last tile 1 wide, a last band 3 high).
    for (const auto& [width, height] : {std::pair{12, 12}, std::pair{13, 7}}) {
        SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height));
        const int S = 16, k = 4, layer = 5;
        auto scene = loadScene("cornell", LoadOptions{.width = width, .height = height});
        const ItemBuffer fresh = ItemBuffer::build(*scene, S, 3);
        ItemBuffer once = fresh, twice = fresh;
        once.retrace(*scene, layer, 40, 3);
        twice.retrace(*scene, layer, 7, 3);
        twice.retrace(*scene, layer, 40, 3);
        EXPECT_EQ(once.strata, fresh.strata);
        size_t moved = 0;
        for (int s = 0; s < S; ++s)
            for (size_t p = 0; p < fresh.pixels(); ++p) {
                ASSERT_TRUE(sameBits(once.at(s, p), twice.at(s, p))) << "layer " << s << " pixel " << p;
                if (s != layer) {
                    ASSERT_TRUE(sameBits(once.at(s, p), fresh.at(s, p))) << "layer " << s << " moved";
                    continue;
                }
                moved += !sameBits(once.at(s, p), fresh.at(s, p));
                if (!interior(p, width, height)) continue;
                // Still in pixel p, in the cell it had.
                const Vec2 r = rasterOf(*scene, once.at(s, p));
                const float fx = r.x - float(p % size_t(width)), fy = r.y - float(p / size_t(width));
                const int c = once.strata[size_t(s) * once.pixels() + p];
                const float eps = 1e-3f;
                EXPECT_GE(fx * k, float(c % k) - eps) << p;
                EXPECT_LE(fx * k, float(c % k + 1) + eps) << p;
                EXPECT_GE(fy * k, float(c / k) - eps) << p;
                EXPECT_LE(fy * k, float(c / k + 1) + eps) << p;
            }
        EXPECT_EQ(moved, fresh.pixels());
    }
}

TEST(ItemBuffer, RetracedPointsAreUniformOverThePixel) {
    // After R retraces of every layer, each pixel has averaged 16·(R+1)
    // points, each uniform in its cell. The mean of their offsets in the
    // pixel, over all pixels, is then 1/2 with a standard deviation of at
    // most sqrt(1/12 / points): 5 of those bound it. A retrace that put its
    // points in the wrong cells, or at the cell's corner, moves it.
    const int size = 8, S = 16, R = 8;
    auto scene = loadScene("cornell", LoadOptions{.width = size, .height = size});
    ItemBuffer buf = ItemBuffer::build(*scene, S, 11);
    double sum[2] = {0, 0};
    size_t points = 0;
    for (int pass = 0; pass <= R; ++pass) {
        for (int s = 0; s < S; ++s)
            for (size_t p = 0; p < buf.pixels(); ++p) {
                if (!interior(p, size, size)) continue;
                const Vec2 r = rasterOf(*scene, buf.at(s, p));
                sum[0] += double(r.x - float(p % size_t(size)));
                sum[1] += double(r.y - float(p / size_t(size)));
                ++points;
            }
        for (int s = 0; s < S; ++s) buf.retrace(*scene, s, uint64_t(pass * S + s), 11);
    }
    const double tolerance = 5 * std::sqrt(1.0 / 12 / double(points));
    EXPECT_NEAR(sum[0] / double(points), 0.5, tolerance);
    EXPECT_NEAR(sum[1] / double(points), 0.5, tolerance);
}

}  // namespace
}  // namespace rb
