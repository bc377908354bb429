#pragma once
// The scene-format table: each file format a scene may come in, by its
// extension, with its reader and (for formats with one) its render block.
// The loader and every message that lists the formats read this table, so a
// new format (glTF, pbrt) is one entry here and its reader.

#include "rb/core/parameters.h"
#include "rb/scene/scene_desc.h"

#include <functional>
#include <string>
#include <vector>

namespace rb {

struct SceneFormat {
    std::string extension;  ///< lower case with the dot: ".json"
    std::string doc;        ///< one line
    /// Reads the scene description from an existing file (InputError at the
    /// file, line and field on bad content).
    std::function<SceneDesc(const std::string& path)> read;
    /// The file's `render` parameters, for the formats that carry them.
    std::function<ParameterSet(const std::string& path)> renderParameters;
};

const std::vector<SceneFormat>& sceneFormats();
/// The format of `path` by its extension (any case); nullptr if none.
const SceneFormat* findSceneFormat(const std::string& path);
/// ".json, .obj, .ply or .bpt".
std::string sceneFormatList();

}  // namespace rb
