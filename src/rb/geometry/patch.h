#pragma once
// A patch is the finite element of stochastic iteration: a planar triangle with
// one material. Radiance is constant over a patch in any given direction
// (SK98 §5), so the patch is also the unit of per-patch state.

#include "rb/core/vec.h"

#include <cstdint>
#include <vector>

namespace rb {

struct Patch {
    Vec3 p[3];          ///< vertices, counter-clockwise seen from the front
    Vec3 n[3];          ///< unit vertex shading normals (the geometric normal for flat meshes)
    Vec3 ng;            ///< unit geometric normal, normalize((p1-p0) x (p2-p0)); emitters emit into its side
    float area = 0;     ///< m^2 (or scene units^2)
    uint32_t material = 0;  ///< index into Scene::materials
    uint32_t object = 0;    ///< index into Scene::objects, for per-object statistics

    Vec3 centroid() const { return (p[0] + p[1] + p[2]) * (1.0f / 3.0f); }
    /// Point at barycentrics b = (b1, b2): (1-b1-b2) p0 + b1 p1 + b2 p2.
    Vec3 point(Vec2 b) const { return p[0] * (1 - b.x - b.y) + p[1] * b.x + p[2] * b.y; }
    /// Interpolated unit shading normal at barycentrics b.
    Vec3 shadingNormal(Vec2 b) const { return normalize(n[0] * (1 - b.x - b.y) + n[1] * b.x + n[2] * b.y); }
};

/// Builds a flat patch (shading normals = geometric normal). Returns area 0 for
/// degenerate triangles; callers drop those.
Patch makeFlatPatch(Vec3 a, Vec3 b, Vec3 c, uint32_t material, uint32_t object);

}  // namespace rb
