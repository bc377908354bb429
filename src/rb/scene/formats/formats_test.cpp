// Input formats: JSON scenes, OBJ+MTL, PLY (ASCII and binary), built-in shapes.
#include "rb/core/error.h"
#include "rb/core/math.h"
#include "rb/scene/builder.h"
#include "rb/scene/loader.h"
#include "rb/scene/formats/ply_reader.h"
#include "rb/scene/formats/text_file.h"
#include "rb/scene/shapes.h"
#include "rb/testing/temp_dir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>

using namespace rb;
using rb::test::TempDir;

namespace {

const std::string kSourceDir = RB_SOURCE_DIR;

void expectSamePatches(const Scene& a, const Scene& b) {
    ASSERT_EQ(a.patches().size(), b.patches().size());
    for (size_t i = 0; i < a.patches().size(); ++i) {
        for (int k = 0; k < 3; ++k) EXPECT_EQ(a.patches()[i].p[k], b.patches()[i].p[k]) << i;
        EXPECT_EQ(a.materialOf(uint32_t(i)).name, b.materialOf(uint32_t(i)).name);
        EXPECT_EQ(a.materialOf(uint32_t(i)).emission, b.materialOf(uint32_t(i)).emission);
    }
}

double totalArea(const Scene& s) {
    double a = 0;
    for (const Patch& p : s.patches()) a += double(p.area);
    return a;
}

void appendFloat(std::string& s, float f) {
    char b[4];
    std::memcpy(b, &f, 4);
    s.append(b, 4);
}

}  // namespace

// The line index (one pass, then a binary search per lookup) agrees with a
// plain scan at every offset, the ends and an empty text included.
TEST(TextPositions, LineIndexAgreesWithAScanAtEveryOffset) {
    for (const std::string& text : {std::string(""), std::string("\n"), std::string("ab\ncd\n\nxyz"),
                                   std::string("{\n  \"a\": [1,\n 2]\n}")}) {
        const LineIndex index(text);
        TextPos scan;
        for (size_t offset = 0; offset <= text.size() + 2; ++offset) {
            const TextPos p = index.at(offset);
            EXPECT_EQ(p.line, scan.line) << offset << " in " << text;
            EXPECT_EQ(p.col, scan.col) << offset << " in " << text;
            if (offset < text.size()) {
                if (text[offset] == '\n') scan = {scan.line + 1, 1};
                else ++scan.col;
            }
        }
    }
}

TEST(JsonScene, CornellJsonEqualsTheBuiltin) {
    auto json = loadScene(kSourceDir + "/scenes/cornell.json");
    auto builtin = loadScene("cornell");
    expectSamePatches(*json, *builtin);
    EXPECT_EQ(json->camera().desc().position, builtin->camera().desc().position);
    EXPECT_EQ(json->renderHints().method, "bundle");
    EXPECT_EQ(json->renderHints().iterations, 500);
    EXPECT_EQ(json->renderHints().seed.value_or(0), 1u);
}

TEST(JsonScene, CornellGlossyJsonEqualsTheBuiltin) {
    auto json = loadScene(kSourceDir + "/scenes/cornell-glossy.json");
    auto builtin = loadScene("cornell-glossy");
    expectSamePatches(*json, *builtin);
    bool sawGold = false, sawPhong = false;
    for (const Material& m : json->materials()) {
        sawGold |= m.bsdf->describe().find("conductor") != std::string::npos;
        sawPhong |= m.bsdf->describe().find("phong") != std::string::npos;
    }
    EXPECT_TRUE(sawGold && sawPhong);
}

TEST(JsonScene, FurnaceJsonEqualsTheBuiltin) {
    expectSamePatches(*loadScene(kSourceDir + "/scenes/furnace.json"), *loadScene("furnace"));
}

