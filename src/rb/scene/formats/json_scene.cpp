#include "rb/scene/formats/json_scene.h"

#include "rb/bsdf/materials.h"
#include "rb/scene/formats/bpt_reader.h"
#include "rb/scene/formats/json_reader.h"
#include "rb/scene/formats/obj_import.h"
#include "rb/scene/formats/ply_import.h"
#include "rb/scene/shapes.h"
#include "rb/scene/builtin/sphere_flake.h"
#include "rb/scene/builtin/terrain.h"
#include "rb/scene/formats/text_file.h"
#include "rb/core/text.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <unordered_map>

namespace fs = std::filesystem;

namespace rb {

namespace {

CameraDesc parseCamera(JsonObject o) {
    CameraDesc c;
    c.position = o.vec3("position", std::nullopt);
    c.lookAt = o.vec3("look_at", std::nullopt);
    c.up = o.vec3("up", Vec3(0, 1, 0));
    c.vfovDegrees = o.number("vfov", 40.0f, {0, 180, true, true});
    if (const nlohmann::json* r = o.get("resolution")) {
        if (!r->is_array() || r->size() != 2) o.fail("resolution", "expected [width, height], got " + describeJson(*r));
        int wh[2];
        for (int i = 0; i < 2; ++i) {
            const std::string ptr = o.pointerOf("resolution") + "/" + std::to_string(i);
            const double x = checkedNumber(o.doc(), ptr, (*r)[size_t(i)], {1, 16384});
            if (x != std::floor(x)) o.doc().fail(ptr, describeJson((*r)[size_t(i)]) + " is not an integer");
            wh[i] = int(x);
        }
        c.width = wh[0];
        c.height = wh[1];
    }
    o.finish();
    const Vec3 f = c.lookAt - c.position;
    if (!(length(f) > 0)) o.fail("look_at", "look_at equals position");
    if (!(length(cross(f, c.up)) > 1e-6f * length(f) * length(c.up)))
        o.fail("up", "up is zero or parallel to the viewing direction");
    return c;
}

// ---- materials: one parser per type, in one table, so that a new type is one entry.
using MaterialParser = std::function<void(JsonObject&, MaterialDesc&)>;

void parseLambert(JsonObject& o, MaterialDesc& m) { m.reflectance = o.color("reflectance", Rgb(0.5f), 1.0f); }

void parsePhong(JsonObject& o, MaterialDesc& m) {
    m.kd = o.color("kd", Rgb(0.5f), 1.0f);
    m.ks = o.color("ks", Rgb(0.0f), 1.0f);
    m.exponent = o.number("exponent", 10.0f, NumRange::nonNegative());
    // Energy conservation of the normalized Phong lobe needs kd + ks <= 1 [materials.h].
    for (int c = 0; c < 3; ++c) {
        const float s = m.kd[c] + m.ks[c];
        if (s > 1) o.fail("ks", "kd + ks = " + std::to_string(s) + " is above 1 in channel " + "rgb"[c] +
                                     " (energy conservation)");
    }
}

void parseConductor(JsonObject& o, MaterialDesc& m) {
    const bool hasPreset = o.has("preset");
    if (hasPreset && (o.has("eta") || o.has("k"))) o.fail("preset", "give either preset or eta and k, not both");
    if (hasPreset) {
        m.preset = o.string("preset", std::nullopt);
        const std::optional<ConductorPreset> p = conductorPreset(m.preset);
        if (!p) o.fail("preset", "unknown conductor preset \"" + m.preset + "\" (valid: " + joined(conductorPresetNames()) + ")");
        m.eta = p->eta;
        m.k = p->k;
    } else {
        m.eta = o.color("eta", std::nullopt);
        m.k = o.color("k", std::nullopt);
        o.get("preset");   // listed among the valid keys
        for (int c = 0; c < 3; ++c)
            if (!(m.eta[c] > 0)) o.fail("eta", "eta must be positive in every channel");
    }
    m.roughness = o.number("roughness", 0.1f, {0, 1, true, false});
}

void parseDielectric(JsonObject& o, MaterialDesc& m) {
    m.ior = o.number("ior", 1.5f, NumRange::positive());
    // An index-matched interface is invisible; the BSDF's half-vector is undefined there.
    if (std::fabs(m.ior - 1.0f) <= 1e-4f) o.fail("ior", std::to_string(m.ior) + " is too close to 1 (the surface would be invisible)");
    m.roughness = o.number("roughness", 0.1f, {0, 1, true, false});
    m.tint = o.color("tint", Rgb(1.0f), 1.0f);
}

const std::vector<std::pair<std::string, std::pair<MaterialType, MaterialParser>>>& materialTable() {
    static const std::vector<std::pair<std::string, std::pair<MaterialType, MaterialParser>>> t = {
        {"lambert", {MaterialType::Lambert, parseLambert}},
        {"phong", {MaterialType::Phong, parsePhong}},
        {"conductor", {MaterialType::Conductor, parseConductor}},
        {"dielectric", {MaterialType::Dielectric, parseDielectric}},
    };
    return t;
}

MaterialDesc parseMaterial(JsonObject o) {
    MaterialDesc m;
    m.name = o.string("name", std::nullopt);
    if (m.name.empty()) o.fail("name", "material name is empty");
    m.loc = o.doc().loc(o.pointer());
    const std::string type = o.string("type", std::nullopt);
    const auto& table = materialTable();
    auto it = std::find_if(table.begin(), table.end(), [&](const auto& e) { return e.first == type; });
    if (it == table.end()) {
        std::vector<std::string> names;
        for (const auto& e : table) names.push_back(e.first);
        o.fail("type", "unknown material type \"" + type + "\" (valid: " + joined(names) + ")");
    }
    m.type = it->second.first;
    it->second.second(o, m);
    m.emission = o.color("emission", Rgb(0.0f));
    o.finish();
    return m;
}

Transform parseTransform(JsonObject o) {
    const Vec3 t = o.vec3("translate", Vec3());
    Vec3 axis(0, 0, 1);
    float degrees = 0;
    if (o.get("rotate")) {
        JsonObject r = o.object("rotate");
        axis = r.vec3("axis", std::nullopt);
        degrees = r.number("angle", std::nullopt);
        r.finish();
        if (!(length(axis) > 0)) r.fail("axis", "rotation axis is zero");
    }
    Vec3 s(1, 1, 1);
    if (const nlohmann::json* v = o.get("scale")) {
        const std::string ptr = o.pointerOf("scale");
        // Zero would flatten the object; negative would mirror it and flip its
        // faces' orientation, which emitters depend on.
        if (v->is_array()) s = o.vec3("scale", std::nullopt);
        else s = Vec3(1, 1, 1) * float(checkedNumber(o.doc(), ptr, *v, NumRange::positive()));
        for (int i = 0; i < 3; ++i)
            if (!(s[i] > 0)) {
                const std::string at = v->is_array() ? ptr + "/" + std::to_string(i) : ptr;
                o.doc().fail(at, describeJson(v->is_array() ? (*v)[size_t(i)] : *v) + " must be positive");
            }
    }
    o.finish();
    return Transform(t, axis, degrees, s);
}

class ObjectParser {
public:
    /// `materialIndex`: name -> index of desc.materials (a lookup per object,
    /// not a scan: loading stays linear in the material count).
    ObjectParser(const JsonDoc& doc, SceneDesc& desc, const std::unordered_map<std::string, uint32_t>& materialIndex)
        : m_doc(doc), m_desc(desc), m_materialIndex(materialIndex) {}

