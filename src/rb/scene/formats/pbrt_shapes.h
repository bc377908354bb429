#pragma once
// pbrt-v4's shapes as our meshes: trianglemesh, bilinearmesh, plymesh and
// the full sphere (shapes.cpp, *::Create), placed in the world and wound so
// that each face's counter-clockwise side is the side of pbrt-v4's surface
// normal n (the side that emits, the outside of a dielectric). Part of the
// pbrt reader (pbrt_scene.h).

#include "rb/geometry/affine.h"
#include "rb/scene/formats/pbrt_params.h"
#include "rb/scene/scene_desc.h"

#include <filesystem>
#include <string>

namespace rb::pbrt {

/// What of the graphics state a shape is made under.
struct ShapeState {
    Affine ctm;                        ///< world from object
    bool reverseOrientation = false;
    bool emitting = false;             ///< an AreaLightSource is in effect
};

/// The world-space mesh of Shape `type` with the parameters `p` (all used:
/// calls p.finish()); plymesh files are looked up in `searchDir`.
MeshDesc makeShape(const std::string& type, ParamList& p, const ShapeState& s, const std::filesystem::path& searchDir);

}  // namespace rb::pbrt
