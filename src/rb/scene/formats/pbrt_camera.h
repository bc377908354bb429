#pragma once
// pbrt-v4's perspective camera (cameras.cpp, PerspectiveCamera::Create) as
// ours. pbrt's camera space is left-handed, so when its raster +x is not our
// right (forward x up) the world is reflected to give pbrt's image rather
// than its mirror image (placeCamera). Part of the pbrt reader (pbrt_scene.h).

#include "rb/geometry/affine.h"
#include "rb/scene/formats/pbrt_params.h"
#include "rb/scene/scene_desc.h"

#include <string>
#include <vector>

namespace rb::pbrt {

struct CameraSetup {
    Affine worldFromCamera;
    float fov = 90;   ///< degrees, of the shorter image axis
    FileLoc loc;      ///< of the Camera directive
};

/// Camera `type` with the parameters `p` (all used: calls p.finish()) under
/// the CTM `cameraFromWorld`.
CameraSetup readCamera(const std::string& type, ParamList& p, const Affine& cameraFromWorld);

/// Our camera for `c` on a width x height film. Reflects `meshes` (the whole
/// world) where pbrt-v4's image would otherwise be the mirror image of ours.
CameraDesc placeCamera(const CameraSetup& c, int width, int height, std::vector<MeshDesc>& meshes);

}  // namespace rb::pbrt
