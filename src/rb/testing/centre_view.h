#pragma once
// The view the furnace tests take: from the centre of a closed scene, along a
// direction off every axis of its tessellation.

#include "rb/geometry/camera.h"
#include "rb/scene/scene.h"

namespace rb::test {

/// A camera at the centre of `scene`'s bounds looking along (0.3, 0.2, 1),
/// `vfovDegrees` wide, of size² pixels.
inline Camera centreView(const Scene& scene, float vfovDegrees, int size) {
    CameraDesc desc;
    desc.position = scene.bounds().center();
    desc.lookAt = desc.position + Vec3(0.3f, 0.2f, 1.0f);
    desc.vfovDegrees = vfovDegrees;
    desc.width = desc.height = size;
    return Camera(desc);
}

}  // namespace rb::test
