#include "rb/scene/builder.h"

#include "rb/bsdf/materials.h"
#include "rb/core/check.h"
#include "rb/core/math.h"
#include "rb/scene/contact_split.h"
#include "rb/scene/default_view.h"
#include "rb/scene/tessellate.h"

#include <algorithm>
#include <cmath>

namespace rb {

// About 5 GB of patches; far beyond what any method here can iterate on.
static constexpr size_t kMaxPatches = size_t(50) * 1000 * 1000;

std::shared_ptr<const Bsdf> makeBsdf(const MaterialDesc& m) {
    switch (m.type) {
    case MaterialType::Lambert: return makeLambert(m.reflectance);
    case MaterialType::Phong: return makePhong(m.kd, m.ks, m.exponent);
    case MaterialType::Conductor: return makeRoughConductor(m.eta, m.k, m.roughness);
    case MaterialType::Dielectric: return makeRoughDielectric(m.ior, m.roughness, m.tint);
    }
    RB_CHECK(false);
    return nullptr;
}

std::unique_ptr<Scene> buildScene(SceneDesc desc, const LoadOptions& options) {
    std::vector<InputTriangle> tris = triangulate(desc);
    std::vector<SceneObject> objects;
    for (const MeshDesc& m : desc.meshes) objects.push_back(SceneObject{m.name});
    std::vector<MeshDesc>().swap(desc.meshes);
    const FileLoc where{desc.source.empty() ? desc.name : desc.source};
    if (tris.empty()) throw InputError(where, "scene is empty: no (non-degenerate) triangles");
    // Areas and squared distances are floats: beyond ~1e15 units they overflow
    // (a scale of 1e30 gave NaN pixels), so say so instead of rendering it.
    constexpr float kMaxCoordinate = 1e15f;
    for (const InputTriangle& t : tris)
        for (const Vec3& p : t.p)
            for (int a = 0; a < 3; ++a)
                if (!(std::fabs(p[a]) <= kMaxCoordinate))
                    throw InputError(where, "object \"" + objects.at(t.object).name +
                                                "\" reaches beyond 1e15 scene units after its transform; scale the "
                                                "scene down");

    float maxEdge = options.maxPatchEdge > 0 ? options.maxPatchEdge : 0.0f;
    int target = options.targetPatches;
    if (target <= 0 && !(maxEdge > 0)) target = desc.render.patches;
    // Only a scene modelled far coarser than the method wants (under a quarter
    // of it) is refined by default: the paper's 9.5k-patch room stays as modelled.
    if (target <= 0 && !(maxEdge > 0) && 4 * tris.size() < size_t(options.minimumPatches))
        target = options.minimumPatches;
    if (target > 0) {
        const float e = maxEdgeForTarget(tris, size_t(target));
        if (e > 0) maxEdge = maxEdge > 0 ? std::min(maxEdge, e) : e;
    }
    Bounds3 inputBounds;
    for (const InputTriangle& t : tris)
        for (const Vec3& p : t.p) inputBounds.extend(p);
    if (options.maxEdgeFraction > 0 && !(options.maxPatchEdge > 0)) {
        const float cap = options.maxEdgeFraction * 2 * inputBounds.boundingRadius();
        if (cap > 0) maxEdge = maxEdge > 0 ? std::min(maxEdge, cap) : cap;
    }
    // Guard against a typo such as --max-edge 0.0001 exhausting memory.
    const size_t count = countPatches(tris, maxEdge);
    if (count > kMaxPatches)
        throw InputError(where, "subdivision would make " + std::to_string(count) + " patches (limit " +
                                    std::to_string(kMaxPatches) + "); use a larger maximum patch edge");
    if (options.memoryCheck) {
        SceneSize size;
        size.patches = count;
        std::vector<Vec3> areaNormals;
        areaNormals.reserve(tris.size());
        for (const InputTriangle& t : tris) areaNormals.push_back(cross(t.p[1] - t.p[0], t.p[2] - t.p[0]) * 0.5f);
        size.maxProjectedArea = maxProjectedArea(areaNormals);
        size.radius = double(inputBounds.boundingRadius());
        const CameraDesc cam = desc.camera.value_or(CameraDesc{});
        size.width = options.width > 0 ? options.width : cam.width;
        size.height = options.height > 0 ? options.height : cam.height;
        const std::string shortfall = options.memoryCheck(size);
        if (!shortfall.empty()) throw InputError(where, shortfall);
    }
    std::vector<Patch> patches = subdivide(tris, maxEdge);
    const size_t inputTriangles = tris.size();
    std::vector<InputTriangle>().swap(tris);
    if (options.splitContacts) patches = splitAtContacts(std::move(patches));
    if (patches.empty()) throw InputError(where, "scene is empty: no patches");

    std::vector<Material> materials;
    materials.reserve(desc.materials.size());
    for (const MaterialDesc& m : desc.materials) materials.push_back(Material{m.name, makeBsdf(m), m.emission});

    const auto resized = [&](CameraDesc cam) {
        if (options.width > 0) cam.width = options.width;
        if (options.height > 0) cam.height = options.height;
        return Camera(cam);
    };
    // Without a camera the view is chosen by what it sees, so it needs the built scene.
    auto scene = std::make_unique<Scene>(desc.name, resized(desc.camera.value_or(CameraDesc{})), std::move(materials),
                                         std::move(objects), std::move(patches), desc.environment);
    if (!desc.camera) scene->setCamera(resized(chooseDefaultView(*scene)));
    scene->setWarnings(desc.warnings);
    scene->setInputTriangles(inputTriangles);
    scene->setRenderHints(desc.render);
    return scene;
}

}  // namespace rb
