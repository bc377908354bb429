#pragma once
// The item buffer [SK98 §5, "Phong interpolation"]: what each pixel sample
// sees, computed once with primary rays, reused by every iteration's image
// estimate.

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
    float cosEye;     ///< dot(normal, toEye): the side of the shading frame the eye is on
};

struct ItemBuffer {
    int width = 0, height = 0, samplesPerPixel = 0;
    /// Sample-major: samples[s * pixels + pixel], so one iteration that uses one
    /// sample per pixel reads a contiguous layer.
    std::vector<ItemSample> samples;

    size_t pixels() const { return size_t(width) * size_t(height); }
    const ItemSample& at(int s, size_t pixel) const { return samples[size_t(s) * pixels() + pixel]; }

    /// samplesPerPixel jittered samples per pixel (stratified on a k×k grid when
    /// samplesPerPixel = k², the strata in a random order per pixel), from
    /// Rng(seed, stream per row): deterministic.
    static ItemBuffer build(const Scene& scene, int samplesPerPixel, uint64_t seed);
};

}  // namespace rb
