#include "fuzz_targets.h"

#include "rb/core/error.h"
#include "rb/scene/builder.h"
#include "rb/scene/formats/bpt_reader.h"
#include "rb/scene/formats/gltf_import.h"
#include "rb/scene/formats/json_scene.h"
#include "rb/scene/formats/obj_import.h"
#include "rb/scene/formats/pbrt_scene.h"
#include "rb/scene/formats/ply_reader.h"

namespace rb::fuzz {

namespace {

// Built too when small: the builder's checks (coordinates, degenerate
// triangles, the default view) see what the readers let through. Larger
// scenes are left out so that one input cannot take seconds.
void buildIfSmall(const SceneDesc& d) {
    size_t faces = 0;
    for (const MeshDesc& m : d.meshes) faces += m.faces.size();
    if (faces == 0 || faces > 2000) return;
    LoadOptions o;
    o.width = o.height = 8;
    buildScene(d, o);
}

template <class F>
void expectInputErrorOnly(F&& f) {
    try {
        f();
    } catch (const InputError&) {
        // The answer to bad input.
    }
}

std::string text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

void json(const uint8_t* data, size_t size) {
    // Mesh files it names are looked up beside "fuzz.json" in a folder that does not exist.
    expectInputErrorOnly([&] { buildIfSmall(parseJsonScene("/nonexistent-fuzz/fuzz.json", text(data, size))); });
}

// The OBJ, then after a line "---mtl---" the MTL that its mtllib lines all name.
void obj(const uint8_t* data, size_t size) {
    const std::string all = text(data, size);
    const size_t cut = all.find("\n---mtl---\n");
    const std::string objText = all.substr(0, cut);
    const std::string mtlText = cut == std::string::npos ? "" : all.substr(cut + 11);
    expectInputErrorOnly([&] {
        SceneDesc d;
        importObj(TextSource{"fuzz.obj", objText},
                  [&](const std::string&) -> std::optional<TextSource> { return TextSource{"fuzz.mtl", mtlText}; }, {}, d);
        buildIfSmall(d);
    });
}

void ply(const uint8_t* data, size_t size) {
    expectInputErrorOnly([&] { parsePly("fuzz.ply", text(data, size)); });
}

void bpt(const uint8_t* data, size_t size) {
    expectInputErrorOnly([&] { parseBpt("fuzz.bpt", text(data, size), 0, 4, "fuzz"); });
}

void gltf(const uint8_t* data, size_t size) {
    const bool binary = size >= 4 && std::string(reinterpret_cast<const char*>(data), 4) == "glTF";
    expectInputErrorOnly(
        [&] { buildIfSmall(parseGltf(binary ? "/nonexistent-fuzz/fuzz.glb" : "/nonexistent-fuzz/fuzz.gltf", text(data, size))); });
}

void pbrt(const uint8_t* data, size_t size) {
    expectInputErrorOnly([&] { buildIfSmall(parsePbrtScene("/nonexistent-fuzz/fuzz.pbrt", text(data, size))); });
}

}  // namespace

const std::vector<Target>& targets() {
    static const std::vector<Target> t = {{"json", json}, {"obj", obj}, {"ply", ply},
                                          {"bpt", bpt},   {"gltf", gltf}, {"pbrt", pbrt}};
    return t;
}

const Target* findTarget(const std::string& name) {
    for (const Target& t : targets())
        if (t.name == name) return &t;
    return nullptr;
}

}  // namespace rb::fuzz
