#include "rb/scene/builtin/scene_kit.h"

#include "rb/bsdf/materials.h"
#include "rb/core/check.h"

namespace rb::kit {

static uint32_t push(SceneDesc& d, MaterialDesc m) {
    d.materials.push_back(std::move(m));
    return uint32_t(d.materials.size() - 1);
}

uint32_t lambert(SceneDesc& d, const std::string& name, Rgb reflectance, Rgb emission) {
    MaterialDesc m;
    m.name = name;
    m.type = MaterialType::Lambert;
    m.reflectance = reflectance;
    m.emission = emission;
    return push(d, m);
}

uint32_t phong(SceneDesc& d, const std::string& name, Rgb kd, Rgb ks, float exponent) {
    MaterialDesc m;
    m.name = name;
    m.type = MaterialType::Phong;
    m.kd = kd;
    m.ks = ks;
    m.exponent = exponent;
    for (int c = 0; c < 3; ++c) RB_CHECK(kd[c] + ks[c] <= 1);   // energy conservation [materials.h]
    return push(d, m);
}

uint32_t conductor(SceneDesc& d, const std::string& name, const std::string& preset, float roughness) {
    MaterialDesc m;
    m.name = name;
    m.type = MaterialType::Conductor;
    m.preset = preset;
    const auto p = conductorPreset(preset);
    RB_CHECK(p.has_value());
    m.eta = p->eta;
    m.k = p->k;
    m.roughness = roughness;
    return push(d, m);
}

Transform place(Vec3 translate, Vec3 scale, Vec3 axis, float degrees) { return Transform(translate, axis, degrees, scale); }

void add(SceneDesc& d, MeshDesc mesh, const std::string& name, const Transform& xf) {
    mesh.name = name;
    xf.apply(mesh);
    d.meshes.push_back(std::move(mesh));
}

void addQuad(SceneDesc& d, uint32_t material, const std::string& name, const Transform& xf) {
    add(d, makeQuad(material), name, xf);
}

}  // namespace rb::kit
