#include "rb/scene/loader.h"

#include "rb/core/error.h"
#include "rb/scene/builder.h"
#include "rb/scene/builtin/builtin_scenes.h"
#include "rb/scene/formats/json_writer.h"
#include "rb/scene/formats/scene_formats.h"
#include "rb/core/text.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace rb {

namespace {

std::string builtinList() { return joined(builtinSceneNames()); }

}  // namespace

SceneDesc loadSceneDesc(const std::string& nameOrPath) {
    if (std::optional<SceneDesc> builtin = builtinSceneDesc(nameOrPath)) return std::move(*builtin);
    const SceneFormat* format = findSceneFormat(nameOrPath);
    std::error_code ec;
    if (!fs::exists(nameOrPath, ec)) {
        if (format) throw InputError(FileLoc{nameOrPath}, "file not found");
        throw InputError(FileLoc{nameOrPath}, "unknown scene (built-in scenes: " + builtinList() + "; or a " +
                                                  sceneFormatList() + " file)");
    }
    if (!format)
        throw InputError(FileLoc{nameOrPath}, "unknown scene file type \"" + fs::path(nameOrPath).extension().string() +
                                                  "\" (expected " + sceneFormatList() + "; built-in scenes: " +
                                                  builtinList() + ")");
    return format->read(nameOrPath);
}

std::unique_ptr<Scene> loadScene(const std::string& nameOrPath, const LoadOptions& options) {
    if (options.targetPatches < 0) throw InputError("target patches: " + std::to_string(options.targetPatches) + " is negative");
    if (options.maxEdgeFraction < 0 || !(options.maxEdgeFraction <= 1))
        throw InputError("max edge fraction: " + std::to_string(options.maxEdgeFraction) + " is not in [0, 1]");
    if (options.maxPatchEdge < 0 || !std::isfinite(options.maxPatchEdge))
        throw InputError("max patch edge: " + std::to_string(options.maxPatchEdge) + " is not a non-negative number");
    if (options.width < 0 || options.height < 0) throw InputError("resolution: negative width or height");
    return buildScene(loadSceneDesc(nameOrPath), options);
}

std::string sceneAsJson(const std::string& nameOrPath, std::vector<std::string>& warnings) {
    const SceneDesc desc = loadSceneDesc(nameOrPath);
    warnings.insert(warnings.end(), desc.warnings.begin(), desc.warnings.end());
    // A scene without a camera gets its default view, which only the built scene can choose.
    const CameraDesc camera = desc.camera ? *desc.camera : buildScene(desc, {})->camera().desc();
    return jsonSceneText(desc, camera, loadRenderParameters(nameOrPath).toJson());
}

ParameterSet loadRenderParameters(const std::string& nameOrPath) {
    const SceneFormat* format = findSceneFormat(nameOrPath);
    std::error_code ec;
    if (!format || !format->renderParameters || !fs::exists(nameOrPath, ec)) return {};  // loadScene names the problem
    return format->renderParameters(nameOrPath);
}

}  // namespace rb
