#pragma once
// The visibility map of one ray-bundle iteration (SK98 §5): an orthographic
// N×N raster on the plane ⟂ d that covers the scene's bounding sphere. Every
// pixel centre is one global line along d.
//
// Unbiased areas: the raster is rotated about d by a random angle and shifted
// by a random sub-pixel offset every iteration, so the pixel centres form a
// randomly placed lattice of density 1/δ². The expected number of centres in
// any planar region R is then exactly area(R)/δ², and pixel counts are unbiased
// estimates of projected (visible) areas even for patches far below the pixel
// size (the paper's open problem, SK98 §8).
//
// Point sampling with a fill rule: vertices are snapped to a fixed-point grid of
// 2^-16 pixel and edge functions are evaluated exactly in 64-bit integers, with
// a tie rule equivalent to moving every sample point by a symbolic infinitesimal
// (-ε, -ε²). A centre on an edge or vertex shared by several triangles is
// therefore counted exactly once, never twice or zero times.

#include "rb/core/vec.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace rb {

/// Placement of the raster for one iteration.
struct MapFrame {
    Vec3 d;           ///< transfer direction (unit); depth increases along +d
    Vec3 u, v;        ///< raster axes ⟂ d, rotated by the iteration's random angle
    Vec3 center;      ///< centre of the scene's bounding sphere
    double radius = 1;  ///< the raster covers [-radius, radius]² around center
    int n = 1;        ///< N: the raster has N×N pixels
    double delta = 1;     ///< pixel edge δ; a pixel's area is δ² (set with setDelta)
    double invDelta = 1;  ///< 1/δ, which toMap multiplies by (set with setDelta)
    double jitterX = 0, jitterY = 0;  ///< sub-pixel shift of the lattice, in [0,1)

    /// Raster coordinates (lattice point (x, y) sits at integer x, y) and depth along d.
    void toMap(Vec3 p, double& x, double& y, double& depth) const {
        double qx = double(p.x) - double(center.x), qy = double(p.y) - double(center.y),
               qz = double(p.z) - double(center.z);
        x = (qx * double(u.x) + qy * double(u.y) + qz * double(u.z) + radius) * invDelta - jitterX;
        y = (qx * double(v.x) + qy * double(v.y) + qz * double(v.z) + radius) * invDelta - jitterY;
        depth = qx * double(d.x) + qy * double(d.y) + qz * double(d.z);
    }
    double pixelArea() const { return delta * delta; }
    /// δ and the 1/δ that toMap uses, which must not disagree.
    void setDelta(double pixel) {
        delta = pixel;
        invDelta = 1.0 / pixel;
    }
};

/// Raster of N×N covering the bounding sphere (center, radius) for direction d,
/// rotated by `angle` about d and shifted by `jitter` ∈ [0,1)² pixels.
/// Lattice points x = 0..N-1 lie at -radius + (x + jitter)δ: every lattice point
/// inside [-radius, radius] is one of them, so none inside the disk is missed.
MapFrame makeMapFrame(Vec3 d, Vec3 center, float radius, int n, float angle, Vec2 jitter);

/// Fixed-point sub-pixel precision of the rasterizer.
inline constexpr int kSubPixelBits = 16;
inline constexpr int64_t kSubPixelOne = int64_t(1) << kSubPixelBits;

/// A triangle projected onto the raster: fixed-point raster coordinates and depth.
struct MapTriangle {
    int64_t x[3], y[3];
    float z[3];
    float centroidDepth() const { return (z[0] + z[1] + z[2]) * (1.0f / 3.0f); }
};

/// Round to the fixed-point grid. Raster coordinates of scene points lie in
/// [-1, N+1] ⊂ (-2^20, 2^20), so adding 2^40 makes them positive and the
/// truncating cast a floor — without a libm call in the hot loop.
inline int64_t snapToSubPixel(double x) {
    constexpr double kOffset = 1099511627776.0;  // 2^40
    return int64_t(x * double(kSubPixelOne) + (kOffset + 0.5)) - int64_t(kOffset);
}

inline MapTriangle projectTriangle(const MapFrame& map, const Vec3 (&p)[3]) {
    MapTriangle t;
    for (int k = 0; k < 3; ++k) {
        double x, y, z;
        map.toMap(p[k], x, y, z);
        t.x[k] = snapToSubPixel(x);
        t.y[k] = snapToSubPixel(y);
        t.z[k] = float(z);
    }
    return t;
}

/// The lattice points [x0, x1] × [y0, y1] of the map in the triangle's
/// bounding box (none where x0 > x1 or y0 > y1): a bound on those it covers.
struct LatticeBox {
    int x0, x1, y0, y1;
    int64_t count() const { return x0 > x1 || y0 > y1 ? 0 : int64_t(x1 - x0 + 1) * int64_t(y1 - y0 + 1); }
};

