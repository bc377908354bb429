#pragma once
// Plain-data description of a scene, between parsing and building:
// the JSON parser, the OBJ/PLY importers and the built-in scenes each fill a
// SceneDesc; buildScene() (builder.h) turns it into a Scene in one place
// (tessellation, BSDFs, ray caster). Tests can build scenes in code with it.

#include "rb/core/error.h"
#include "rb/core/rgb.h"
#include "rb/core/vec.h"
#include "rb/geometry/camera.h"
#include "rb/scene/scene.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rb {

enum class MaterialType { Lambert, Phong, Conductor, Dielectric };

/// One material with validated parameters; only the fields of its type are used.
struct MaterialDesc {
    std::string name;
    MaterialType type = MaterialType::Lambert;
    Rgb reflectance{0.5f};          ///< lambert ρ
    Rgb kd{0.5f}, ks{0.0f};         ///< phong, kd + ks ≤ 1 per channel
    float exponent = 1;             ///< phong n
    std::string preset;             ///< conductor preset name, "" when eta/k were given
    Rgb eta{1.0f}, k{0.0f};         ///< conductor complex index
    float roughness = 0.1f;         ///< GGX alpha (conductor, dielectric)
    float ior = 1.5f;               ///< dielectric interior/exterior
    Rgb tint{1.0f};                 ///< dielectric transmission/reflection tint
    Rgb emission;                   ///< one-sided diffuse Le on the front side
    FileLoc loc;                    ///< where it was defined, for messages
};

/// A polygon mesh in world space; one per scene object.
struct MeshDesc {
    struct Face {
        std::vector<uint32_t> v;   ///< position indices, counter-clockwise seen from the front
        std::vector<uint32_t> n;   ///< normal indices, same length as v, or empty (flat)
        uint32_t material = 0;     ///< index into SceneDesc::materials
    };
    std::string name;              ///< object name (OBJ o/g, JSON "name", or the shape type)
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;     ///< shading normals referenced by Face::n
    std::vector<Face> faces;
};

struct SceneDesc {
    std::string name;
    std::string source;                   ///< file it came from, for messages ("" for built-ins)
    std::optional<CameraDesc> camera;     ///< nullopt: the loader frames the bounds
    std::vector<MaterialDesc> materials;
    std::vector<MeshDesc> meshes;
    Rgb environment;
    SceneRenderHints render;
    /// What a reader mapped approximately or dropped, one line each
    /// ("file:line:col: warning: ..."); the CLI prints them after loading.
    std::vector<std::string> warnings;

    /// Index of the material called `materialName`, if any (the first one defined).
    std::optional<uint32_t> findMaterial(const std::string& materialName) const {
        for (uint32_t i = 0; i < materials.size(); ++i)
            if (materials[i].name == materialName) return i;
        return std::nullopt;
    }
};

}  // namespace rb
