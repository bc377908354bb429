#pragma once
// 64-bit FNV-1a, the one byte hash of the project: the scene's fingerprint
// (scene/scene_hash.h) and a checkpoint's checksum (render/checkpoint.h). It
// finds accidents (another scene, a damaged file), not attacks.

#include "rb/core/rgb.h"
#include "rb/core/vec.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace rb {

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

}  // namespace rb
