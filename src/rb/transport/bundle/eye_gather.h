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

#include "rb/core/rgb.h"
#include "rb/transport/bundle/patch_state.h"
#include "rb/transport/bundle/visibility_engine.h"
#include "rb/transport/bundle/visibility_map.h"

namespace rb {

/// Radiance arriving at x from ωi = -d (sent along +d by the line's previous
/// hit) and from ωi = +d, each already multiplied by |ng·d| like I_i, so that
/// it replaces I_i(∓d) in the image estimate.
struct PointIncoming {
    Rgb minus, plus;
    int lines = 0;  ///< lines averaged; 0 = none usable (use the patch average)
};

/// One iteration's lines and how the eye reads them.
struct GatherLines {
    const LineIndex& lines;
    const MapFrame& map;
    const PatchGeometry& geometry;
    const PatchRadiance& radiance;  ///< L(±d) that the transfer read
    Rgb environment;
    float radius;                   ///< in map pixels (gatherRadius())
};

/// The lines within g.radius map pixels of x's projection, or the nearest one
/// when none is that close. ng: the geometric normal of x's patch.
PointIncoming gatherAtPoint(const GatherLines& g, Vec3 x, Vec3 ng);

/// The gather radius of estimate n (0-based): radius0 · (1 + n/64)^(-1/6), so
/// that its width shrinks with the iterations as progressive photon mapping's
/// does (r² ∝ n^(-1/3)) and the smoothing bias vanishes in the average; it
/// stops at the nearest line (see docs/algorithms.md for what remains).
float gatherRadius(float radius0, int64_t n);

}  // namespace rb
