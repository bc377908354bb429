#include "rb/scene/formats/pbrt_scene.h"

#include "rb/geometry/affine.h"
#include "rb/scene/formats/pbrt_camera.h"
#include "rb/scene/formats/pbrt_materials.h"
#include "rb/scene/formats/pbrt_params.h"
#include "rb/scene/formats/pbrt_shapes.h"
#include "rb/scene/formats/pbrt_tokenizer.h"
#include "rb/scene/formats/text_file.h"

#include <array>
#include <filesystem>
#include <map>

namespace fs = std::filesystem;

namespace rb {

namespace {

using namespace pbrt;

struct MaterialRef {
    int anonymous = 0;     ///< index into Parser::m_anonymous when `named` is empty
    std::string named;
    FileLoc loc;           ///< of the Material / NamedMaterial directive
};

struct GraphicsState {
    // As pbrt-v4's Transform (src/pbrt/util/transform.cpp) acting on column
    // vectors, the CTM post-multiplies (ctm = ctm * T); affine only here.
    Affine ctm;
    bool reverseOrientation = false;
    MaterialRef material;
    std::optional<Rgb> areaLight;   ///< L·scale of the AreaLightSource in effect
};

struct PendingShape {
    MeshDesc mesh;
    MaterialRef material;
    std::optional<Rgb> emission;
    FileLoc loc;
};

class Parser {
public:
    Parser(const std::string& path, const std::string& text, SceneDesc& desc)
        : m_desc(desc), m_warnings(desc.warnings) {
        m_searchDir = fs::path(path).parent_path();
        m_tokens.push(path, text);
        MatDef def;   // pbrt-v4's initial material: "diffuse" with its defaults
        def.desc.name = "default";
        def.desc.type = MaterialType::Lambert;
        def.desc.reflectance = Rgb(0.5f);
        def.desc.loc = FileLoc{path};
        m_anonymous.push_back(def);
    }

    void run() {
        while (auto t = m_tokens.next()) directive(*t);
    }
    void finish();

private:
    // ---- tokens
    double number(const PbrtToken& d) {
        const std::optional<PbrtToken> t = m_tokens.next();
        if (!t || t->kind != PbrtToken::Kind::Number)
            throw InputError(t ? t->loc : d.loc, d.text + ": expected a number, got " + describeToken(t));
        checkFloat(*t, d.text);
        return t->number;
    }
    std::array<double, 3> number3(const PbrtToken& d) {
        const double x = number(d), y = number(d), z = number(d);
        return {x, y, z};
    }
    Vec3 vec3(const PbrtToken& d) {
        const std::array<double, 3> v = number3(d);
        return Vec3(float(v[0]), float(v[1]), float(v[2]));
    }
    std::string quoted(const PbrtToken& d, const std::string& what) {
        const std::optional<PbrtToken> t = m_tokens.next();
        if (!t || t->kind != PbrtToken::Kind::String)
            throw InputError(t ? t->loc : d.loc, d.text + ": expected " + what + " in quotes, got " + describeToken(t));
        return t->text;
    }
    Affine matrix16(const PbrtToken& d);
    ParamList params(const PbrtToken& d, const std::string& name) {
        const std::string context = d.text + " \"" + name + "\"";
        return ParamList(context, readParams(m_tokens, context), d.loc, m_warnings);
    }

    // ---- directives
    void directive(const PbrtToken& t);
    void requireWorld(const PbrtToken& t) const {
        if (!m_world) throw InputError(t.loc, t.text + ": not allowed before WorldBegin");
    }
    void requireOptions(const PbrtToken& t) const {
        if (m_world) throw InputError(t.loc, t.text + ": not allowed after WorldBegin");
    }
    std::pair<std::string, std::string> nestedFile(const PbrtToken& d, const std::string& verb);
    void include(const PbrtToken& d);
    void import(const PbrtToken& d);
    void lookAt(const PbrtToken& d);
    void camera(const PbrtToken& d);
    void film(const PbrtToken& d);
    void ignoredOption(const PbrtToken& d);
    void shape(const PbrtToken& d);
    void assignMaterials();

