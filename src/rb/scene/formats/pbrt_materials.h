#pragma once
// pbrt-v4's materials and lights as ours: Material / MakeNamedMaterial
// (materials.cpp, *Material::Create), AreaLightSource "diffuse" and the
// uniform LightSource "infinite" (lights.cpp). Part of the pbrt reader
// (pbrt_scene.h).

#include "rb/scene/formats/pbrt_params.h"
#include "rb/scene/scene_desc.h"

#include <string>

namespace rb::pbrt {

struct MatDef {
    MaterialDesc desc;
    bool noSurface = false;   ///< "interface" / "none": pbrt-v4 gives such shapes no surface
};

/// The material of `type` with the parameters `p`, named `name`. Leaves
/// p.finish() to the caller (MakeNamedMaterial's "type" is among `p`).
MatDef makeMaterial(const std::string& type, ParamList& p, const std::string& name);

/// AreaLightSource `type`: the radiance L·scale of the shapes that follow.
Rgb areaLightRadiance(const std::string& type, ParamList& p);

/// LightSource `type`: the radiance of the uniform environment it adds.
Rgb environmentRadiance(const std::string& type, ParamList& p);

}  // namespace rb::pbrt