TEST(JsonScene, ShapesExampleLoadsWithItsPatchTarget) {
    auto s = loadScene(kSourceDir + "/scenes/shapes.json");
    EXPECT_NEAR(double(s->patches().size()), 20000.0, 1000.0);
    EXPECT_EQ(s->objects().size(), 5u);
    // The lamp: a [-1,1]² quad scaled by 0.4 = 0.64 m², facing down, Le = (12, 11, 9).
    EXPECT_NEAR(double(s->emittedPower().r), double(kPi) * 12 * 0.64, 1e-4);
    for (uint32_t i : s->emitters().patchIndices()) EXPECT_NEAR(double(s->patch(i).ng.y), -1.0, 1e-5);
    // LoadOptions override the scene's patch target and resolution.
    LoadOptions o;
    o.targetPatches = 5000;
    o.width = 64;
    o.height = 48;
    auto t = loadScene(kSourceDir + "/scenes/shapes.json", o);
    EXPECT_NEAR(double(t->patches().size()), 5000.0, 250.0);
    EXPECT_EQ(t->camera().width(), 64);
    EXPECT_EQ(t->camera().height(), 48);
}

TEST(Shapes, TransformScalesRotatesThenTranslates) {
    const Transform xf(Vec3(1, 2, 3), Vec3(0, 0, 1), 90, Vec3(2, 1, 1));
    const Vec3 p = xf.point(Vec3(1, 0, 0));   // scale -> (2,0,0), rotate 90° about z -> (0,2,0)
    EXPECT_NEAR(double(p.x), 1.0, 1e-6);
    EXPECT_NEAR(double(p.y), 4.0, 1e-6);
    EXPECT_NEAR(double(p.z), 3.0, 1e-6);
    // Normals use the inverse transpose: a 45° normal under x-scale 2 tilts toward y.
    const Transform s(Vec3(), Vec3(0, 0, 1), 0, Vec3(2, 1, 1));
    const Vec3 n = s.normal(normalize(Vec3(1, 1, 0)));
    EXPECT_NEAR(double(n.x), 1.0 / std::sqrt(5.0), 1e-6);
    EXPECT_NEAR(double(n.y), 2.0 / std::sqrt(5.0), 1e-6);
}

TEST(Shapes, BoxAndSpheresAreClosedAndOriented) {
    for (bool inward : {false, true}) {
        for (int kind = 0; kind < 3; ++kind) {
            SceneDesc d;
            d.materials.push_back(MaterialDesc{});
            d.meshes.push_back(kind == 0 ? makeBox(0, inward)
                                         : kind == 1 ? makeIcosphere(0, 2, inward, true)
                                                     : makeUvSphere(0, 24, 12, inward, true));
            d.camera = CameraDesc{};
            auto s = buildScene(d, {});
            double signedVolume = 0;   // Σ (centroid·ng) A / 3: +V for outward fronts
            for (const Patch& p : s->patches()) signedVolume += double(dot(p.centroid(), p.ng) * p.area) / 3.0;
            const double v = kind == 0 ? 8.0 : 4.0 / 3.0 * double(kPi);
            EXPECT_NEAR(signedVolume, inward ? -v : v, 0.1 * v) << kind;
            if (kind == 0) continue;
            for (const Patch& p : s->patches()) {
                EXPECT_GT(dot(p.n[0], p.ng), 0.5f) << "shading normals follow the orientation";
            }
        }
    }
}

