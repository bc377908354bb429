#include "rb/transport/bundle/eye_gather.h"

#include <algorithm>
#include <cmath>

namespace rb {

namespace {

/// A line's hit belongs to x's surface when its patch faces within ~37° of x's
/// patch: that keeps a curved mesh's neighbours and rejects the crossing walls
/// of a corner and the back of the same object.
constexpr float kSameSurfaceCos = 0.8f;

struct LineSample {
    Rgb minus, plus;
    bool valid = false;
};

/// x's tangent plane in map coordinates: its depth at x and its depth slopes
/// per world unit along the raster axes, and the depth window of a hit on it.
struct Plane {
    double depth, slopeU, slopeV, tolerance;
    Vec3 ng;
};

/// The line through lattice point (px, py), offset (a, b) world units along the
/// raster axes from x: where it crosses x's plane, and what that crossing sees.
LineSample sampleLine(const GatherLines& g, int px, int py, double a, double b, const Plane& plane) {
    LineSample out;
    std::span<const LineHit> hits = g.lines.line(px, py);
    if (hits.empty()) return out;
    const double crossing = plane.depth + a * plane.slopeU + b * plane.slopeV;
    const Vec3 ng = plane.ng;
    size_t own = hits.size();
    double best = plane.tolerance;
    for (size_t k = 0; k < hits.size(); ++k) {
        double gap = std::fabs(double(hits[k].depth) - crossing);
        if (gap > best) continue;
        if (dot(g.geometry.frames[hits[k].patch].n, ng) < kSameSurfaceCos) continue;
        best = gap;
        own = k;
    }
    if (own == hits.size()) return out;
    out.valid = true;
    out.minus = own > 0 ? g.radiance.plus[hits[own - 1].patch] : g.environment;
    out.plus = own + 1 < hits.size() ? g.radiance.minus[hits[own + 1].patch] : g.environment;
    return out;
}

}  // namespace

float gatherRadius(float radius0, int64_t n) {
    return radius0 * float(std::pow(1.0 + double(n) / 64.0, -1.0 / 6.0));
}

PointIncoming gatherAtPoint(const GatherLines& g, Vec3 x, Vec3 ng) {
    const float radius = g.radius;
    PointIncoming out;
    const double nd = double(dot(ng, g.map.d));
    // Seen edge-on the point receives nothing from ±d (the factor |ng·d| is 0),
    // and its crossings would run off to infinity.
    if (std::fabs(nd) < 1e-4) return out;
    double mx, my, depth;
    g.map.toMap(x, mx, my, depth);
    const int n = g.map.n;
    const double delta = g.map.delta;
    // The line at offset (a, b) meets the plane n·(p - x) = 0 at depth
    // depth - (a n·u + b n·v) / n·d. A coplanar hit lies there up to the
    // fixed-point snap and float depths, plus, on a curved mesh, its sag under
    // the footprint; both grow as the plane turns edge-on.
    const double reach = std::max(double(radius), 0.75);
    const Plane plane{depth, -double(dot(ng, g.map.u)) / nd, -double(dot(ng, g.map.v)) / nd,
                      delta * (0.25 + reach) / std::max(std::fabs(nd), 0.05), ng};
    if (radius <= 0.5f) {
        // The nearest line alone: every lattice point but one is farther than 0.5.
        const int px = int(std::floor(mx + 0.5)), py = int(std::floor(my + 0.5));
        if (px < 0 || py < 0 || px >= n || py >= n) return out;
        LineSample s = sampleLine(g, px, py, (double(px) - mx) * delta, (double(py) - my) * delta, plane);
        if (s.valid) out = {s.minus, s.plus, 1};
    } else {
        const int x0 = std::max(0, int(std::ceil(mx - reach))), x1 = std::min(n - 1, int(std::floor(mx + reach)));
        const int y0 = std::max(0, int(std::ceil(my - reach))), y1 = std::min(n - 1, int(std::floor(my + reach)));
        const double r2 = double(radius) * double(radius);
        LineSample nearest;
        double nearestD2 = 1e30;
        for (int py = y0; py <= y1; ++py) {
            for (int px = x0; px <= x1; ++px) {
                const double ox = double(px) - mx, oy = double(py) - my, d2 = ox * ox + oy * oy;
                if (d2 > r2 && d2 >= nearestD2) continue;
                LineSample s = sampleLine(g, px, py, ox * delta, oy * delta, plane);
                if (!s.valid) continue;
                if (d2 <= r2) {
                    out.minus += s.minus;
                    out.plus += s.plus;
                    ++out.lines;
                } else if (d2 < nearestD2) {
                    nearest = s;
                    nearestD2 = d2;
                }
            }
        }
        if (out.lines == 0 && nearest.valid) out = {nearest.minus, nearest.plus, 1};
    }
    if (out.lines == 0) return out;
    const float w = float(std::fabs(nd)) / float(out.lines);
    out.minus *= w;
    out.plus *= w;
    return out;
}

}  // namespace rb
