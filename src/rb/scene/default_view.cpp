#include "rb/scene/default_view.h"

#include "rb/core/math.h"
#include "rb/geometry/ray_caster.h"

#include <algorithm>
#include <cmath>

namespace rb {

CameraDesc axisView(const Bounds3& bounds, int axis) {
    static const std::array<Vec3, 6> kDirs = {Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1, 0, 0),
                                              Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)};
    CameraDesc c;
    c.vfovDegrees = 40.0f;
    const Vec3 centre = bounds.center();
    const float r = std::max(bounds.boundingRadius(), 1e-6f);
    // The bounding sphere touches the frustum when distance = r / sin(vfov/2).
    const float dist = r / std::sin(0.5f * c.vfovDegrees * kPi / 180.0f);
    const Vec3 d = kDirs.at(size_t(axis));
    c.position = centre + d * dist;
    c.lookAt = centre;
    c.up = axis == 4 ? Vec3(0, 0, -1) : axis == 5 ? Vec3(0, 0, 1) : Vec3(0, 1, 0);
    c.width = c.height = 256;
    return c;
}

namespace {

// 16 points of a (0,2)-net in base 2 (Hammersley), for the emitter points:
// spread over the emitters without a generator that would need a stream.
Vec2 hammersley(uint32_t i, uint32_t n) {
    uint32_t bits = i;
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return {(float(i) + 0.5f) / float(n), float(bits) * 2.3283064365386963e-10f};
}

bool lit(const Scene& scene, Vec3 p, Vec3 ng) {
    constexpr uint32_t kPoints = 16;
    for (uint32_t i = 0; i < kPoints; ++i) {
        const Vec2 u = hammersley(i, kPoints);
        const EmitterConnection c = connectToEmitter(scene.emitters(), p, u.x, hammersley((i * 7 + 3) % kPoints, kPoints));
        if (!c.valid() || dot(c.wi, ng) <= 0) continue;
        if (!scene.rays().occluded(spawnRayTo(p, ng, c.sample.p, c.sample.n))) return true;
    }
    return false;
}

}  // namespace

double litFrontFraction(const Scene& scene, const CameraDesc& view) {
    constexpr int kGrid = 48;
    CameraDesc grid = view;
    grid.width = grid.height = kGrid;
    const Camera camera(grid);
    const bool hasEmitters = !scene.emitters().empty();
    int count = 0;
    for (int y = 0; y < kGrid; ++y)
        for (int x = 0; x < kGrid; ++x) {
            const Ray ray = camera.generateRay(Vec2(float(x) + 0.5f, float(y) + 0.5f));
            const std::optional<Hit> hit = scene.rays().intersect(ray);
            if (!hit) continue;
            const Patch& patch = scene.patch(hit->patch);
            if (dot(patch.ng, ray.d) >= 0) continue;   // its back
            const Vec3 p = patch.point(hit->bary);
            if (!hasEmitters || scene.materialOf(hit->patch).isEmitter() || lit(scene, p, patch.ng)) ++count;
        }
    return double(count) / double(kGrid * kGrid);
}

CameraDesc chooseDefaultView(const Scene& scene) {
    CameraDesc best = axisView(scene.bounds(), 0);
    double bestScore = litFrontFraction(scene, best);
    for (int axis = 1; axis < 6; ++axis) {
        const CameraDesc view = axisView(scene.bounds(), axis);
        const double score = litFrontFraction(scene, view);
        if (score > bestScore) best = view, bestScore = score;
    }
    return best;
}

}  // namespace rb