TEST(ObjImport, KsAndNsMakeAPhongMaterial) {
    TempDir d("phong");
    d.write("m.mtl", "newmtl shiny\nKd 0.3 0.4 0.5\nKs 0.2 0.2 0.2\nNs 25\nnewmtl lamp\nKd 0.5\nKe 4 5 6\n");
    const std::string obj = d.write("m.obj", "mtllib m.mtl\no tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                             "usemtl shiny\nf 1 2 3\no lamp\nusemtl lamp\nf 2 4 3\n");
    auto s = loadScene(obj);
    ASSERT_EQ(s->patches().size(), 2u);
    const Material& shiny = s->materialOf(0);
    EXPECT_EQ(shiny.name, "shiny");
    EXPECT_NE(shiny.bsdf->describe().find("phong"), std::string::npos) << shiny.bsdf->describe();
    EXPECT_NE(shiny.bsdf->describe().find("n=25"), std::string::npos) << shiny.bsdf->describe();
    const Material& lamp = s->materialOf(1);
    EXPECT_NE(lamp.bsdf->describe().find("lambert"), std::string::npos);
    EXPECT_EQ(lamp.emission, Rgb(4, 5, 6));
    EXPECT_EQ(s->objects().size(), 2u);
    // No side-car camera: the default view looks down -z at the bounds.
    EXPECT_EQ(s->camera().width(), 256);
    EXPECT_NEAR(double(s->camera().forward().z), -1.0, 1e-6);
    EXPECT_TRUE(s->camera().project(Vec3(0.5f, 0.5f, 0)).has_value());
}

TEST(ObjImport, SideCarCameraIsUsedForPlainObj) {
    auto s = loadScene(kSourceDir + "/data/cornell-box.obj");
    EXPECT_EQ(s->camera().desc().position, Vec3(278, 273, -800));
    EXPECT_EQ(s->camera().width(), 512);
    EXPECT_FLOAT_EQ(s->camera().desc().vfovDegrees, 39.3f);
    expectSamePatches(*s, *loadScene("cornell"));
}

TEST(ObjImport, NormalsBecomeShadingNormalsAndQuadsAreFanned) {
    TempDir d("normals");
    const std::string obj = d.write("m.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0.6 0 0.8\n"
                                             "f 1//1 2//2 3//2 4//1\n");
    auto s = loadScene(obj);
    ASSERT_EQ(s->patches().size(), 2u);
    EXPECT_EQ(s->inputTriangles(), 2u);
    EXPECT_EQ(s->patch(0).n[1], Vec3(0.6f, 0, 0.8f));
    EXPECT_EQ(s->patch(0).ng, Vec3(0, 0, 1));
    EXPECT_NEAR(totalArea(*s), 1.0, 1e-6);
    // Subdivision interpolates the shading normals and keeps the area.
    LoadOptions o;
    o.maxPatchEdge = 0.1f;
    auto f = loadScene(obj, o);
    EXPECT_GT(f->patches().size(), 100u);
    EXPECT_NEAR(totalArea(*f), 1.0, 1e-5);
    for (const Patch& p : f->patches())
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(double(length(p.n[k])), 1.0, 1e-5);
}

TEST(Ply, AsciiAndBinaryLoadTheSameTriangles) {
    TempDir d("ply");
    const std::string header = "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                               "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
    const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5f}, {0, 1, 0}};
    std::string ascii = "ply\nformat ascii 1.0\ncomment test\n" + header;
    std::string bin = "ply\nformat binary_little_endian 1.0\n" + header;
    for (const auto& p : v) {
        ascii += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
        for (float c : p) appendFloat(bin, c);
    }
    ascii += "3 0 1 2\n4 0 2 3 1\n";
    const int faces[2][5] = {{3, 0, 1, 2, -1}, {4, 0, 2, 3, 1}};
    for (const auto& f : faces) {
        bin.push_back(char(f[0]));
        for (int k = 1; k <= f[0]; ++k) {
            const int32_t i = f[k];
            char b[4];
            std::memcpy(b, &i, 4);
            bin.append(b, 4);
        }
    }
    const PlyMesh a = parsePly("a.ply", ascii), b = parsePly("b.ply", bin);
    ASSERT_EQ(a.positions.size(), 4u);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.faces, b.faces);
    auto sa = loadScene(d.write("a.ply", ascii)), sb = loadScene(d.write("b.ply", bin));
    expectSamePatches(*sa, *sb);
    EXPECT_EQ(sa->patches().size(), 3u);   // a triangle plus a fanned quad
}

