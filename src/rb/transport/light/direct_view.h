#pragma once
// M·Le: the emitters (and the environment) seen directly by the camera. It is
// the same in every iteration of SK98 §4 (P_n = M Le + M T*_n L_{n-1}), so it is
// computed once, deterministically, and added to the averaged splats.

#include "rb/image/film.h"
#include "rb/scene/scene.h"

#include <cstdint>

namespace rb {

/// Average of Le (or the environment for rays that escape) over jittered primary
/// rays on a ⌊√n⌋² grid of strata per pixel (n = samplesPerPixel); pixels near an
/// emitter edge (a non-uniform 3x3 neighbourhood) get kEdgeStrata² strata instead.
/// Each pixel and pass has its own rb::Rng stream, streams::directView(pixel):
/// thread-count independent.
Film directView(const Scene& scene, uint64_t seed, int samplesPerPixel);

/// Strata per axis for pixels on an emitter edge (1024 rays per such pixel).
inline constexpr int kEdgeStrata = 32;


}  // namespace rb
