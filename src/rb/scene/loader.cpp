#include "rb/scene/loader.h"

#include "rb/core/error.h"
#include "rb/scene/bpt_reader.h"
#include "rb/scene/builder.h"
#include "rb/scene/builtin_scenes.h"
#include "rb/scene/json_scene.h"
#include "rb/scene/obj_import.h"
#include "rb/scene/ply_import.h"
#include "rb/scene/text_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace rb {

namespace {

std::string lowerExtension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

std::string builtinList() {
    std::string s;
    for (const std::string& n : builtinSceneNames()) s += (s.empty() ? "" : ", ") + n;
    return s;
}

// A plain OBJ/PLY has no camera: take `<file>.camera.json` beside it when present.
std::optional<CameraDesc> sideCarCamera(const std::string& path) {
    const std::string car = path + ".camera.json";
    std::optional<std::string> text = readWholeFile(car);
    if (!text) return std::nullopt;
    return parseCameraFile(car, *text);
}

SceneDesc loadPlainMesh(const std::string& path, const std::string& ext) {
    SceneDesc d;
    d.name = fs::path(path).stem().string();
    d.source = path;
    std::optional<std::string> text = readWholeFile(path);
    if (!text) throw InputError(FileLoc{path}, "file not found or unreadable");
    if (ext == ".obj") {
        const fs::path dir = fs::path(path).parent_path();
        auto mtl = [&](const std::string& name) -> std::optional<TextSource> {
            const std::string p = (dir / name).string();
            std::optional<std::string> t = readWholeFile(p);
            if (!t) return std::nullopt;
            return TextSource{p, std::move(*t)};
        };
        importObj(TextSource{path, std::move(*text)}, mtl, {}, d);
    } else if (ext == ".bpt") {
        MaterialDesc grey;
        grey.name = "default";
        grey.reflectance = Rgb(0.5f);
        d.materials.push_back(grey);
        d.meshes.push_back(parseBpt(path, *text, 0, 8, d.name));
    } else {
        MaterialDesc grey;
        grey.name = "default";
        grey.reflectance = Rgb(0.5f);
        d.materials.push_back(grey);
        d.meshes.push_back(plyToMesh(parsePly(path, *text), 0, d.name));
    }
    d.camera = sideCarCamera(path);
    return d;
}

}  // namespace

std::unique_ptr<Scene> loadScene(const std::string& nameOrPath, const LoadOptions& options) {
    if (options.targetPatches < 0) throw InputError("target patches: " + std::to_string(options.targetPatches) + " is negative");
    if (options.maxEdgeFraction < 0 || !(options.maxEdgeFraction <= 1))
        throw InputError("max edge fraction: " + std::to_string(options.maxEdgeFraction) + " is not in [0, 1]");
    if (options.maxPatchEdge < 0 || !std::isfinite(options.maxPatchEdge))
        throw InputError("max patch edge: " + std::to_string(options.maxPatchEdge) + " is not a non-negative number");
    if (options.width < 0 || options.height < 0) throw InputError("resolution: negative width or height");

    if (std::optional<SceneDesc> builtin = builtinSceneDesc(nameOrPath)) return buildScene(*builtin, options);

    const std::string ext = lowerExtension(nameOrPath);
    std::error_code ec;
    const bool exists = fs::exists(nameOrPath, ec);
    if (!exists) {
        if (ext == ".json" || ext == ".obj" || ext == ".ply" || ext == ".bpt")
            throw InputError(FileLoc{nameOrPath}, "file not found");
        throw InputError(FileLoc{nameOrPath}, "unknown scene (built-in scenes: " + builtinList() +
                                                  "; or a .json, .obj, .ply or .bpt file)");
    }
    if (ext == ".json") {
        std::optional<std::string> text = readWholeFile(nameOrPath);
        if (!text) throw InputError(FileLoc{nameOrPath}, "cannot read the file");
        return buildScene(parseJsonScene(nameOrPath, *text), options);
    }
    if (ext == ".obj" || ext == ".ply" || ext == ".bpt") return buildScene(loadPlainMesh(nameOrPath, ext), options);
    throw InputError(FileLoc{nameOrPath}, "unknown scene file type \"" + ext + "\" (expected .json, .obj, .ply or .bpt; built-in scenes: " +
                                              builtinList() + ")");
}

ParameterSet loadRenderParameters(const std::string& nameOrPath) {
    if (lowerExtension(nameOrPath) != ".json") return {};
    std::optional<std::string> text = readWholeFile(nameOrPath);
    if (!text) return {};  // loadScene names the problem
    return parseRenderParameters(nameOrPath, *text);
}

}  // namespace rb
