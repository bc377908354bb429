#include "rb/transport/light/splat.h"

#include <algorithm>
#include <cmath>

namespace rb {

std::optional<Splat> splatToEye(const Scene& scene, const LightVertex& v) {
    const Camera& camera = scene.camera();
    std::optional<Vec2> raster = camera.project(v.p);
    if (!raster) return std::nullopt;
    Vec3 toEye = camera.position() - v.p;
    float dist2 = lengthSquared(toEye);
    if (!(dist2 > 0)) return std::nullopt;
    toEye = toEye / std::sqrt(dist2);
    Vec3 fromEye = -toEye;
    float cosCam = dot(fromEye, camera.forward());
    float we = camera.importance(fromEye);
    if (!(cosCam > 0) || !(we > 0)) return std::nullopt;

    // Adjoint BSDF: wo = toward the light side, wi = toward the eye [light_vertex.h].
    Rgb f = v.bsdf->eval(v.frame.toLocal(toEye), v.localArrive(), TransportMode::Importance);
    if (f.isBlack()) return std::nullopt;
    float cosX = std::fabs(dot(toEye, v.ns)) * shadingCorrection(v, toEye);
    if (!(cosX > 0)) return std::nullopt;
    if (scene.rays().occluded(spawnRayTo(v.p, v.ng, camera.position(), Vec3(0, 0, 0)))) return std::nullopt;

    int x = std::min(int(raster->x), camera.width() - 1);
    int y = std::min(int(raster->y), camera.height() - 1);
    Rgb value = v.power * f * (cosX * cosCam * we / dist2);
    return Splat{uint32_t(y) * uint32_t(camera.width()) + uint32_t(x), value};
}

}  // namespace rb
