#include "rb/scene/scene_hash.h"

#include "rb/core/fnv1a.h"
#include "rb/scene/scene.h"

#include <cstdio>

namespace rb {

uint64_t sceneHash(const Scene& scene) {
    Fnv1a h;
    // Field by field rather than whole structs: padding bytes are not data.
    h.value(uint64_t(scene.patches().size()));
    for (const Patch& p : scene.patches()) {
        for (int k = 0; k < 3; ++k) h.vec(p.p[k]), h.vec(p.n[k]);
        h.vec(p.ng);
        h.value(p.area);
        h.value(p.material);
    }
    h.value(uint64_t(scene.materials().size()));
    for (const Material& m : scene.materials()) {
        h.text(m.name);
        h.rgb(m.emission);
        h.text(m.bsdf ? m.bsdf->describe() : std::string());
    }
    const CameraDesc& c = scene.camera().desc();
    h.vec(c.position), h.vec(c.lookAt), h.vec(c.up);
    h.value(c.vfovDegrees);
    h.value(c.width), h.value(c.height);
    h.rgb(scene.environment());
    return h.result();
}

std::string sceneHashHex(const Scene& scene) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", (unsigned long long)sceneHash(scene));
    return text;
}

}  // namespace rb