    void parse(JsonObject o) {
        const std::string type = o.string("type", std::nullopt);
        static const std::vector<std::string> kTypes = {"mesh", "quad", "box", "sphere", "sphereflake", "terrain", "water"};
        if (std::find(kTypes.begin(), kTypes.end(), type) == kTypes.end())
            o.fail("type", "unknown object type \"" + type + "\" (valid: " + joined(kTypes) + ")");
        Transform xf;
        if (o.get("transform")) xf = parseTransform(o.object("transform"));
        const std::string name = o.string("name", "");
        if (type == "mesh") {
            parseMesh(o, xf, name);
            return;
        }
        const uint32_t mat = material(o, true).value();
        MeshDesc mesh;
        if (type == "quad") {
            mesh = makeQuad(mat);
        } else if (type == "sphereflake") {
            mesh = parseSphereFlake(o, mat);
        } else if (type == "terrain") {
            mesh = parseTerrain(o, mat);
        } else if (type == "water") {
            WaterParams w;
            w.size = o.number("size", w.size, NumRange::positive());
            w.cells = int(o.integer("cells", w.cells, 1, 4096));
            w.level = o.number("level", w.level);
            w.waves = o.number("waves", w.waves, {0, 2, false, false});
            mesh = makeWater(mat, w);
        } else if (type == "box") {
            mesh = makeBox(mat, o.boolean("inward", false));
        } else {
            const bool inward = o.boolean("inward", false), smooth = o.boolean("smooth", true);
            const std::string tess = o.string("tessellation", "icosphere");
            if (tess == "icosphere") {
                mesh = makeIcosphere(mat, int(o.integer("level", 3, 0, 6)), inward, smooth);
            } else if (tess == "uv") {
                const int seg = int(o.integer("segments", 32, 3, 4096)), rings = int(o.integer("rings", 16, 2, 4096));
                mesh = makeUvSphere(mat, seg, rings, inward, smooth);
            } else {
                o.fail("tessellation", "unknown sphere tessellation \"" + tess + "\" (valid: icosphere, uv)");
            }
        }
        o.finish();
        if (!name.empty()) mesh.name = name;
        xf.apply(mesh);
        m_desc.meshes.push_back(std::move(mesh));
    }

private:
    // Procedural objects [docs/scene-format.md]: the same generators as the built-in scenes.
    MeshDesc parseSphereFlake(JsonObject& o, uint32_t mat) {
        SphereFlakeParams p;
        p.depth = int(o.integer("depth", p.depth, 0, 5));
        p.radius = o.number("radius", p.radius, NumRange::positive());
        p.ratio = o.number("ratio", p.ratio, {0, 1, true, true});
        p.base = o.vec3("base", p.base);
        if (const nlohmann::json* v = o.get("levels")) {
            if (!v->is_array() || v->empty()) o.fail("levels", "expected a non-empty array of icosphere levels, got " + describeJson(*v));
            p.levels.clear();
            for (size_t i = 0; i < v->size(); ++i) {
                const std::string ptr = o.pointerOf("levels") + "/" + std::to_string(i);
                const double x = checkedNumber(o.doc(), ptr, (*v)[i], {0, 6});
                if (x != std::floor(x)) o.doc().fail(ptr, describeJson((*v)[i]) + " is not an integer");
                p.levels.push_back(int(x));
            }
        }
        // The same guard as the builder's, before generating: 9^5 spheres at level 6 is 4 G triangles.
        if (sphereFlakeTriangles(p) > size_t(20) * 1000 * 1000)
            o.fail("depth", "the sphere-flake would have " + std::to_string(sphereFlakeTriangles(p)) +
                                " triangles (limit 20000000)");
        return makeSphereFlake(mat, p);
    }

