#pragma once
// Per-point gather (docs/algorithms.md, "Per-point gather"): the radiance that
// arrives at an eye sample's visible point x along ±d, read from the global
// lines of this iteration's visibility map that pass near x, instead of the
// average I_i over x's whole patch.
//
// A line through lattice point k crosses x's tangent plane at x_k, within the
// gather radius of x (measured in the map plane). Its hit on x's own surface is
// the hit nearest x_k in depth whose patch faces like x's; the hits before and
// after it on the line are what x_k sees along -d and +d. Averaged over the
// iteration's random rotation and shift, the line estimate is the incoming
// radiance averaged over the footprint of the gather disk on the surface: the
// image resolves indirect light at the map's resolution, not the patches'.
//
// Lines whose crossing x_k is not on x's surface (past an edge, or inside an
// occluder that stands on it) are left out; the rest are averaged. If none is
// left, the caller falls back to the patch average.
//
// The exact engine may keep only a stretch of the map's lines at a time
// (LineVisitor), so a point reads its lines stretch by stretch into a
// PointGather: in the same order as from the whole map at once, so with the
// same bits.

#include "rb/core/rgb.h"
#include "rb/transport/bundle/patch_state.h"
#include "rb/transport/bundle/visibility_engine.h"
#include "rb/transport/bundle/visibility_map.h"

#include <vector>

namespace rb {

/// Radiance arriving at x from ωi = -d (sent along +d by the line's previous
/// hit) and from ωi = +d, each already multiplied by |ng·d| like I_i, so that
/// it replaces I_i(∓d) in the image estimate.
struct PointIncoming {
    Rgb minus, plus;
    int lines = 0;  ///< lines averaged; 0 = none usable (use the patch average)
};

/// One iteration's map and how the eye reads its lines.
struct GatherLines {
    const MapFrame& map;
    const PatchGeometry& geometry;
    const PatchRadiance& radiance;  ///< L(±d) that the transfer reads
    Rgb environment;
    float radius;                   ///< in map pixels (gatherRadius())
};

/// What a point has read so far of the lines near it.
struct PointGather {
    Rgb minus, plus;                ///< sums over the lines within the radius
    Rgb nearestMinus, nearestPlus;  ///< the nearest line beyond it, in case none is within
    double nearestD2 = 1e30;
    int lines = 0;
    bool nearest = false;
};

/// Reads, of the lines within g.radius map pixels of x's projection (and the
/// nearest one, in case none is that close), those of the lattice points
/// [begin, end) of `lines` (LineVisitor) into acc. ng: the geometric normal
/// of x's patch.
void gatherAtPoint(const GatherLines& g, const LineIndex& lines, size_t begin, size_t end, Vec3 x, Vec3 ng,
                   PointGather& acc);

/// The point's incoming radiance once acc has read the whole map.
PointIncoming gatheredAt(const GatherLines& g, Vec3 ng, const PointGather& acc);

/// The gathers at many points through one transfer: shown each stretch of
/// the map's lines, it updates the points whose lines lie in it (in
/// parallel, each point by one task: deterministic).
class PointGathers final : public LineVisitor {
public:
    struct Point {
        Vec3 x, ng;  ///< ng = 0: no point (nothing is read)
    };
    /// The points of the next gathers, `count` of them, for the caller to set,
    /// every one (Point(): no point); their storage is kept from gather to gather.
    std::vector<Point>& points(size_t count);
    /// Starts the gathers at points() along g's map; g must outlive the
    /// transfer, which must show it every stretch of the map.
    void begin(const GatherLines& g);
    void visit(const LineIndex& lines, size_t begin, size_t end) override;
    PointIncoming result(size_t i) const { return gatheredAt(*m_g, m_points[i].ng, m_gathers[i]); }
    /// Bytes per point held during a transfer.
    static constexpr size_t kBytesPerPoint = sizeof(Point) + sizeof(PointGather) + sizeof(uint32_t) + 2 * sizeof(int);
    /// Seconds spent in visit() since begin().
    double seconds() const { return m_seconds; }
    size_t bytes() const;

private:
    /// Before the first of several stretches: which rows each point reads.
    void bucket();

    const GatherLines* m_g = nullptr;
    bool m_bucketed = false;
    std::vector<Point> m_points;
    std::vector<PointGather> m_gathers;
    std::vector<uint32_t> m_order;     ///< points by the first map row they read
    std::vector<uint32_t> m_rowStart;  ///< m_order[m_rowStart[y] ...]: those whose first row is y
    std::vector<int> m_firstRow, m_lastRow;  ///< per point: the map rows it reads (-1: none)
    int m_maxRows = 0;                 ///< the most rows one point reads
    double m_seconds = 0;
};

/// The gather radius of estimate n (0-based): radius0 · (1 + n/64)^(-1/6), so
/// that its width shrinks with the iterations as progressive photon mapping's
/// does (r² ∝ n^(-1/3)) and the smoothing bias vanishes in the average; it
/// stops at the nearest line (see docs/algorithms.md for what remains).
float gatherRadius(float radius0, int64_t n);

}  // namespace rb
