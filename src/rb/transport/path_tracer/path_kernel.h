#pragma once
// One path-traced radiance sample along a camera ray: the per-sample kernel of
// the path tracer, kept apart from the image loop so tests and benchmarks can
// drive it directly.

#include "rb/core/rgb.h"
#include "rb/geometry/camera.h"
#include "rb/sampling/rng.h"
#include "rb/scene/scene.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <cstdint>

namespace rb {

/// Counters a kernel call adds to (per tile, summed in a fixed order).
struct PathStats {
    uint64_t rays = 0;        ///< closest-hit plus shadow queries
    uint64_t shadowRays = 0;  ///< of which shadow (occlusion) queries
};

/// Hard cap on the path length when options.maxDepth = 0. Russian roulette
/// alone never ends a path through materials of albedo exactly 1 (survival
/// min(1, max β) = 1); the cap drops only paths longer than this, whose
/// throughput is ≤ λ^kSafetyDepth for a scene with max albedo λ < 1.
inline constexpr int kSafetyDepth = 1024;

/// Estimate of the radiance arriving at ray.o from -ray.d (an unbiased estimate
/// of L(h(o, d), -d) up to the safety cap). Draws from rng in a fixed order.
/// `options.maxDepth` is used as is (0: unlimited).
Rgb estimateRadiance(const Scene& scene, const Ray& cameraRay, const PathTracerOptions& options, Rng& rng,
                     PathStats& stats);

}  // namespace rb
