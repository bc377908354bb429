// glTF 2.0 import: the Cornell box as glTF against its OBJ, node transforms,
// the material mapping, the camera, and one located line for bad input.
#include "rb/bsdf/fresnel.h"
#include "rb/scene/builder.h"
#include "rb/scene/formats/gltf_import.h"
#include "rb/scene/loader.h"
#include "rb/testing/temp_dir.h"
#include "rb/testing/errors.h"

#include <gtest/gtest.h>

#include <cstring>
#include <map>

using namespace rb;
using rb::test::inputErrorMessage;
using rb::test::TempDir;

namespace {

const std::string kData = std::string(RB_SOURCE_DIR) + "/data/";

std::string base64(const std::string& bytes) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
        if (i + 2 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 2]));
        out += k[(v >> 18) & 63];
        out += k[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? k[v & 63] : '=';
    }
    return out;
}

// One triangle, (0,0,0) (1,0,0) (0,1,0), front side +z, in a data URI; the
// caller adds nodes, materials and cameras as JSON text.
struct TriangleGltf {
    std::string nodes = R"([{"mesh": 0}])";
    std::string materials = R"([{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0}}])";
    std::string primitive = R"("attributes": {"POSITION": 0}, "material": 0)";
    std::string extra;   // more top-level members, each followed by a comma
    int byteLength = 36;

    std::string text() const {
        std::string bin;
        for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) {
            char b[4];
            std::memcpy(b, &f, 4);
            bin.append(b, 4);
        }
        return "{\n\"asset\": {\"version\": \"2.0\"},\n" + extra + "\"scenes\": [{\"nodes\": [0]}],\n\"nodes\": " + nodes +
               ",\n\"meshes\": [{\"primitives\": [{" + primitive + "}]}],\n\"materials\": " + materials +
               ",\n\"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"count\": 3, \"type\": \"VEC3\"}],\n"
               "\"bufferViews\": [{\"buffer\": 0, \"byteLength\": " + std::to_string(byteLength) + "}],\n"
               "\"buffers\": [{\"byteLength\": 36, \"uri\": \"data:application/octet-stream;base64," + base64(bin) +
               "\"}]\n}\n";
    }
};

std::map<std::string, double> areaByMaterial(const Scene& s) {
    std::map<std::string, double> a;
    for (uint32_t i = 0; i < s.patches().size(); ++i) a[s.materialOf(i).name] += double(s.patch(i).area);
    return a;
}

}  // namespace

// The committed glTF (obj2gltf of the OBJ, data/README.md) is the same box:
// triangles, area per material, emitted power and camera.
TEST(GltfScene, CornellBoxMatchesItsObj) {
    auto gltf = loadScene(kData + "cornell-box.gltf");
    auto obj = loadScene(kData + "cornell-box.obj");
    EXPECT_EQ(gltf->patches().size(), obj->patches().size());
    EXPECT_TRUE(gltf->warnings().empty()) << gltf->warnings().front();
    const auto ga = areaByMaterial(*gltf), oa = areaByMaterial(*obj);
    ASSERT_EQ(ga.size(), oa.size());
    for (const auto& [name, area] : oa) EXPECT_NEAR(ga.at(name), area, 1e-5 * area) << name;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(gltf->emittedPower()[c], obj->emittedPower()[c], 1e-5 * double(obj->emittedPower()[c]));
    for (const Vec3 p : {Vec3(278, 548, 280), Vec3(556, 0, 559), Vec3(0, 548, 0), Vec3(100, 100, 300)}) {
        const auto a = gltf->camera().project(p), b = obj->camera().project(p);
        ASSERT_TRUE(a && b);
        // Raster units of the glTF's 256² against the OBJ's 512².
        EXPECT_NEAR(a->x * 2, b->x, 1e-2f);
        EXPECT_NEAR(a->y * 2, b->y, 1e-2f);
    }
}

