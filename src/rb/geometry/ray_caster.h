#pragma once
// Closest-hit and occlusion queries over all patches, through Embree 3. This is
// the only file family that includes rtcore.h.

#include "rb/geometry/camera.h"
#include "rb/geometry/patch.h"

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

/// Ray leaving surface point p (geometric normal ng) in direction d, with its
/// origin pushed off the surface to the side d goes to, so that it cannot hit
/// the patch it starts on. The offset scales with |p|, so it is robust for
/// scenes in millimetres and in metres alike.
Ray spawnRay(Vec3 p, Vec3 ng, Vec3 d);
/// Shadow ray from surface point p to point q (itself on a surface with normal
/// nq, or nq = 0 for a point in free space such as the pinhole). tMax stops
/// short of q's surface.
Ray spawnRayTo(Vec3 p, Vec3 ng, Vec3 q, Vec3 nq);
/// `ray` ending short of distance t by the same relative margin as
/// spawnRayTo's segments: an occlusion test of what lies before a hit at t.
Ray stopShortOf(const Ray& ray, float t);

}  // namespace rb
