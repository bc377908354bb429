#include "rb/scene/scene.h"

#include "rb/core/check.h"

#include <algorithm>

namespace rb {

Scene::Scene(std::string name, Camera camera, std::vector<Material> materials, std::vector<SceneObject> objects,
             std::vector<Patch> patches, Rgb environment)
    : m_name(std::move(name)),
      m_camera(camera),
      m_materials(std::move(materials)),
      m_objects(std::move(objects)),
      m_patches(std::move(patches)),
      m_environment(environment) {
    for (const Patch& p : m_patches) {
        RB_CHECK(p.material < m_materials.size());
        for (const Vec3& v : p.p) m_bounds.extend(v);
    }
    for (const Material& m : m_materials) RB_CHECK(m.bsdf != nullptr);
    // The caster keeps a pointer to m_patches, which no longer moves from here on.
    m_rayCaster = std::make_unique<RayCaster>(std::span<const Patch>(m_patches));
    m_emitters = EmitterSampler(m_patches, m_materials);
}

float Scene::maxAlbedo() const {
    float a = 0;
    for (const Material& m : m_materials) a = std::max(a, m.bsdf->maxAlbedo());
    return a;
}

}  // namespace rb
