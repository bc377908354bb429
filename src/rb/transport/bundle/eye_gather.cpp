#include "rb/transport/bundle/eye_gather.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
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
LineSample sampleLine(const LineIndex& lines, const GatherLines& g, int px, int py, double a, double b,
                      const Plane& plane) {
    LineSample out;
    std::span<const LineHit> hits = lines.line(px, py);
    if (hits.empty()) return out;
    const double crossing = plane.depth + a * plane.slopeU + b * plane.slopeV;
    const Vec3 ng = plane.ng;
    size_t own = hits.size();
    double best = plane.tolerance;
    for (size_t k = 0; k < hits.size(); ++k) {
        double gap = std::fabs(double(hits[k].depth) - crossing);
        if (gap > best) continue;
        if (dot(g.geometry.normals[hits[k].patch], ng) < kSameSurfaceCos) continue;
        best = gap;
        own = k;
    }
    if (own == hits.size()) return out;
    out.valid = true;
    out.minus = own > 0 ? g.radiance.plusOf(hits[own - 1].patch) : g.environment;
    out.plus = own + 1 < hits.size() ? g.radiance.minusOf(hits[own + 1].patch) : g.environment;
    return out;
}

/// Where x's lines are: its projection, its tangent plane, and the lattice
/// points it reads, rows [y0, y1] × columns [x0, x1] (the nearest one alone
/// when the radius is at most 0.5).
struct Footprint {
    double mx, my;
    Plane plane;
    bool nearestOnly;
    int x0, x1, y0, y1;
};

/// False where x reads nothing: seen edge-on, it receives nothing from ±d (the
/// factor |ng·d| is 0), and its crossings would run off to infinity.
bool footprint(const GatherLines& g, Vec3 x, Vec3 ng, Footprint& f) {
    const double nd = double(dot(ng, g.map.d));
    if (std::fabs(nd) < 1e-4) return false;
    double depth;
    g.map.toMap(x, f.mx, f.my, depth);
    const int n = g.map.n;
    const double delta = g.map.delta;
    // The line at offset (a, b) meets the plane n·(p - x) = 0 at depth
    // depth - (a n·u + b n·v) / n·d. A coplanar hit lies there up to the
    // fixed-point snap and float depths, plus, on a curved mesh, its sag under
    // the footprint; both grow as the plane turns edge-on.
    const double reach = std::max(double(g.radius), 0.75);
    f.plane = {depth, -double(dot(ng, g.map.u)) / nd, -double(dot(ng, g.map.v)) / nd,
               delta * (0.25 + reach) / std::max(std::fabs(nd), 0.05), ng};
    f.nearestOnly = g.radius <= 0.5f;
    if (f.nearestOnly) {
        // The nearest line alone: every lattice point but one is farther than 0.5.
        f.x0 = f.x1 = int(std::floor(f.mx + 0.5));
        f.y0 = f.y1 = int(std::floor(f.my + 0.5));
        if (f.x0 < 0 || f.y0 < 0 || f.x0 >= n || f.y0 >= n) return false;
    } else {
        f.x0 = std::max(0, int(std::ceil(f.mx - reach)));
        f.x1 = std::min(n - 1, int(std::floor(f.mx + reach)));
        f.y0 = std::max(0, int(std::ceil(f.my - reach)));
        f.y1 = std::min(n - 1, int(std::floor(f.my + reach)));
    }
    return f.x0 <= f.x1 && f.y0 <= f.y1;
}

}  // namespace

void gatherAtPoint(const GatherLines& g, const LineIndex& lines, size_t begin, size_t end, Vec3 x, Vec3 ng,
                   PointGather& acc) {
    Footprint f;
    if (begin >= end || !footprint(g, x, ng, f)) return;
    const size_t n = size_t(g.map.n);
    const int firstRow = int(begin / n), lastRow = int((end - 1) / n);
    const double delta = g.map.delta;
    const double r2 = double(g.radius) * double(g.radius);
    // Row-major over the footprint, as from the whole map at once: the sums
    // and the nearest line come out the same whatever the stretches.
    for (int py = std::max(f.y0, firstRow), y1 = std::min(f.y1, lastRow); py <= y1; ++py) {
        const int xs = py == firstRow ? int(begin % n) : 0, xe = py == lastRow ? int((end - 1) % n) : int(n) - 1;
        for (int px = std::max(f.x0, xs), x1 = std::min(f.x1, xe); px <= x1; ++px) {
            const double ox = double(px) - f.mx, oy = double(py) - f.my;
            if (f.nearestOnly) {
                LineSample s = sampleLine(lines, g, px, py, ox * delta, oy * delta, f.plane);
                if (s.valid) acc.minus = s.minus, acc.plus = s.plus, acc.lines = 1;
                continue;
            }
            const double d2 = ox * ox + oy * oy;
            if (d2 > r2 && d2 >= acc.nearestD2) continue;
            LineSample s = sampleLine(lines, g, px, py, ox * delta, oy * delta, f.plane);
            if (!s.valid) continue;
            if (d2 <= r2) {
                acc.minus += s.minus;
                acc.plus += s.plus;
                ++acc.lines;
            } else if (d2 < acc.nearestD2) {
                acc.nearestMinus = s.minus;
                acc.nearestPlus = s.plus;
                acc.nearest = true;
                acc.nearestD2 = d2;
            }
        }
    }
}

