#include "rb/geometry/patch.h"

namespace rb {

Patch makeFlatPatch(Vec3 a, Vec3 b, Vec3 c, uint32_t material, uint32_t object) {
    Patch patch;
    patch.p[0] = a;
    patch.p[1] = b;
    patch.p[2] = c;
    Vec3 n = cross(b - a, c - a);
    float len = length(n);
    patch.area = 0.5f * len;
    patch.ng = len > 0 ? n / len : Vec3(0, 0, 1);
    patch.n[0] = patch.n[1] = patch.n[2] = patch.ng;
    patch.material = material;
    patch.object = object;
    return patch;
}

}  // namespace rb
