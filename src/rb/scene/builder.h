#pragma once
// SceneDesc -> Scene: tessellation, BSDF construction, camera, ray caster.

#include "rb/scene/loader.h"
#include "rb/scene/scene_desc.h"

#include <memory>

namespace rb {

/// Builds the scene; a scene without a camera gets chooseDefaultView's
/// (default_view.h). Subdivision: options.maxPatchEdge and options.targetPatches
/// (the finer of the two when both are set); when neither is set, the scene's
/// own render.patches target. Resolution: options.width/height override the
/// camera's. Throws InputError when no patch is left (empty scene).
/// The description is taken by value and its meshes dropped once they are
/// triangles, and the triangles once they are patches: a million-triangle
/// mesh, its triangles and its patches are then not all held while the
/// contact cut and the BVH build take their own copies (docs/performance.md).
std::unique_ptr<Scene> buildScene(SceneDesc desc, const LoadOptions& options);

/// BSDF for a validated material description.
std::shared_ptr<const Bsdf> makeBsdf(const MaterialDesc& m);

}  // namespace rb
