#include "rb/scene/formats/obj_import.h"

#include "rb/core/error.h"

#include <tiny_obj_loader.h>

#include <charconv>
#include <cmath>
#include <set>
#include <unordered_map>

namespace rb {

namespace {

struct Token {
    std::string text;
    int col = 0;
};

// Splits one line (comment stripped) into blank-separated tokens with columns.
std::vector<Token> tokenize(const std::string& line) {
    std::vector<Token> out;
    size_t i = 0;
    const size_t end = std::min(line.size(), line.find('#'));
    while (i < end) {
        while (i < end && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        const size_t s = i;
        while (i < end && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        if (i > s) out.push_back({line.substr(s, i - s), int(s) + 1});
    }
    return out;
}

// Lines end at \n, \r\n or a lone \r, as tinyobjloader's safeGetline has it:
// our checks must see the lines its parser sees (a lone \r once hid a face
// from them, and tinyobjloader read a normal that did not exist).
template <class F>
void forEachLine(const std::string& text, F&& f) {
    size_t pos = 0;
    int line = 0;
    while (pos <= text.size()) {
        size_t e = text.find_first_of("\r\n", pos);
        if (e == std::string::npos) e = text.size();
        f(text.substr(pos, e - pos), ++line);
        pos = e + (e + 1 < text.size() && text[e] == '\r' && text[e + 1] == '\n' ? 2 : 1);
    }
}

std::optional<double> parseNumber(const std::string& s) {
    double v = 0;
    const char* b = s.data();
    if (!s.empty() && s[0] == '+') ++b;
    const auto [e, ec] = std::from_chars(b, s.data() + s.size(), v);
    // Finite as the float it becomes, too (Ns 1e39 aborted an internal check).
    if (ec != std::errc() || e != s.data() + s.size() || !std::isfinite(float(v))) return std::nullopt;
    return v;
}

// ---- MTL: parsed here (Kd, Ks, Ns, Ke only) so each value keeps its line.
struct MtlEntry {
    MaterialDesc desc;
    int ksLine = 0;
};

void parseMtl(const TextSource& src, std::map<std::string, MtlEntry>& out) {
    MtlEntry* cur = nullptr;
    forEachLine(src.text, [&](const std::string& line, int ln) {
        const auto tok = tokenize(line);
        if (tok.empty()) return;
        const std::string& key = tok[0].text;
        if (key == "newmtl") {
            if (tok.size() < 2) throw InputError(FileLoc{src.label, ln, tok[0].col}, "newmtl without a name");
            // One token, as tinyobjloader reads it, so both agree on the names.
            const std::string name = tok[1].text;
            MtlEntry e;
            e.desc.name = name;
            e.desc.type = MaterialType::Lambert;
            e.desc.reflectance = Rgb(0.0f);
            e.desc.kd = Rgb(0.0f);
            e.desc.exponent = 1;   // tinyobjloader's default Ns
            e.desc.loc = FileLoc{src.label, ln};
            cur = &(out[name] = e);
            return;
        }
        if (key != "Kd" && key != "Ks" && key != "Ke" && key != "Ns") return;
        if (!cur) throw InputError(FileLoc{src.label, ln, tok[0].col}, key + " before any newmtl");
        const std::string where = "material \"" + cur->desc.name + "\": " + key;
        std::vector<float> v;
        for (size_t i = 1; i < tok.size(); ++i) {
            const auto x = parseNumber(tok[i].text);
            if (!x) throw InputError(FileLoc{src.label, ln, tok[i].col}, where + ": \"" + tok[i].text + "\" is not a finite number");
            if (*x < 0) throw InputError(FileLoc{src.label, ln, tok[i].col}, where + ": " + tok[i].text + " is negative");
            if (key != "Ke" && key != "Ns" && *x > 1)
                throw InputError(FileLoc{src.label, ln, tok[i].col}, where + ": " + tok[i].text + " is above 1");
            v.push_back(float(*x));
        }
        const size_t want = key == "Ns" ? 1 : 3;
        if (!(v.size() == want || (want == 3 && v.size() == 1)))
            throw InputError(FileLoc{src.label, ln, tok[0].col},
                             where + ": expected " + (want == 1 ? "1 number" : "1 or 3 numbers") + ", got " +
                                 std::to_string(v.size()));
        const Rgb c = v.size() == 3 ? Rgb(v[0], v[1], v[2]) : Rgb(v[0]);
        if (key == "Kd") cur->desc.kd = cur->desc.reflectance = c;
        else if (key == "Ks") { cur->desc.ks = c; cur->ksLine = ln; }
        else if (key == "Ke") cur->desc.emission = c;
        else cur->desc.exponent = v[0];
    });
    // Kd + Ks > 1 would make the Phong albedo exceed 1 [materials.h].
    for (auto& [name, e] : out) {
        if (e.desc.ks.maxComponent() > 0) {
            e.desc.type = MaterialType::Phong;
            const Rgb sum = e.desc.kd + e.desc.ks;
            for (int c = 0; c < 3; ++c)
                if (sum[c] > 1)
                    throw InputError(FileLoc{e.desc.loc.file, e.ksLine},
                                     "material \"" + name + "\": Kd + Ks = " + std::to_string(sum[c]) +
                                         " is above 1 in channel " + "rgb"[c] + " (energy conservation)");
        }
    }
}

// ---- OBJ: line-by-line checks that tinyobjloader does not make.
struct ObjScan {
    std::vector<std::pair<std::string, FileLoc>> mtllibs;
    std::vector<std::pair<std::string, FileLoc>> usemtls;
};

ObjScan scanObj(const TextSource& src) {
    ObjScan scan;
    size_t counts[3] = {0, 0, 0};   // v, vt, vn so far
    struct Deferred { long idx; int kind; FileLoc loc; };
    std::vector<Deferred> deferred;   // positive indices, checked against the final counts
    static const char* kKindName[3] = {"vertex", "texture coordinate", "normal"};
    forEachLine(src.text, [&](const std::string& line, int ln) {
        const auto tok = tokenize(line);
        if (tok.empty()) return;
        const std::string& key = tok[0].text;
        if (key == "v" || key == "vn" || key == "vt") {
            const size_t need = key == "vt" ? 1 : 3;
            if (tok.size() < need + 1)
                throw InputError(FileLoc{src.label, ln, tok[0].col}, key + " needs " + std::to_string(need) + " numbers");
            for (size_t i = 1; i < tok.size() && i <= 3; ++i)
                if (!parseNumber(tok[i].text))
                    throw InputError(FileLoc{src.label, ln, tok[i].col}, key + ": \"" + tok[i].text + "\" is not a finite number");
            ++counts[key == "v" ? 0 : (key == "vt" ? 1 : 2)];
        } else if (key == "f") {
            if (tok.size() < 4)
                throw InputError(FileLoc{src.label, ln, tok[0].col}, "face with " + std::to_string(tok.size() - 1) +
                                                                         " vertices (need at least 3)");
            for (size_t i = 1; i < tok.size(); ++i) {
                const std::string& t = tok[i].text;
                const FileLoc loc{src.label, ln, tok[i].col};
                size_t start = 0;
                for (int kind = 0; kind < 3 && start <= t.size(); ++kind) {
                    size_t slash = t.find('/', start);
                    if (slash == std::string::npos) slash = t.size();
                    const std::string part = t.substr(start, slash - start);
                    start = slash + 1;
                    if (part.empty()) {
                        if (kind == 0) throw InputError(loc, "face vertex \"" + t + "\" has no vertex index");
                        continue;
                    }
                    long idx = 0;
                    const auto [e, ec] = std::from_chars(part.data(), part.data() + part.size(), idx);
                    if (ec != std::errc() || e != part.data() + part.size())
                        throw InputError(loc, "bad face index \"" + t + "\"");
                    if (idx == 0) throw InputError(loc, "face index 0 is invalid (OBJ indices start at 1)");
                    if (idx < 0 && long(counts[kind]) + idx < 0)
                        throw InputError(loc, std::string("relative ") + kKindName[kind] + " index " + std::to_string(idx) +
                                                  " out of range (" + std::to_string(counts[kind]) + " defined so far)");
                    if (idx > 0) deferred.push_back({idx, kind, loc});
                }
            }
        } else if (key == "mtllib") {
            for (size_t i = 1; i < tok.size(); ++i) scan.mtllibs.push_back({tok[i].text, FileLoc{src.label, ln, tok[i].col}});
        } else if (key == "usemtl") {
            if (tok.size() < 2) throw InputError(FileLoc{src.label, ln, tok[0].col}, "usemtl without a name");
            scan.usemtls.push_back({tok[1].text, FileLoc{src.label, ln, tok[1].col}});
        }
    });
    for (const Deferred& d : deferred)
        if (size_t(d.idx) > counts[d.kind])
            throw InputError(d.loc, std::string(kKindName[d.kind]) + " index " + std::to_string(d.idx) +
                                        " out of range (the file has " + std::to_string(counts[d.kind]) + ")");
    return scan;
}

uint32_t defaultMaterial(SceneDesc& desc) {
    if (auto m = desc.findMaterial("default")) return *m;
    MaterialDesc d;
    d.name = "default";
    d.type = MaterialType::Lambert;
    d.reflectance = Rgb(0.5f);
    desc.materials.push_back(d);
    return uint32_t(desc.materials.size() - 1);
}

}  // namespace

ObjImportResult importObj(const TextSource& obj, const MtlLookup& mtl, const ObjImportOptions& options,
                          SceneDesc& desc) {
    const ObjScan scan = scanObj(obj);

    std::map<std::string, MtlEntry> mtlEntries;
    std::string mtlText;
    // With one material for every face the MTL is not needed, so a missing one is no error.
    const bool needMtl = !options.material;
    for (const auto& [name, loc] : scan.mtllibs) {
        if (!needMtl) break;
        std::optional<TextSource> src = mtl(name);
        if (!src) throw InputError(loc, "mtllib: material file not found: " + name);
        parseMtl(*src, mtlEntries);
        mtlText += src->text + "\n";
    }
    for (const auto& [name, loc] : scan.usemtls) {
        if (!needMtl || mtlEntries.count(name)) continue;
        std::string known;
        for (const auto& [n, e] : mtlEntries) known += (known.empty() ? "" : ", ") + n;
        throw InputError(loc, "usemtl: unknown material \"" + name + "\" (" +
                                  (known.empty() ? std::string("no mtllib materials loaded") : "defined: " + known) + ")");
    }

    tinyobj::ObjReaderConfig config;
    config.triangulate = false;     // we fan-triangulate ourselves (tessellate.cpp)
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(obj.text, mtlText, config))
        throw InputError(FileLoc{obj.label}, "OBJ parse error: " + reader.Error());
    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const auto& tmats = reader.GetMaterials();

    // MTL materials enter desc.materials when a face first uses them.
    std::unordered_map<int, uint32_t> mtlToDesc;
    auto materialFor = [&](const std::string& object, int mtlId) -> uint32_t {
        if (options.material) return *options.material;
        if (auto it = options.objectMaterials.find(object); it != options.objectMaterials.end()) return it->second;
        if (mtlId < 0 || size_t(mtlId) >= tmats.size()) return defaultMaterial(desc);
        if (auto it = mtlToDesc.find(mtlId); it != mtlToDesc.end()) return it->second;
        auto e = mtlEntries.find(tmats[size_t(mtlId)].name);
        if (e == mtlEntries.end()) return defaultMaterial(desc);
        desc.materials.push_back(e->second.desc);
        const uint32_t id = uint32_t(desc.materials.size() - 1);
        mtlToDesc[mtlId] = id;
        return id;
    };

    ObjImportResult result;
    const size_t firstMesh = desc.meshes.size();
    std::map<std::string, size_t> meshByName;   // groups that reappear join their first mesh
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        if (shape.mesh.num_face_vertices.empty()) continue;
        const std::string name = shape.name.empty() ? "object" : shape.name;
        size_t meshIndex;
        if (auto it = meshByName.find(name); it != meshByName.end()) {
            meshIndex = it->second;
        } else {
            desc.meshes.push_back(MeshDesc{});
            desc.meshes.back().name = name;
            meshIndex = desc.meshes.size() - 1;
            meshByName[name] = meshIndex;
            result.objectNames.push_back(name);
        }
        MeshDesc& mesh = desc.meshes[meshIndex];
        std::unordered_map<int, uint32_t> vmap, nmap;
        auto mapIndex = [](std::unordered_map<int, uint32_t>& m, std::vector<Vec3>& dst, const std::vector<float>& src,
                           int i) {
            auto it = m.find(i);
            if (it != m.end()) return it->second;
            dst.push_back({src[3 * size_t(i)], src[3 * size_t(i) + 1], src[3 * size_t(i) + 2]});
            return m[i] = uint32_t(dst.size() - 1);
        };
        // A last guard behind the line checks: no index tinyobjloader returns
        // may reach past what it read.
        for (const tinyobj::index_t& ix : shape.mesh.indices)
            if (ix.vertex_index < 0 || size_t(ix.vertex_index) >= attrib.vertices.size() / 3 ||
                size_t(ix.normal_index + 1) > attrib.normals.size() / 3)
                throw InputError(FileLoc{obj.label}, "OBJ parse error: a face index is out of range");
        size_t offset = 0;
        for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
            const size_t nv = shape.mesh.num_face_vertices[f];
            MeshDesc::Face face;
            bool allNormals = true;
            for (size_t k = 0; k < nv; ++k) allNormals &= shape.mesh.indices[offset + k].normal_index >= 0;
            for (size_t k = 0; k < nv; ++k) {
                const tinyobj::index_t& ix = shape.mesh.indices[offset + k];
                face.v.push_back(mapIndex(vmap, mesh.positions, attrib.vertices, ix.vertex_index));
                if (allNormals) face.n.push_back(mapIndex(nmap, mesh.normals, attrib.normals, ix.normal_index));
            }
            offset += nv;
            const int mtlId = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
            face.material = materialFor(name, mtlId);
            mesh.faces.push_back(std::move(face));
        }
    }
    for (size_t i = firstMesh; i < desc.meshes.size(); ++i) options.transform.apply(desc.meshes[i]);
    result.meshesAdded = result.objectNames.size();
    return result;
}

}  // namespace rb
