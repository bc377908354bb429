#pragma once
// SceneDesc -> our JSON scene format (docs/scene-format.md), so that a scene
// read from any format can be inspected and edited: `raybundle convert`.
// Meshes are written inline (positions, normals, faces), one object per mesh
// and material; numbers are the shortest text that reads back as the same
// float, so reading the output gives the same patches bit for bit.

#include "rb/scene/scene_desc.h"

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace rb {

/// The JSON text of `desc` seen by `camera` (the scene's, or the default view
/// the loader chose), with `render` as its render block when not empty.
std::string jsonSceneText(const SceneDesc& desc, const CameraDesc& camera, const nlohmann::json& render);

}  // namespace rb
