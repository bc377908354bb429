#pragma once
// Haines' sphere-flake (Standard Procedural Databases, "balls"): a sphere with
// nine children a third of its radius touching it, six around its equator and
// three on top, each child with its own nine children arranged around the
// direction away from its parent, recursively. The paper's second test scene
// [SK98 §7] is a golden sphere-flake of 56745 patches.

#include "rb/scene/scene_desc.h"

#include <vector>

namespace rb {

struct SphereFlakeParams {
    int depth = 3;              ///< recursion levels below the root: 1 + 9 + ... + 9^depth spheres
    float radius = 1;           ///< root sphere radius
    float ratio = 1.0f / 3;     ///< child radius / parent radius
    /// Icosphere subdivision level per recursion level (root first); the last
    /// entry repeats for deeper levels. 4,3,2,0 makes 57140 triangles at depth 3.
    std::vector<int> levels = {4, 3, 2, 0};
    /// Where the flake stands: x, z of the root's centre and y of its lowest point.
    Vec3 base;
};

/// Number of spheres: Σ_{l=0}^{depth} 9^l.
size_t sphereFlakeSpheres(int depth);
/// Number of triangles the flake tessellates into: Σ_l 9^l · 20·4^levels[l].
size_t sphereFlakeTriangles(const SphereFlakeParams& p);
/// All spheres as one mesh with smooth (radial) normals, fronts outward.
MeshDesc makeSphereFlake(uint32_t material, const SphereFlakeParams& p);

}  // namespace rb
