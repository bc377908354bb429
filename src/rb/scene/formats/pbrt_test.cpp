// The pbrt-v4 reader: transforms, the camera against pbrt's own projection,
// the Cornell box against its OBJ, emitting sides, materials, files, errors.
#include "rb/bsdf/materials.h"
#include "rb/core/error.h"
#include "rb/scene/builder.h"
#include "rb/scene/formats/pbrt_scene.h"
#include "rb/scene/formats/text_file.h"
#include "rb/scene/loader.h"
#include "rb/testing/temp_dir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

using namespace rb;
using rb::test::TempDir;

namespace {

const std::string kSourceDir = RB_SOURCE_DIR;

SceneDesc parse(const std::string& text) { return parsePbrtScene("t.pbrt", text); }

void expectNear(Vec3 a, Vec3 b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol) << a << " vs " << b;
    EXPECT_NEAR(a.y, b.y, tol) << a << " vs " << b;
    EXPECT_NEAR(a.z, b.z, tol) << a << " vs " << b;
}

// Counter-clockwise (emitting) normal of a face, unit.
Vec3 faceNormal(const MeshDesc& m, const MeshDesc::Face& f) {
    Vec3 n;
    for (size_t i = 0; i < f.v.size(); ++i) n += cross(m.positions[f.v[i]], m.positions[f.v[(i + 1) % f.v.size()]]);
    return normalize(n);
}