PointIncoming gatheredAt(const GatherLines& g, Vec3 ng, const PointGather& acc) {
    PointIncoming out{acc.minus, acc.plus, acc.lines};
    if (out.lines == 0 && acc.nearest) out = {acc.nearestMinus, acc.nearestPlus, 1};
    if (out.lines == 0) return out;
    const double nd = double(dot(ng, g.map.d));
    const float w = float(std::fabs(nd)) / float(out.lines);
    out.minus *= w;
    out.plus *= w;
    return out;
}

std::vector<PointGathers::Point>& PointGathers::points(size_t count) {
    m_points.resize(count);
    return m_points;
}

size_t PointGathers::bytes() const {
    return m_points.capacity() * sizeof(Point) + m_gathers.capacity() * sizeof(PointGather) +
           (m_order.capacity() + m_rowStart.capacity()) * sizeof(uint32_t) +
           (m_firstRow.capacity() + m_lastRow.capacity()) * sizeof(int);
}

void PointGathers::begin(const GatherLines& g) {
    m_g = &g;
    m_gathers.resize(m_points.size());  // set by the first visit
    m_bucketed = false;
    m_seconds = 0;
}

void PointGathers::bucket() {
    // The points by their first row (counting sort), so that a stretch visits
    // only those that may read it.
    const size_t count = m_points.size();
    m_firstRow.resize(count);
    m_lastRow.resize(count);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            m_gathers[i] = PointGather();
            Footprint f;
            const bool reads = footprint(*m_g, m_points[i].x, m_points[i].ng, f);
            m_firstRow[i] = reads ? f.y0 : -1;
            m_lastRow[i] = reads ? f.y1 : -1;
        }
    });
    const int n = m_g->map.n;
    m_rowStart.assign(size_t(n) + 2, 0);
    m_maxRows = 0;
    for (size_t i = 0; i < count; ++i)
        if (m_firstRow[i] >= 0) {
            ++m_rowStart[size_t(m_firstRow[i]) + 2];
            m_maxRows = std::max(m_maxRows, m_lastRow[i] - m_firstRow[i] + 1);
        }
    for (int y = 0; y < n; ++y) m_rowStart[size_t(y) + 2] += m_rowStart[size_t(y) + 1];
    m_order.resize(m_rowStart[size_t(n) + 1]);
    for (size_t i = 0; i < count; ++i)
        if (m_firstRow[i] >= 0) m_order[m_rowStart[size_t(m_firstRow[i]) + 1]++] = uint32_t(i);
    // m_rowStart[y] is now where row y's points start.
    m_bucketed = true;
}

void PointGathers::visit(const LineIndex& lines, size_t begin, size_t end) {
    auto t0 = std::chrono::steady_clock::now();
    const size_t n = size_t(m_g->map.n);
    if (!m_bucketed && begin == 0 && end == n * n) {
        // The whole map at once (ordinary scenes): every point, once.
        const size_t count = m_points.size();
        tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 256), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                m_gathers[i] = PointGather();
                gatherAtPoint(*m_g, lines, begin, end, m_points[i].x, m_points[i].ng, m_gathers[i]);
            }
        });
    } else if (begin < end) {
        if (!m_bucketed) bucket();
        const int firstRow = int(begin / n), lastRow = int((end - 1) / n);
        const size_t lo = m_rowStart[size_t(std::max(0, firstRow - m_maxRows + 1))];
        const size_t hi = m_rowStart[size_t(lastRow) + 1];
        tbb::parallel_for(tbb::blocked_range<size_t>(lo, hi, 256), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t k = r.begin(); k != r.end(); ++k) {
                const uint32_t i = m_order[k];
                if (m_lastRow[i] < firstRow) continue;
                gatherAtPoint(*m_g, lines, begin, end, m_points[i].x, m_points[i].ng, m_gathers[i]);
            }
        });
    }
    m_seconds += secondsSince(t0);
}

float gatherRadius(float radius0, int64_t n) {
    return radius0 * float(std::pow(1.0 + double(n) / 64.0, -1.0 / 6.0));
}

}  // namespace rb
