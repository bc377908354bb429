// The visibility map alone: fill rule and unbiased pixel-count areas (SK98 §5).

#include "rb/core/frame.h"
#include "rb/core/math.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"
#include "rb/testing/statistics.h"
#include "rb/transport/bundle/visibility_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rb {
namespace {

/// Pixel-coverage counts of a triangle soup under one raster placement.
std::vector<int> coverage(const std::vector<std::array<Vec3, 3>>& tris, const MapFrame& map) {
    std::vector<int> count(size_t(map.n) * size_t(map.n), 0);
    for (const auto& t : tris) {
        Vec3 p[3] = {t[0], t[1], t[2]};
        rasterizeTriangle(projectTriangle(map, p), map.n, 0, map.n,
                          [&](int x, int y, float) { ++count[size_t(y) * size_t(map.n) + size_t(x)]; });
    }
    return count;
}

/// A square [-1,1]² in the plane z = 0, as a grid of k×k cells split into two
/// triangles each (alternating diagonals), so that edges and vertices are shared.
std::vector<std::array<Vec3, 3>> squareMesh(int k) {
    std::vector<std::array<Vec3, 3>> tris;
    auto P = [&](int i, int j) { return Vec3(-1 + 2.0f * float(i) / float(k), -1 + 2.0f * float(j) / float(k), 0); };
    for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) {
            if ((i + j) % 2 == 0) {
                tris.push_back({P(i, j), P(i + 1, j), P(i + 1, j + 1)});
                tris.push_back({P(i, j), P(i + 1, j + 1), P(i, j + 1)});
            } else {
                tris.push_back({P(i, j), P(i + 1, j), P(i, j + 1)});
                tris.push_back({P(i + 1, j), P(i + 1, j + 1), P(i, j + 1)});
            }
        }
    return tris;
}

TEST(VisibilityMap, SharedEdgesAndVerticesAreCountedOnce) {
    // Grid vertices placed exactly on lattice points (angle 0, no shift) make
    // every edge and vertex pass through pixel centres: the worst case for ties.
    auto tris = squareMesh(8);
    // radius chosen so that δ = 2·1.0001·R'/n: make the cell edge an integer
    // number of pixels by using the frame's own δ below.
    MapFrame map = makeMapFrame({0, 0, 1}, {0, 0, 0}, 2.0f, 64, 0.0f, {0, 0});
    // Re-derive a δ such that the grid lines (multiples of 0.25) fall on lattice points.
    map.setDelta(0.25 / 4.0);  // 4 pixels per cell
    map.radius = 2.0;        // lattice x at -2 + xδ: grid line -1 + 0.25 i ↔ x = 16 + 4 i
    std::vector<int> count = coverage(tris, map);
    int inside = 0;
    for (int y = 0; y < map.n; ++y)
        for (int x = 0; x < map.n; ++x) {
            int c = count[size_t(y) * size_t(map.n) + size_t(x)];
            EXPECT_LE(c, 1) << "pixel " << x << "," << y << " counted twice";
            bool strictlyInside = x > 16 && x < 48 && y > 16 && y < 48;
            if (strictlyInside) {
                EXPECT_EQ(c, 1) << "pixel " << x << "," << y << " missed";
            }
            inside += c;
        }
    // The square's closed lattice has 33×33 points, the open one 31×31; the fill
    // rule keeps exactly one of each pair of opposite boundary sides: 32×32.
    EXPECT_EQ(inside, 32 * 32);

    // And under random placements: never twice, never a hole in the interior.
    Rng rng(7, 1);
    for (int r = 0; r < 20; ++r) {
        Vec3 d = uniformSphere(rng.next2D());
        if (std::fabs(d.z) < 0.3f) continue;
        MapFrame m = makeMapFrame(d, {0, 0, 0}, 1.5f, 97, kTwoPi * rng.next1D(), rng.next2D());
        for (int c : coverage(tris, m)) ASSERT_LE(c, 1);
    }
}

