#pragma once
// The camera of a scene that brings none (an OBJ or PLY without its side-car,
// a glTF without a camera, a pbrt file without `Camera`): of the six views
// along the axes, the one that sees the most lit front faces. A box such as
// the Cornell box is seen through its open side instead of from behind a wall.

#include "rb/geometry/camera.h"
#include "rb/scene/scene.h"

#include <array>

namespace rb {

/// The view from the `axis` side of `bounds` (0..5: +z, -z, +x, -x, +y, -y),
/// looking at its centre from far enough that the bounding sphere fits the
/// 40° vertical field of view; 256x256. Up is +y, or -z looking down and +z
/// looking up.
CameraDesc axisView(const Bounds3& bounds, int axis);

/// Fraction of a coarse grid of the view's pixels (48x48) that see a lit front
/// face: an emitter's front side, or a front side that one of 16 fixed emitter
/// points reaches unoccluded from its front (with no emitters: any front face,
/// lit by the environment). Deterministic: no random numbers.
double litFrontFraction(const Scene& scene, const CameraDesc& view);

/// The axisView with the largest litFrontFraction; ties keep the earlier axis,
/// so a scene that looks the same from everywhere is seen from +z.
CameraDesc chooseDefaultView(const Scene& scene);

}  // namespace rb
