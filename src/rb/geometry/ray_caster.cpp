#include "rb/geometry/ray_caster.h"

#include "rb/core/check.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>

namespace rb {

namespace {

// An Embree API error is a bug in how we drive Embree (bad buffer, use after
// release), never bad user input, so it aborts like RB_CHECK.
void embreeErrorFunction(void* /*userPtr*/, RTCError code, const char* message) {
    std::fprintf(stderr, "%s:%d: internal check failed: Embree error %d: %s\n", __FILE__, __LINE__,
                 int(code), message ? message : "(no message)");
    std::abort();
}

// Owning handles: each releases its Embree object exactly once.
struct DeviceHandle {
    RTCDevice device = nullptr;
    DeviceHandle() {
        device = rtcNewDevice(nullptr);
        // The error callback cannot be registered before the device exists, so a
        // failed creation is reported through rtcGetDeviceError(nullptr).
        if (!device) {
            std::fprintf(stderr, "%s:%d: internal check failed: rtcNewDevice failed (error %d)\n", __FILE__,
                         __LINE__, int(rtcGetDeviceError(nullptr)));
            std::abort();
        }
        rtcSetDeviceErrorFunction(device, embreeErrorFunction, nullptr);
    }
    ~DeviceHandle() { rtcReleaseDevice(device); }
    DeviceHandle(const DeviceHandle&) = delete;
    DeviceHandle& operator=(const DeviceHandle&) = delete;
};

struct SceneHandle {
    RTCScene scene = nullptr;
    explicit SceneHandle(RTCDevice device) : scene(rtcNewScene(device)) { RB_CHECK(scene != nullptr); }
    ~SceneHandle() { rtcReleaseScene(scene); }
    SceneHandle(const SceneHandle&) = delete;
    SceneHandle& operator=(const SceneHandle&) = delete;
};

/// Rays per Embree stream call: a stack buffer, enough for Embree to form
/// full packets of 16.
constexpr size_t kStream = 64;

RTCIntersectContext contextFor(RayCaster::Coherence coherence) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = coherence == RayCaster::Coherence::Coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                                                : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return context;
}

/// Writes `ray` into r in place: built in a temporary and copied, as a
/// stream's 64 rays were, the copy's wide loads waited on the narrow stores
/// just made (store-to-load forwarding), 15% of a camera retrace's time.
void setRtcRay(RTCRay& r, const Ray& ray) {
    r.org_x = ray.o.x;
    r.org_y = ray.o.y;
    r.org_z = ray.o.z;
    r.tnear = ray.tMin;
    r.dir_x = ray.d.x;
    r.dir_y = ray.d.y;
    r.dir_z = ray.d.z;
    r.time = 0.0f;
    r.tfar = ray.tMax;
    r.mask = 0xFFFFFFFFu;
    r.id = 0;
    r.flags = 0;
}

/// A closest-hit query of `ray`, no hit yet.
void setRtcRayHit(RTCRayHit& rayHit, const Ray& ray) {
    setRtcRay(rayHit.ray, ray);
    rayHit.hit.Ng_x = rayHit.hit.Ng_y = rayHit.hit.Ng_z = 0.0f;
    rayHit.hit.u = rayHit.hit.v = 0.0f;
    rayHit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rayHit.hit.primID = RTC_INVALID_GEOMETRY_ID;
    for (unsigned& id : rayHit.hit.instID) id = RTC_INVALID_GEOMETRY_ID;
}

/// `rays` in streams of kStream on the stack: each stream written by
/// `set(stream[i], ray)`, traced by `trace(stream, n)`, and its results
/// handed to `read(index in rays, ray)`.
template <class RtcRay, class Set, class Trace, class Read>
void inStreams(std::span<const Ray> rays, Set set, Trace trace, Read read) {
    alignas(16) RtcRay stream[kStream];
    for (size_t first = 0; first < rays.size(); first += kStream) {
        const size_t n = std::min(kStream, rays.size() - first);
        for (size_t i = 0; i < n; ++i) set(stream[i], rays[first + i]);
        trace(stream, n);
        for (size_t i = 0; i < n; ++i) read(first + i, stream[i]);
    }
}

}  // namespace

struct RayCaster::Impl {
    DeviceHandle device;
    SceneHandle scene{device.device};
    size_t patchCount = 0;

