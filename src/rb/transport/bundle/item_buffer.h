#pragma once
// The item buffer [SK98 §5, "Phong interpolation"]: what each pixel sample
// sees, computed with primary rays and reused by the iterations' image
// estimates. A layer may be traced again at fresh sub-pixel points (retrace),
// so that a long run's antialiasing is not that of a fixed few points.

#include "rb/core/vec.h"
#include "rb/scene/scene.h"

#include <cstdint>
#include <vector>

namespace rb {

struct ItemSample {
    uint32_t patch;   ///< kNoPatch where the ray leaves the scene
    Vec3 normal;      ///< unit shading normal at the hit
    Vec3 toEye;       ///< unit direction from the hit to the eye (= -ray direction)
    Vec2 bary;        ///< barycentrics of the hit on the patch
    /// The side of the shading frame the eye is on (computed, not kept: 4 of
    /// a sample's 36 bytes, which a million samples take).
    float cosEye() const { return dot(normal, toEye); }
};

struct ItemBuffer {
    int width = 0, height = 0, samplesPerPixel = 0;
    /// Sample-major: samples[s * pixels + pixel], so one iteration that uses one
    /// sample per pixel reads a contiguous layer.
    std::vector<ItemSample> samples;
    /// Each sample's cell of the k×k grid (0 when not a square), indexed as
    /// samples: a retrace keeps it, so every pixel keeps one sample per cell.
    std::vector<uint8_t> strata;

    size_t pixels() const { return size_t(width) * size_t(height); }
    const ItemSample& at(int s, size_t pixel) const { return samples[size_t(s) * pixels() + pixel]; }

    /// samplesPerPixel jittered samples per pixel (stratified on a k×k grid when
    /// samplesPerPixel = k², the strata in a random order per pixel), from
    /// Rng(seed, stream per row): deterministic.
    static ItemBuffer build(const Scene& scene, int samplesPerPixel, uint64_t seed);
    /// Traces layer `layer` again: each pixel's sample at a fresh uniform point
    /// of its cell, from Rng(seed, streams::itemBufferRetrace(retrace, row)), so
    /// the result depends on (seed, layer, retrace) alone, not on the retraces
    /// before it or on the thread count.
    void retrace(const Scene& scene, int layer, uint64_t retrace, uint64_t seed);
};

}  // namespace rb