// Cells of half a pixel: every triangle's box holds one lattice point at most,
// a vertex shared by up to eight triangles, which rasterizeTriangle's one-point
// path must count once, as its loop does.
TEST(VisibilityMap, OnePointBoxesKeepTheFillRule) {
    auto tris = squareMesh(8);
    MapFrame map = makeMapFrame({0, 0, 1}, {0, 0, 0}, 2.0f, 16, 0.0f, {0, 0});
    map.setDelta(0.5);  // grid line -1 + 0.25 i at x = 2 + i/2: a lattice point every other line
    map.radius = 2.0;
    int onePoint = 0;
    for (const auto& t : tris) {
        Vec3 p[3] = {t[0], t[1], t[2]};
        const int64_t points = latticeBox(projectTriangle(map, p), map.n).count();
        ASSERT_LE(points, 1);
        onePoint += points == 1;
    }
    EXPECT_EQ(onePoint, 2 * 8 * 8) << "each cell has one corner on the lattice, and two triangles";
    std::vector<int> count = coverage(tris, map);
    int inside = 0;
    for (int y = 0; y < map.n; ++y)
        for (int x = 0; x < map.n; ++x) {
            const int c = count[size_t(y) * size_t(map.n) + size_t(x)];
            EXPECT_LE(c, 1) << "pixel " << x << "," << y << " counted twice";
            if (x > 2 && x < 6 && y > 2 && y < 6) {
                EXPECT_EQ(c, 1) << "pixel " << x << "," << y << " missed";
            }
            inside += c;
        }
    EXPECT_EQ(inside, 4 * 4);  // of the 5×5 closed lattice, one of each pair of opposite sides
}

/// Mean and standard error of the pixel-count area estimate count·δ² of one
/// triangle over many independently placed rasters.
struct AreaEstimate {
    double mean = 0, standardError = 0;
};
AreaEstimate estimateArea(const Vec3 (&p)[3], Vec3 d, int rasters, uint64_t seed) {
    Rng rng(seed, 3);
    double sum = 0, sum2 = 0;
    for (int r = 0; r < rasters; ++r) {
        MapFrame map = makeMapFrame(d, {0, 0, 0}, 1.0f, 32, kTwoPi * rng.next1D(), rng.next2D());
        int count = 0;
        rasterizeTriangle(projectTriangle(map, p), map.n, 0, map.n, [&](int, int, float) { ++count; });
        double a = double(count) * map.pixelArea();
        sum += a;
        sum2 += a * a;
    }
    AreaEstimate e;
    e.mean = sum / rasters;
    double var = std::max(0.0, sum2 / rasters - e.mean * e.mean) * rasters / (rasters - 1);
    e.standardError = std::sqrt(var / rasters);
    return e;
}

TEST(VisibilityMap, PixelCountIsUnbiasedForPatchesFarBelowThePixelSize) {
    // A tilted triangle near the map centre, seen along d with |cos θ| = 0.6.
    // Pixel area δ² ≈ (2/32)² ≈ 3.9e-3; the triangle areas span 0.006 … 3 pixels
    // (at 0.0006 pixels the 9000 hits below would take 15M rasters).
    const Vec3 d = normalize(Vec3(0.8f, 0, 0.6f));
    Frame f(Vec3(0, 0, 1));
    std::vector<test::Comparison> sizes;
    for (float scale : {0.01f, 0.02f, 0.05f, 0.12f, 0.3f}) {
        Vec3 p[3] = {Vec3(0.1f, 0.05f, 0), Vec3(0.1f + scale, 0.05f, 0), Vec3(0.1f + 0.3f * scale, 0.05f + 0.8f * scale, 0)};
        double area = 0.5 * double(length(cross(p[1] - p[0], p[2] - p[0])));
        double projected = area * 0.6;
        const double pixel = double(sqr(float(2.0 * 1.0001 / 32)));
        // Bernoulli-like counts: the number of rasters must make the expected
        // number of hits large even for the smallest patch; 9000 hits (relative
        // standard error about 1%) resolve ±5% at 4.5σ.
        int rasters = int(std::clamp(9000.0 / (projected / pixel), 2000.0, 2000000.0));
        AreaEstimate e = estimateArea(p, d, rasters, uint64_t(scale * 1e4f));
        // k = 4.5 standard errors: a false failure has probability < 1e-5 per size.
        EXPECT_NEAR(e.mean, projected, 4.5 * e.standardError)
            << "size " << projected / pixel << " pixels, " << rasters << " rasters";
        EXPECT_GT(e.standardError, 0.0);
        sizes.push_back({"area of a " + std::to_string(projected / pixel) + "-pixel patch", projected, e.standardError});
    }
    test::expectResolves(test::weakest(sizes), 4.5);
}

}  // namespace
}  // namespace rb
