#include "rb/scene/formats/json_writer.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace rb {

namespace {

std::string num(float v) {
    // "-0" would read back as the integer 0; the sign of a zero normal component is kept.
    if (v == 0 && std::signbit(v)) return "-0.0";
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);   // shortest round trip
    return std::string(buf, r.ptr);
}
std::string vec(Vec3 v) { return "[" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + "]"; }
std::string colour(Rgb c) {
    if (c.r == c.g && c.g == c.b) return num(c.r);
    return "[" + num(c.r) + ", " + num(c.g) + ", " + num(c.b) + "]";
}
std::string str(const std::string& s) { return nlohmann::json(s).dump(); }

std::string material(const MaterialDesc& m, const std::string& name) {
    std::string out = "    {\"name\": " + str(name) + ", ";
    switch (m.type) {
    case MaterialType::Lambert: out += "\"type\": \"lambert\", \"reflectance\": " + colour(m.reflectance); break;
    case MaterialType::Phong:
        out += "\"type\": \"phong\", \"kd\": " + colour(m.kd) + ", \"ks\": " + colour(m.ks) + ", \"exponent\": " + num(m.exponent);
        break;
    case MaterialType::Conductor:
        out += "\"type\": \"conductor\", ";
        out += m.preset.empty() ? "\"eta\": " + colour(m.eta) + ", \"k\": " + colour(m.k) : "\"preset\": " + str(m.preset);
        out += ", \"roughness\": " + num(m.roughness);
        break;
    case MaterialType::Dielectric:
        out += "\"type\": \"dielectric\", \"ior\": " + num(m.ior) + ", \"roughness\": " + num(m.roughness) +
               ", \"tint\": " + colour(m.tint);
        break;
    }
    if (!m.emission.isBlack()) out += ", \"emission\": " + colour(m.emission);
    return out + "}";
}

// One object per (material, with normals or not) of a mesh: a JSON mesh has
// one material, and its normals belong to its positions. Vertices are the
// distinct (position, normal) pairs its faces use, in first-use order.
void meshObjects(const MeshDesc& mesh, const std::vector<std::string>& materialNames, std::vector<std::string>& out) {
    std::map<std::pair<uint32_t, bool>, std::vector<size_t>> groups;
    std::vector<std::pair<uint32_t, bool>> order;
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
        const auto key = std::make_pair(mesh.faces[f].material, !mesh.faces[f].n.empty());
        auto [it, added] = groups.try_emplace(key);
        if (added) order.push_back(key);
        it->second.push_back(f);
    }
    for (const auto& key : order) {
        const bool normals = key.second;
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> vertex;
        std::vector<std::pair<uint32_t, uint32_t>> vertices;
        std::string faces;
        for (size_t f : groups[key]) {
            const MeshDesc::Face& face = mesh.faces[f];
            faces += faces.empty() ? "[" : ", [";
            for (size_t k = 0; k < face.v.size(); ++k) {
                const auto pn = std::make_pair(face.v[k], normals ? face.n[k] : 0u);
                auto [it, added] = vertex.try_emplace(pn, uint32_t(vertices.size()));
                if (added) vertices.push_back(pn);
                faces += (k ? ", " : "") + std::to_string(it->second);
            }
            faces += "]";
        }
        std::string o = "    {\"type\": \"mesh\", \"name\": " + str(mesh.name) + ", \"material\": " +
                        str(materialNames.at(key.first)) + ",\n     \"positions\": [";
        for (size_t i = 0; i < vertices.size(); ++i) o += (i ? ", " : "") + vec(mesh.positions.at(vertices[i].first));
        o += "],\n";
        if (normals) {
            o += "     \"normals\": [";
            for (size_t i = 0; i < vertices.size(); ++i) o += (i ? ", " : "") + vec(mesh.normals.at(vertices[i].second));
            o += "],\n";
        }
        out.push_back(o + "     \"faces\": [" + faces + "]}");
    }
}

}  // namespace

std::string jsonSceneText(const SceneDesc& desc, const CameraDesc& camera, const nlohmann::json& render) {
    // JSON material names are unique; imported ones need not be.
    std::vector<std::string> names;
    std::set<std::string> taken;
    for (const MaterialDesc& m : desc.materials) {
        std::string n = m.name.empty() ? "material" : m.name;
        for (int k = 2; taken.count(n); ++k) n = (m.name.empty() ? "material" : m.name) + "#" + std::to_string(k);
        taken.insert(n);
        names.push_back(n);
    }
    std::string out = "{\n";
    out += "  \"description\": " + str("converted by raybundle convert from " + (desc.source.empty() ? desc.name : desc.source)) + ",\n";
    out += "  \"camera\": {\"position\": " + vec(camera.position) + ", \"look_at\": " + vec(camera.lookAt) +
           ", \"up\": " + vec(camera.up) + ", \"vfov\": " + num(camera.vfovDegrees) + ", \"resolution\": [" +
           std::to_string(camera.width) + ", " + std::to_string(camera.height) + "]},\n";
    if (!desc.environment.isBlack()) out += "  \"environment\": " + colour(desc.environment) + ",\n";
    if (!render.empty()) out += "  \"render\": " + render.dump() + ",\n";
    out += "  \"materials\": [\n";
    for (size_t i = 0; i < desc.materials.size(); ++i)
        out += material(desc.materials[i], names[i]) + (i + 1 < desc.materials.size() ? ",\n" : "\n");
    out += "  ],\n  \"objects\": [\n";
    std::vector<std::string> objects;
    for (const MeshDesc& m : desc.meshes) meshObjects(m, names, objects);
    for (size_t i = 0; i < objects.size(); ++i) out += objects[i] + (i + 1 < objects.size() ? ",\n" : "\n");
    return out + "  ]\n}\n";
}

}  // namespace rb