// The message of the InputError that parsing `text` throws; "" if none.
std::string errorOf(const std::string& text) {
    try {
        parse(text);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

#define EXPECT_PBRT_ERROR(text, lineCol, needle)                                                   \
    do {                                                                                           \
        const std::string msg_ = errorOf(text);                                                    \
        const std::string prefix_ = std::string("t.pbrt:") + lineCol + ": error: ";                \
        EXPECT_EQ(msg_.substr(0, prefix_.size()), prefix_) << msg_;                                \
        EXPECT_NE(msg_.find(needle), std::string::npos) << msg_;                                   \
        EXPECT_EQ(msg_.find('\n'), std::string::npos) << msg_;                                     \
    } while (0)

const char* kTriangle = R"(Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0])";

}  // namespace

// ---- Parsing and transforms

TEST(PbrtScene, TrianglesUnderNestedTransforms) {
    const SceneDesc d = parse(R"(# a comment
WorldBegin
AttributeBegin
  Translate 1 2 3
  AttributeBegin
    Scale 2 2 2
    Rotate 90 0 0 1   # counter-clockwise about +z
    Shape "trianglemesh" "point3 P" [1 0 0  0 1 0  0 0 1] "integer indices" [0 1 2]
  AttributeEnd
  ConcatTransform [1 0 0 0  0 1 0 0  0 0 1 0  10 20 30 1]
  Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
AttributeEnd
AttributeBegin
  # Column by column: the second column (2 1 0 0) makes x' = x + 2y.
  ConcatTransform [1 0 0 0  2 1 0 0  0 0 1 0  0 0 0 1]
  Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
AttributeEnd
Translate 0 0 7
Transform [1 0 0 0  0 1 0 0  0 0 1 0  0 5 0 1]
Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
)");
    ASSERT_EQ(d.meshes.size(), 4u);
    ASSERT_EQ(d.meshes[0].positions.size(), 3u);
    // T(1,2,3) S(2) Rz(90): (1,0,0) -> (0,1,0) -> (0,2,0) -> (1,4,3).
    expectNear(d.meshes[0].positions[0], Vec3(1, 4, 3));
    expectNear(d.meshes[0].positions[1], Vec3(-1, 2, 3));
    expectNear(d.meshes[0].positions[2], Vec3(1, 2, 5));
    expectNear(d.meshes[1].positions[0], Vec3(11, 22, 33));
    expectNear(d.meshes[1].positions[1], Vec3(12, 22, 33));
    expectNear(d.meshes[1].positions[2], Vec3(11, 23, 33));
    expectNear(d.meshes[2].positions[1], Vec3(1, 0, 0));
    expectNear(d.meshes[2].positions[2], Vec3(2, 1, 0));
    // Transform replaces the CTM (the Translate before it is gone).
    expectNear(d.meshes[3].positions[2], Vec3(0, 6, 0));
    ASSERT_EQ(d.meshes[0].faces.size(), 1u);
    EXPECT_EQ(d.meshes[0].faces[0].v, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_FALSE(d.camera.has_value());
    EXPECT_TRUE(d.warnings.empty());
    // pbrt-v4's initial material: diffuse 0.5.
    ASSERT_EQ(d.materials.size(), 1u);
    EXPECT_EQ(d.materials[0].type, MaterialType::Lambert);
    EXPECT_EQ(d.materials[0].reflectance, Rgb(0.5f));
}

TEST(PbrtScene, CoordSysTransformCameraPlacesObjectsAtTheCamera) {
    const SceneDesc d = parse(R"(LookAt 1 2 3  1 2 10  0 1 0
Camera "perspective"
WorldBegin
CoordSysTransform "camera"
Shape "trianglemesh" "point3 P" [0 0 0  0 0 1  1 0 1]
)");
    ASSERT_EQ(d.meshes.size(), 1u);
    expectNear(d.meshes[0].positions[0], Vec3(1, 2, 3));
    expectNear(d.meshes[0].positions[1], Vec3(1, 2, 4));   // camera +z = forward
}

TEST(PbrtScene, BilinearMeshIsOneQuadInRingOrder) {
    const SceneDesc d = parse(
        "WorldBegin\nShape \"bilinearmesh\" \"point3 P\" [0 0 0  1 0 0  0 1 0  1 1 0] \"integer indices\" [0 1 2 3]\n");
    ASSERT_EQ(d.meshes.size(), 1u);
    ASSERT_EQ(d.meshes[0].faces.size(), 1u);
    // p00 p10 p01 p11 -> the ring p00 p10 p11 p01, counter-clockwise about
    // pbrt's n = (p10 - p00) x (p01 - p00) = +z.
    EXPECT_EQ(d.meshes[0].faces[0].v, (std::vector<uint32_t>{0, 1, 3, 2}));
    expectNear(faceNormal(d.meshes[0], d.meshes[0].faces[0]), Vec3(0, 0, 1));
}

TEST(PbrtScene, SphereIsAScaledIcosphere) {
    const SceneDesc d = parse("WorldBegin\nTranslate 0 0 5\nShape \"sphere\" \"float radius\" 2\n");
    ASSERT_EQ(d.meshes.size(), 1u);
    EXPECT_EQ(d.meshes[0].faces.size(), 20u * 256u);   // level 4
    for (const Vec3& p : d.meshes[0].positions) EXPECT_NEAR(length(p - Vec3(0, 0, 5)), 2.0f, 1e-4f);
}

// ---- The camera, against pbrt-v4's projection computed by hand:
// cameraFromWorld = [Scale(-1,1,1)] LookAt; camera x = up x dir (LookAt in
// transform.cpp); screen = (x, y) / (z tan(fov/2)); the screen window spans
// [-1, 1] on the shorter axis; raster y points down (cameras.cpp).
namespace {

struct PbrtView {
    Vec3 eye, look, up;
    float fov;
    int w, h;
    bool flipX;   // "Scale -1 1 1" before LookAt
};

Vec2 pbrtRaster(const PbrtView& v, Vec3 p) {
    const Vec3 dir = normalize(v.look - v.eye);
    const Vec3 right = normalize(cross(normalize(v.up), dir));
    const Vec3 newUp = cross(dir, right);
    const Vec3 q = p - v.eye;
    const float x = dot(q, right) * (v.flipX ? -1.0f : 1.0f), y = dot(q, newUp), z = dot(q, dir);
    const float t = std::tan(v.fov * 0.5f * 3.14159265f / 180.0f);
    const float sx = x / (z * t), sy = y / (z * t);
    const float frame = float(v.w) / float(v.h);
    const float xmax = frame > 1 ? frame : 1.0f, ymax = frame > 1 ? 1.0f : 1.0f / frame;
    return Vec2((sx + xmax) / (2 * xmax) * float(v.w), (ymax - sy) / (2 * ymax) * float(v.h));
}

std::string viewText(const PbrtView& v, Vec3 p) {
    std::ostringstream s;
    if (v.flipX) s << "Scale -1 1 1\n";
    s << "LookAt " << v.eye.x << " " << v.eye.y << " " << v.eye.z << "  " << v.look.x << " " << v.look.y << " " << v.look.z
      << "  " << v.up.x << " " << v.up.y << " " << v.up.z << "\n";
    s << "Camera \"perspective\" \"float fov\" " << v.fov << "\n";
    s << "Film \"rgb\" \"integer xresolution\" " << v.w << " \"integer yresolution\" " << v.h << "\n";
    s << "WorldBegin\nShape \"trianglemesh\" \"point3 P\" [" << p.x << " " << p.y << " " << p.z << "  " << p.x + 1 << " "
      << p.y << " " << p.z << "  " << p.x << " " << p.y + 1 << " " << p.z << "]\n";
    return s.str();
}

}  // namespace

TEST(PbrtCamera, ProjectionMatchesPbrtWithAndWithoutMirroring) {
    const Vec3 points[] = {{1.3f, 0.7f, 2.0f}, {-0.9f, -0.4f, 3.5f}, {0.2f, 1.1f, 6.0f}};
    for (bool flip : {false, true})
        for (auto [w, h] : {std::pair{640, 360}, std::pair{300, 600}, std::pair{256, 256}}) {
            const PbrtView v{{0.5f, 0.2f, -4}, {0.1f, 0.3f, 0}, {0.1f, 1, 0.2f}, 50, w, h, flip};
            for (Vec3 p : points) {
                const SceneDesc d = parse(viewText(v, p));
                ASSERT_TRUE(d.camera.has_value());
                EXPECT_EQ(d.camera->width, w);
                EXPECT_EQ(d.camera->height, h);
                // Where the triangle's first vertex lands on our film is where pbrt puts p.
                const std::optional<Vec2> ours = Camera(*d.camera).project(d.meshes.at(0).positions.at(0));
                const Vec2 theirs = pbrtRaster(v, p);
                ASSERT_TRUE(ours.has_value()) << p;
                EXPECT_NEAR(ours->x, theirs.x, 2e-3f) << "flip " << flip << " " << w << "x" << h << " " << p;
                EXPECT_NEAR(ours->y, theirs.y, 2e-3f) << "flip " << flip << " " << w << "x" << h << " " << p;
            }
        }
}

TEST(PbrtCamera, BareLookAtMirrorsTheWorldAndKeepsFacesTowardsTheCamera) {
    // A bare LookAt down +z with +y up: pbrt's raster +x is world +x, ours
    // (forward x up) is -x, so the world is mirrored through x = eye.x.
    const SceneDesc d = parse(R"(LookAt 2 0 -5  2 0 0  0 1 0
Camera "perspective"
WorldBegin
Shape "trianglemesh" "point3 P" [3 0 0  4 0 0  3 1 0]
)");
    ASSERT_TRUE(d.camera.has_value());
    expectNear(d.meshes[0].positions[0], Vec3(1, 0, 0));
    expectNear(d.meshes[0].positions[1], Vec3(0, 0, 0));
    // pbrt's n = (p1-p0) x (p2-p0) = +z points away from the camera; after the mirror it still does.
    expectNear(faceNormal(d.meshes[0], d.meshes[0].faces[0]), Vec3(0, 0, 1));
    // With Scale -1 1 1 nothing moves.
    const SceneDesc e = parse("Scale -1 1 1\nLookAt 2 0 -5  2 0 0  0 1 0\nCamera \"perspective\"\nWorldBegin\n" +
                              std::string("Shape \"trianglemesh\" \"point3 P\" [3 0 0  4 0 0  3 1 0]\n"));
    expectNear(e.meshes[0].positions[0], Vec3(3, 0, 0));
    expectNear(faceNormal(e.meshes[0], e.meshes[0].faces[0]), Vec3(0, 0, 1));
}

TEST(PbrtCamera, FovIsTheShorterAxisAngle) {
    const auto vfov = [](const std::string& film) {
        return parse("Camera \"perspective\" \"float fov\" 60\n" + film + "WorldBegin\n").camera.value().vfovDegrees;
    };
    EXPECT_NEAR(vfov("Film \"rgb\" \"integer xresolution\" 800 \"integer yresolution\" 400\n"), 60.0f, 1e-4f);
    // Portrait: the horizontal angle is 60, so tan(v/2) = tan(30°) · 2.
    const float expected = 2 * std::atan(std::tan(30.0f * 3.14159265f / 180) * 2) * 180 / 3.14159265f;
    EXPECT_NEAR(vfov("Film \"rgb\" \"integer xresolution\" 400 \"integer yresolution\" 800\n"), expected, 1e-3f);
    // Defaults: fov 90, 1280x720.
    const SceneDesc d = parse("Camera \"perspective\"\nWorldBegin\n");
    EXPECT_NEAR(d.camera->vfovDegrees, 90.0f, 1e-4f);
    EXPECT_EQ(d.camera->width, 1280);
    EXPECT_EQ(d.camera->height, 720);
}

// ---- The Cornell box: scenes/cornell.pbrt against data/cornell-box.obj.
TEST(PbrtScene, CornellMatchesTheObj) {
    const std::string path = kSourceDir + "/scenes/cornell.pbrt";
    const SceneDesc desc = parsePbrtScene(path, readWholeFile(path).value());
    EXPECT_TRUE(desc.warnings.empty()) << desc.warnings.front();
    const auto pbrt = buildScene(desc, LoadOptions{});
    const auto obj = loadScene(kSourceDir + "/data/cornell-box.obj");
    EXPECT_EQ(pbrt->patches().size(), obj->patches().size());
    EXPECT_EQ(pbrt->inputTriangles(), obj->inputTriangles());
    const auto areas = [](const Scene& s) {
        std::map<std::string, double> a;
        for (uint32_t i = 0; i < s.patches().size(); ++i) {
            std::string name = s.materialOf(i).name;
            if (const size_t plus = name.find("+light"); plus != std::string::npos) name.resize(plus);
            a[name] += double(s.patch(i).area);
        }
        return a;
    };
    const auto ap = areas(*pbrt), ao = areas(*obj);
    ASSERT_EQ(ap.size(), ao.size());
    for (const auto& [name, area] : ao) {
        ASSERT_TRUE(ap.count(name)) << name;
        EXPECT_NEAR(ap.at(name), area, 1e-6 * area) << name;
    }
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(pbrt->emittedPower()[c], obj->emittedPower()[c], 1e-5f * obj->emittedPower()[c]);
    EXPECT_GT(pbrt->emittedPower().r, 0.0f);
    // The light emits downwards, into the room.
    for (uint32_t i = 0; i < pbrt->patches().size(); ++i)
        if (pbrt->materialOf(i).isEmitter()) {
            EXPECT_FALSE(pbrt->emitted(i, Vec3(0, -1, 0)).isBlack());
            EXPECT_TRUE(pbrt->emitted(i, Vec3(0, 1, 0)).isBlack());
        }
    // Same view: the light's centre and corners of the red (x = 556) and green walls.
    EXPECT_EQ(pbrt->camera().width(), obj->camera().width());
    EXPECT_EQ(pbrt->camera().height(), obj->camera().height());
    for (Vec3 p : {Vec3(278, 548.7f, 279.5f), Vec3(552.8f, 0, 0), Vec3(556, 548.8f, 559.2f), Vec3(0, 0, 559.2f)}) {
        const auto a = pbrt->camera().project(p), b = obj->camera().project(p);
        ASSERT_TRUE(a && b) << p;
        EXPECT_NEAR(a->x, b->x, 1e-2f) << p;
        EXPECT_NEAR(a->y, b->y, 1e-2f) << p;
    }
    // The red wall is on the left of the image, the green one on the right (a
    // mirrored world would pass the tests above).
    int red = 0, green = 0;
    for (uint32_t i = 0; i < pbrt->patches().size(); ++i) {
        const std::string& name = pbrt->materialOf(i).name;
        if (name != "red" && name != "green") continue;
        const auto at = pbrt->camera().project(pbrt->patch(i).centroid());
        ASSERT_TRUE(at.has_value());
        EXPECT_EQ(at->x < 256, name == "red") << name << " at x " << at->x;
        ++(name == "red" ? red : green);
    }
    EXPECT_EQ(red, 2);
    EXPECT_EQ(green, 2);
}

// ---- Which side emits (pbrt-v4's n, shapes.h/interaction.h).
namespace {
Vec3 emittingNormal(const std::string& before, const std::string& shape = kTriangle) {
    const SceneDesc d = parse("WorldBegin\nAreaLightSource \"diffuse\" \"rgb L\" [1 2 3]\n" + before + "\n" + shape + "\n");
    EXPECT_EQ(d.meshes.size(), 1u);
    EXPECT_EQ(d.materials.at(d.meshes.at(0).faces.at(0).material).emission, Rgb(1, 2, 3));
    return faceNormal(d.meshes[0], d.meshes[0].faces[0]);
}
}  // namespace

TEST(PbrtScene, EmittingSideFollowsReverseOrientationAndMirroring) {
    expectNear(emittingNormal(""), Vec3(0, 0, 1));                     // counter-clockwise
    expectNear(emittingNormal("ReverseOrientation"), Vec3(0, 0, -1));
    // A mirroring transform: the world-space winding flips, pbrt flips n back
    // (transformSwapsHandedness): the object's +z side, transformed, emits.
    expectNear(emittingNormal("Scale -1 1 1"), Vec3(0, 0, 1));
    expectNear(emittingNormal("Scale 1 1 -1"), Vec3(0, 0, -1));
    expectNear(emittingNormal("Scale 1 1 -1\nReverseOrientation"), Vec3(0, 0, 1));
    // Shading normals decide (the geometric normal is turned towards them).
    expectNear(emittingNormal("", R"(Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0] "normal N" [0 0 -1  0 0 -1  0 0 -1])"),
               Vec3(0, 0, -1));
    expectNear(emittingNormal("ReverseOrientation",
                              R"(Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0] "normal N" [0 0 -1  0 0 -1  0 0 -1])"),
               Vec3(0, 0, 1));
}

TEST(PbrtScene, SphereEmitsOutwardUnlessReversed) {
    for (bool reverse : {false, true}) {
        const SceneDesc d = parse(std::string("WorldBegin\nAreaLightSource \"diffuse\"\nTranslate 1 2 3\n") +
                                  (reverse ? "ReverseOrientation\n" : "") + "Shape \"sphere\"\n");
        const MeshDesc& m = d.meshes.at(0);
        EXPECT_EQ(d.materials.at(m.faces[0].material).emission, Rgb(1.0f));   // L defaults to the illuminant: white 1
        for (const MeshDesc::Face& f : m.faces) {
            const Vec3 c = (m.positions[f.v[0]] + m.positions[f.v[1]] + m.positions[f.v[2]]) * (1.0f / 3) - Vec3(1, 2, 3);
            const float s = dot(faceNormal(m, f), normalize(c));
            ASSERT_GT(reverse ? -s : s, 0.9f);
            ASSERT_GT(dot(m.normals[f.n[0]], faceNormal(m, f)), 0.0f);   // shading normals on the same side
        }
    }
    EXPECT_NE(errorOf("WorldBegin\nAreaLightSource \"diffuse\"\nScale -1 1 1\nShape \"sphere\"\n").find("mirroring"),
              std::string::npos);
}

// ---- Materials and lights.
TEST(PbrtScene, MaterialsMapToOurs) {
    const SceneDesc d = parse(R"(WorldBegin
MakeNamedMaterial "gold" "string type" "conductor" "spectrum eta" "metal-Au-eta" "spectrum k" "metal-Au-k" "float roughness" 0.01
MakeNamedMaterial "cu" "string type" "conductor" "float roughness" 0.04 "bool remaproughness" false
MakeNamedMaterial "r" "string type" "conductor" "rgb reflectance" [0.5 0.8 0]
MakeNamedMaterial "glass" "string type" "dielectric" "spectrum eta" "glass-BK7"
MakeNamedMaterial "coat" "string type" "coateddiffuse" "rgb reflectance" [0.5 0.5 0.5] "float roughness" 0.01
NamedMaterial "gold"
Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
NamedMaterial "cu"
Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
NamedMaterial "r"
Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
NamedMaterial "glass"
Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
NamedMaterial "coat"
Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
Material "dielectric"
Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
)");
    ASSERT_EQ(d.materials.size(), 6u);
    const MaterialDesc& gold = d.materials[0];
    EXPECT_EQ(gold.type, MaterialType::Conductor);
    EXPECT_EQ(gold.preset, "gold");
    EXPECT_EQ(gold.eta, conductorPreset("gold")->eta);
    EXPECT_EQ(gold.k, conductorPreset("gold")->k);
    EXPECT_NEAR(gold.roughness, 0.1f, 1e-6f);   // alpha = sqrt(roughness)
    const MaterialDesc& cu = d.materials[1];
    EXPECT_EQ(cu.eta, conductorPreset("copper")->eta);   // pbrt-v4's default metal
    EXPECT_NEAR(cu.roughness, 0.04f, 1e-6f);
    const MaterialDesc& r = d.materials[2];
    EXPECT_EQ(r.eta, Rgb(1.0f));
    // Normal-incidence Fresnel with eta 1: k^2 / (4 + k^2) = reflectance.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.k[c] * r.k[c] / (4 + r.k[c] * r.k[c]), (Rgb(0.5f, 0.8f, 0)[c]), 1e-5f);
    EXPECT_EQ(d.materials[3].type, MaterialType::Dielectric);
    EXPECT_NEAR(d.materials[3].ior, 1.5185f, 1e-6f);
    EXPECT_NEAR(d.materials[3].roughness, 1e-3f, 1e-9f);   // smooth: our minimum alpha
    const MaterialDesc& coat = d.materials[4];
    EXPECT_EQ(coat.type, MaterialType::Phong);
    EXPECT_NEAR(coat.ks.r, 0.04f, 1e-6f);
    EXPECT_NEAR(coat.kd.g, 0.5f * 0.96f, 1e-6f);
    EXPECT_NEAR(coat.exponent, 2 / 0.01f - 2, 1e-2f);
    EXPECT_NEAR(d.materials[5].ior, 1.5f, 1e-6f);
    // Warnings: the "r" conductor, the glass and the anonymous dielectric are smooth in pbrt; the coat is approximate.
    EXPECT_EQ(d.warnings.size(), 3u + 1u);
}

TEST(PbrtScene, AreaLightsMakeMaterialVariantsAndTexturesWarn) {
    const SceneDesc d = parse(R"(WorldBegin
Texture "checks" "spectrum" "checkerboard"
NamedMaterial "m"
Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [2 4 6] "float scale" 0.5
  Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
AttributeEnd
Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0]
MakeNamedMaterial "m" "string type" "diffuse" "texture reflectance" "checks"
LightSource "infinite" "rgb L" [0.1 0.2 0.3] "float scale" 2
)");
    ASSERT_EQ(d.materials.size(), 2u);
    EXPECT_EQ(d.materials[0].name, "m");
    EXPECT_EQ(d.materials[0].reflectance, Rgb(0.5f));   // the texture's material falls back to the default
    EXPECT_TRUE(d.materials[0].emission.isBlack());
    EXPECT_EQ(d.materials[1].name, "m+light");
    EXPECT_EQ(d.materials[1].emission, Rgb(1, 2, 3));
    EXPECT_EQ(d.meshes.at(2).faces[0].material, 0u);   // the light ended with its attribute block
    expectNear(Vec3(d.environment.r, d.environment.g, d.environment.b), Vec3(0.2f, 0.4f, 0.6f));
    ASSERT_EQ(d.warnings.size(), 2u);   // the Texture line, the texture parameter
    EXPECT_EQ(d.warnings[0].rfind("t.pbrt:2:1: warning: Texture \"checks\"", 0), 0u) << d.warnings[0];
    EXPECT_EQ(d.warnings[1].rfind("t.pbrt:10:", 0), 0u) << d.warnings[1];
}

TEST(PbrtScene, InterfaceMaterialSkipsTheShape) {
    const SceneDesc d = parse("WorldBegin\nMaterial \"interface\"\n" + std::string(kTriangle) + "\n");
    EXPECT_TRUE(d.meshes.empty());
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_EQ(d.warnings[0].rfind("t.pbrt:3:1: warning: ", 0), 0u) << d.warnings[0];
}

// ---- Files: Include, Import, plymesh.
TEST(PbrtScene, IncludesResolveAgainstTheMainFilesDirectory) {
    TempDir dir("pbrt_include");
    std::filesystem::create_directories(dir.path("sub"));
    // sub/a.pbrt includes "b.pbrt": pbrt-v4 finds it next to the main file, not in sub/.
    dir.write("sub/a.pbrt", "Translate 0 0 1\nInclude \"b.pbrt\"\n");
    dir.write("b.pbrt", "Shape \"plymesh\" \"string filename\" \"m.ply\"\n");
    dir.write("m.ply", "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
                       "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 0\n3 0 1 2\n4 0 1 2 3\n5 0 1 2 3 4\n");
    dir.write("i.pbrt", "Translate 100 0 0\nMakeNamedMaterial \"fromImport\" \"string type\" \"diffuse\"\n" +
                            std::string(kTriangle) + "\n");
    const std::string main = "WorldBegin\nAttributeBegin\nInclude \"sub/a.pbrt\"\nAttributeEnd\nImport \"i.pbrt\"\n"
                             "NamedMaterial \"fromImport\"\n" + std::string(kTriangle) + "\n";
    const std::string path = dir.write("main.pbrt", main);
    const SceneDesc d = parsePbrtScene(path, main);
    ASSERT_EQ(d.meshes.size(), 3u);
    EXPECT_EQ(d.meshes[0].name, "m");
    ASSERT_EQ(d.meshes[0].faces.size(), 2u);   // the pentagon is skipped, as pbrt-v4 does
    EXPECT_EQ(d.meshes[0].faces[1].v, (std::vector<uint32_t>{0, 1, 2, 3}));
    expectNear(d.meshes[0].positions[2], Vec3(1, 1, 1));   // the Translate of the included file
    expectNear(d.meshes[1].positions[1], Vec3(101, 0, 0));
    expectNear(d.meshes[2].positions[1], Vec3(1, 0, 0));   // the Import's Translate stayed inside it
    EXPECT_EQ(d.materials.at(d.meshes[2].faces[0].material).name, "fromImport");
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_NE(d.warnings[0].find("b.pbrt:1:"), std::string::npos) << d.warnings[0];
    // An error in an included file names that file's line and column.
    dir.write("bad.pbrt", "\n  Shape \"cone\"\n");
    try {
        parsePbrtScene(path, "WorldBegin\nInclude \"bad.pbrt\"\n");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.loc().file, dir.path("bad.pbrt"));
        EXPECT_EQ(e.loc().line, 2);
        EXPECT_EQ(e.loc().col, 3);
    }
}

