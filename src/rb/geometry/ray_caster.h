#pragma once
// Closest-hit and occlusion queries over all patches, through Embree 3. This is
// the only file family that includes rtcore.h.

#include "rb/geometry/camera.h"
#include "rb/geometry/patch.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <span>

namespace rb {

struct Hit {
    uint32_t patch = 0;   ///< index into the patch array the caster was built from
    float t = 0;          ///< distance along the (unit) ray direction
    Vec2 bary;            ///< barycentrics (b1, b2) as in Patch::point
};

class RayCaster {
public:
    /// Builds the BVH; the patch array must outlive the caster and stay as it is:
    /// Embree reads its vertices in place.
    explicit RayCaster(std::span<const Patch> patches);
    ~RayCaster();
    RayCaster(const RayCaster&) = delete;
    RayCaster& operator=(const RayCaster&) = delete;

    std::optional<Hit> intersect(const Ray& ray) const;
    bool occluded(const Ray& ray) const;

    /// How a batch of rays is traced. Coherent: rays of neighbouring origins
    /// and directions (camera rays through adjacent pixels, shadow rays from
    /// adjacent points to a small light), which Embree traces together as
    /// packets; the hits are those of the single-ray queries.
    enum class Coherence { Incoherent, Coherent };
    /// hits[i] = intersect(rays[i]) for every i; the spans have one size.
    void intersect(std::span<const Ray> rays, std::span<std::optional<Hit>> hits, Coherence coherence) const;
    /// blocked[i] = occluded(rays[i]) for every i; the spans have one size.
    void occluded(std::span<const Ray> rays, std::span<uint8_t> blocked, Coherence coherence) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// Offset scale for a point: relative to its largest coordinate, with an
/// absolute floor of kRayEpsilon for scenes whose coordinates are below 1.
///
/// 1e-4 relative is ~800 float ulps (2^-23 ≈ 1.2e-7) of the coordinate
/// magnitude, far above the few-ulp error of a hit point rebuilt from
/// barycentrics or from o + t·d (for t up to ~100·|p|), and still invisible:
/// 0.05 mm in the 556 mm Cornell box, 0.1 mm in a metre-sized room.
inline constexpr float kRayEpsilon = 1e-4f;

inline float offsetScale(Vec3 p) { return kRayEpsilon * std::max(1.0f, maxAbsComponent(p)); }

/// p pushed off its surface (normal n) towards the side `towards` points to.
inline Vec3 offsetPoint(Vec3 p, Vec3 n, Vec3 towards) {
    float side = dot(towards, n) >= 0 ? 1.0f : -1.0f;
    return p + n * (side * offsetScale(p));
}

// The spawns are inline, as Camera::generateRay is: called across files,
// each returned its Ray through memory, and the copy into the caller's
// batch waited on those narrow stores (store-to-load forwarding: about
// half of spawnRayTo's time in the eye's direct light, docs/performance.md).

/// Ray leaving surface point p (geometric normal ng) in direction d, with its
/// origin pushed off the surface to the side d goes to, so that it cannot hit
/// the patch it starts on. The offset scales with |p|, so it is robust for
/// scenes in millimetres and in metres alike.
inline Ray spawnRay(Vec3 p, Vec3 ng, Vec3 d) {
    // Moving the origin off the plane to d's side means the ray can only move
    // away from the plane, so tMin = 0 cannot produce a self-hit, even at grazing
    // angles where a tMin offset along d would not help.
    return Ray{offsetPoint(p, ng, d), d, 0.0f, INFINITY};
}

/// Shadow ray from surface point p to point q (itself on a surface with normal
/// nq, or nq = 0 for a point in free space such as the pinhole). tMax stops
/// short of q's surface.
inline Ray spawnRayTo(Vec3 p, Vec3 ng, Vec3 q, Vec3 nq) {
    Vec3 o = offsetPoint(p, ng, q - p);
    // The target is pulled off its own surface towards the origin's side, so
    // the segment's two ends lie strictly in front of both surfaces.
    Vec3 target = lengthSquared(nq) > 0 ? offsetPoint(q, nq, o - q) : q;
    Vec3 d = target - o;
    float dist = length(d);
    if (!(dist > 0)) return Ray{o, ng, 0.0f, 0.0f};  // coincident ends: nothing can block
    // A relative shortening on top, so rounding in t cannot reach q's surface.
    return Ray{o, d / dist, 0.0f, dist * (1.0f - kRayEpsilon)};
}

/// `ray` ending short of distance t by the same relative margin as
/// spawnRayTo's segments: an occlusion test of what lies before a hit at t.
inline Ray stopShortOf(const Ray& ray, float t) { return Ray{ray.o, ray.d, ray.tMin, t * (1.0f - kRayEpsilon)}; }

}  // namespace rb