    MeshDesc parseTerrain(JsonObject& o, uint32_t mat) {
        TerrainParams p;
        p.seed = uint64_t(o.integer("seed", int64_t(p.seed), 0, int64_t(1) << 53));
        p.level = int(o.integer("level", p.level, 1, 11));
        p.size = o.number("size", p.size, NumRange::positive());
        p.height = o.number("height", p.height, NumRange::nonNegative());
        p.roughness = o.number("roughness", p.roughness, {0, 1, false, false});
        p.island = o.number("island", p.island);
        p.bands = {{-std::numeric_limits<float>::infinity(), mat}};
        if (const nlohmann::json* v = o.get("bands")) {
            if (!v->is_array()) o.fail("bands", "expected an array of {\"above\": h, \"material\": m}, got " + describeJson(*v));
            for (size_t i = 0; i < v->size(); ++i) {
                JsonObject b(m_doc, (*v)[i], o.pointerOf("bands") + "/" + std::to_string(i));
                const float above = b.number("above", std::nullopt);
                if (above < p.bands.back().first) b.fail("above", "bands must be in increasing order of height");
                const uint32_t m = lookup(b, "material", b.string("material", std::nullopt));
                b.finish();
                p.bands.emplace_back(above, m);
            }
        }
        return makeTerrain(p);
    }

