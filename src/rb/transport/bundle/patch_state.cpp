#include "rb/transport/bundle/patch_state.h"

#include "rb/core/check.h"
#include "rb/transport/bundle/visibility_engine.h"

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
    double total = 0;
    for (const Patch& p : patches) total += double(p.area);
    const double most = total / double(kAreaChunks);
    g.chunkStart.push_back(0);
    double area = 0;
    for (size_t i = 0; i < patches.size(); ++i) {
        area += double(patches[i].area);
        if (i + 1 - g.chunkStart.back() == kPatchChunk || area >= most || i + 1 == patches.size()) {
            g.chunkStart.push_back(uint32_t(i + 1));
            area = 0;
        }
    }
    return g;
}

}  // namespace rb
