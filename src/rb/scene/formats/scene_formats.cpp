#include "rb/scene/formats/scene_formats.h"

#include "rb/core/error.h"
#include "rb/scene/formats/bpt_reader.h"
#include "rb/scene/formats/gltf_import.h"
#include "rb/scene/formats/json_scene.h"
#include "rb/scene/formats/obj_import.h"
#include "rb/scene/formats/pbrt_scene.h"
#include "rb/scene/formats/ply_import.h"
#include "rb/scene/formats/text_file.h"

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;

namespace rb {

namespace {

std::string readOrFail(const std::string& path) {
    std::optional<std::string> text = readWholeFile(path);
    if (!text) throw InputError(FileLoc{path}, "file not found or unreadable");
    return std::move(*text);
}

// A plain OBJ/PLY has no camera: take `<file>.camera.json` beside it when present.
std::optional<CameraDesc> sideCarCamera(const std::string& path) {
    const std::string car = path + ".camera.json";
    std::optional<std::string> text = readWholeFile(car);
    if (!text) return std::nullopt;
    return parseCameraFile(car, *text);
}

/// An OBJ, PLY or BPT file as a scene: its meshes, grey Lambert where it
/// names no material, and the side-car camera.
SceneDesc loadPlainMesh(const std::string& path, const std::string& ext) {
    SceneDesc d;
    d.name = fs::path(path).stem().string();
    d.source = path;
    std::string text = readOrFail(path);
    if (ext == ".obj") {
        const fs::path dir = fs::path(path).parent_path();
        auto mtl = [&](const std::string& name) -> std::optional<TextSource> {
            const std::string p = (dir / name).string();
            std::optional<std::string> t = readWholeFile(p);
            if (!t) return std::nullopt;
            return TextSource{p, std::move(*t)};
        };
        importObj(TextSource{path, std::move(text)}, mtl, {}, d);
    } else if (ext == ".bpt") {
        MaterialDesc grey;
        grey.name = "default";
        grey.reflectance = Rgb(0.5f);
        d.materials.push_back(grey);
        d.meshes.push_back(parseBpt(path, text, 0, 8, d.name));
    } else {
        MaterialDesc grey;
        grey.name = "default";
        grey.reflectance = Rgb(0.5f);
        d.materials.push_back(grey);
        d.meshes.push_back(plyToMesh(parsePly(path, text), 0, d.name));
    }
    d.camera = sideCarCamera(path);
    return d;
}

std::vector<SceneFormat> makeFormats() {
    const auto plain = [](const std::string& ext) {
        return [ext](const std::string& path) { return loadPlainMesh(path, ext); };
    };
    return {
        {".json", "the JSON scene format (docs/scene-format.md)",
         [](const std::string& path) { return parseJsonScene(path, readOrFail(path)); },
         [](const std::string& path) { return parseRenderParameters(path, readOrFail(path)); }},
        {".obj", "Wavefront OBJ with its MTL materials", plain(".obj"), nullptr},
        {".ply", "PLY triangles and polygons, ASCII or binary", plain(".ply"), nullptr},
        {".bpt", "Bézier patches (the Newell teapot's format)", plain(".bpt"), nullptr},
        {".gltf", "glTF 2.0, JSON with its buffers", readGltfScene, nullptr},
        {".glb", "glTF 2.0, binary", readGltfScene, nullptr},
        {".pbrt", "pbrt-v4 scene, the common subset (docs/scene-format.md)",
         [](const std::string& path) { return parsePbrtScene(path, readOrFail(path)); }, nullptr},
    };
}

}  // namespace

const std::vector<SceneFormat>& sceneFormats() {
    static const std::vector<SceneFormat> table = makeFormats();
    return table;
}

const SceneFormat* findSceneFormat(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    for (const SceneFormat& f : sceneFormats())
        if (f.extension == ext) return &f;
    return nullptr;
}

std::string sceneFormatList() {
    std::string out;
    const auto& formats = sceneFormats();
    for (size_t i = 0; i < formats.size(); ++i)
        out += (i == 0 ? "" : i + 1 == formats.size() ? " or " : ", ") + formats[i].extension;
    return out;
}

}  // namespace rb
