#pragma once
// PLY mesh -> MeshDesc (one material for the whole mesh).

#include "rb/scene/formats/ply_reader.h"
#include "rb/scene/scene_desc.h"

namespace rb {

MeshDesc plyToMesh(const PlyMesh& ply, uint32_t material, const std::string& name);

}  // namespace rb
