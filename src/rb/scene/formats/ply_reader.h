#pragma once
// A small PLY reader: ASCII and binary_little_endian, vertex x y z (and
// optionally nx ny nz), face vertex_indices lists; other elements and
// properties are skipped. Errors are InputError with the file and, for ASCII,
// the line (and column) of the bad token.

#include "rb/core/vec.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rb {

struct PlyMesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;                   ///< empty, or one per position
    std::vector<std::vector<uint32_t>> faces;    ///< polygons, indices checked < positions.size()
};

/// Parses `bytes` (the whole file); `label` names the file in messages.
PlyMesh parsePly(const std::string& label, const std::string& bytes);

}  // namespace rb