// A grid of a few thousand triangles written as ASCII and in both binary byte
// orders (with normals, a ushort face count field and int indices) reads
// back the same in all three; a big-endian file read as little-endian would not.
TEST(Ply, BothBinaryByteOrdersReadLikeAscii) {
    constexpr int n = 40;   // 41² vertices, 2·40² = 3200 triangles
    std::vector<Vec3> pos;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) pos.push_back({float(i) * 0.25f, float(j) * 0.5f + 0.125f, float(i * j) / 7.0f});
    std::vector<std::array<int, 3>> tris;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int a = j * (n + 1) + i;
            tris.push_back({a, a + 1, a + n + 2});
            tris.push_back({a, a + n + 2, a + n + 1});
        }
    const auto header = [&](const std::string& format) {
        return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(pos.size()) +
               "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
               "property float nz\nelement face " + std::to_string(tris.size()) +
               "\nproperty list ushort int vertex_indices\nend_header\n";
    };
    const auto bytes = [](const void* p, size_t size, bool big) {
        std::string b(static_cast<const char*>(p), size);
        if (big) std::reverse(b.begin(), b.end());
        return b;
    };
    std::string ascii = header("ascii"), le = header("binary_little_endian"), be = header("binary_big_endian");
    for (const Vec3& p : pos) {
        char line[128];
        std::snprintf(line, sizeof line, "%.9g %.9g %.9g 0 0 1\n", double(p.x), double(p.y), double(p.z));
        ascii += line;
        for (float c : {p.x, p.y, p.z, 0.0f, 0.0f, 1.0f}) {
            le += bytes(&c, 4, false);
            be += bytes(&c, 4, true);
        }
    }
    for (const auto& t : tris) {
        ascii += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
        const uint16_t three = 3;
        le += bytes(&three, 2, false);
        be += bytes(&three, 2, true);
        for (int v : t) {
            le += bytes(&v, 4, false);
            be += bytes(&v, 4, true);
        }
    }
    const PlyMesh a = parsePly("a.ply", ascii), l = parsePly("l.ply", le), b = parsePly("b.ply", be);
    ASSERT_EQ(a.faces.size(), 3200u);
    EXPECT_EQ(l.positions, a.positions);
    EXPECT_EQ(b.positions, a.positions);
    EXPECT_EQ(b.normals, a.normals);
    EXPECT_EQ(l.faces, a.faces);
    EXPECT_EQ(b.faces, a.faces);
    // The same big-endian bytes declared little-endian are not this mesh.
    std::string wrong = be;
    wrong.replace(wrong.find("binary_big_endian"), 17, "binary_little_endian");
    EXPECT_THROW(parsePly("w.ply", wrong), InputError);
}

TEST(Ply, BeethovenDataLoads) {
    auto s = loadScene(kSourceDir + "/data/beethoven.ply");
    EXPECT_EQ(s->inputTriangles(), 5030u);
    EXPECT_EQ(s->patches().size(), 5030u);
}

