#pragma once
// Wavefront OBJ + MTL import through tinyobjloader. tinyobjloader is
// permissive (it accepts out-of-range face indices and bad numbers silently),
// so the text is checked line by line first and every mistake is reported at
// its OBJ or MTL line.
//
// MTL mapping: Kd -> lambert; Ks > 0 -> phong (kd = Kd, ks = Ks, exponent = Ns),
// Kd + Ks must stay <= 1 per channel; Ke -> emission. Other MTL keys are ignored.

#include "rb/scene/scene_desc.h"
#include "rb/scene/shapes.h"

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rb {

/// A text file (or embedded text) with the label used in messages.
struct TextSource {
    std::string label;
    std::string text;
};

/// Finds the MTL named on an `mtllib` line; nullopt when it does not exist.
using MtlLookup = std::function<std::optional<TextSource>(const std::string& mtlName)>;

struct ObjImportOptions {
    /// Every face gets this material (index into SceneDesc::materials); the MTL is then unused.
    std::optional<uint32_t> material;
    /// Material per OBJ object/group name, over the MTL's choice.
    std::map<std::string, uint32_t> objectMaterials;
    Transform transform;
};

struct ObjImportResult {
    std::vector<std::string> objectNames;   ///< names of the meshes appended, in order
    size_t meshesAdded = 0;
};

/// Appends one mesh per OBJ object to desc.meshes and the MTL materials that
/// faces use to desc.materials. Throws InputError (OBJ/MTL file:line:col).
ObjImportResult importObj(const TextSource& obj, const MtlLookup& mtl, const ObjImportOptions& options,
                          SceneDesc& desc);

}  // namespace rb