    std::optional<uint32_t> material(JsonObject& o, bool required) {
        const nlohmann::json* v = o.get("material");
        if (!v) {
            if (required) o.fail("material", "missing required key \"material\"");
            return std::nullopt;
        }
        return lookup(o, "material", o.string("material", std::nullopt));
    }

    uint32_t lookup(JsonObject& o, const std::string& key, const std::string& name) {
        if (auto it = m_materialIndex.find(name); it != m_materialIndex.end()) return it->second;
        if (auto m = m_desc.findMaterial(name)) return *m;  // one an earlier mesh's MTL added
        std::vector<std::string> names;
        for (const MaterialDesc& m : m_desc.materials) names.push_back(m.name);
        o.fail(key, "unknown material \"" + name + "\" (defined: " + (names.empty() ? "none" : joined(names)) + ")");
    }

    // A mesh written out in the scene itself ("positions", "faces" and
    // optionally "normals"), as `raybundle convert` writes every imported
    // mesh. A zero normal is kept, as from an OBJ: the builder then uses the
    // face's own.
    void parseInlineMesh(JsonObject& o, const Transform& xf, const std::string& name) {
        MeshDesc mesh;
        mesh.name = name.empty() ? "mesh" : name;
        const uint32_t mat = material(o, true).value();
        const auto vectors = [&](const std::string& key) {
            const nlohmann::json& a = o.require(key);
            const std::string p = o.pointerOf(key);
            if (!a.is_array()) m_doc.fail(p, "expected an array of [x, y, z], got " + describeJson(a));
            std::vector<Vec3> out;
            out.reserve(a.size());
            for (size_t i = 0; i < a.size(); ++i) {
                const std::string pi = p + "/" + std::to_string(i);
                if (!a[i].is_array() || a[i].size() != 3) m_doc.fail(pi, "expected [x, y, z], got " + describeJson(a[i]));
                Vec3 v;
                for (int c = 0; c < 3; ++c) {
                    const nlohmann::json& x = a[i][size_t(c)];
                    // The usual case without building a pointer; checkedNumber says what is wrong.
                    const double d = x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN();
                    v[c] = std::fabs(d) <= double(std::numeric_limits<float>::max())
                               ? float(d)
                               : float(checkedNumber(m_doc, pi + "/" + std::to_string(c), x, {}));
                }
                out.push_back(v);
            }
            return out;
        };
        mesh.positions = vectors("positions");
        if (o.has("normals")) {
            mesh.normals = vectors("normals");
            if (mesh.normals.size() != mesh.positions.size())
                o.fail("normals", std::to_string(mesh.normals.size()) + " normals for " +
                                      std::to_string(mesh.positions.size()) + " positions (one per position)");
        }
        const nlohmann::json& faces = o.require("faces");
        if (!faces.is_array()) o.fail("faces", "expected an array of index arrays, got " + describeJson(faces));
        for (size_t i = 0; i < faces.size(); ++i) {
            const std::string pi = o.pointerOf("faces") + "/" + std::to_string(i);
            if (!faces[i].is_array() || faces[i].size() < 3)
                m_doc.fail(pi, "expected an array of at least 3 position indices, got " + describeJson(faces[i]));
            MeshDesc::Face f;
            f.material = mat;
            for (size_t k = 0; k < faces[i].size(); ++k) {
                const nlohmann::json& x = faces[i][k];
                if (x.is_number_unsigned() && x.get<uint64_t>() < mesh.positions.size()) {
                    f.v.push_back(uint32_t(x.get<uint64_t>()));
                    continue;
                }
                const std::string pk = pi + "/" + std::to_string(k);
                checkedNumber(m_doc, pk, x, {0, double(mesh.positions.size()) - 1, false, false});
                m_doc.fail(pk, "an index must be a whole number");
            }
            if (!mesh.normals.empty()) f.n = f.v;
            mesh.faces.push_back(std::move(f));
        }
        o.finish();
        xf.apply(mesh);
        m_desc.meshes.push_back(std::move(mesh));
    }