TEST(JsonScene, ObjectMaterialsMustNameObjectsOfTheObj) {
    TempDir d("objmat");
    d.write("m.obj", "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string f = d.write("s.json", "{\n\"camera\": { \"position\": [0, 0, 3], \"look_at\": [0, 0, 0] },\n"
                                            "\"materials\": [ { \"name\": \"m\", \"type\": \"lambert\" } ],\n"
                                            "\"objects\": [ { \"type\": \"mesh\", \"file\": \"m.obj\",\n"
                                            "  \"object_materials\": { \"b\": \"m\" } } ]\n}\n");
    try {
        loadScene(f);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(e.message().find("the OBJ has no object \"b\" (objects: a)"), std::string::npos) << e.what();
        EXPECT_EQ(e.loc().line, 5);
    }
}

TEST(JsonScene, MeshTransformsApplyToObjAndPly) {
    TempDir d("xf");
    d.write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    d.write("t.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const std::string f = d.write("s.json", R"({
  "camera": { "position": [0, 0, 10], "look_at": [0, 0, 0] },
  "materials": [ { "name": "m", "type": "lambert", "reflectance": [0.1, 0.2, 0.3] } ],
  "objects": [
    { "type": "mesh", "file": "t.obj", "material": "m", "transform": { "scale": 2, "translate": [10, 0, 0] } },
    { "type": "mesh", "file": "t.ply", "material": "m", "name": "tri",
      "transform": { "rotate": { "axis": [0, 0, 1], "angle": 180 }, "translate": [0, 0, -1] } }
  ]
})");
    auto s = loadScene(f);
    ASSERT_EQ(s->patches().size(), 2u);
    EXPECT_FLOAT_EQ(s->patch(0).area, 2.0f);
    EXPECT_EQ(s->patch(0).p[1], Vec3(12, 0, 0));
    EXPECT_NEAR(double(s->patch(1).p[1].x), -1.0, 1e-6);
    EXPECT_NEAR(double(s->patch(1).p[1].y), 0.0, 1e-6);
    EXPECT_FLOAT_EQ(s->patch(1).p[1].z, -1.0f);
    EXPECT_EQ(s->objects()[1].name, "tri");
    EXPECT_EQ(s->camera().width(), 256);
}

TEST(Bezier, TeapotTessellatesToAnOutwardSurface) {
    auto s = loadScene(kSourceDir + "/data/teapot.bpt");
    // 32 patches x 8 x 8 quads, minus the triangles of collapsed cells.
    EXPECT_GT(s->inputTriangles(), 3500u);
    EXPECT_LE(s->inputTriangles(), 32u * 8 * 8 * 2);
    double signedVolume = 0;
    for (const Patch& p : s->patches()) signedVolume += double(dot(p.centroid(), p.ng) * p.area) / 3.0;
    EXPECT_GT(signedVolume, 0.0);
    size_t agree = 0;
    for (const Patch& p : s->patches()) {
        for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(p.n[k].x)) << "finite shading normals";
        agree += dot(p.n[0], p.ng) > 0 ? 1 : 0;
    }
    EXPECT_GT(double(agree), 0.99 * double(s->patches().size())) << "shading normals on the front side";
}

TEST(JsonScene, PaperRoomHasAboutNineThousandPatches) {
    auto s = loadScene(kSourceDir + "/scenes/room.json");
    EXPECT_EQ(s->objects().size(), 11u);   // room: 6 quads, lamp, pedestal, bust, teapot, ball
    EXPECT_GT(s->patches().size(), 8500u);
    EXPECT_LT(s->patches().size(), 10000u);
    // Everything sits inside the room's [-2,2] x [0,3] x [-2,2].
    EXPECT_GE(s->bounds().lo.y, -1e-4f);
    EXPECT_LE(s->bounds().hi.y, 3.0f + 1e-4f);
    EXPECT_GE(s->bounds().lo.x, -2.0f - 1e-4f);
}

TEST(JsonScene, SmoothOptionAveragesFaceNormalsAtVertices) {
    TempDir d("smooth");
    // Two triangles folded 90° along the x axis.
    d.write("f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\n");
    const std::string f = d.write("s.json", R"({
  "camera": { "position": [3, 3, 3], "look_at": [0, 0, 0] },
  "materials": [ { "name": "m", "type": "lambert" } ],
  "objects": [ { "type": "mesh", "file": "f.obj", "material": "m", "smooth": true } ]
})");
    auto s = loadScene(f);
    ASSERT_EQ(s->patches().size(), 2u);
    // The origin is shared by both faces, with normals (0,0,1) and (0,1,0) and equal
    // areas, so its shading normal is their normalized mean.
    const Vec3 n = s->patch(0).n[0];
    EXPECT_NEAR(double(n.x), 0.0, 1e-6);
    EXPECT_NEAR(double(n.y), std::sqrt(0.5), 1e-6);
    EXPECT_NEAR(double(n.z), std::sqrt(0.5), 1e-6);
    EXPECT_EQ(s->patch(0).n[2], s->patch(0).ng);   // vertex 3 belongs to one face only
}
