#include "rb/scene/scene_hash.h"

#include "rb/scene/scene.h"

#include <cstdio>
#include <cstring>
#include <string_view>

namespace rb {

namespace {

class Fnv1a {
public:
    void bytes(const void* data, size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < n; ++i) m_h = (m_h ^ p[i]) * 0x100000001b3ull;
    }
    void text(std::string_view s) {
        uint64_t n = s.size();
        bytes(&n, sizeof n);  // the length first, so "ab"+"c" differs from "a"+"bc"
        bytes(s.data(), s.size());
    }
    template <class T> void value(const T& v) { bytes(&v, sizeof v); }
    void vec(Vec3 v) { value(v.x), value(v.y), value(v.z); }
    void rgb(Rgb c) { value(c.r), value(c.g), value(c.b); }
    uint64_t result() const { return m_h; }

private:
    uint64_t m_h = 0xcbf29ce484222325ull;
};

}  // namespace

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
