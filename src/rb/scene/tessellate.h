#pragma once
// Tessellation into planar triangular patches (SK98 §5: finite elements; docs/algorithms.md):
// fan-triangulate every face, drop degenerate triangles, then optionally
// subdivide each triangle uniformly into k² sub-triangles.

#include "rb/geometry/patch.h"
#include "rb/scene/scene_desc.h"

#include <cstddef>
#include <vector>

namespace rb {

/// A triangle of the input, before subdivision.
struct InputTriangle {
    Vec3 p[3];
    Vec3 n[3];           ///< unit shading normals (ng for flat faces)
    bool smooth = false; ///< true when the normals came from the mesh
    uint32_t material = 0;
    uint32_t object = 0;
    float longestEdge() const;
};

/// Fan-triangulates every face of every mesh (object i = mesh i); degenerate
/// triangles (zero or sliver area, non-finite vertices) are dropped.
std::vector<InputTriangle> triangulate(const SceneDesc& desc);

/// Subdivision factor k = ceil(longest edge / maxEdge) (1 when maxEdge <= 0).
int subdivisionFactor(const InputTriangle& t, float maxEdge);
/// Number of patches subdivide() makes: Σ k².
size_t countPatches(const std::vector<InputTriangle>& tris, float maxEdge);
/// Edge bound that makes about `target` patches, found by bisection on the
/// (monotone, step-shaped) countPatches(). 0 when the input already has at
/// least `target` triangles (no subdivision).
float maxEdgeForTarget(const std::vector<InputTriangle>& tris, size_t target);

/// Splits each triangle into k² patches on the regular barycentric grid, so
/// every patch edge is at most maxEdge; shading normals are interpolated.
std::vector<Patch> subdivide(const std::vector<InputTriangle>& tris, float maxEdge);

}  // namespace rb