inline LatticeBox latticeBox(const MapTriangle& t, int n) {
    const int64_t loX = std::min({t.x[0], t.x[1], t.x[2]}), hiX = std::max({t.x[0], t.x[1], t.x[2]});
    const int64_t loY = std::min({t.y[0], t.y[1], t.y[2]}), hiY = std::max({t.y[0], t.y[1], t.y[2]});
    // Lattice points are the multiples of kSubPixelOne (arithmetic shifts: floor).
    return {int(std::max<int64_t>(0, (loX + kSubPixelOne - 1) >> kSubPixelBits)),
            int(std::min<int64_t>(n - 1, hiX >> kSubPixelBits)),
            int(std::max<int64_t>(0, (loY + kSubPixelOne - 1) >> kSubPixelBits)),
            int(std::min<int64_t>(n - 1, hiY >> kSubPixelBits))};
}

/// Calls emit(x, y, depth) for every lattice point (x, y) with yBegin ≤ y < yEnd,
/// 0 ≤ x < n, that lies inside the triangle under the fill rule above, row by
/// row, x increasing. The depths are those of the unclipped triangle to the
/// bit: the steps start at its first row inside the map whatever yBegin is, so
/// that a map processed a stretch of rows at a time sorts its lines as one
/// processed at once does.
template <class Emit>
inline void rasterizeTriangle(const MapTriangle& tri, int n, int yBegin, int yEnd, Emit&& emit) {
    int64_t x[3] = {tri.x[0], tri.x[1], tri.x[2]};
    int64_t y[3] = {tri.y[0], tri.y[1], tri.y[2]};
    float z[3] = {tri.z[0], tri.z[1], tri.z[2]};
    int64_t area2 = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    if (area2 == 0) return;  // seen edge-on: covers no lattice point (measure zero)
    if (area2 < 0) {         // make it counter-clockwise so that the inside is E > 0
        std::swap(x[1], x[2]);
        std::swap(y[1], y[2]);
        std::swap(z[1], z[2]);
        area2 = -area2;
    }
    const LatticeBox box = latticeBox(tri, n);
    const int x0 = box.x0, x1 = box.x1, y0 = box.y0, y1 = std::min(box.y1, yEnd - 1);
    if (x0 > x1 || std::max(y0, yBegin) > y1) return;

    // Edge k runs from vertex k+1 to vertex k+2; E_k / area2 is the barycentric of vertex k.
    int64_t dx[3], dy[3], rowE[3], bias[3];
    for (int k = 0; k < 3; ++k) {
        int a = (k + 1) % 3, b = (k + 2) % 3;
        dx[k] = x[b] - x[a];
        dy[k] = y[b] - y[a];
        // Tie rule: a point with E = 0 is inside iff E(p + (-ε, -ε²)) > 0.
        bias[k] = (dy[k] > 0 || (dy[k] == 0 && dx[k] < 0)) ? 0 : 1;
        int64_t px = int64_t(x0) << kSubPixelBits, py = int64_t(y0) << kSubPixelBits;
        rowE[k] = dx[k] * (py - y[a]) - dy[k] * (px - x[a]);
    }
    // Depth = Σ E_k z_k / area2 is linear in the raster position: step it along
    // with the edge functions (double, so that the steps do not drift).
    const double invArea2 = 1.0 / double(area2);
    const auto depthAt = [&](const int64_t (&e)[3]) {
        return (double(e[0]) * double(z[0]) + double(e[1]) * double(z[1]) + double(e[2]) * double(z[2])) * invArea2;
    };
    const auto inside = [&](int64_t e0, int64_t e1, int64_t e2) {
        return e0 >= bias[0] && e1 >= bias[1] && e2 >= bias[2];
    };
    if (x0 == x1 && y0 == y1) {
        // One lattice point in the box, as most of a fine mesh's triangles on
        // the map have: no steps, and the depth only where it is inside (the
        // loop below would give it the same bits).
        if (inside(rowE[0], rowE[1], rowE[2])) emit(x0, y0, float(depthAt(rowE)));
        return;
    }
    double rowDepth = depthAt(rowE);
    const double one = double(kSubPixelOne);
    const double depthDx = -one * (double(dy[0]) * double(z[0]) + double(dy[1]) * double(z[1]) +
                                   double(dy[2]) * double(z[2])) * invArea2;
    const double depthDy = one * (double(dx[0]) * double(z[0]) + double(dx[1]) * double(z[1]) +
                                  double(dx[2]) * double(z[2])) * invArea2;
    for (int py = y0; py < yBegin; ++py) {  // the same steps as unclipped: the same bits
        for (int k = 0; k < 3; ++k) rowE[k] += dx[k] << kSubPixelBits;
        rowDepth += depthDy;
    }
    for (int py = std::max(y0, yBegin); py <= y1; ++py) {
        int64_t e0 = rowE[0], e1 = rowE[1], e2 = rowE[2];
        double depth = rowDepth;
        for (int px = x0; px <= x1; ++px) {
            if (inside(e0, e1, e2)) emit(px, py, float(depth));
            e0 -= dy[0] << kSubPixelBits;
            e1 -= dy[1] << kSubPixelBits;
            e2 -= dy[2] << kSubPixelBits;
            depth += depthDx;
        }
        for (int k = 0; k < 3; ++k) rowE[k] += dx[k] << kSubPixelBits;
        rowDepth += depthDy;
    }
}

}  // namespace rb