    void parseMesh(JsonObject& o, const Transform& xf, const std::string& name) {
        if (!o.has("file") && o.has("positions")) return parseInlineMesh(o, xf, name);
        const std::string file = o.string("file", std::nullopt);
        const fs::path resolved = (fs::path(m_doc.path()).parent_path() / file).lexically_normal();
        std::string ext = resolved.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (ext != ".obj" && ext != ".ply" && ext != ".bpt")
            o.fail("file", "mesh file \"" + file + "\" is not .obj, .ply or .bpt");
        std::optional<std::string> text = readWholeFile(resolved.string());
        if (!text) o.fail("file", "mesh file not found: " + file + " (looked for " + resolved.string() + ")");
        const std::optional<uint32_t> mat = material(o, ext != ".obj");
        const int steps = ext == ".bpt" ? int(o.integer("steps", 8, 1, 256)) : 0;
        const bool flip = ext == ".bpt" && o.boolean("flip", false);
        const bool smooth = ext != ".bpt" && o.boolean("smooth", false);
        const FileLoc ref = m_doc.loc(o.pointerOf("file"));
        try {
            if (ext == ".bpt") {
                o.finish();
                MeshDesc mesh = parseBpt(resolved.string(), *text, *mat, steps,
                                         name.empty() ? resolved.stem().string() : name, flip);
                xf.apply(mesh);
                m_desc.meshes.push_back(std::move(mesh));
                return;
            }
            if (ext == ".ply") {
                o.finish();
                MeshDesc mesh = plyToMesh(parsePly(resolved.string(), *text), *mat,
                                          name.empty() ? resolved.stem().string() : name);
                if (smooth) computeSmoothNormals(mesh);
                xf.apply(mesh);
                m_desc.meshes.push_back(std::move(mesh));
                return;
            }
            ObjImportOptions opt;
            opt.material = mat;
            opt.transform = xf;
            std::map<std::string, std::string> perObject;   // OBJ object -> JSON pointer of its entry
            if (o.get("object_materials")) {
                if (mat) o.fail("object_materials", "give either material or object_materials, not both");
                JsonObject om = o.object("object_materials");
                for (const auto& [objName, value] : o.require("object_materials").items()) {
                    const std::string ptr = om.pointerOf(objName);
                    if (!value.is_string()) m_doc.fail(ptr, "expected a material name, got " + describeJson(value));
                    om.get(objName);
                    opt.objectMaterials[objName] = lookup(om, objName, value.get<std::string>());
                    perObject[objName] = ptr;
                }
            }
            o.finish();
            const fs::path dir = resolved.parent_path();
            auto mtl = [&](const std::string& mtlName) -> std::optional<TextSource> {
                const std::string p = (dir / mtlName).lexically_normal().string();
                std::optional<std::string> t = readWholeFile(p);
                if (!t) return std::nullopt;
                return TextSource{p, std::move(*t)};
            };
            const ObjImportResult r = importObj(TextSource{resolved.string(), std::move(*text)}, mtl, opt, m_desc);
            if (smooth)
                for (size_t i = m_desc.meshes.size() - r.meshesAdded; i < m_desc.meshes.size(); ++i)
                    computeSmoothNormals(m_desc.meshes[i]);
            for (const auto& [objName, ptr] : perObject)
                if (std::find(r.objectNames.begin(), r.objectNames.end(), objName) == r.objectNames.end())
                    m_doc.fail(ptr, "the OBJ has no object \"" + objName + "\" (objects: " + joined(r.objectNames) + ")",
                               /*atKey=*/true);
            if (!name.empty() && r.meshesAdded == 1) m_desc.meshes.back().name = name;
        } catch (const InputError& e) {
            if (e.loc().file == m_doc.path()) throw;
            // Errors inside the mesh file keep its location; say which scene line loaded it.
            throw InputError(e.loc(), e.message() + " (mesh referenced at " + ref.str() + ")");
        }
    }

