#pragma once
// What the memory of a render depends on, known before the scene is built
// (LoadOptions::memoryCheck, core/memory.h): the patch count, the image, and
// how many patches a global line crosses at most (the visibility map's depth
// complexity, through the largest projected area).

#include "rb/core/vec.h"

#include <cstddef>
#include <span>

namespace rb {

class Scene;

struct SceneSize {
    size_t patches = 0;          ///< after subdivision (the contact cut adds a few percent)
    double maxProjectedArea = 0; ///< max over directions d of Σ A_i |n_i · d| (subdivision keeps it)
    double radius = 0;           ///< of the bounding sphere
    int width = 0, height = 0;   ///< the camera's image
};

/// max over d of Σ |a_i · d| for area-weighted normals a_i = A_i n_i, over 256
/// fixed directions of a hemisphere, raised by the largest error that spacing
/// allows (a few percent), so that it bounds the true maximum.
double maxProjectedArea(std::span<const Vec3> areaNormals);

/// A built scene's size, as the check before building saw it (the render log
/// prints the estimate from it).
SceneSize sceneSize(const Scene& scene);

}  // namespace rb