    std::optional<Hit> hitOf(const RTCRayHit& h) const {
        if (h.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
        RB_CHECK(h.hit.primID < patchCount);
        // Embree's hit point is (1-u-v) p0 + u p1 + v p2, which is Patch::point's (b1, b2).
        return Hit{h.hit.primID, h.ray.tfar, Vec2(h.hit.u, h.hit.v)};
    }
};

RayCaster::RayCaster(std::span<const Patch> patches) : m_impl(std::make_unique<Impl>()) {
    RTCScene scene = m_impl->scene.scene;
    m_impl->patchCount = patches.size();
    // ROBUST: watertight edge tests, so rays through shared edges and vertices of
    // the tessellation never slip between two patches [Embree 3 API, rtcSetSceneFlags].
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);

    if (!patches.empty()) {
        RB_CHECK(patches.size() <= size_t(0xFFFFFFF0u) / 8);
        RTCGeometry geom = rtcNewGeometry(m_impl->device.device, RTC_GEOMETRY_TYPE_TRIANGLE);
        RB_CHECK(geom != nullptr);
        rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
        // The patches' own vertices are Embree's vertex buffer, read in place:
        // patch i's p[k] is float3 number 8i + k of the array at a 12-byte
        // stride (a Patch is eight float3 long), and patch i is triangle
        // (8i, 8i+1, 8i+2), so primID == patch index. The buffer ends at the
        // last patch's p[2], whose 16-byte load stays inside that patch
        // [Embree 3 API, rtcSetSharedGeometryBuffer].
        static_assert(sizeof(Patch) == 8 * sizeof(Vec3) && offsetof(Patch, p) == 0);
        constexpr size_t kStride = sizeof(Patch) / sizeof(Vec3);
        rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, patches.data(), 0,
                                   sizeof(Vec3), kStride * (patches.size() - 1) + 3);
        auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), patches.size()));
        RB_CHECK(indices != nullptr);
        for (size_t i = 0; i < patches.size(); ++i)
            for (int k = 0; k < 3; ++k) indices[3 * i + size_t(k)] = uint32_t(kStride * i + size_t(k));
        rtcCommitGeometry(geom);
        rtcAttachGeometry(scene, geom);
        // The scene holds its own reference.
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene);
}

RayCaster::~RayCaster() = default;

std::optional<Hit> RayCaster::intersect(const Ray& ray) const {
    // Everything per query lives on this stack frame, so concurrent calls on a
    // committed scene share no mutable state.
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rayHit;
    setRtcRayHit(rayHit, ray);
    rtcIntersect1(m_impl->scene.scene, &context, &rayHit);
    return m_impl->hitOf(rayHit);
}

void RayCaster::intersect(std::span<const Ray> rays, std::span<std::optional<Hit>> hits, Coherence coherence) const {
    RB_CHECK(rays.size() == hits.size());
    if (rays.size() == 1) {  // the same hit without a stream's set-up
        hits[0] = intersect(rays[0]);
        return;
    }
    RTCIntersectContext context = contextFor(coherence);
    inStreams<RTCRayHit>(rays, setRtcRayHit, [&](RTCRayHit* stream, size_t n) {
        rtcIntersect1M(m_impl->scene.scene, &context, stream, unsigned(n), sizeof(RTCRayHit));
    }, [&](size_t i, const RTCRayHit& h) { hits[i] = m_impl->hitOf(h); });
}

void RayCaster::occluded(std::span<const Ray> rays, std::span<uint8_t> blocked, Coherence coherence) const {
    RB_CHECK(rays.size() == blocked.size());
    if (rays.size() == 1) {
        blocked[0] = occluded(rays[0]);
        return;
    }
    RTCIntersectContext context = contextFor(coherence);
    inStreams<RTCRay>(rays, setRtcRay, [&](RTCRay* stream, size_t n) {
        rtcOccluded1M(m_impl->scene.scene, &context, stream, unsigned(n), sizeof(RTCRay));
    }, [&](size_t i, const RTCRay& r) { blocked[i] = r.tfar < 0.0f; });
}

bool RayCaster::occluded(const Ray& ray) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r;
    setRtcRay(r, ray);
    rtcOccluded1(m_impl->scene.scene, &context, &r);
    // Embree marks an occluded ray by setting tfar to -inf.
    return r.tfar < 0.0f;
}

}  // namespace rb
