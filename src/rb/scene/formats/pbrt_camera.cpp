#include "rb/core/text.h"
#include "rb/scene/formats/pbrt_camera.h"

#include "rb/scene/shapes.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace rb::pbrt {

namespace {
constexpr double kPiD = 3.14159265358979323846;
}

CameraSetup readCamera(const std::string& type, ParamList& p, const Affine& cameraFromWorld) {
    if (type != "perspective") p.failHere("unsupported camera type (only \"perspective\")");
    CameraSetup c;
    c.loc = p.loc();
    // fov defaults to 90 and is the angle of the shorter image axis.
    c.fov = p.oneFloat("fov", 90);
    if (!(c.fov > 0 && c.fov < 180)) p.fail(*p.get("fov", {"float"}), "must be in (0, 180) degrees");
    if (const Param* q = p.get("lensradius", {"float"}); q && p.single(*q).numbers[0] > 0)
        p.warnings().add(q->loc, p.context() + ": " + q->decl() + " ignored: a pinhole camera (no depth of field)");
    p.ignoreSilently("focaldistance");   // only with a lens
    for (const char* name : {"frameaspectratio", "screenwindow"})
        if (const Param* q = p.get(name, {"float"})) p.fail(*q, "not supported (it changes the framing)");
    // The exposure time scales pbrt-v4's image (PixelSensor::Create: imaging ratio = exposure · ISO / 100).
    const float open = p.oneFloat("shutteropen", 0), close = p.oneFloat("shutterclose", 1);
    if (std::fabs(close - open) != 1.0f)
        p.warnings().add(p.loc(), p.context() + ": an exposure time other than 1 (shutter " + formatNumber(double(open)) + " to " +
                                      formatNumber(double(close)) + ") scales pbrt-v4's image; ignored");
    p.finish();
    const std::optional<Affine> worldFromCamera = cameraFromWorld.inverse();
    if (!worldFromCamera) p.failHere("the current transform is singular");
    c.worldFromCamera = *worldFromCamera;
    return c;
}

CameraDesc placeCamera(const CameraSetup& cam, int width, int height, std::vector<MeshDesc>& meshes) {
    const Affine& w = cam.worldFromCamera;
    const Vec3 pos = w.point(Vec3(0, 0, 0));
    const Vec3 x = w.vector(Vec3(1, 0, 0)), y = w.vector(Vec3(0, 1, 0)), z = w.vector(Vec3(0, 0, 1));
    const float lx = length(x), ly = length(y), lz = length(z);
    const float tol = 1e-4f * lz;
    if (std::fabs(lx - lz) > tol || std::fabs(ly - lz) > tol || std::fabs(dot(x, y)) > tol * lz ||
        std::fabs(dot(y, z)) > tol * lz || std::fabs(dot(x, z)) > tol * lz)
        throw InputError(cam.loc, "Camera: the camera transform has a non-uniform scale or a shear (not supported)");
    const Vec3 forward = z / lz, up = y / ly, right = x / lx;
    // pbrt-v4's camera space is left-handed: raster +x is camera +x, which is
    // `right` in the world. Our camera puts forward x up at raster +x. When
    // they disagree (a bare LookAt in a right-handed world) pbrt's image is
    // the mirror image of ours; reflecting the world through the plane of the
    // camera's position, forward and up makes ours the same as pbrt's.
    // transformMesh() reverses every face's winding with the reflection, so
    // each face's counter-clockwise (emitting) side stays the same surface side.
    if (dot(cross(forward, up), right) < 0) {
        // x -> x - 2 ((x - pos)·right) right
        const double r[3] = {double(right.x), double(right.y), double(right.z)};
        const double rp = r[0] * double(pos.x) + r[1] * double(pos.y) + r[2] * double(pos.z);
        Affine mirror;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) mirror.a[i][j] = (i == j ? 1 : 0) - 2 * r[i] * r[j];
            mirror.t[i] = 2 * rp * r[i];
        }
        for (MeshDesc& m : meshes) transformMesh(mirror, m);
    }
    CameraDesc c;
    c.position = pos;
    c.lookAt = pos + forward * std::max(1.0f, length(pos));
    c.up = up;
    c.width = width;
    c.height = height;
    // pbrt's fov spans the shorter axis (the screen window is [-1,1] there).
    const double aspect = double(width) / double(height);
    const double halfTan = std::tan(double(cam.fov) * kPiD / 360);
    c.vfovDegrees = float(aspect > 1 ? double(cam.fov) : 360 / kPiD * std::atan(halfTan / aspect));
    return c;
}

}  // namespace rb::pbrt