TEST(GltfScene, NodeTransformsComposeParentFirstAndMirroringKeepsTheFrontSide) {
    TempDir dir("gltf");
    TriangleGltf g;
    // Parent translates by (10, 0, 0); the child scales x by -2 (a mirror), then turns 90° about z.
    g.nodes = R"([{"translation": [10, 0, 0], "children": [1]},
                  {"mesh": 0, "rotation": [0, 0, 0.7071067811865476, 0.7071067811865476], "scale": [-2, 1, 1]}])";
    const SceneDesc d = readGltfScene(dir.write("t.gltf", g.text()));
    ASSERT_EQ(d.meshes.size(), 1u);
    const MeshDesc& m = d.meshes[0];
    // x -> T R S x: (1,0,0) -> S (-2,0,0) -> R (0,-2,0) -> T (10,-2,0); (0,1,0) -> (0,1,0) -> (-1,0,0) -> (9,0,0).
    EXPECT_NEAR(m.positions[1].x, 10, 1e-5);
    EXPECT_NEAR(m.positions[1].y, -2, 1e-5);
    EXPECT_NEAR(m.positions[2].x, 9, 1e-5);
    EXPECT_NEAR(m.positions[2].y, 0, 1e-5);
    // The mirror turns the counter-clockwise normal to -z unless the winding is reversed.
    // The mirror keeps the triangle in z = 0 with its front side +z, but the
    // vertex order it gives is clockwise from there: the reader reverses it.
    const MeshDesc::Face& f = m.faces.at(0);
    EXPECT_EQ(f.v, (std::vector<uint32_t>{2, 1, 0}));
    const Vec3 n = cross(m.positions[f.v[1]] - m.positions[f.v[0]], m.positions[f.v[2]] - m.positions[f.v[0]]);
    EXPECT_GT(n.z, 0.0f);
    // With det > 0 (no mirror) the front stays +z.
    g.nodes = R"([{"mesh": 0, "scale": [2, 1, 1]}])";
    const SceneDesc d2 = readGltfScene(dir.write("u.gltf", g.text()));
    const MeshDesc& m2 = d2.meshes[0];
    const Vec3 n2 = cross(m2.positions[m2.faces[0].v[1]] - m2.positions[m2.faces[0].v[0]],
                          m2.positions[m2.faces[0].v[2]] - m2.positions[m2.faces[0].v[0]]);
    EXPECT_GT(n2.z, 0.0f);
    // A matrix is column-major: its translation is elements 12 to 14.
    g.nodes = R"([{"mesh": 0, "matrix": [2, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  5, 6, 7, 1]}])";
    const SceneDesc d3 = readGltfScene(dir.write("v.gltf", g.text()));
    EXPECT_EQ(d3.meshes[0].positions[1], Vec3(7, 6, 7));
    g.nodes = R"([{"mesh": 0, "matrix": [1, 0, 0, 1,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]}])";
    EXPECT_NE(test::inputErrorMessage([&] { readGltfScene(dir.write("w.gltf", g.text())); })
                  .find("/nodes/0/matrix: is not affine"),
              std::string::npos);
}

