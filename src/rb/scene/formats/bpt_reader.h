#pragma once
// Bézier patch files (.bpt, as data/teapot.bpt): a patch count, then per patch
// a degree line "3 3" and 16 control points "x y z", row-major. Each bicubic
// patch is evaluated on a steps x steps grid of quads with analytic normals.

#include "rb/scene/scene_desc.h"

#include <string>

namespace rb {

/// Tessellated patches as one mesh, fronts along dv x du (outward for the
/// Newell teapot), or du x dv with `flip`; degenerate grid cells (where control
/// points coincide, e.g. the teapot's lid tip) are left to triangulate() to drop.
/// Throws InputError with line:col for malformed files.
MeshDesc parseBpt(const std::string& label, const std::string& text, uint32_t material, int steps,
                  const std::string& name, bool flip = false);

}  // namespace rb
