#include "rb/transport/bundle/patch_state.h"

#include "rb/core/check.h"

namespace rb {

PatchGeometry PatchGeometry::build(std::span<const Patch> patches) {
    PatchGeometry g;
    g.patches = patches;
    g.normals.reserve(patches.size());
    g.invArea.reserve(patches.size());
    g.material.reserve(patches.size());
    Bounds3 bounds;
    for (const Patch& p : patches) {
        RB_CHECK(p.area > 0);
        g.normals.push_back(p.ng);
        g.invArea.push_back(1.0f / p.area);
        g.material.push_back(p.material);
        for (const Vec3& v : p.p) bounds.extend(v);
    }
    if (!bounds.empty()) {
        g.center = bounds.center();
        g.radius = bounds.boundingRadius();
    }
    return g;
}

}  // namespace rb
