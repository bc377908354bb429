#include "rb/scene/scene_info.h"

#include <sstream>
#include <vector>

namespace rb {

std::string describeScene(const Scene& scene) {
    std::ostringstream os;
    os << "scene: " << scene.name() << "\n";
    os << "patches: " << scene.patches().size() << " (input triangles: " << scene.inputTriangles() << ")\n";
    double area = 0;
    std::vector<size_t> perMaterial(scene.materials().size(), 0);
    for (const Patch& p : scene.patches()) {
        area += double(p.area);
        ++perMaterial[p.material];
    }
    os << "total area: " << area << "\n";
    os << "bounds: " << scene.bounds().lo << " - " << scene.bounds().hi << "\n";
    const CameraDesc& c = scene.camera().desc();
    os << "camera: position " << c.position << ", look_at " << c.lookAt << ", up " << c.up << ", vfov "
       << c.vfovDegrees << ", " << c.width << "x" << c.height << "\n";
    os << "objects: " << scene.objects().size() << "\n";
    os << "materials: " << scene.materials().size() << "\n";
    for (size_t i = 0; i < scene.materials().size(); ++i) {
        const Material& m = scene.materials()[i];
        os << "  " << m.name << ": " << m.bsdf->describe();
        if (m.isEmitter()) os << ", emission " << m.emission;
        os << " (" << perMaterial[i] << " patches)\n";
    }
    os << "emitting patches: " << scene.emitters().patchIndices().size() << "\n";
    os << "emitted power: " << scene.emittedPower() << "\n";
    os << "environment: " << scene.environment() << "\n";
    os << "max albedo: " << scene.maxAlbedo() << "\n";
    const SceneRenderHints& r = scene.renderHints();
    if (!r.empty()) {
        os << "render hints:";
        if (!r.method.empty()) os << " method " << r.method;
        if (r.iterations > 0) os << " iterations " << r.iterations;
        if (r.patches > 0) os << " patches " << r.patches;
        if (r.seed) os << " seed " << *r.seed;
        os << "\n";
    }
    return os.str();
}

}  // namespace rb