TEST(GltfScene, MaterialsMapToConductorDielectricPhongLambertAndEmission) {
    TempDir dir("gltf");
    TriangleGltf g;
    const auto material = [&](const std::string& json) {
        g.materials = "[" + json + "]";
        return readGltfScene(dir.write("m.gltf", g.text())).materials.at(0);
    };
    // Metal: the base colour is the reflectance at normal incidence.
    const MaterialDesc metal =
        material(R"({"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.6, 0.2, 1], "metallicFactor": 1, "roughnessFactor": 0.5}})");
    EXPECT_EQ(metal.type, MaterialType::Conductor);
    const Rgb f0 = fresnelConductor(1.0f, metal.eta, metal.k);
    EXPECT_NEAR(f0.r, 0.9f, 1e-3f);
    EXPECT_NEAR(f0.g, 0.6f, 1e-3f);
    EXPECT_NEAR(f0.b, 0.2f, 1e-3f);
    EXPECT_FLOAT_EQ(metal.roughness, 0.25f);   // α = roughness²
    // Transmission with an ior: a dielectric tinted by the base colour.
    const MaterialDesc glass = material(
        R"({"pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0.1},
            "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}, "KHR_materials_ior": {"ior": 1.33}}})");
    EXPECT_EQ(glass.type, MaterialType::Dielectric);
    EXPECT_FLOAT_EQ(glass.ior, 1.33f);
    // A rough non-metal is Lambert; a smoother one a Phong lobe over it.
    EXPECT_EQ(material(R"({"pbrMetallicRoughness": {"metallicFactor": 0}})").type, MaterialType::Lambert);
    const MaterialDesc plastic =
        material(R"({"pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1], "metallicFactor": 0, "roughnessFactor": 0.5}})");
    EXPECT_EQ(plastic.type, MaterialType::Phong);
    EXPECT_FLOAT_EQ(plastic.kd.r + plastic.ks.r, 1.0f);
    EXPECT_FLOAT_EQ(plastic.exponent, 2 / (0.25f * 0.25f) - 2);   // α = 0.5²
    // Emission: the factor times the strength.
    const MaterialDesc light = material(
        R"({"pbrMetallicRoughness": {"metallicFactor": 0}, "emissiveFactor": [1, 0.5, 0],
            "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 8}}})");
    EXPECT_EQ(light.emission, Rgb(8, 4, 0));
}

TEST(GltfScene, TexturesBecomeTheirFactorsWithOneWarning) {
    TempDir dir("gltf");
    TriangleGltf g;
    g.materials = R"([{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0,
                                                 "baseColorTexture": {"index": 0}}}])";
    g.extra = R"("textures": [{"source": 0}], "images": [{"uri": "data:image/png;base64,AAAA"}],)" "\n";
    const SceneDesc d = readGltfScene(dir.write("t.gltf", g.text()));
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_NE(d.warnings[0].find("t.gltf:"), std::string::npos) << d.warnings[0];
    EXPECT_NE(d.warnings[0].find("warning: /materials/0: 1 material(s) use textures"), std::string::npos) << d.warnings[0];
    EXPECT_EQ(d.materials.at(0).reflectance, Rgb(0.5f));
}

TEST(GltfScene, TheFirstPerspectiveCameraLooksDownItsNodesMinusZ) {
    TempDir dir("gltf");
    TriangleGltf g;
    // Looking from (0.25, 0.25, 5) down -z at the triangle, 2:1 film.
    g.nodes = R"([{"mesh": 0}, {"camera": 0, "translation": [0.25, 0.25, 5]}])";
    g.extra = R"("cameras": [{"type": "perspective", "perspective": {"yfov": 0.5, "aspectRatio": 2, "znear": 0.1}}],)" "\n";
    std::string text = g.text();
    text.replace(text.find("\"nodes\": [0]"), 12, "\"nodes\": [0, 1]");
    const SceneDesc d = readGltfScene(dir.write("c.gltf", text));
    ASSERT_TRUE(d.camera);
    EXPECT_EQ(d.camera->width, 512);
    EXPECT_EQ(d.camera->height, 256);
    EXPECT_NEAR(d.camera->vfovDegrees, 0.5 * 180 / M_PI, 1e-4);
    const Camera cam(*d.camera);
    const auto centre = cam.project(Vec3(0.25f, 0.25f, 0));
    ASSERT_TRUE(centre);
    EXPECT_NEAR(centre->x, 256, 1e-3);
    // glTF's +x is the image's right: a point to +x lands right of the centre.
    const auto right = cam.project(Vec3(0.5f, 0.25f, 0));
    ASSERT_TRUE(right);
    EXPECT_GT(right->x, 256.0f);
}

