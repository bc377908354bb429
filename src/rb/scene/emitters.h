#pragma once
// Sampling points on the area emitters, with probability proportional to each
// emitting patch's power (luminance of π Le A), uniform within the patch.

#include "rb/core/rgb.h"
#include "rb/core/vec.h"
#include "rb/geometry/patch.h"
#include "rb/sampling/rng.h"

#include <cstdint>
#include <vector>

namespace rb {

struct Material;

struct EmitterSample {
    uint32_t patch = 0;
    Vec3 p;           ///< point on the emitter
    Vec3 n;           ///< its geometric normal (emission side)
    Rgb Le;           ///< radiance emitted from the front side
    float pdfA = 0;   ///< area density of choosing p (patch choice × 1/area)
};

class EmitterSampler {
public:
    EmitterSampler() = default;
    EmitterSampler(const std::vector<Patch>& patches, const std::vector<Material>& materials);

    bool empty() const { return m_patches.empty(); }
    /// u1 picks the patch, u2 the point on it.
    EmitterSample sample(float u1, Vec2 u2) const;
    /// Area density sample() has at a point on emitting patch `patch` (0 for non-emitters).
    float pdfA(uint32_t patch) const;
    Rgb totalPower() const { return m_totalPower; }
    /// Emitting patch indices, in increasing order.
    const std::vector<uint32_t>& patchIndices() const { return m_patches; }

private:
    std::vector<uint32_t> m_patches;   // global ids of emitting patches
    std::vector<Patch> m_geometry;     // copies of those patches, so the sampler is self-contained
    std::vector<float> m_cdf;           // over m_patches, last entry 1
    std::vector<float> m_pdfAByPatch;   // indexed by global patch id
    std::vector<Rgb> m_Le;              // per m_patches entry
    Rgb m_totalPower;
};

/// One point on the emitters as seen from a surface point: the shared step of
/// next-event estimation (the path tracer's and the ray-bundle method's).
struct EmitterConnection {
    Vec3 wi;             ///< unit direction from the surface point to the emitter point
    Rgb Le;              ///< radiance arriving along -wi (front side only)
    float dist2 = 0;
    float pdfW = 0;      ///< solid-angle density: pdfA · d² / cos θ_light
    EmitterSample sample;
    bool valid() const { return pdfW > 0; }
};

/// Samples a point on `sampler`'s emitters as seen from p and converts its area
/// density to solid angle; invalid (pdfW = 0) when the point shows its back or
/// coincides with p. Visibility is not tested: the caller traces the shadow
/// ray where the BSDF may be nonzero.
EmitterConnection connectToEmitter(const EmitterSampler& sampler, Vec3 p, float uPatch, Vec2 uPoint);
inline EmitterConnection connectToEmitter(const EmitterSampler& sampler, Vec3 p, Rng& rng) {
    float uPatch = rng.next1D();
    Vec2 uPoint = rng.next2D();
    return connectToEmitter(sampler, p, uPatch, uPoint);
}

}  // namespace rb
