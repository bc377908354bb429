#pragma once
// JSON scene files (docs/scene-format.md) -> SceneDesc.

#include "rb/core/parameters.h"
#include "rb/scene/scene_desc.h"

#include <string>

namespace rb {

/// Parses the JSON scene `text` read from `path`; mesh files are resolved
/// relative to the directory of `path`. Throws InputError with file:line:col
/// and the JSON pointer of the offending value.
SceneDesc parseJsonScene(const std::string& path, const std::string& text);

/// The scene's `render` block as parameters, each with its file:line:col:
/// the run's and the methods' parameters, which the renderer checks (an
/// unknown key fails there, at its line). Empty without a render block.
ParameterSet parseRenderParameters(const std::string& path, const std::string& text);

/// Parses a camera object (the same as a JSON scene's "camera") from a side-car
/// file such as `model.obj.camera.json`.
CameraDesc parseCameraFile(const std::string& path, const std::string& text);

}  // namespace rb
