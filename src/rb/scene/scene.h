#pragma once
// A built scene, ready to render: tessellated patches, materials, the camera,
// emitters and the ray caster. Built once by the scene builder; read-only
// (and so safe to share between threads) afterwards.

#include "rb/bsdf/bsdf.h"
#include "rb/core/rgb.h"
#include "rb/geometry/camera.h"
#include "rb/geometry/patch.h"
#include "rb/geometry/ray_caster.h"
#include "rb/scene/emitters.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rb {

struct Material {
    std::string name;
    std::shared_ptr<const Bsdf> bsdf;
    /// One-sided diffuse emission: radiance Le leaving the front (geometric-normal) side.
    Rgb emission;
    bool isEmitter() const { return !emission.isBlack(); }
};

/// The optional "render" block of a JSON scene (docs/scene-format.md): defaults the
/// CLI uses where its own flags are absent. Empty/zero fields were not given.
struct SceneRenderHints {
    std::string method;                 ///< e.g. "bundle", "pt"; "" = not given
    int64_t iterations = 0;             ///< 0 = not given
    int patches = 0;                    ///< target patch count; 0 = not given (loadScene applies it)
    std::optional<uint64_t> seed;       ///< not given = nullopt
    bool empty() const { return method.empty() && iterations == 0 && patches == 0 && !seed; }
};

struct SceneObject {
    std::string name;   ///< "floor", "left_wall", ... from the OBJ groups or the JSON
};

class Scene {
public:
    /// Takes ownership of the pieces and builds the BVH and the emitter sampler.
    Scene(std::string name, Camera camera, std::vector<Material> materials, std::vector<SceneObject> objects,
          std::vector<Patch> patches, Rgb environment);
    // The ray caster points into m_patches: a Scene stays where it was built.
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    const std::string& name() const { return m_name; }
    const Camera& camera() const { return m_camera; }
    void setCamera(const Camera& c) { m_camera = c; }
    const std::vector<Material>& materials() const { return m_materials; }
    const std::vector<SceneObject>& objects() const { return m_objects; }
    const std::vector<Patch>& patches() const { return m_patches; }
    const Patch& patch(uint32_t i) const { return m_patches[i]; }
    const Material& materialOf(uint32_t patch) const { return m_materials[m_patches[patch].material]; }
    /// Le of patch i toward direction w (world): emission on the front side, 0 behind.
    Rgb emitted(uint32_t patch, Vec3 w) const {
        const Patch& p = m_patches[patch];
        return dot(w, p.ng) > 0 ? m_materials[p.material].emission : Rgb();
    }
    /// Uniform radiance arriving from infinity along rays that leave the scene.
    Rgb environment() const { return m_environment; }
    const Bounds3& bounds() const { return m_bounds; }
    const RayCaster& rays() const { return *m_rayCaster; }
    const EmitterSampler& emitters() const { return m_emitters; }
    /// Total emitted power Φe = Σ π Le A over emitting patches (RGB, watts per channel
    /// in scene units), plus nothing for the environment, which has no finite area.
    Rgb emittedPower() const { return m_emitters.totalPower(); }
    /// Largest directional albedo of any material (the contraction λ of the transport operator, SK98 §2).
    float maxAlbedo() const;

    /// Render defaults from the scene file (empty for built-ins and plain OBJ/PLY).
    const SceneRenderHints& renderHints() const { return m_renderHints; }
    void setRenderHints(const SceneRenderHints& h) { m_renderHints = h; }
    /// Triangles after fan-triangulating the input faces, before subdivision
    /// (degenerate ones dropped), for `raybundle info`.
    size_t inputTriangles() const { return m_inputTriangles; }
    void setInputTriangles(size_t n) { m_inputTriangles = n; }
    /// What the scene's reader mapped approximately or dropped (SceneDesc::warnings).
    const std::vector<std::string>& warnings() const { return m_warnings; }
    void setWarnings(std::vector<std::string> w) { m_warnings = std::move(w); }

private:
    std::string m_name;
    Camera m_camera;
    std::vector<Material> m_materials;
    std::vector<SceneObject> m_objects;
    std::vector<Patch> m_patches;
    Rgb m_environment;
    Bounds3 m_bounds;
    std::unique_ptr<RayCaster> m_rayCaster;
    EmitterSampler m_emitters;
    SceneRenderHints m_renderHints;
    size_t m_inputTriangles = 0;
    std::vector<std::string> m_warnings;
};

}  // namespace rb
