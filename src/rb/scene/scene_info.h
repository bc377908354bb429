#pragma once
// Human-readable summary of a built scene, for `raybundle info SCENE`.

#include "rb/scene/scene.h"

#include <string>

namespace rb {

/// Multi-line text: patches, input triangles, bounds, camera, each material
/// (name, BSDF, emission, patch count) and the total emitted power Φe.
std::string describeScene(const Scene& scene);

}  // namespace rb
