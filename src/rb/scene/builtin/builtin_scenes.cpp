#include "rb/scene/builtin/builtin_scenes.h"

#include "rb/bsdf/materials.h"
#include "rb/core/check.h"
#include "rb/scene/builtin/cornell_data.h"
#include "rb/scene/loader.h"
#include "rb/scene/formats/obj_import.h"
#include "rb/scene/shapes.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <map>

namespace rb {

namespace {

const char* const kCornellLabel = "<built-in>/cornell-box.obj";
const char* const kCornellMtlLabel = "<built-in>/cornell-box.mtl";

std::optional<TextSource> cornellMtl(const std::string& name) {
    if (name != "cornell-box.mtl") return std::nullopt;
    return TextSource{kCornellMtlLabel, kCornellBoxMtl};
}

SceneDesc cornellGlossyDesc() {
    // Materials first, so the OBJ import can point the two objects at them.
    SceneDesc d;
    MaterialDesc floor;
    floor.name = "glossy_floor";
    floor.type = MaterialType::Phong;
    floor.kd = Rgb(0.3f);
    floor.ks = Rgb(0.4f);   // kd + ks = 0.7 <= 1
    floor.exponent = 30;
    MaterialDesc gold;
    gold.name = "rough_gold";
    gold.type = MaterialType::Conductor;
    gold.preset = "gold";
    const auto preset = conductorPreset("gold");
    RB_CHECK(preset.has_value());
    gold.eta = preset->eta;
    gold.k = preset->k;
    gold.roughness = 0.2f;
    d.materials = {floor, gold};
    ObjImportOptions opt;
    opt.objectMaterials = {{"floor", 0}, {"tall_block", 1}};
    importObj(TextSource{kCornellLabel, kCornellBoxObj}, cornellMtl, opt, d);
    d.camera = cornellCamera();
    return d;
}

// "key=value,key=value" -> map, each key once.
std::map<std::string, std::string> parseParams(const std::string& spec, const std::string& params) {
    std::map<std::string, std::string> out;
    size_t pos = 0;
    while (pos <= params.size()) {
        size_t comma = params.find(',', pos);
        if (comma == std::string::npos) comma = params.size();
        const std::string item = params.substr(pos, comma - pos);
        const size_t eq = item.find('=');
        if (eq == std::string::npos || eq == 0)
            throw InputError(FileLoc{spec}, "parameter \"" + item + "\" is not key=value");
        const std::string key = item.substr(0, eq);
        if (out.count(key)) throw InputError(FileLoc{spec}, "parameter " + key + " given twice");
        out[key] = item.substr(eq + 1);
        pos = comma + 1;
    }
    return out;
}

double parseValue(const std::string& spec, const std::string& key, const std::string& v) {
    double x = 0;
    const auto [e, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    if (ec != std::errc() || e != v.data() + v.size() || !std::isfinite(float(x)))
        throw InputError(FileLoc{spec}, key + ": \"" + v + "\" is not a finite number (as a float)");
    return x;
}

SceneDesc furnaceFromParams(const std::string& spec, const std::map<std::string, std::string>& params) {
    FurnaceParams p;
    for (const auto& [key, value] : params) {
        const double x = parseValue(spec, key, value);
        if (key == "albedo") {
            if (x < 0) throw InputError(FileLoc{spec}, "albedo: " + value + " is negative");
            // Checked as the float it becomes: 0.99999999 rounds to 1.
            if (float(x) >= 1.0f)
                throw InputError(FileLoc{spec}, "albedo: " + value + " must be below 1 (L = Le/(1-albedo))");
            p.albedo = float(x);
        } else if (key == "emission") {
            if (x < 0) throw InputError(FileLoc{spec}, "emission: " + value + " is negative");
            p.emission = float(x);
        } else if (key == "level") {
            if (x != std::floor(x) || x < 0 || x > 6)
                throw InputError(FileLoc{spec}, "level: " + value + " is not an integer in 0..6");
            p.level = int(x);
        } else {
            throw InputError(FileLoc{spec}, "unknown parameter \"" + key + "\" (valid: albedo, emission, level)");
        }
    }
    SceneDesc d = furnaceDesc(p);
    d.name = spec;
    return d;
}

SceneDesc terrainFromParams(const std::string& spec, const std::map<std::string, std::string>& params) {
    TerrainSceneParams p;
    for (const auto& [key, value] : params) {
        if (key == "light") {
            if (value == "sun") p.light = TerrainLight::Sun;
            else if (value == "overcast") p.light = TerrainLight::Overcast;
            else if (value == "dusk") p.light = TerrainLight::Dusk;
            else throw InputError(FileLoc{spec}, "light: \"" + value + "\" is not one of sun, overcast, dusk");
        } else if (key == "waves") {
            const double x = parseValue(spec, key, value);
            // Beyond ~2 the steepest slope exceeds 1 and the sea folds over itself.
            if (x < 0 || x > 2) throw InputError(FileLoc{spec}, "waves: " + value + " is not in 0..2");
            p.waves = float(x);
        } else {
            throw InputError(FileLoc{spec}, "unknown parameter \"" + key + "\" (valid: light, waves)");
        }
    }
    SceneDesc d = terrainSceneDesc(p);
    d.name = spec;
    return d;
}

}  // namespace

CameraDesc cornellCamera() {
    CameraDesc c;
    c.position = {278, 273, -800};
    c.lookAt = {278, 273, 0};
    c.up = {0, 1, 0};
    c.vfovDegrees = 39.3f;
    c.width = c.height = 512;
    return c;
}

SceneDesc cornellBoxDesc() {
    SceneDesc d;
    importObj(TextSource{kCornellLabel, kCornellBoxObj}, cornellMtl, {}, d);
    d.camera = cornellCamera();
    d.name = "cornell";
    return d;
}

SceneDesc furnaceDesc(const FurnaceParams& p) {
    SceneDesc d;
    d.name = "furnace";
    MaterialDesc m;
    m.name = "furnace";
    m.type = MaterialType::Lambert;
    m.reflectance = Rgb(p.albedo);
    m.emission = Rgb(p.emission);
    d.materials.push_back(m);
    // Flat normals: shading normal = geometric normal keeps the Lambert albedo
    // exactly ρ, which the analytic answer needs.
    d.meshes.push_back(makeIcosphere(0, p.level, /*inward=*/true, /*smooth=*/false));
    CameraDesc c;
    c.position = {0, 0, 0};
    c.lookAt = {0, 0, 1};
    c.up = {0, 1, 0};
    c.vfovDegrees = 60;
    d.camera = c;
    return d;
}

std::vector<std::string> builtinSceneNames() { return {"cornell", "cornell-glossy", "furnace", "room", "flake", "terrain"}; }

std::optional<SceneDesc> builtinSceneDesc(const std::string& spec) {
    const size_t colon = spec.find(':');
    const std::string name = spec.substr(0, colon);
    const bool hasParams = colon != std::string::npos;
    const std::vector<std::string> names = builtinSceneNames();
    if (std::find(names.begin(), names.end(), name) == names.end()) return std::nullopt;
    const auto params = hasParams ? parseParams(spec, spec.substr(colon + 1)) : std::map<std::string, std::string>{};
    if (name == "furnace") return furnaceFromParams(spec, params);
    if (name == "terrain") return terrainFromParams(spec, params);
    if (hasParams) throw InputError(FileLoc{spec}, "built-in scene \"" + name + "\" takes no parameters");
    SceneDesc d = name == "cornell"  ? cornellBoxDesc()
                  : name == "room"   ? roomSceneDesc()
                  : name == "flake"  ? flakeSceneDesc()
                                     : cornellGlossyDesc();
    d.name = name;
    return d;
}

}  // namespace rb
