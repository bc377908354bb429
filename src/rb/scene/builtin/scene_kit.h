#pragma once
// Small builders for scenes made in code (the built-in paper scenes): they
// mirror the JSON scene format's materials and objects one to one, so a
// built-in and its export under scenes/ make the same patches.

#include "rb/scene/scene_desc.h"
#include "rb/scene/shapes.h"

#include <string>

namespace rb::kit {

/// Adds a material and returns its index.
uint32_t lambert(SceneDesc& d, const std::string& name, Rgb reflectance, Rgb emission = Rgb());
uint32_t phong(SceneDesc& d, const std::string& name, Rgb kd, Rgb ks, float exponent);
/// Conductor from a preset of conductorPreset() (RB_CHECKed to exist).
uint32_t conductor(SceneDesc& d, const std::string& name, const std::string& preset, float roughness);

/// Rotation about one axis, as JSON {"rotate": {"axis": a, "angle": deg}}.
Transform place(Vec3 translate, Vec3 scale, Vec3 axis = Vec3(0, 0, 1), float degrees = 0);
/// Adds `mesh` placed by `xf` under `name`.
void add(SceneDesc& d, MeshDesc mesh, const std::string& name, const Transform& xf = {});
/// JSON {"type": "quad"} (front +z before the transform).
void addQuad(SceneDesc& d, uint32_t material, const std::string& name, const Transform& xf);

}  // namespace rb::kit