    const JsonDoc& m_doc;
    SceneDesc& m_desc;
    const std::unordered_map<std::string, uint32_t>& m_materialIndex;
};

SceneRenderHints parseRender(JsonObject o) {
    SceneRenderHints h;
    h.method = o.string("method", "");
    h.iterations = o.integer("iterations", 0, 0, int64_t(1) << 50);
    h.patches = int(o.integer("patches", 0, 0, int64_t(1) << 30));
    if (o.has("seed")) h.seed = uint64_t(o.integer("seed", std::nullopt, 0, int64_t(1) << 53));
    else o.get("seed");
    // The other keys are the methods' parameters, checked by the method that
    // renders (parseRenderParameters).
    return h;
}

}  // namespace

SceneDesc parseJsonScene(const std::string& path, const std::string& text) {
    const JsonDoc doc(path, text);
    JsonObject root(doc, doc.root(), "");
    SceneDesc d;
    d.name = fs::path(path).stem().string();
    d.source = path;
    root.string("description", "");
    if (!root.has("camera")) doc.fail("", "missing required key \"camera\" (a JSON scene needs a camera)");
    d.camera = parseCamera(root.object("camera"));
    std::unordered_map<std::string, uint32_t> materialIndex;
    if (const nlohmann::json* mats = root.get("materials")) {
        if (!mats->is_array()) root.fail("materials", "expected an array of materials, got " + describeJson(*mats));
        for (size_t i = 0; i < mats->size(); ++i) {
            const std::string ptr = root.pointerOf("materials") + "/" + std::to_string(i);
            MaterialDesc m = parseMaterial(JsonObject(doc, (*mats)[i], ptr));
            if (!materialIndex.emplace(m.name, uint32_t(d.materials.size())).second)
                doc.fail(ptr + "/name", "material \"" + m.name + "\" is defined twice");
            d.materials.push_back(std::move(m));
        }
    }
    const nlohmann::json& objs = root.require("objects");
    if (!objs.is_array()) root.fail("objects", "expected an array of objects, got " + describeJson(objs));
    if (objs.empty()) root.fail("objects", "scene is empty: no objects");
    ObjectParser objects(doc, d, materialIndex);
    for (size_t i = 0; i < objs.size(); ++i)
        objects.parse(JsonObject(doc, objs[i], root.pointerOf("objects") + "/" + std::to_string(i)));
    d.environment = root.color("environment", Rgb(0.0f));
    if (root.get("render")) d.render = parseRender(root.object("render"));
    root.finish();
    return d;
}

ParameterSet parseRenderParameters(const std::string& path, const std::string& text) {
    const JsonDoc doc(path, text);
    ParameterSet set;
    if (!doc.root().is_object() || !doc.root().contains("render")) return set;
    const nlohmann::json& render = doc.root()["render"];
    if (!render.is_object()) doc.fail("/render", "expected an object, got " + describeJson(render));
    for (const auto& [key, v] : render.items()) {
        const std::string ptr = "/render" + JsonPositions::escape(key);
        std::optional<ParameterValue> value = ParameterSet::valueFromJson(v);
        if (!value) doc.fail(ptr, "expected a number, a string or true/false, got " + describeJson(v));
        set.set(key, std::move(*value), ParameterOrigin::sceneFile(doc.loc(ptr)));
    }
    return set;
}

CameraDesc parseCameraFile(const std::string& path, const std::string& text) {
    const JsonDoc doc(path, text);
    return parseCamera(JsonObject(doc, doc.root(), ""));
}

}  // namespace rb
