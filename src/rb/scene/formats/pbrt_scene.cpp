#include "rb/scene/formats/pbrt_scene.h"

#include "rb/bsdf/materials.h"
#include "rb/core/text.h"
#include "rb/scene/formats/pbrt_tokenizer.h"
#include "rb/scene/formats/ply_reader.h"
#include "rb/scene/formats/text_file.h"
#include "rb/scene/shapes.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>

namespace fs = std::filesystem;

namespace rb {

namespace {

constexpr double kPiD = 3.14159265358979323846;

// A number for messages: "0.04", "1e-05", "18".
std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

// ---- Transforms, as pbrt-v4's Transform (src/pbrt/util/transform.cpp): 4x4,
// row-major, acting on column vectors; the CTM post-multiplies (ctm = ctm * T).
struct Mat4 {
    double m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
};

Mat4 operator*(const Mat4& a, const Mat4& b) {
    Mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a.m[i][k] * b.m[k][j];
            r.m[i][j] = s;
        }
    return r;
}

Mat4 transpose(const Mat4& a) {
    Mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = a.m[j][i];
    return r;
}

// Gauss-Jordan with partial pivoting; nullopt when singular.
std::optional<Mat4> inverse(const Mat4& a) {
    double w[4][8];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            w[i][j] = a.m[i][j];
            w[i][j + 4] = i == j ? 1 : 0;
        }
    for (int c = 0; c < 4; ++c) {
        int piv = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::fabs(w[r][c]) > std::fabs(w[piv][c])) piv = r;
        if (!(std::fabs(w[piv][c]) > 1e-300)) return std::nullopt;
        for (int j = 0; j < 8; ++j) std::swap(w[c][j], w[piv][j]);
        const double inv = 1 / w[c][c];
        for (int j = 0; j < 8; ++j) w[c][j] *= inv;
        for (int r = 0; r < 4; ++r)
            if (r != c) {
                const double f = w[r][c];
                for (int j = 0; j < 8; ++j) w[r][j] -= f * w[c][j];
            }
    }
    Mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = w[i][j + 4];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            if (!std::isfinite(r.m[i][j])) return std::nullopt;
    return r;
}