// ---- Errors: one line at file:line:col naming the directive or parameter.
TEST(PbrtErrors, EachAtItsLocation) {
    EXPECT_PBRT_ERROR("WorldBegin\n  Frobnicate 1", "2:3", "unknown directive \"Frobnicate\"");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"disk\"", "2:1", "Shape \"disk\": unsupported shape type");
    EXPECT_PBRT_ERROR("WorldBegin\nMaterial \"hair\"", "2:1", "Material \"hair\": unsupported material type");
    EXPECT_PBRT_ERROR("WorldBegin\nLightSource \"point\"", "2:1", "LightSource \"point\": unsupported light type");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"sphere\" \"rgb radius\" [1 1 1]", "2:16", "\"rgb radius\": expected type float");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"sphere\" \"float radius\" [1 2]", "2:16", "\"float radius\": expected 1 value, got 2");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"sphere\" \"float radiu\" 1", "2:16", "\"float radiu\": unknown parameter");
    EXPECT_PBRT_ERROR("Translate 1 nan 3", "1:13", "Translate: expected a number, got \"nan\"");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"sphere\" \"float radius\" 1e39", "2:31", "out of range for a 32-bit float");
    EXPECT_PBRT_ERROR("Scale 1 1e400 1", "1:9", "out of range");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"sphere", "2:7", "unterminated string");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0\nAttributeEnd", "2:33",
                      "\"point3 P\": [ is not closed");
    EXPECT_PBRT_ERROR("WorldBegin\nInclude \"missing.pbrt\"", "2:1", "Include: file not found: \"missing.pbrt\"");
    EXPECT_PBRT_ERROR("WorldBegin\nAttributeEnd", "2:1", "AttributeEnd: no matching AttributeBegin");
    EXPECT_PBRT_ERROR("WorldBegin\nAttributeBegin\n", "2:1", "AttributeBegin: no matching AttributeEnd");
    EXPECT_PBRT_ERROR("WorldBegin\nNamedMaterial \"nope\"\n" + std::string(kTriangle), "2:1",
                      "NamedMaterial: \"nope\" is not defined");
    EXPECT_PBRT_ERROR("WorldBegin\nAreaLightSource \"diffuse\" \"bool twosided\" true", "2:27",
                      "\"bool twosided\": two-sided emitters are not supported");
    EXPECT_PBRT_ERROR("WorldBegin\nAreaLightSource \"diffuse\" \"blackbody L\" 5500", "2:27", "\"blackbody L\": blackbody");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1.5 2]",
                      "2:74", "\"integer indices\": expected a 32-bit integer, got \"1.5\"");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 3]",
                      "2:76", "\"integer indices\": index 3 out of range (3 points)");
    EXPECT_PBRT_ERROR("WorldBegin\nLightSource \"infinite\" \"string filename\" \"sky.exr\"", "2:24",
                      "\"string filename\": not supported");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"plymesh\" \"string filename\" \"m.ply.gz\"", "2:17", "gzip");
    EXPECT_PBRT_ERROR("Shape \"sphere\"", "1:1", "Shape: not allowed before WorldBegin");
    EXPECT_PBRT_ERROR("WorldBegin\nMakeNamedMaterial \"a\" \"string type\" \"diffuse\"\nMakeNamedMaterial \"a\" \"string type\" \"diffuse\"",
                      "3:1", "MakeNamedMaterial \"a\": named material redefined");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"sphere\" \"float zmax\" 0.5", "2:1", "partial spheres");
    EXPECT_PBRT_ERROR("WorldBegin\nMaterial \"diffuse\" \"rgb reflectance\" [0.5 1.2 0.5]", "2:20",
                      "\"rgb reflectance\": component 2 is above 1");
    EXPECT_PBRT_ERROR("WorldBegin\nShape \"sphere\" \"color radius\" 1", "2:16", "pbrt-v3");
}

TEST(PbrtErrors, ProjectiveTransformsAreRejectedAtTheDirective) {
    // Column by column: the fourth number of each column is the last row.
    EXPECT_PBRT_ERROR("WorldBegin\n  Transform [1 0 0 0  0 1 0 0  0 0 1 0.5  0 0 0 1]\n" + std::string(kTriangle), "2:3",
                      "Transform: projective transforms are not supported");
    EXPECT_PBRT_ERROR("ConcatTransform [1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 2]", "1:1",
                      "ConcatTransform: projective transforms are not supported");
    // An affine matrix with a translation in elements 13-15 is fine.
    EXPECT_EQ(errorOf("ConcatTransform [1 0 0 0  0 1 0 0  0 0 1 0  1 2 3 1]\nWorldBegin\n"), "");
}

TEST(PbrtErrors, SamplerGivesOneWarningAtItsLine) {
    const SceneDesc d = parse("Camera \"perspective\"\nSampler \"halton\" \"integer pixelsamples\" 16\nWorldBegin\n");
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_EQ(d.warnings[0].rfind("t.pbrt:2:1: warning: Sampler \"halton\"", 0), 0u) << d.warnings[0];
}