TEST(GltfErrors, BadInputIsOneLineWithFileLineAndJsonPointer) {
    TempDir dir("gltf");
    const auto error = [&](const TriangleGltf& g, const std::string& name = "e.gltf") {
        const std::string path = dir.write(name, g.text());
        return inputErrorMessage([&] { loadScene(path); });
    };
    const std::string e = dir.path("e.gltf");
    TriangleGltf g;
    g.byteLength = 24;   // the accessor's 36 bytes do not fit
    EXPECT_EQ(error(g), e + ":7:15: error: /accessors/0: 3 elements run past the end of buffer view 0");
    g = {};
    g.primitive = R"("attributes": {"POSITION": 4})";
    EXPECT_EQ(error(g), e + ":5:56: error: /meshes/0/primitives/0/attributes/POSITION: accessor 4 does not exist");
    g = {};
    g.primitive = R"("attributes": {"NORMAL": 0})";
    EXPECT_EQ(error(g), e + ":5:43: error: /meshes/0/primitives/0/attributes: has no POSITION");
    g = {};
    g.materials = R"([{"pbrMetallicRoughness": {"baseColorFactor": [1.5, 0, 0, 1]}}])";
    EXPECT_EQ(error(g), e + ":6:61: error: /materials/0/pbrMetallicRoughness/baseColorFactor/0: must be a number in [0, 1]");
    g = {};
    g.primitive = R"("attributes": {"POSITION": 0}, "material": 3)";
    EXPECT_EQ(error(g), e + ":5:72: error: /meshes/0/primitives/0/material: material 3 does not exist");
    g = {};
    g.extra = R"("extensionsRequired": ["KHR_draco_mesh_compression"], "extensionsUsed": ["KHR_draco_mesh_compression"],)" "\n";
    EXPECT_EQ(error(g), e + ":3:24: error: /extensionsRequired/0: required extension \"KHR_draco_mesh_compression\" is not supported");
    g = {};
    g.nodes = R"([{"mesh": 0, "children": [0]}])";
    EXPECT_EQ(error(g), e + ":4:11: error: /nodes/0: the node hierarchy has a cycle or is deeper than 64 levels");
    g = {};
    g.nodes = R"([{"mesh": 0, "translation": [1, 2]}])";
    EXPECT_EQ(error(g), e + ":4:38: error: /nodes/0/translation: needs 3 numbers");
    // Syntax errors come from our own JSON parse, at their line and column.
    const std::string broken = dir.write("b.gltf", "{\n  \"asset\": {\"version\": \"2.0\"},,\n}");
    EXPECT_EQ(inputErrorMessage([&] { loadScene(broken); }).rfind(broken + ":2:31: error: invalid JSON", 0), 0u);
    // A missing external buffer: tinygltf's message, with the file.
    std::string text = TriangleGltf{}.text();
    text.replace(text.find("\"uri\": \"data:"), std::string("\"uri\": \"data:").size(), "\"uri\": \"missing.bin\", \"x\": \"");
    const std::string missing = dir.write("m.gltf", text);
    const std::string m = inputErrorMessage([&] { loadScene(missing); });
    EXPECT_EQ(m.rfind(missing + ": error: invalid glTF: ", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    // A .glb that is not one.
    const std::string glb = dir.write("x.glb", "glTF not really");
    EXPECT_EQ(inputErrorMessage([&] { loadScene(glb); }),
              glb + ": error: invalid glTF: not a binary glTF file (no glTF header and JSON chunk)");
}

// A .glb made from the same JSON with the buffer as its BIN chunk reads the same.
TEST(GltfScene, BinaryGlbReadsLikeTheJsonForm) {
    TempDir dir("gltf");
    std::string json = TriangleGltf{}.text();
    const size_t u = json.find(", \"uri\"");
    json = json.substr(0, u) + "}]\n}\n";
    while (json.size() % 4) json += ' ';
    std::string bin;
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) {
        char b[4];
        std::memcpy(b, &f, 4);
        bin.append(b, 4);
    }
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const std::string glb = "glTF" + u32(2) + u32(uint32_t(12 + 8 + json.size() + 8 + bin.size())) + u32(uint32_t(json.size())) +
                            "JSON" + json + u32(uint32_t(bin.size())) + std::string("BIN\0", 4) + bin;
    const SceneDesc a = readGltfScene(dir.write("t.glb", glb));
    const SceneDesc b = readGltfScene(dir.write("t.gltf", TriangleGltf{}.text()));
    ASSERT_EQ(a.meshes.size(), 1u);
    EXPECT_EQ(a.meshes[0].positions, b.meshes[0].positions);
}