struct D3 {
    double x = 0, y = 0, z = 0;
};
D3 d3(Vec3 v) { return {double(v.x), double(v.y), double(v.z)}; }
Vec3 f3(D3 v) { return Vec3(float(v.x), float(v.y), float(v.z)); }
D3 sub(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dotD(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 crossD(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
D3 scaleD(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double lenD(D3 a) { return std::sqrt(dotD(a, a)); }

D3 applyPoint(const Mat4& t, D3 p) {
    const double* r[4] = {t.m[0], t.m[1], t.m[2], t.m[3]};
    const double x = r[0][0] * p.x + r[0][1] * p.y + r[0][2] * p.z + r[0][3];
    const double y = r[1][0] * p.x + r[1][1] * p.y + r[1][2] * p.z + r[1][3];
    const double z = r[2][0] * p.x + r[2][1] * p.y + r[2][2] * p.z + r[2][3];
    const double w = r[3][0] * p.x + r[3][1] * p.y + r[3][2] * p.z + r[3][3];
    return w == 1 ? D3{x, y, z} : D3{x / w, y / w, z / w};
}
D3 applyVector(const Mat4& t, D3 v) {
    return {t.m[0][0] * v.x + t.m[0][1] * v.y + t.m[0][2] * v.z, t.m[1][0] * v.x + t.m[1][1] * v.y + t.m[1][2] * v.z,
            t.m[2][0] * v.x + t.m[2][1] * v.y + t.m[2][2] * v.z};
}
// Normals transform by the inverse transpose; `inv` is the inverse.
D3 applyNormal(const Mat4& inv, D3 n) {
    return {inv.m[0][0] * n.x + inv.m[1][0] * n.y + inv.m[2][0] * n.z,
            inv.m[0][1] * n.x + inv.m[1][1] * n.y + inv.m[2][1] * n.z,
            inv.m[0][2] * n.x + inv.m[1][2] * n.y + inv.m[2][2] * n.z};
}
// Transform::SwapsHandedness(): the upper 3x3 has a negative determinant.
bool swapsHandedness(const Mat4& t) {
    const auto& m = t.m;
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    return det < 0;
}

Mat4 translateM(D3 d) {
    Mat4 r;
    r.m[0][3] = d.x, r.m[1][3] = d.y, r.m[2][3] = d.z;
    return r;
}
Mat4 scaleM(D3 s) {
    Mat4 r;
    r.m[0][0] = s.x, r.m[1][1] = s.y, r.m[2][2] = s.z;
    return r;
}
// pbrt-v4 Rotate(theta, axis): counter-clockwise about the axis, right-handed.
Mat4 rotateM(double degrees, D3 axis) {
    const D3 a = scaleD(axis, 1 / lenD(axis));
    const double th = degrees * kPiD / 180, s = std::sin(th), c = std::cos(th);
    Mat4 r;
    r.m[0][0] = a.x * a.x + (1 - a.x * a.x) * c;
    r.m[0][1] = a.x * a.y * (1 - c) - a.z * s;
    r.m[0][2] = a.x * a.z * (1 - c) + a.y * s;
    r.m[1][0] = a.x * a.y * (1 - c) + a.z * s;
    r.m[1][1] = a.y * a.y + (1 - a.y * a.y) * c;
    r.m[1][2] = a.y * a.z * (1 - c) - a.x * s;
    r.m[2][0] = a.x * a.z * (1 - c) - a.y * s;
    r.m[2][1] = a.y * a.z * (1 - c) + a.x * s;
    r.m[2][2] = a.z * a.z + (1 - a.z * a.z) * c;
    return r;
}

// ---- Parameter lists: "type name" value-or-[values].
struct Param {
    std::string type, name;
    FileLoc loc;                      ///< of the "type name" string
    std::vector<double> numbers;
    std::vector<FileLoc> numberLocs;
    std::vector<std::string> strings;
    std::vector<bool> bools;
    bool used = false;
    std::string decl() const { return "\"" + type + " " + name + "\""; }
    size_t count() const { return numbers.size() + strings.size() + bools.size(); }
};

class Warnings {
public:
    explicit Warnings(std::vector<std::string>& out) : m_out(out) {}
    void add(const FileLoc& loc, const std::string& message) { m_out.push_back(loc.str() + ": warning: " + message); }
    /// Only the first time `key` is seen.
    void once(const std::string& key, const FileLoc& loc, const std::string& message) {
        if (m_keys.insert(key).second) add(loc, message);
    }

private:
    std::vector<std::string>& m_out;
    std::set<std::string> m_keys;
};

class ParamList {
public:
    ParamList(std::string context, std::vector<Param> params, FileLoc loc, Warnings& warnings)
        : m_context(std::move(context)), m_params(std::move(params)), m_loc(std::move(loc)), m_warnings(warnings) {}

    const std::string& context() const { return m_context; }
    const FileLoc& loc() const { return m_loc; }
    Warnings& warnings() { return m_warnings; }

    [[noreturn]] void fail(const Param& p, const std::string& message) const {
        throw InputError(p.loc, m_context + ": " + p.decl() + ": " + message);
    }
    [[noreturn]] void failHere(const std::string& message) const { throw InputError(m_loc, m_context + ": " + message); }

    /// The parameter called `name`, marked used; its type must be one of `types`.
    const Param* get(const std::string& name, const std::vector<std::string>& types) {
        for (Param& p : m_params) {
            if (p.name != name) continue;
            p.used = true;
            if (std::find(types.begin(), types.end(), p.type) == types.end())
                fail(p, "expected type " + joined(types, " or ") + " for \"" + name + "\"");
            return &p;
        }
        return nullptr;
    }
    bool has(const std::string& name) const {
        return std::any_of(m_params.begin(), m_params.end(), [&](const Param& p) { return p.name == name; });
    }
    const Param& single(const Param& p) const {
        if (p.count() != 1) fail(p, "expected 1 value, got " + std::to_string(p.count()));
        return p;
    }
    std::optional<float> optFloat(const std::string& name) {
        const Param* p = get(name, {"float"});
        if (!p) return std::nullopt;
        return float(single(*p).numbers[0]);
    }
    float oneFloat(const std::string& name, float def) { return optFloat(name).value_or(def); }
    int oneInt(const std::string& name, int def) {
        const Param* p = get(name, {"integer"});
        return p ? int(single(*p).numbers[0]) : def;
    }
    bool oneBool(const std::string& name, bool def) {
        const Param* p = get(name, {"bool"});
        return p ? bool(single(*p).bools[0]) : def;
    }
    std::optional<std::string> optString(const std::string& name) {
        const Param* p = get(name, {"string"});
        if (!p) return std::nullopt;
        return single(*p).strings[0];
    }
    /// All values of an array parameter of `type`, `perItem` numbers per item.
    std::vector<double> numbers(const std::string& name, const std::string& type, size_t perItem) {
        const Param* p = get(name, {type});
        if (!p) return {};
        if (p->numbers.empty() || p->numbers.size() % perItem != 0)
            fail(*p, "expected a non-zero multiple of " + std::to_string(perItem) + " values, got " +
                         std::to_string(p->numbers.size()));
        return p->numbers;
    }
    /// A parameter that pbrt-v4 knows and that does not change our image: a warning if present.
    void ignore(const std::string& name, const std::string& why) {
        for (Param& p : m_params)
            if (p.name == name) {
                p.used = true;
                m_warnings.add(p.loc, m_context + ": " + p.decl() + " ignored (" + why + ")");
            }
    }
    void ignoreSilently(const std::string& name) {
        for (Param& p : m_params)
            if (p.name == name) p.used = true;
    }
    /// Every parameter must have been looked up: pbrt-v4 rejects unused ones too.
    void finish() const {
        for (const Param& p : m_params)
            if (!p.used) fail(p, "unknown parameter");
    }

private:
    std::string m_context;
    std::vector<Param> m_params;
    FileLoc m_loc;
    Warnings& m_warnings;
};

// ---- Materials.
struct MatDef {
    MaterialDesc desc;
    bool noSurface = false;   ///< "interface" / "none": pbrt-v4 gives such shapes no surface
};


// Named spectra of pbrt-v4 (src/pbrt/util/spectrum.cpp) that have an RGB
// conductor preset here; suffix "-eta" or "-k".
std::optional<std::pair<std::string, Rgb>> metalSpectrum(const std::string& spectrum, const std::string& suffix) {
    static const std::map<std::string, std::string> kMetals = {
        {"metal-Au", "gold"}, {"metal-Ag", "silver"}, {"metal-Cu", "copper"}, {"metal-Al", "aluminium"}};
    if (spectrum.size() <= suffix.size() || spectrum.compare(spectrum.size() - suffix.size(), suffix.size(), suffix) != 0)
        return std::nullopt;
    const auto it = kMetals.find(spectrum.substr(0, spectrum.size() - suffix.size()));
    if (it == kMetals.end()) return std::nullopt;
    const std::optional<ConductorPreset> preset = conductorPreset(it->second);
    if (!preset) return std::nullopt;
    return std::make_pair(it->second, suffix == "-eta" ? preset->eta : preset->k);
}

// pbrt-v4's glass spectra as one constant index: the value at 550 nm,
// interpolated in pbrt-v4's own tables (GlassBK7_eta[] ... in spectrum.cpp).
// pbrt-v4 renders them with dispersion; the average colour hardly differs.
const std::map<std::string, float>& glassSpectra() {
    static const std::map<std::string, float> kGlass = {
        {"glass-BK7", 1.5185f}, {"glass-BAF10", 1.6731f}, {"glass-FK51A", 1.4878f}, {"glass-LASF9", 1.8558f},
        {"glass-F5", 1.6771f},  {"glass-F10", 1.7336f},   {"glass-F11", 1.7911f}};
    return kGlass;
}

std::vector<std::string> keysOf(const std::map<std::string, float>& m) {
    std::vector<std::string> k;
    for (const auto& [name, v] : m) k.push_back(name);
    return k;
}

// The three numbers of an "rgb" parameter; negative components are errors,
// and so are components above 1 of a reflectance, as in pbrt-v4
// (ParameterDictionary::extractSpectrumArray in src/pbrt/paramdict.cpp).
Rgb rgbValue(const ParamList& p, const Param& q, bool albedo) {
    if (q.numbers.size() != 3) p.fail(q, "expected 3 values, got " + std::to_string(q.count()));
    const Rgb c(float(q.numbers[0]), float(q.numbers[1]), float(q.numbers[2]));
    for (int i = 0; i < 3; ++i) {
        if (c[i] < 0) p.fail(q, "component " + std::to_string(i + 1) + " is negative");
        if (albedo && c[i] > 1) p.fail(q, "component " + std::to_string(i + 1) + " is above 1 (a reflectance)");
    }
    return c;
}

// A spectrum-valued parameter that must be RGB here (reflectance, L).
// nullopt when absent, or a texture (the caller's default, with a warning).
std::optional<Rgb> rgbParam(ParamList& p, const std::string& name, bool albedo) {
    const Param* q = p.get(name, {"rgb", "spectrum", "blackbody", "texture"});
    if (!q) return std::nullopt;
    if (q->type == "texture") {
        p.warnings().add(q->loc, p.context() + ": " + q->decl() + ": textures are not supported; using the default");
        return std::nullopt;
    }
    if (q->type == "blackbody") p.fail(*q, "blackbody spectra are not supported (give \"rgb " + name + "\")");
    if (q->type == "spectrum") p.fail(*q, "spectra are not supported here (give \"rgb " + name + "\")");
    return rgbValue(p, *q, albedo);
}

// ---- Meshes.
D3 faceNormal(const MeshDesc& m, const MeshDesc::Face& f) {
    D3 n;   // Newell's method: the area vector of the polygon, counter-clockwise
    for (size_t i = 0; i < f.v.size(); ++i) {
        const D3 a = d3(m.positions[f.v[i]]), b = d3(m.positions[f.v[(i + 1) % f.v.size()]]);
        const D3 c = crossD(a, b);
        n = {n.x + c.x, n.y + c.y, n.z + c.z};
    }
    return n;
}

void reverseFace(MeshDesc::Face& f) {
    std::reverse(f.v.begin(), f.v.end());
    std::reverse(f.n.begin(), f.n.end());
}

// Makes every face counter-clockwise about the side its shading normals
// point to (pbrt-v4 turns the geometric normal towards the shading normal
// of meshes with "N": SetShadingGeometry(..., true) in interaction.h).
// Faces without normals, or whose normals cancel, follow `flip`.
void orientAlongNormals(MeshDesc& m, bool flip) {
    for (MeshDesc::Face& f : m.faces) {
        const D3 ng = faceNormal(m, f);
        if (f.n.empty()) {
            if (flip) reverseFace(f);
            continue;
        }
        D3 ns;
        for (uint32_t i : f.n) ns = {ns.x + double(m.normals[i].x), ns.y + double(m.normals[i].y), ns.z + double(m.normals[i].z)};
        const double d = dotD(ng, ns);
        if (d < 0 || (d == 0 && flip)) reverseFace(f);
    }
}

struct MaterialRef {
    int anonymous = 0;     ///< index into Parser::m_anonymous when `named` is empty
    std::string named;
    FileLoc loc;           ///< of the Material / NamedMaterial directive
};

struct GraphicsState {
    Mat4 ctm;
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

struct CameraSetup {
    Mat4 cameraFromWorld;
    float fov = 90;
    FileLoc loc;
};

class Parser {
public:
    Parser(const std::string& path, const std::string& text, SceneDesc& desc)
        : m_desc(desc), m_warnings(desc.warnings) {
        m_searchDir = fs::path(path).parent_path();
        m_files.push_back(std::make_unique<PbrtTokenizer>(path, text));
        MatDef def;   // pbrt-v4's initial material: "diffuse" with its defaults
        def.desc.name = "default";
        def.desc.type = MaterialType::Lambert;
        def.desc.reflectance = Rgb(0.5f);
        def.desc.loc = FileLoc{path};
        m_anonymous.push_back(def);
    }

    void run() {
        while (auto t = next()) directive(*t);
    }
    void finish();

private:
    // ---- tokens
    std::optional<PbrtToken> next() {
        if (m_peek) return std::exchange(m_peek, std::nullopt);
        while (!m_files.empty()) {
            if (auto t = m_files.back()->next()) return t;
            m_files.pop_back();   // the end of an Included file: on with the including one
        }
        return std::nullopt;
    }
    const std::optional<PbrtToken>& peek() {
        if (!m_peek) m_peek = next();
        return m_peek;
    }
    static void checkFloat(const PbrtToken& t, const std::string& context) {
        if (!(std::fabs(t.number) <= double(std::numeric_limits<float>::max())))
            throw InputError(t.loc, context + ": " + t.text + " is out of range for a 32-bit float");
    }
    double number(const PbrtToken& d) {
        const std::optional<PbrtToken> t = next();
        if (!t || t->kind != PbrtToken::Kind::Number)
            throw InputError(t ? t->loc : d.loc, d.text + ": expected a number, got " + describeToken(t));
        checkFloat(*t, d.text);
        return t->number;
    }
    D3 number3(const PbrtToken& d) {
        const double x = number(d), y = number(d), z = number(d);
        return {x, y, z};
    }
    std::string quoted(const PbrtToken& d, const std::string& what) {
        const std::optional<PbrtToken> t = next();
        if (!t || t->kind != PbrtToken::Kind::String)
            throw InputError(t ? t->loc : d.loc, d.text + ": expected " + what + " in quotes, got " + describeToken(t));
        return t->text;
    }
    Mat4 matrix16(const PbrtToken& d) {
        std::optional<PbrtToken> t = next();
        if (!t || t->kind != PbrtToken::Kind::OpenBracket)
            throw InputError(t ? t->loc : d.loc, d.text + ": expected [ and 16 numbers, got " + describeToken(t));
        Mat4 m;
        for (int i = 0; i < 16; ++i) m.m[i / 4][i % 4] = number(d);
        t = next();
        if (!t || t->kind != PbrtToken::Kind::CloseBracket)
            throw InputError(t ? t->loc : d.loc, d.text + ": expected ] after 16 numbers, got " + describeToken(t));
        // The file lists the matrix column by column (the translation is
        // elements 13-15): pbrt-v4 transposes what it reads (scene.cpp, Transform()).
        return transpose(m);
    }
    std::vector<Param> readParams(const std::string& context);
    void addValue(const std::string& context, Param& p, const PbrtToken& v);
    ParamList params(const PbrtToken& d, const std::string& name) {
        const std::string context = d.text + " \"" + name + "\"";
        return ParamList(context, readParams(context), d.loc, m_warnings);
    }

    // ---- directives
    void directive(const PbrtToken& t);
    void requireWorld(const PbrtToken& t) const {
        if (!m_world) throw InputError(t.loc, t.text + ": not allowed before WorldBegin");
    }
    void requireOptions(const PbrtToken& t) const {
        if (m_world) throw InputError(t.loc, t.text + ": not allowed after WorldBegin");
    }
    std::optional<std::string> findFile(const std::string& name, std::string& lookedFor) const;
    std::string resolve(const PbrtToken& d, const std::string& name) const;
    void include(const PbrtToken& d);
    void import(const PbrtToken& d);
    void camera(const PbrtToken& d);
    void film(const PbrtToken& d);
    void ignoredOption(const PbrtToken& d);
    MatDef material(const std::string& type, ParamList& p, const std::string& name);
    float alpha(ParamList& p, bool warnSmooth);
    float dielectricEta(ParamList& p);
    void areaLight(const PbrtToken& d);
    void light(const PbrtToken& d);
    void shape(const PbrtToken& d);
    MeshDesc polygonMesh(ParamList& p, size_t perFace, const std::string& name);
    MeshDesc plyMesh(ParamList& p);

    SceneDesc& m_desc;
    Warnings m_warnings;
    fs::path m_searchDir;
    std::vector<std::unique_ptr<PbrtTokenizer>> m_files;
    std::optional<PbrtToken> m_peek;
    int m_importDepth = 0;

    bool m_world = false;
    GraphicsState m_state;
    struct Pushed {
        GraphicsState state;
        FileLoc loc;
    };
    std::vector<Pushed> m_stack;
    size_t m_stackBase = 0;   ///< an Imported file pops only what it pushed
    std::map<std::string, Mat4> m_coordSystems;

    std::optional<CameraSetup> m_camera;
    int m_width = 1280, m_height = 720;   // pbrt-v4's Film defaults (film.cpp)

    std::vector<MatDef> m_anonymous;
    std::map<std::string, MatDef> m_named;
    std::vector<PendingShape> m_shapes;
};

std::vector<Param> Parser::readParams(const std::string& context) {
    static const std::set<std::string> kTypes = {"integer", "float",  "point2",  "vector2", "point3",   "vector3", "normal",
                                                 "bool",    "string", "texture", "rgb",     "spectrum", "blackbody"};
    std::vector<Param> out;
    while (peek() && peek()->kind == PbrtToken::Kind::String) {
        const PbrtToken decl = *next();
        std::vector<std::string> words;
        for (size_t i = 0; i < decl.text.size();) {
            while (i < decl.text.size() && (decl.text[i] == ' ' || decl.text[i] == '\t')) ++i;
            const size_t s = i;
            while (i < decl.text.size() && decl.text[i] != ' ' && decl.text[i] != '\t') ++i;
            if (i > s) words.push_back(decl.text.substr(s, i - s));
        }
        if (words.size() != 2)
            throw InputError(decl.loc, context + ": \"" + decl.text + "\" is not a parameter declaration (\"type name\")");
        Param p;
        p.loc = decl.loc;
        p.type = words[0] == "normal3" ? "normal" : words[0];
        p.name = words[1];
        if (!kTypes.count(p.type)) {
            // pbrt-v3's names, which pbrt-v4 only reads with --upgrade.
            static const std::map<std::string, std::string> kOld = {{"point", "point3"}, {"vector", "vector3"}, {"color", "rgb"}};
            const auto old = kOld.find(p.type);
            throw InputError(decl.loc, context + ": " + p.decl() + ": unknown parameter type \"" + p.type + "\"" +
                                           (old != kOld.end() ? " (pbrt-v3; pbrt-v4 calls it \"" + old->second + "\")" : ""));
        }
        for (const Param& q : out)
            if (q.name == p.name) throw InputError(decl.loc, context + ": " + p.decl() + ": parameter given twice");
        std::optional<PbrtToken> v = next();
        if (v && v->kind == PbrtToken::Kind::OpenBracket) {
            const FileLoc open = v->loc;
            while (true) {
                v = next();
                if (v && v->kind == PbrtToken::Kind::CloseBracket) break;
                const bool value = v && (v->kind == PbrtToken::Kind::Number || v->kind == PbrtToken::Kind::String ||
                                         v->text == "true" || v->text == "false");
                if (!value)
                    throw InputError(open, context + ": " + p.decl() + ": [ is not closed: expected a value or ], got " +
                                               describeToken(v) +
                                               (v ? " at " + std::to_string(v->loc.line) + ":" + std::to_string(v->loc.col) : ""));
                addValue(context, p, *v);
            }
        } else {
            if (!v) throw InputError(decl.loc, context + ": " + p.decl() + ": no value before the end of the file");
            addValue(context, p, *v);
        }
        out.push_back(std::move(p));
    }
    return out;
}

void Parser::addValue(const std::string& context, Param& p, const PbrtToken& v) {
    const auto bad = [&](const std::string& what) {
        throw InputError(v.loc, context + ": " + p.decl() + ": expected " + what + ", got " + describeToken(v));
    };
    using K = PbrtToken::Kind;
    if (p.type == "bool") {
        // pbrt-v4 writes true/false bare; pbrt-v3's quoted "true" is read as well.
        if ((v.kind != K::Identifier && v.kind != K::String) || (v.text != "true" && v.text != "false"))
            bad("true or false");
        p.bools.push_back(v.text == "true");
    } else if (p.type == "string" || p.type == "texture") {
        if (v.kind != K::String) bad("a quoted string");
        p.strings.push_back(v.text);
    } else if (p.type == "spectrum" && v.kind == K::String) {
        if (!p.numbers.empty()) bad("a number");
        p.strings.push_back(v.text);
    } else {
        if (v.kind != K::Number || !p.strings.empty()) bad("a number");
        checkFloat(v, context + ": " + p.decl());
        if (p.type == "integer") {
            // pbrt-v4's parseInt(): digits only, within 32 bits.
            long long x = 0;
            const char* b = v.text.data() + (v.text[0] == '+' ? 1 : 0);
            const auto [e, ec] = std::from_chars(b, v.text.data() + v.text.size(), x);
            if (ec != std::errc() || e != v.text.data() + v.text.size() || x > std::numeric_limits<int>::max() ||
                x < std::numeric_limits<int>::min())
                bad("a 32-bit integer");
        }
        p.numbers.push_back(v.number);
        p.numberLocs.push_back(v.loc);
    }
}

std::optional<std::string> Parser::findFile(const std::string& name, std::string& lookedFor) const {
    const fs::path p(name);
    // pbrt-v4's ResolveFilename(): relative to the main scene file's
    // directory, also in included files (SetSearchDirectory() is called once).
    const fs::path full = p.is_absolute() || m_searchDir.empty() ? p : m_searchDir / p;
    lookedFor = full.string();
    std::error_code ec;
    if (name.empty() || !fs::is_regular_file(full, ec)) return std::nullopt;
    return lookedFor;
}

std::string Parser::resolve(const PbrtToken& d, const std::string& name) const {
    std::string lookedFor;
    const std::optional<std::string> path = findFile(name, lookedFor);
    if (!path) throw InputError(d.loc, d.text + ": file not found: \"" + name + "\" (looked for " + lookedFor + ")");
    return *path;
}

void Parser::include(const PbrtToken& d) {
    const std::string name = quoted(d, "a file name");
    const std::string path = resolve(d, name);
    if (m_files.size() + size_t(m_importDepth) > 64)
        throw InputError(d.loc, d.text + ": files nested more than 64 deep (does \"" + name + "\" include itself?)");
    std::optional<std::string> text = readWholeFile(path);
    if (!text) throw InputError(d.loc, d.text + ": cannot read " + path);
    // Textual inclusion, as in pbrt-v4: the state carries on in both directions.
    m_files.push_back(std::make_unique<PbrtTokenizer>(path, std::move(*text)));
}

void Parser::import(const PbrtToken& d) {
    requireWorld(d);   // pbrt-v4: "Import statement only allowed inside world definition block"
    const std::string name = quoted(d, "a file name");
    const std::string path = resolve(d, name);
    if (m_files.size() + size_t(m_importDepth) > 64)
        throw InputError(d.loc, d.text + ": files nested more than 64 deep (does \"" + name + "\" import itself?)");
    std::optional<std::string> text = readWholeFile(path);
    if (!text) throw InputError(d.loc, d.text + ": cannot read " + path);
    // pbrt-v4 parses an Imported file with a copy of the graphics state
    // (BasicSceneBuilder::CopyForImport) and keeps only what it defines.
    std::vector<std::unique_ptr<PbrtTokenizer>> outer = std::move(m_files);
    m_files.clear();
    m_files.push_back(std::make_unique<PbrtTokenizer>(path, std::move(*text)));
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
    m_files = std::move(outer);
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
        m_state.ctm = Mat4();
    } else if (d == "Translate") {
        m_state.ctm = m_state.ctm * translateM(number3(t));
    } else if (d == "Scale") {
        m_state.ctm = m_state.ctm * scaleM(number3(t));
    } else if (d == "Rotate") {
        const double angle = number(t);
        const D3 axis = number3(t);
        if (!(lenD(axis) > 0)) throw InputError(t.loc, "Rotate: the axis is zero");
        m_state.ctm = m_state.ctm * rotateM(angle, axis);
    } else if (d == "LookAt") {
        const D3 eye = number3(t), look = number3(t), up = number3(t);
        // pbrt-v4's LookAt() (transform.cpp): camera x = up x dir, y = dir x x, z = dir.
        const D3 dir0 = sub(look, eye);
        if (!(lenD(dir0) > 0)) throw InputError(t.loc, "LookAt: the eye and the look-at point are the same");
        if (!(lenD(up) > 0)) throw InputError(t.loc, "LookAt: the up vector is zero");
        const D3 dir = scaleD(dir0, 1 / lenD(dir0));
        const D3 r0 = crossD(scaleD(up, 1 / lenD(up)), dir);
        if (!(lenD(r0) > 1e-12)) throw InputError(t.loc, "LookAt: the up vector is parallel to the viewing direction");
        const D3 right = scaleD(r0, 1 / lenD(r0)), newUp = crossD(dir, right);
        Mat4 worldFromCamera;
        const D3 cols[4] = {right, newUp, dir, eye};
        for (int c = 0; c < 4; ++c) {
            worldFromCamera.m[0][c] = cols[c].x;
            worldFromCamera.m[1][c] = cols[c].y;
            worldFromCamera.m[2][c] = cols[c].z;
        }
        m_state.ctm = m_state.ctm * *inverse(worldFromCamera);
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
        const std::optional<PbrtToken> value = next();
        if (!value) throw InputError(t.loc, "Option: no value before the end of the file");
        m_warnings.add(t.loc, "Option \"" + name + "\" ignored");
    } else if (d == "WorldBegin") {
        requireOptions(t);
        m_world = true;
        m_state.ctm = Mat4();
        m_coordSystems["world"] = Mat4();
    } else if (d == "WorldEnd") {
        m_warnings.add(t.loc, "WorldEnd ignored (a pbrt-v3 directive; pbrt-v4 has none)");
    } else if (d == "Material") {
        requireWorld(t);
        const std::string type = quoted(t, "a material type");
        ParamList p = params(t, type);
        const std::string where = fs::path(t.loc.file).filename().string() + ":" + std::to_string(t.loc.line);
        MatDef m = material(type, p, type + "@" + where);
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
        MatDef m = material(*type, p, name);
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
        areaLight(t);
    } else if (d == "LightSource") {
        light(t);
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
    if (type != "perspective") p.failHere("unsupported camera type (only \"perspective\")");
    CameraSetup c;
    c.cameraFromWorld = m_state.ctm;
    c.loc = d.loc;
    // pbrt-v4's PerspectiveCamera::Create (cameras.cpp): fov defaults to 90
    // and is the angle of the shorter image axis.
    c.fov = p.oneFloat("fov", 90);
    if (!(c.fov > 0 && c.fov < 180)) p.fail(*p.get("fov", {"float"}), "must be in (0, 180) degrees");
    if (const Param* q = p.get("lensradius", {"float"}); q && p.single(*q).numbers[0] > 0)
        m_warnings.add(q->loc, p.context() + ": " + q->decl() + " ignored: a pinhole camera (no depth of field)");
    p.ignoreSilently("focaldistance");   // only with a lens
    for (const char* name : {"frameaspectratio", "screenwindow"})
        if (const Param* q = p.get(name, {"float"})) p.fail(*q, "not supported (it changes the framing)");
    // The exposure time scales pbrt-v4's image (PixelSensor::Create: imaging ratio = exposure · ISO / 100).
    const float open = p.oneFloat("shutteropen", 0), close = p.oneFloat("shutterclose", 1);
    if (std::fabs(close - open) != 1.0f)
        m_warnings.add(d.loc, p.context() + ": an exposure time other than 1 (shutter " + num(double(open)) + " to " +
                                  num(double(close)) + ") scales pbrt-v4's image; ignored");
    p.finish();
    const std::optional<Mat4> worldFromCamera = inverse(m_state.ctm);
    if (!worldFromCamera) p.failHere("the current transform is singular");
    m_coordSystems["camera"] = *worldFromCamera;   // pbrt-v4 names it so (scene.cpp, Camera())
    m_camera = c;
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

float Parser::alpha(ParamList& p, bool warnSmooth) {
    const auto rough = [&](const std::string& name) -> std::optional<float> {
        const Param* q = p.get(name, {"float", "texture"});
        if (!q) return std::nullopt;
        if (q->type == "texture") {
            m_warnings.add(q->loc, p.context() + ": " + q->decl() + ": textures are not supported; using the default");
            return std::nullopt;
        }
        const float v = float(p.single(*q).numbers[0]);
        if (v < 0) p.fail(*q, "is negative");
        return v;
    };
    const float r = rough("roughness").value_or(0.0f);
    const float u = rough("uroughness").value_or(r), v = rough("vroughness").value_or(r);
    // TrowbridgeReitzDistribution::RoughnessToAlpha (util/scattering.h): alpha = sqrt(roughness).
    const bool remap = p.oneBool("remaproughness", true);
    const float au = remap ? std::sqrt(u) : u, av = remap ? std::sqrt(v) : v;
    float a = au;
    if (au != av) {
        a = 0.5f * (au + av);
        m_warnings.add(p.loc(), p.context() + ": anisotropic roughness (alpha " + num(double(au)) + ", " +
                                    num(double(av)) + ") approximated by the isotropic mean " + num(double(a)));
    }
    // pbrt-v4 treats alpha < 1e-3 as perfectly smooth (EffectivelySmooth()); our
    // GGX clamps alpha to 1e-3 (kMinAlpha), nearly the same image.
    if (a < 1e-3f) {
        if (warnSmooth)
            m_warnings.add(p.loc(), p.context() + ": pbrt-v4 renders it perfectly smooth (alpha " + num(double(a)) +
                                        " < 1e-3); raybundle's GGX uses alpha 1e-3");
        a = 1e-3f;
    }
    if (a > 1) {
        m_warnings.add(p.loc(), p.context() + ": GGX alpha " + num(double(a)) + " clamped to 1");
        a = 1;
    }
    return a;
}

float Parser::dielectricEta(ParamList& p) {
    // DielectricMaterial::Create: "float eta" or a spectrum, default 1.5.
    const Param* q = p.get("eta", {"float", "spectrum", "rgb", "texture"});
    if (!q) return 1.5f;
    if (q->type == "float") {
        const float eta = float(p.single(*q).numbers[0]);
        if (!(eta > 0)) p.fail(*q, "must be positive");
        if (std::fabs(eta - 1.0f) <= 1e-4f) p.fail(*q, "an index of 1 (an invisible surface) is not supported");
        return eta;
    }
    if (q->type == "spectrum" && q->strings.size() == 1) {
        const auto it = glassSpectra().find(q->strings[0]);
        if (it == glassSpectra().end())
            p.fail(*q, "unknown glass spectrum \"" + q->strings[0] + "\" (known: " + joined(keysOf(glassSpectra())) + ")");
        return it->second;
    }
    p.fail(*q, "not supported (give \"float eta\" or a named glass spectrum)");
}

// pbrt-v4 materials (materials.cpp, *Material::Create) as ours.
MatDef Parser::material(const std::string& type, ParamList& p, const std::string& name) {
    MatDef m;
    m.desc.name = name;
    m.desc.loc = p.loc();
    p.ignore("normalmap", "normal maps are not supported");
    p.ignore("displacement", "displacement is not supported");
    if (type == "interface" || type == "none" || type.empty()) {
        m.noSurface = true;
        return m;
    }
    MaterialDesc& d = m.desc;
    if (type == "diffuse") {
        d.type = MaterialType::Lambert;
        d.reflectance = rgbParam(p, "reflectance", true).value_or(Rgb(0.5f));
    } else if (type == "conductor") {
        d.type = MaterialType::Conductor;
        const std::vector<std::string> kTypes = {"rgb", "spectrum", "blackbody", "texture"};
        const Param* eta = p.get("eta", kTypes);
        const Param* k = p.get("k", kTypes);
        const Param* refl = p.get("reflectance", kTypes);
        if (refl && (eta || k)) p.fail(*refl, "cannot be given with eta or k (pbrt-v4 rejects it too)");
        const ConductorPreset copper = *conductorPreset("copper");   // pbrt-v4's default: metal-Cu-eta/-k
        d.eta = copper.eta;
        d.k = copper.k;
        d.preset = "copper";
        if (refl) {
            // ConductorMaterial::GetBxDF (materials.h): eta = 1, k = 2 sqrt(r) / sqrt(1 - r),
            // r clamped to [0, 0.9999]: a conductor whose normal-incidence
            // reflectance is r. The same formula here, per RGB channel.
            if (const std::optional<Rgb> r = rgbParam(p, "reflectance", true)) {
                d.eta = Rgb(1.0f);
                for (int c = 0; c < 3; ++c) {
                    const float rc = std::clamp((*r)[c], 0.0f, 0.9999f);
                    d.k[c] = 2 * std::sqrt(rc) / std::sqrt(1 - rc);
                }
                d.preset.clear();
            }
        }
        std::string etaPreset = "copper", kPreset = "copper";
        const auto read = [&](const Param* q, const std::string& suffix, Rgb& out, std::string& preset) {
            if (!q) return;
            if (q->type == "texture") {
                m_warnings.add(q->loc, p.context() + ": " + q->decl() + ": textures are not supported; using copper's");
            } else if (q->type == "spectrum" && q->strings.size() == 1) {
                const auto metal = metalSpectrum(q->strings[0], suffix);
                if (!metal)
                    p.fail(*q, "spectrum \"" + q->strings[0] + "\" has no RGB preset here (known: metal-Au" + suffix +
                                   ", metal-Ag" + suffix + ", metal-Cu" + suffix + ", metal-Al" + suffix + ")");
                preset = metal->first;
                out = metal->second;
            } else if (q->type == "rgb") {
                out = rgbValue(p, *q, false);
                preset.clear();
            } else {
                p.fail(*q, "not supported (give a named metal spectrum or rgb)");
            }
        };
        read(eta, "-eta", d.eta, etaPreset);
        read(k, "-k", d.k, kPreset);
        if (eta || k) d.preset = etaPreset == kPreset ? etaPreset : "";
        for (int c = 0; c < 3; ++c)
            if (eta && !(d.eta[c] > 0)) p.fail(*eta, "component " + std::to_string(c + 1) + " must be positive");
        d.roughness = alpha(p, true);
    } else if (type == "dielectric") {
        d.type = MaterialType::Dielectric;
        d.ior = dielectricEta(p);
        d.tint = Rgb(1.0f);
        d.roughness = alpha(p, true);
    } else if (type == "coateddiffuse") {
        // CoatedDiffuseMaterial is a diffuse base under a dielectric coat
        // (a stochastic layered BSDF in pbrt-v4). Approximated by our
        // energy-conserving Phong: ks = the coat's normal-incidence Fresnel
        // reflectance ((eta-1)/(eta+1))^2 (0.04 for the default 1.5), kd =
        // reflectance·(1 - ks), and the exponent of the Phong lobe as wide as a
        // microfacet lobe of the coat's alpha, n = 2/alpha^2 - 2 (Walter et
        // al. 2007, §5.2), capped at 10000 (pbrt's smooth coat: alpha -> 0).
        d.type = MaterialType::Phong;
        const Rgb r = rgbParam(p, "reflectance", true).value_or(Rgb(0.5f));
        const float a = alpha(p, false);
        const float eta = dielectricEta(p);
        const float ks = ((eta - 1) / (eta + 1)) * ((eta - 1) / (eta + 1));
        d.ks = Rgb(ks);
        d.kd = r * (1 - ks);
        d.exponent = std::min(2 / (a * a) - 2, 10000.0f);
        for (const char* n : {"thickness", "albedo", "g", "maxdepth", "nsamples"})
            p.ignore(n, "the coating is approximated by a Phong lobe");
        m_warnings.add(p.loc(), p.context() + ": approximated by Phong (ks " + num(double(ks)) + ", kd = reflectance·" +
                                    num(double(1 - ks)) + ", exponent " + num(double(d.exponent)) + ")");
    } else {
        p.failHere("unsupported material type \"" + type +
                   "\" (supported: diffuse, conductor, dielectric, coateddiffuse, interface)");
    }
    return m;
}

void Parser::areaLight(const PbrtToken& d) {
    requireWorld(d);
    const std::string type = quoted(d, "an area light type");
    ParamList p = params(d, type);
    if (type != "diffuse") p.failHere("unsupported area light type (only \"diffuse\")");
    // DiffuseAreaLight::Create (lights.cpp) divides the spectrum by the
    // photometric value of the colour space's illuminant
    // (SpectrumToPhotometric takes only the illuminant part of an RGB
    // illuminant spectrum), so that "rgb L" [1 1 1] renders as RGB (1, 1, 1):
    // our emission is L·scale. No L: the illuminant itself, i.e. white 1.
    const Rgb L = rgbParam(p, "L", false).value_or(Rgb(1.0f));
    const float scale = p.oneFloat("scale", 1);
    if (scale < 0) p.fail(*p.get("scale", {"float"}), "is negative");
    if (const Param* q = p.get("twosided", {"bool"}); q && p.single(*q).bools[0])
        p.fail(*q, "two-sided emitters are not supported (our emitters are one-sided)");
    for (const char* name : {"filename", "power"})
        if (const Param* q = p.get(name, {"string", "float"})) p.fail(*q, "not supported");
    p.finish();
    m_state.areaLight = L * scale;
}

void Parser::light(const PbrtToken& d) {
    requireWorld(d);
    const std::string type = quoted(d, "a light type");
    ParamList p = params(d, type);
    if (type != "infinite")
        p.failHere("unsupported light type (only a uniform \"infinite\" light; use AreaLightSource for emitters)");
    // LightSource "infinite" (lights.cpp): L (default: the illuminant, white
    // 1 after the photometric normalisation), times scale; "illuminance" E
    // rescales by E / pi.
    const Rgb L = rgbParam(p, "L", false).value_or(Rgb(1.0f));
    float scale = p.oneFloat("scale", 1);
    if (scale < 0) p.fail(*p.get("scale", {"float"}), "is negative");
    if (const float e = p.oneFloat("illuminance", -1); e > 0) scale *= e / 3.14159265f;
    for (const char* name : {"filename", "portal"})
        if (const Param* q = p.get(name, {"string", "point3"})) p.fail(*q, "not supported (a uniform environment only)");
    p.finish();
    m_desc.environment += L * scale;
}

// trianglemesh (perFace 3) and bilinearmesh (perFace 4), Triangle::CreateMesh
// and BilinearPatch::CreateMesh in shapes.cpp.
MeshDesc Parser::polygonMesh(ParamList& p, size_t perFace, const std::string& name) {
    const std::vector<double> P = p.numbers("P", "point3", 3);
    if (P.empty()) p.failHere("no \"point3 P\"");
    const size_t nP = P.size() / 3;
    std::vector<double> idx;
    if (const Param* q = p.get("indices", {"integer"})) {
        idx = q->numbers;
        if (idx.empty() || idx.size() % perFace != 0)
            p.fail(*q, "expected a non-zero multiple of " + std::to_string(perFace) + " values, got " +
                           std::to_string(idx.size()));
        for (size_t i = 0; i < idx.size(); ++i)
            if (idx[i] < 0 || idx[i] >= double(nP))
                throw InputError(q->numberLocs[i], p.context() + ": " + q->decl() + ": index " +
                                                       std::to_string(int64_t(idx[i])) + " out of range (" +
                                                       std::to_string(nP) + " points)");
    } else if (nP == perFace) {
        for (size_t i = 0; i < perFace; ++i) idx.push_back(double(i));   // one face, as pbrt-v4 allows
    } else {
        p.failHere("no \"integer indices\" (required unless there are exactly " + std::to_string(perFace) + " points)");
    }
    const std::vector<double> N = p.numbers("N", "normal", 3);
    if (!N.empty() && N.size() != P.size())
        p.fail(*p.get("N", {"normal"}), std::to_string(N.size() / 3) + " normals for " + std::to_string(nP) + " points");
    if (p.has("uv")) {
        p.ignoreSilently("uv");
        m_warnings.once("uv", p.loc(), p.context() + ": \"uv\" ignored (no textures); later ones without a warning");
    }
    p.ignore("S", "shading tangents are not used");
    p.ignoreSilently("faceIndices");   // only for ptex textures
    MeshDesc m;
    m.name = name;
    for (size_t i = 0; i < nP; ++i) m.positions.emplace_back(float(P[3 * i]), float(P[3 * i + 1]), float(P[3 * i + 2]));
    for (size_t i = 0; i < N.size() / 3; ++i) m.normals.emplace_back(float(N[3 * i]), float(N[3 * i + 1]), float(N[3 * i + 2]));
    for (size_t f = 0; f < idx.size(); f += perFace) {
        MeshDesc::Face face;
        // A bilinear patch is p00 p10 p01 p11; as a polygon p00 p10 p11 p01,
        // counter-clockwise about pbrt's n = dpdu x dpdv = (p10-p00) x (p01-p00).
        const size_t order3[] = {0, 1, 2}, order4[] = {0, 1, 3, 2};
        for (size_t k = 0; k < perFace; ++k) face.v.push_back(uint32_t(idx[f + (perFace == 4 ? order4[k] : order3[k])]));
        if (!m.normals.empty()) face.n = face.v;
        m.faces.push_back(std::move(face));
    }
    return m;
}

MeshDesc Parser::plyMesh(ParamList& p) {
    const Param* q = p.get("filename", {"string"});
    if (!q) p.failHere("no \"string filename\"");
    const std::string name = p.single(*q).strings[0];
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0)
        p.fail(*q, "gzip-compressed PLY files are not supported; decompress \"" + name + "\" first");
    std::string lookedFor;
    const std::optional<std::string> path = findFile(name, lookedFor);
    if (!path) p.fail(*q, "file not found: \"" + name + "\" (looked for " + lookedFor + ")");
    const std::optional<std::string> bytes = readWholeFile(*path);
    if (!bytes) p.fail(*q, "cannot read " + *path);
    if (const Param* disp = p.get("displacement", {"texture"})) p.fail(*disp, "displacement is not supported");
    p.ignoreSilently("edgelength");   // only with displacement
    const PlyMesh ply = parsePly(*path, *bytes);
    MeshDesc m;
    m.name = fs::path(name).stem().string();
    m.positions = ply.positions;
    m.normals = ply.normals;
    size_t skipped = 0;
    for (const auto& f : ply.faces) {
        // TriQuadMesh::ReadPLY (util/mesh.cpp) keeps triangles and quads only;
        // a quad becomes a bilinear patch whose n is the ring's counter-clockwise normal.
        if (f.size() != 3 && f.size() != 4) {
            ++skipped;
            continue;
        }
        MeshDesc::Face face;
        face.v = f;
        if (!m.normals.empty()) face.n = f;
        m.faces.push_back(std::move(face));
    }
    if (skipped > 0)
        m_warnings.add(q->loc, p.context() + ": " + std::to_string(skipped) +
                                   " faces with more than 4 vertices skipped, as pbrt-v4 skips them");
    return m;
}

void Parser::shape(const PbrtToken& d) {
    requireWorld(d);
    const std::string type = quoted(d, "a shape type");
    ParamList p = params(d, type);
    if (const Param* a = p.get("alpha", {"float", "texture"}); a && (a->type == "texture" || p.single(*a).numbers[0] != 1))
        p.fail(*a, "alpha cut-outs are not supported");
    if (const Param* e = p.get("emissionfilename", {"string"})) p.fail(*e, "image-textured emission is not supported");
    MeshDesc mesh;
    bool sphere = false;
    if (type == "trianglemesh") {
        mesh = polygonMesh(p, 3, "trianglemesh");
    } else if (type == "bilinearmesh") {
        mesh = polygonMesh(p, 4, "bilinearmesh");
    } else if (type == "plymesh") {
        mesh = plyMesh(p);
    } else if (type == "sphere") {
        // Sphere::Create (shapes.cpp): radius 1, full by default. Partial spheres are not supported.
        sphere = true;
        const float radius = p.oneFloat("radius", 1);
        if (!(radius > 0)) p.fail(*p.get("radius", {"float"}), "must be positive");
        const float zmin = p.oneFloat("zmin", -radius), zmax = p.oneFloat("zmax", radius), phimax = p.oneFloat("phimax", 360);
        if (std::min(zmin, zmax) > -radius || std::max(zmin, zmax) < radius || phimax < 360)
            p.failHere("partial spheres (zmin, zmax, phimax) are not supported");
        mesh = makeIcosphere(0, 4, false, true);
        mesh.name = "sphere";
        for (Vec3& v : mesh.positions) v = v * radius;
    } else {
        p.failHere("unsupported shape type (supported: trianglemesh, plymesh, bilinearmesh, sphere)");
    }
    p.finish();

    const Mat4& ctm = m_state.ctm;
    const std::optional<Mat4> inv = inverse(ctm);
    if (!inv) throw InputError(d.loc, p.context() + ": the current transform is singular");
    for (Vec3& v : mesh.positions) v = f3(applyPoint(ctm, d3(v)));
    for (Vec3& n : mesh.normals) {
        D3 w = applyNormal(*inv, d3(n));
        if (m_state.reverseOrientation && !sphere) w = scaleD(w, -1);   // TriangleMesh: n = -n when reversed
        const double len = lenD(w);
        n = len > 0 ? f3(scaleD(w, 1 / len)) : n;
    }
    // pbrt-v4's surface normal n, whose side emits (DiffuseAreaLight::L) and
    // is the outside of a dielectric:
    // - meshes (Triangle::InteractionFromIntersection, BilinearPatch): the
    //   counter-clockwise normal of the world-space face, flipped when
    //   ReverseOrientation xor the transform swaps handedness, then turned
    //   towards the shading normal N if there is one (which ReverseOrientation negates);
    // - spheres: the object-space outward normal flipped by the same xor,
    //   then transformed (Sphere::InteractionFromIntersection), so a
    //   mirroring transform turns it inward.
    const bool flip = m_state.reverseOrientation != swapsHandedness(ctm);
    if (sphere) {
        orientAlongNormals(mesh, false);   // the transformed normals point outward
        if (flip) {
            for (MeshDesc::Face& f : mesh.faces) reverseFace(f);
            for (Vec3& n : mesh.normals) n = -n;
        }
        // Sphere::Sample (shapes.h) flips only for ReverseOrientation: pbrt-v4's
        // light sampling and its intersections disagree about such a sphere's emitting side.
        if (m_state.areaLight && swapsHandedness(ctm))
            throw InputError(d.loc, p.context() + ": an emitting sphere under a mirroring transform is not supported "
                                                  "(pbrt-v4's Sphere::Sample and Sphere::Intersect disagree on its side)");
    } else {
        orientAlongNormals(mesh, flip);
    }
    if (mesh.faces.empty()) {
        m_warnings.add(d.loc, p.context() + ": no faces; skipped");
        return;
    }
    m_shapes.push_back(PendingShape{std::move(mesh), m_state.material, m_state.areaLight, d.loc});
}

void Parser::finish() {
    if (m_stack.size() > m_stackBase) throw InputError(m_stack.back().loc, "AttributeBegin: no matching AttributeEnd");

    // Materials in the order shapes first use them; an emitting shape uses a
    // copy "<material>+light" with the emission (ours is per material).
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

    if (!m_camera) return;   // the loader frames the scene
    const Mat4 w = *inverse(m_camera->cameraFromWorld);
    const D3 pos = applyPoint(w, {0, 0, 0});
    const D3 x = applyVector(w, {1, 0, 0}), y = applyVector(w, {0, 1, 0}), z = applyVector(w, {0, 0, 1});
    const double lx = lenD(x), ly = lenD(y), lz = lenD(z);
    const double tol = 1e-4 * lz;
    if (std::fabs(lx - lz) > tol || std::fabs(ly - lz) > tol || std::fabs(dotD(x, y)) > tol * lz ||
        std::fabs(dotD(y, z)) > tol * lz || std::fabs(dotD(x, z)) > tol * lz)
        throw InputError(m_camera->loc, "Camera: the camera transform has a non-uniform scale or a shear (not supported)");
    const D3 forward = scaleD(z, 1 / lz), up = scaleD(y, 1 / ly), right = scaleD(x, 1 / lx);
    // pbrt-v4's camera space is left-handed: raster +x is camera +x, which is
    // `right` in the world. Our camera puts forward x up at raster +x. When
    // they disagree (a bare LookAt in a right-handed world) pbrt's image is
    // the mirror image of ours; reflecting the world through the plane of the
    // camera's position, forward and up makes ours the same as pbrt's.
    // Positions and normals are reflected and every face's winding reversed,
    // so each face's counter-clockwise (emitting) side stays the same surface side.
    if (dotD(crossD(forward, up), right) < 0) {
        const auto reflectPoint = [&](Vec3 v) {
            const D3 p = d3(v);
            return f3(sub(p, scaleD(right, 2 * dotD(sub(p, pos), right))));
        };
        for (MeshDesc& m : m_desc.meshes) {
            for (Vec3& v : m.positions) v = reflectPoint(v);
            for (Vec3& n : m.normals) n = f3(sub(d3(n), scaleD(right, 2 * dotD(d3(n), right))));
            for (MeshDesc::Face& f : m.faces) reverseFace(f);
        }
    }
    CameraDesc c;
    c.position = f3(pos);
    c.lookAt = f3(D3{pos.x + forward.x * std::max(1.0, lenD(pos)), pos.y + forward.y * std::max(1.0, lenD(pos)),
                     pos.z + forward.z * std::max(1.0, lenD(pos))});
    c.up = f3(up);
    c.width = m_width;
    c.height = m_height;
    // pbrt's fov spans the shorter axis (the screen window is [-1,1] there).
    const double aspect = double(m_width) / double(m_height);
    const double halfTan = std::tan(double(m_camera->fov) * kPiD / 360);
    c.vfovDegrees = float(aspect > 1 ? double(m_camera->fov) : 360 / kPiD * std::atan(halfTan / aspect));
    m_desc.camera = c;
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
