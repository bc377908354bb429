#include "rb/scene/formats/ply_import.h"

namespace rb {

MeshDesc plyToMesh(const PlyMesh& ply, uint32_t material, const std::string& name) {
    MeshDesc m;
    m.name = name;
    m.positions = ply.positions;
    m.normals = ply.normals;
    const bool smooth = !ply.normals.empty();
    for (const auto& f : ply.faces) {
        MeshDesc::Face face;
        face.v = f;
        if (smooth) face.n = f;
        face.material = material;
        m.faces.push_back(std::move(face));
    }
    return m;
}

}  // namespace rb
