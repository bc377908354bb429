#pragma once
// glTF 2.0 (.gltf and .glb) through tinygltf: the meshes of the default scene
// with their node transforms, the first perspective camera a node carries,
// and the metallic-roughness materials mapped to ours (docs/scene-format.md
// lists what each becomes and what is lost). Errors name the file, the line
// and column where the JSON text has them, and the JSON pointer of the value.

#include "rb/scene/scene_desc.h"

#include <string>

namespace rb {

SceneDesc readGltfScene(const std::string& path);
/// The same for the file's bytes; `path` names it in messages, tells .glb
/// from .gltf, and is where external buffers are looked up from.
SceneDesc parseGltf(const std::string& path, const std::string& bytes);

/// Complex index of refraction of a conductor whose reflectance at normal
/// incidence is `f0` and at grazing angles tends to `edgeTint` (per channel
/// in [0, 1)), by Gulbrandsen's artist-friendly metallic Fresnel (JCGT 2014,
/// §2): glTF gives a metal's base colour as its f0 only.
void conductorFromReflectance(Rgb f0, Rgb edgeTint, Rgb& eta, Rgb& k);

}  // namespace rb