    SceneDesc& m_desc;
    Warnings m_warnings;
    fs::path m_searchDir;
    PbrtTokenStream m_tokens;
    int m_importDepth = 0;

    bool m_world = false;
    GraphicsState m_state;
    struct Pushed {
        GraphicsState state;
        FileLoc loc;
    };
    std::vector<Pushed> m_stack;
    size_t m_stackBase = 0;   ///< an Imported file pops only what it pushed
    std::map<std::string, Affine> m_coordSystems;

    std::optional<CameraSetup> m_camera;
    int m_width = 1280, m_height = 720;   // pbrt-v4's Film defaults (film.cpp)

    std::vector<MatDef> m_anonymous;
    std::map<std::string, MatDef> m_named;
    std::vector<PendingShape> m_shapes;
};

Affine Parser::matrix16(const PbrtToken& d) {
    std::optional<PbrtToken> t = m_tokens.next();
    if (!t || t->kind != PbrtToken::Kind::OpenBracket)
        throw InputError(t ? t->loc : d.loc, d.text + ": expected [ and 16 numbers, got " + describeToken(t));
    double m[16];
    for (double& v : m) v = number(d);
    t = m_tokens.next();
    if (!t || t->kind != PbrtToken::Kind::CloseBracket)
        throw InputError(t ? t->loc : d.loc, d.text + ": expected ] after 16 numbers, got " + describeToken(t));
    // The file lists the matrix column by column (the translation is
    // elements 13-15): pbrt-v4 transposes what it reads (scene.cpp, Transform()).
    // pbrt-v4 takes any 4x4; a projective one would leave our affine meshes.
    if (m[3] != 0 || m[7] != 0 || m[11] != 0 || m[15] != 1)
        throw InputError(d.loc, d.text + ": projective transforms are not supported (elements 4, 8, 12 and 16, the "
                                         "last row, must be 0 0 0 1)");
    return Affine::fromColumns(m);
}

std::pair<std::string, std::string> Parser::nestedFile(const PbrtToken& d, const std::string& verb) {
    const std::string name = quoted(d, "a file name");
    std::string lookedFor;
    const std::optional<std::string> path = findPbrtFile(m_searchDir, name, lookedFor);
    if (!path) throw InputError(d.loc, d.text + ": file not found: \"" + name + "\" (looked for " + lookedFor + ")");
    if (m_tokens.depth() + size_t(m_importDepth) > 64)
        throw InputError(d.loc, d.text + ": files nested more than 64 deep (does \"" + name + "\" " + verb + " itself?)");
    std::optional<std::string> text = readWholeFile(*path);
    if (!text) throw InputError(d.loc, d.text + ": cannot read " + *path);
    return {*path, std::move(*text)};
}

void Parser::include(const PbrtToken& d) {
    auto [path, text] = nestedFile(d, "include");
    // Textual inclusion, as in pbrt-v4: the state carries on in both directions.
    m_tokens.push(std::move(path), std::move(text));
}

void Parser::import(const PbrtToken& d) {
    requireWorld(d);   // pbrt-v4: "Import statement only allowed inside world definition block"
    auto [path, text] = nestedFile(d, "import");
    // pbrt-v4 parses an Imported file with a copy of the graphics state
    // (BasicSceneBuilder::CopyForImport) and keeps only what it defines.
    PbrtTokenStream outer = std::exchange(m_tokens, PbrtTokenStream{});
    m_tokens.push(std::move(path), std::move(text));
    const GraphicsState saved = m_state;
    const size_t savedBase = m_stackBase;
    m_stackBase = m_stack.size();
    ++m_importDepth;
    run();
    if (m_stack.size() > m_stackBase)
        throw InputError(m_stack.back().loc, "AttributeBegin: no matching AttributeEnd before the end of the imported file");
    --m_importDepth;
    m_stackBase = savedBase;
    m_state = saved;
    m_tokens = std::move(outer);
}

// pbrt-v4's LookAt() (transform.cpp), in float as there: camera x = up x dir,
// y = dir x x, z = dir, at the eye; the CTM gets the inverse, camera from world.
void Parser::lookAt(const PbrtToken& t) {
    const Vec3 eye = vec3(t), look = vec3(t), up = vec3(t);
    const Vec3 dir0 = look - eye;
    if (!(length(dir0) > 0)) throw InputError(t.loc, "LookAt: the eye and the look-at point are the same");
    if (!(length(up) > 0)) throw InputError(t.loc, "LookAt: the up vector is zero");
    const Vec3 dir = normalize(dir0);
    const Vec3 r0 = cross(normalize(up), dir);
    if (!(length(r0) > 1e-12f)) throw InputError(t.loc, "LookAt: the up vector is parallel to the viewing direction");
    const Vec3 right = normalize(r0), newUp = cross(dir, right);
    const Vec3 cols[4] = {right, newUp, dir, eye};
    double m[16] = {};   // the last row is implied
    for (int c = 0; c < 4; ++c)
        m[c * 4] = double(cols[c].x), m[c * 4 + 1] = double(cols[c].y), m[c * 4 + 2] = double(cols[c].z);
    m_state.ctm = m_state.ctm * *Affine::fromColumns(m).inverse();   // orthonormal: always invertible
}

void Parser::directive(const PbrtToken& t) {
    if (t.kind != PbrtToken::Kind::Identifier)
        throw InputError(t.loc, "expected a directive, got " + describeToken(t));
    const std::string& d = t.text;
    if (d == "AttributeBegin" || d == "TransformBegin") {
        requireWorld(t);   // pbrt-v4's VERIFY_WORLD
        if (d == "TransformBegin")
            m_warnings.once("TransformBegin", t.loc,
                            "TransformBegin/TransformEnd are deprecated; read as AttributeBegin/AttributeEnd, as pbrt-v4 does");
        m_stack.push_back({m_state, t.loc});
    } else if (d == "AttributeEnd" || d == "TransformEnd") {
        requireWorld(t);
        if (m_stack.size() <= m_stackBase)
            throw InputError(t.loc, d + ": no matching " + (d == "AttributeEnd" ? "AttributeBegin" : "TransformBegin"));
        m_state = m_stack.back().state;
        m_stack.pop_back();
    } else if (d == "Identity") {
        m_state.ctm = Affine();
    } else if (d == "Translate") {
        const auto [x, y, z] = number3(t);
        m_state.ctm = m_state.ctm * Affine::translate(x, y, z);
    } else if (d == "Scale") {
        const auto [x, y, z] = number3(t);
        m_state.ctm = m_state.ctm * Affine::scale(x, y, z);
    } else if (d == "Rotate") {
        const double angle = number(t);
        const auto [x, y, z] = number3(t);
        const std::optional<Affine> r = Affine::rotate(angle, x, y, z);
        if (!r) throw InputError(t.loc, "Rotate: the axis is zero");
        m_state.ctm = m_state.ctm * *r;
    } else if (d == "LookAt") {
        lookAt(t);
    } else if (d == "Transform") {
        m_state.ctm = matrix16(t);
    } else if (d == "ConcatTransform") {
        m_state.ctm = m_state.ctm * matrix16(t);
    } else if (d == "CoordinateSystem") {
        m_coordSystems[quoted(t, "a name")] = m_state.ctm;
    } else if (d == "CoordSysTransform") {
        const std::string name = quoted(t, "a name");
        const auto it = m_coordSystems.find(name);
        if (it == m_coordSystems.end())   // pbrt-v4 warns and goes on, too
            m_warnings.add(t.loc, "CoordSysTransform: no coordinate system \"" + name + "\"; the transform is unchanged");
        else
            m_state.ctm = it->second;
    } else if (d == "ReverseOrientation") {
        requireWorld(t);
        m_state.reverseOrientation = !m_state.reverseOrientation;
    } else if (d == "Include") {
        include(t);
    } else if (d == "Import") {
        import(t);
    } else if (d == "Camera") {
        camera(t);
    } else if (d == "Film") {
        film(t);
    } else if (d == "Sampler" || d == "Integrator" || d == "PixelFilter" || d == "Accelerator") {
        ignoredOption(t);
    } else if (d == "ColorSpace") {
        const std::string name = quoted(t, "a colour space name");
        m_warnings.add(t.loc, "ColorSpace \"" + name + "\" ignored: RGB values are read as linear sRGB");
    } else if (d == "Option") {
        const std::string name = quoted(t, "an option name");
        const std::optional<PbrtToken> value = m_tokens.next();
        if (!value) throw InputError(t.loc, "Option: no value before the end of the file");
        m_warnings.add(t.loc, "Option \"" + name + "\" ignored");
    } else if (d == "WorldBegin") {
        requireOptions(t);
        m_world = true;
        m_state.ctm = Affine();
        m_coordSystems["world"] = Affine();
    } else if (d == "WorldEnd") {
        m_warnings.add(t.loc, "WorldEnd ignored (a pbrt-v3 directive; pbrt-v4 has none)");
    } else if (d == "Material") {
        requireWorld(t);
        const std::string type = quoted(t, "a material type");
        ParamList p = params(t, type);
        const std::string where = fs::path(t.loc.file).filename().string() + ":" + std::to_string(t.loc.line);
        MatDef m = makeMaterial(type, p, type + "@" + where);
        p.finish();
        m_anonymous.push_back(std::move(m));
        m_state.material = MaterialRef{int(m_anonymous.size() - 1), "", t.loc};
    } else if (d == "MakeNamedMaterial") {
        requireWorld(t);
        const std::string name = quoted(t, "a material name");
        ParamList p = params(t, name);
        const std::optional<std::string> type = p.optString("type");
        if (!type) p.failHere("no \"string type\" parameter");
        if (m_named.count(name)) p.failHere("named material redefined (first defined at " + m_named[name].desc.loc.str() + ")");
        MatDef m = makeMaterial(*type, p, name);
        p.finish();
        m_named[name] = std::move(m);
    } else if (d == "NamedMaterial") {
        requireWorld(t);
        // Looked up when the scene is complete, as pbrt-v4 does
        // (BasicScene::CreateMaterials): it may be defined further down.
        m_state.material = MaterialRef{0, quoted(t, "a material name"), t.loc};
    } else if (d == "Texture") {
        requireWorld(t);
        const std::string name = quoted(t, "a texture name");
        const std::string type = quoted(t, "a texture type");
        const std::string cls = quoted(t, "a texture class");
        params(t, name);   // read past; not looked at
        m_warnings.add(t.loc, "Texture \"" + name + "\" (" + cls +
                                  ") ignored: textures are not supported; materials that use it get their default value");
    } else if (d == "AreaLightSource") {
        requireWorld(t);
        const std::string type = quoted(t, "an area light type");
        ParamList p = params(t, type);
        m_state.areaLight = areaLightRadiance(type, p);
    } else if (d == "LightSource") {
        requireWorld(t);
        const std::string type = quoted(t, "a light type");
        ParamList p = params(t, type);
        m_desc.environment += environmentRadiance(type, p);
    } else if (d == "Shape") {
        shape(t);
    } else if (d == "ObjectBegin" || d == "ObjectEnd" || d == "ObjectInstance" || d == "MakeNamedMedium" ||
               d == "MediumInterface" || d == "Attribute" || d == "ActiveTransform" || d == "TransformTimes") {
        throw InputError(t.loc, d + ": not supported by this reader (pbrt-v4's common subset only)");
    } else {
        throw InputError(t.loc, "unknown directive \"" + d + "\"");
    }
}

void Parser::camera(const PbrtToken& d) {
    requireOptions(d);
    const std::string type = quoted(d, "a camera type");
    ParamList p = params(d, type);
    m_camera = readCamera(type, p, m_state.ctm);
    m_coordSystems["camera"] = m_camera->worldFromCamera;   // pbrt-v4 names it so (scene.cpp, Camera())
}

void Parser::film(const PbrtToken& d) {
    requireOptions(d);
    const std::string type = quoted(d, "a film type");
    ParamList p = params(d, type);
    if (type != "rgb" && type != "gbuffer" && type != "spectral") p.failHere("unknown film type (rgb, gbuffer or spectral)");
    for (const char* name : {"xresolution", "yresolution"}) {
        const Param* q = p.get(name, {"integer"});
        if (!q) continue;
        const double v = p.single(*q).numbers[0];
        if (!(v >= 1 && v <= 16384)) p.fail(*q, "must be in 1..16384");
        (std::string(name) == "xresolution" ? m_width : m_height) = int(v);
    }
    p.ignoreSilently("filename");
    p.ignoreSilently("savefp16");
    for (const char* name : {"cropwindow", "pixelbounds", "iso", "whitebalance", "sensor", "maxcomponentvalue", "diagonal",
                             "coordinatesystem", "nbuckets", "lambdamin", "lambdamax"})
        p.ignore(name, "film settings other than the resolution are not used");
    p.finish();
}

void Parser::ignoredOption(const PbrtToken& d) {
    requireOptions(d);
    const std::string name = quoted(d, "a type name");
    params(d, name);   // read past; not looked at
    m_warnings.add(d.loc, d.text + " \"" + name + "\" ignored: raybundle's render method and its parameters "
                                                  "decide this (the expected image is the same)");
}

void Parser::shape(const PbrtToken& d) {
    requireWorld(d);
    const std::string type = quoted(d, "a shape type");
    ParamList p = params(d, type);
    MeshDesc mesh = makeShape(type, p, ShapeState{m_state.ctm, m_state.reverseOrientation, m_state.areaLight.has_value()},
                              m_searchDir);
    if (mesh.faces.empty()) {
        m_warnings.add(d.loc, p.context() + ": no faces; skipped");
        return;
    }
    m_shapes.push_back(PendingShape{std::move(mesh), m_state.material, m_state.areaLight, d.loc});
}

void Parser::finish() {
    if (m_stack.size() > m_stackBase) throw InputError(m_stack.back().loc, "AttributeBegin: no matching AttributeEnd");
    assignMaterials();
    if (m_camera) m_desc.camera = placeCamera(*m_camera, m_width, m_height, m_desc.meshes);   // else the loader frames it
}

// Materials in the order shapes first use them; an emitting shape uses a
// copy "<material>+light" with the emission (ours is per material).
void Parser::assignMaterials() {
    std::map<std::pair<std::string, std::vector<float>>, uint32_t> index;
    std::map<std::string, int> variants;
    for (PendingShape& s : m_shapes) {
        const MatDef* def = nullptr;
        std::string key;
        if (s.material.named.empty()) {
            def = &m_anonymous[size_t(s.material.anonymous)];
            key = "#" + std::to_string(s.material.anonymous);
        } else {
            const auto it = m_named.find(s.material.named);
            if (it == m_named.end())
                throw InputError(s.material.loc, "NamedMaterial: \"" + s.material.named +
                                                     "\" is not defined (no MakeNamedMaterial of that name in the scene)");
            def = &it->second;
            key = "=" + s.material.named;
        }
        if (def->noSurface) {
            m_warnings.add(s.loc, "Shape: its material has no surface (\"interface\"): pbrt-v4 uses such shapes as "
                                  "medium boundaries only; skipped");
            continue;
        }
        const Rgb e = s.emission.value_or(Rgb());
        const auto k = std::make_pair(key, std::vector<float>{e.r, e.g, e.b});
        auto it = index.find(k);
        if (it == index.end()) {
            MaterialDesc m = def->desc;
            if (!e.isBlack()) {
                const int n = ++variants[key];
                m.name += n == 1 ? "+light" : "+light" + std::to_string(n);
                m.emission = e;
            }
            m_desc.materials.push_back(m);
            it = index.emplace(k, uint32_t(m_desc.materials.size() - 1)).first;
        }
        for (MeshDesc::Face& f : s.mesh.faces) f.material = it->second;
        m_desc.meshes.push_back(std::move(s.mesh));
    }
}

}  // namespace

SceneDesc parsePbrtScene(const std::string& path, const std::string& text) {
    SceneDesc desc;
    desc.name = fs::path(path).stem().string();
    desc.source = path;
    Parser parser(path, text, desc);
    parser.run();
    parser.finish();
    return desc;
}

}  // namespace rb
