// Bad input: every mistake is one InputError line naming the file, the line
// (and column) where known, and the JSON pointer or OBJ/MTL/PLY item at fault.
#include "rb/core/error.h"
#include "rb/scene/formats/json_positions.h"
#include "rb/scene/loader.h"
#include "rb/testing/temp_dir.h"

#include <gtest/gtest.h>

using namespace rb;
using rb::test::TempDir;

namespace {

InputError loadError(const std::string& spec) {
    try {
        loadScene(spec);
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError for " << spec;
    return InputError("(no error)");
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

#define EXPECT_CONTAINS(s, part) EXPECT_TRUE(contains(s, part)) << "message: " << (s)

const char* const kCamera = R"("camera": { "position": [0, 0, 3], "look_at": [0, 0, 0] },)";

// A valid scene with `materials` spliced in as the materials array body;
// the material list starts on line 3.
std::string sceneWithMaterials(const std::string& materials) {
    return std::string("{\n") + kCamera + "\n\"materials\": [\n" + materials +
           "\n],\n\"objects\": [ { \"type\": \"quad\", \"material\": \"m\" } ]\n}\n";
}

}  // namespace

TEST(SceneErrors, JsonSyntaxErrorHasLineAndColumn) {
    TempDir d("syntax");
    const std::string f = d.write("s.json", "{\n  \"camera\": { \"position\": [0,0,3], \"look_at\": [0,0,0] },\n"
                                            "  \"objects\": [ { \"type\": \"quad\", } ]\n}\n");
    const InputError e = loadError(f);
    EXPECT_CONTAINS(std::string(e.what()), f + ":3:");
    EXPECT_CONTAINS(e.message(), "invalid JSON");
    EXPECT_EQ(e.loc().line, 3);
    EXPECT_EQ(e.loc().col, 34);
}

// Deep nesting once sent the position scanner into an endless loop (arrays)
// or gave a bogus duplicate-key error (objects): it is refused at the
// bracket that goes one level too deep, in a scene and in a side-car camera.
TEST(SceneErrors, NestingTooDeepIsOneErrorAtItsBracket) {
    TempDir d("deep");
    const std::string arrays = d.write("a.json", std::string(514, '[') + std::string(514, ']'));
    InputError e = loadError(arrays);
    EXPECT_CONTAINS(e.message(), "nested deeper than 128 levels");
    EXPECT_EQ(e.loc().line, 1);
    EXPECT_EQ(e.loc().col, 129);
    std::string objects;
    for (int i = 0; i < 600; ++i) objects += "{\"a\": ";
    objects += "1" + std::string(600, '}');
    e = loadError(d.write("o.json", objects));
    EXPECT_CONTAINS(e.message(), "nested deeper than 128 levels");
    // Brackets inside strings and comments do not count.
    EXPECT_EQ(JsonPositions::tooDeep("[\"" + std::string(300, '[') + "\" /* " + std::string(300, '{') + " */]"),
              std::string::npos);
    EXPECT_EQ(JsonPositions::tooDeep(std::string(128, '[') + std::string(128, ']')), std::string::npos);
    EXPECT_EQ(JsonPositions::tooDeep(std::string(129, '[')), 128u);
}

TEST(SceneErrors, InfinityLiteralIsAJsonSyntaxError) {
    TempDir d("inf");
    const std::string f = d.write("s.json", sceneWithMaterials(R"({ "name": "m", "type": "lambert", "emission": Infinity })"));
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "invalid JSON");
    EXPECT_EQ(e.loc().line, 4);
}

TEST(SceneErrors, ReflectanceAboveOneNamesThePointer) {
    TempDir d("refl");
    const std::string f = d.write("s.json", sceneWithMaterials(R"({ "name": "m", "type": "lambert", "reflectance": 1.3 })"));
    const InputError e = loadError(f);
    EXPECT_CONTAINS(std::string(e.what()), "s.json:4:");
    EXPECT_CONTAINS(e.message(), "/materials/0/reflectance: 1.3 is above 1");
    EXPECT_EQ(e.loc().line, 4);
}

TEST(SceneErrors, NegativeEmissionComponentIsRejected) {
    TempDir d("neg");
    const std::string f = d.write("s.json", sceneWithMaterials(
        "{ \"name\": \"x\", \"type\": \"lambert\" },\n{ \"name\": \"m\", \"type\": \"lambert\", \"emission\": [1, -2, 1] }"));
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "/materials/1/emission/1: -2 is negative");
    EXPECT_EQ(e.loc().line, 5);
}

TEST(SceneErrors, NanStringWhereANumberBelongs) {
    TempDir d("nan");
    const std::string f = d.write("s.json", sceneWithMaterials(R"({ "name": "m", "type": "phong", "exponent": "nan" })"));
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "/materials/0/exponent: expected a number, got \"nan\"");
    EXPECT_EQ(e.loc().line, 4);
}

TEST(SceneErrors, UnknownKeyListsTheValidKeys) {
    TempDir d("key");
    const std::string f = d.write("s.json", sceneWithMaterials(R"({ "name": "m", "type": "lambert", "reflectanse": 0.5 })"));
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "unknown key \"reflectanse\"");
    EXPECT_CONTAINS(e.message(), "valid keys: name, type, reflectance, emission");
    EXPECT_EQ(e.loc().line, 4);
}

TEST(SceneErrors, UnknownTopLevelKey) {
    TempDir d("top");
    const std::string f = d.write("s.json", std::string("{\n") + kCamera +
                                                "\n\"objects\": [ { \"type\": \"quad\", \"material\": \"m\" } ],\n"
                                                "\"materials\": [ { \"name\": \"m\", \"type\": \"lambert\" } ],\n"
                                                "\"enviroment\": 1\n}\n");
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "unknown key \"enviroment\"");
    EXPECT_CONTAINS(e.message(), "environment");
    EXPECT_EQ(e.loc().line, 5);
}

TEST(SceneErrors, UnknownMaterialTypeListsTypes) {
    TempDir d("type");
    const std::string f = d.write("s.json", sceneWithMaterials(R"({ "name": "m", "type": "lambertian" })"));
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "unknown material type \"lambertian\" (valid: lambert, phong, conductor, dielectric)");
    EXPECT_EQ(e.loc().line, 4);
}

TEST(SceneErrors, UnknownConductorPresetListsPresets) {
    TempDir d("preset");
    const std::string f = d.write("s.json", sceneWithMaterials(R"({ "name": "m", "type": "conductor", "preset": "platinum" })"));
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "unknown conductor preset \"platinum\"");
    EXPECT_CONTAINS(e.message(), "gold");
    EXPECT_EQ(e.loc().line, 4);
}

TEST(SceneErrors, PhongKdPlusKsAboveOne) {
    TempDir d("phong");
    const std::string f = d.write("s.json", sceneWithMaterials(R"({ "name": "m", "type": "phong", "kd": 0.6, "ks": [0.3, 0.5, 0.3] })"));
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "/materials/0/ks: kd + ks");
    EXPECT_CONTAINS(e.message(), "above 1 in channel g");
    EXPECT_EQ(e.loc().line, 4);
}

TEST(SceneErrors, NonPositiveIor) {
    TempDir d("ior");
    const std::string f = d.write("s.json", sceneWithMaterials(R"({ "name": "m", "type": "dielectric", "ior": 0 })"));
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "/materials/0/ior: 0 must be positive");
    EXPECT_EQ(e.loc().line, 4);
}

TEST(SceneErrors, UnknownMaterialNameInObject) {
    TempDir d("matname");
    const std::string f = d.write("s.json", std::string("{\n") + kCamera +
                                                "\n\"materials\": [ { \"name\": \"white\", \"type\": \"lambert\" } ],\n"
                                                "\"objects\": [ { \"type\": \"box\", \"material\": \"whte\" } ]\n}\n");
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "/objects/0/material: unknown material \"whte\" (defined: white)");
    EXPECT_EQ(e.loc().line, 4);
}

TEST(SceneErrors, MissingMeshFileNamesSceneLineAndPath) {
    TempDir d("mesh");
    const std::string f = d.write("s.json", std::string("{\n") + kCamera +
                                                "\n\"objects\": [\n  { \"type\": \"mesh\", \"file\": \"../nowhere/box.obj\" }\n]\n}\n");
    const InputError e = loadError(f);
    EXPECT_CONTAINS(std::string(e.what()), f + ":4:");
    EXPECT_CONTAINS(e.message(), "mesh file not found: ../nowhere/box.obj");
    EXPECT_EQ(e.loc().line, 4);
}

TEST(SceneErrors, JsonSceneWithoutCamera) {
    TempDir d("nocam");
    const std::string f = d.write("s.json", "{\n  \"objects\": [ { \"type\": \"quad\", \"material\": \"m\" } ]\n}\n");
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "missing required key \"camera\"");
    EXPECT_EQ(e.loc().file, f);
    EXPECT_EQ(e.loc().line, 1);
}

TEST(SceneErrors, EmptyObjectListIsAnEmptyScene) {
    TempDir d("empty");
    const std::string f = d.write("s.json", std::string("{\n") + kCamera + "\n\"objects\": []\n}\n");
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "scene is empty");
    EXPECT_EQ(e.loc().line, 3);
}

TEST(SceneErrors, OnlyDegenerateGeometryIsAnEmptyScene) {
    TempDir d("degen");
    d.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    const std::string f = d.write("s.json", std::string("{\n") + kCamera +
                                                "\n\"materials\": [ { \"name\": \"m\", \"type\": \"lambert\" } ],\n"
                                                "\"objects\": [ { \"type\": \"mesh\", \"file\": \"flat.obj\", \"material\": \"m\" } ]\n}\n");
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "scene is empty");
    EXPECT_EQ(e.loc().file, f);
}

TEST(SceneErrors, CameraValuesAreChecked) {
    TempDir d("cam");
    const std::string f = d.write("s.json", "{\n\"camera\": { \"position\": [0, 0, 3], \"look_at\": [0, 0, 0],\n"
                                            "  \"vfov\": 190 },\n\"objects\": []\n}\n");
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "/camera/vfov: 190 is above or equal to 180");
    EXPECT_EQ(e.loc().line, 3);
}

TEST(SceneErrors, DuplicateKey) {
    TempDir d("dup");
    const std::string f = d.write("s.json", sceneWithMaterials("{ \"name\": \"m\", \"type\": \"lambert\",\n  \"type\": \"phong\" }"));
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "/materials/0/type: duplicate key");
    EXPECT_EQ(e.loc().line, 5);
}

// Finite as a double, infinite as a float: these aborted an internal check
// (phong exponent, ior, MTL Ns) or reached the pixels as inf (emission).
TEST(SceneErrors, NumbersBeyondTheFloatRangeAreInputErrors) {
    TempDir d("float");
    InputError e = loadError(d.write("p.json", sceneWithMaterials(
                                                   R"({ "name": "m", "type": "phong", "kd": 0.5, "ks": 0.3, "exponent": 3.5e38 })")));
    EXPECT_CONTAINS(e.message(), "/materials/0/exponent: 3.5e+38 is beyond the float range");
    EXPECT_EQ(e.loc().line, 4);
    e = loadError(d.write("i.json", sceneWithMaterials(R"({ "name": "m", "type": "dielectric", "ior": 1e300 })")));
    EXPECT_CONTAINS(e.message(), "/materials/0/ior");
    EXPECT_CONTAINS(e.message(), "beyond the float range");
    d.write("n.mtl", "newmtl shiny\nKd 0.5 0.5 0.5\nKs 0.2 0.2 0.2\nNs 1e39\n");
    e = loadError(d.write("n.obj", "mtllib n.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl shiny\nf 1 2 3\n"));
    EXPECT_EQ(e.loc().line, 4);
    EXPECT_CONTAINS(e.message(), "Ns: \"1e39\" is not a finite number");
    e = loadError(d.write("v.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n"));
    EXPECT_EQ(e.loc().line, 2);
    EXPECT_CONTAINS(e.message(), "is not a finite number");
    e = loadError("furnace:emission=1e39");
    EXPECT_CONTAINS(e.message(), "emission");
}

// A scale of 1e30 is a float, but areas and squared distances overflow: it
// gave NaN pixels. The object is named instead.
TEST(SceneErrors, ObjectsBeyondTheFloatGeometryRangeAreNamed) {
    TempDir d("huge");
    const std::string f = d.write("h.json", R"({ "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]},
  "materials": [{"name": "m", "type": "lambert", "reflectance": 0.5}],
  "objects": [{"type": "quad", "material": "m"},
              {"name": "wall", "type": "quad", "material": "m", "transform": {"scale": 1e30}}] })");
    EXPECT_CONTAINS(loadError(f).message(), "object \"wall\" reaches beyond 1e15 scene units");
}

TEST(SceneErrors, ObjFaceIndexOutOfRangeReportsTheObjLine) {
    TempDir d("objidx");
    const std::string obj = d.write("m.obj", "# a triangle\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n");
    const InputError e = loadError(obj);
    EXPECT_EQ(e.loc().file, obj);
    EXPECT_EQ(e.loc().line, 6);
    EXPECT_EQ(e.loc().col, 7);
    EXPECT_CONTAINS(e.message(), "vertex index 4 out of range (the file has 3)");
}

TEST(SceneErrors, ObjErrorInsideJsonSceneNamesBothFiles) {
    TempDir d("objjson");
    const std::string obj = d.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n");
    const std::string f = d.write("s.json", std::string("{\n") + kCamera +
                                                "\n\"materials\": [ { \"name\": \"m\", \"type\": \"lambert\" } ],\n"
                                                "\"objects\": [ { \"type\": \"mesh\", \"file\": \"m.obj\", \"material\": \"m\" } ]\n}\n");
    const InputError e = loadError(f);
    EXPECT_EQ(e.loc().file, obj);
    EXPECT_EQ(e.loc().line, 4);
    EXPECT_CONTAINS(e.message(), "face index 0 is invalid");
    EXPECT_CONTAINS(e.message(), "referenced at " + f + ":4:");
}

TEST(SceneErrors, MtlKdPlusKsAboveOneNamesFileAndMaterial) {
    TempDir d("mtl");
    const std::string mtl = d.write("m.mtl", "newmtl shiny\nKd 0.7 0.7 0.7\nKs 0.5 0.2 0.2\nNs 20\n");
    const std::string obj = d.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl shiny\nf 1 2 3\n");
    const InputError e = loadError(obj);
    EXPECT_EQ(e.loc().file, mtl);
    EXPECT_EQ(e.loc().line, 3);
    EXPECT_CONTAINS(e.message(), "material \"shiny\": Kd + Ks");
    EXPECT_CONTAINS(e.message(), "above 1 in channel r");
}

TEST(SceneErrors, UsemtlOfUnknownMaterial) {
    TempDir d("usemtl");
    d.write("m.mtl", "newmtl white\nKd 0.7 0.7 0.7\n");
    const std::string obj = d.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl whit\nf 1 2 3\n");
    const InputError e = loadError(obj);
    EXPECT_EQ(e.loc().line, 5);
    EXPECT_CONTAINS(e.message(), "unknown material \"whit\" (defined: white)");
}

TEST(SceneErrors, PlyBadHeaderLine) {
    TempDir d("plyhdr");
    const std::string ply = d.write("m.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty floot x\nend_header\n");
    const InputError e = loadError(ply);
    EXPECT_EQ(e.loc().line, 4);
    EXPECT_CONTAINS(e.message(), "unknown property type \"floot\"");
}

TEST(SceneErrors, PlyTruncatedAscii) {
    TempDir d("plytrunc");
    const std::string ply = d.write("m.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                             "end_header\n0 0 0\n1 0 0\n0 1\n");
    const InputError e = loadError(ply);
    EXPECT_CONTAINS(e.message(), "unexpected end of file while reading vertex 2 of 3");
    EXPECT_EQ(e.loc().line, 12);
}

TEST(SceneErrors, PlyTruncatedBinary) {
    TempDir d("plybin");
    std::string bytes = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n";
    bytes += std::string(20, '\0');   // 5 of the 9 floats
    const std::string ply = d.write("m.ply", bytes);
    const InputError e = loadError(ply);
    EXPECT_EQ(e.loc().file, ply);
    EXPECT_CONTAINS(e.message(), "truncated binary data while reading vertex 1 of 3");
}

TEST(SceneErrors, PlyFaceIndexOutOfRange) {
    TempDir d("plyidx");
    const std::string ply = d.write("m.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                             "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
    const InputError e = loadError(ply);
    EXPECT_CONTAINS(e.message(), "vertex index 3 out of range (3 vertices)");
    EXPECT_EQ(e.loc().line, 13);
}

TEST(SceneErrors, UnknownBuiltinListsTheBuiltins) {
    const InputError e = loadError("cornel");
    EXPECT_CONTAINS(e.message(), "unknown scene");
    EXPECT_CONTAINS(e.message(), "cornell, cornell-glossy, furnace");
}

TEST(SceneErrors, FileNotFound) {
    const InputError e = loadError("/nonexistent/dir/scene.json");
    EXPECT_EQ(e.loc().file, "/nonexistent/dir/scene.json");
    EXPECT_CONTAINS(e.message(), "file not found");
}

TEST(SceneErrors, BuiltinParameters) {
    EXPECT_CONTAINS(loadError("furnace:albedo=0.5,colour=1").message(), "unknown parameter \"colour\" (valid: albedo, emission, level)");
    EXPECT_CONTAINS(loadError("furnace:albedo=1").message(), "must be below 1");
    EXPECT_CONTAINS(loadError("furnace:emission=-1").message(), "negative");
    EXPECT_CONTAINS(loadError("furnace:albedo=nan").message(), "not a finite number");
    EXPECT_CONTAINS(loadError("cornell:albedo=0.5").message(), "takes no parameters");
}

TEST(SceneErrors, MissingMaterialPointsAtTheObject) {
    TempDir d("nomat");
    const std::string f = d.write("s.json", std::string("{\n") + kCamera +
                                                "\n\"objects\": [\n  { \"type\": \"sphere\" }\n]\n}\n");
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "/objects/0/material: missing required key \"material\"");
    EXPECT_EQ(e.loc().line, 4);
    EXPECT_EQ(e.loc().col, 3);
}

TEST(SceneErrors, CommentsAreAllowedAndLinesStayRight) {
    TempDir d("comments");
    const std::string f = d.write("s.json", "// a scene\n{\n/* camera\n below */\n" + std::string(kCamera) +
                                                "\n\"objects\": [ { \"type\": \"box\", \"material\": \"m\", \"inward\": 1 } ],\n"
                                                "\"materials\": [ { \"name\": \"m\", \"type\": \"lambert\" } ]\n}\n");
    const InputError e = loadError(f);
    EXPECT_CONTAINS(e.message(), "/objects/0/inward: expected true or false, got 1");
    EXPECT_EQ(e.loc().line, 6);
}

// Robustness: any prefix of a valid file either loads or is an InputError
// (never a crash or an internal check); run under ASan in CI.
TEST(SceneErrors, EveryTruncationIsLoadedOrAnInputError) {
    TempDir d("trunc");
    const std::string json = std::string("{\n") + kCamera +
                             "\n\"materials\": [ { \"name\": \"m\", \"type\": \"lambert\", \"reflectance\": [0.2, 0.3, 0.4] } ],\n"
                             "\"objects\": [ { \"type\": \"mesh\", \"file\": \"m.obj\", \"material\": \"m\" },\n"
                             "  { \"type\": \"mesh\", \"file\": \"m.ply\", \"material\": \"m\" } ]\n}\n";
    const std::string obj = "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf -3 -2 -1\n";
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    ply.append(reinterpret_cast<const char*>(v), sizeof v);
    const int32_t f[3] = {0, 1, 2};
    ply.push_back(char(3));
    ply.append(reinterpret_cast<const char*>(f), sizeof f);
    int errors = 0, loads = 0;
    auto attempt = [&](const std::string& j, const std::string& o, const std::string& p) {
        d.write("m.obj", o);
        d.write("m.ply", p);
        try {
            loadScene(d.write("s.json", j));
            ++loads;
        } catch (const InputError& e) {
            EXPECT_FALSE(e.loc().file.empty()) << e.what();
            ++errors;
        }
    };
    for (size_t n = 0; n < json.size(); n += 3) attempt(json.substr(0, n), obj, ply);
    for (size_t n = 0; n < obj.size(); ++n) attempt(json, obj.substr(0, n), ply);
    for (size_t n = 0; n < ply.size(); ++n) attempt(json, obj, ply.substr(0, n));
    attempt(json, obj, ply);
    EXPECT_GE(loads, 1);
    EXPECT_GT(errors, 100);
}

TEST(SceneErrors, BezierBadTokenAndDegree) {
    TempDir d("bpt");
    const InputError e = loadError(d.write("a.bpt", "# x\n1\n3 3\n0 0 0\n1 0 zero\n"));
    EXPECT_EQ(e.loc().line, 5);
    EXPECT_EQ(e.loc().col, 5);
    EXPECT_CONTAINS(e.message(), "\"zero\" is not a finite number (patch 0 of 1)");
    const InputError g = loadError(d.write("b.bpt", "1\n2 3\n"));
    EXPECT_EQ(g.loc().line, 2);
    EXPECT_CONTAINS(g.message(), "only bicubic");
}

// A file that declares 1 patch but holds 2 used to lose the second in silence.
TEST(SceneErrors, BezierDataBeyondTheDeclaredPatchesIsAnError) {
    TempDir d("bpt2");
    std::string patch = "3 3\n";
    for (int i = 0; i < 16; ++i) patch += std::to_string(i % 4) + " " + std::to_string(i / 4) + " 0\n";
    const InputError e = loadError(d.write("two.bpt", "1\n" + patch + patch));
    EXPECT_EQ(e.loc().line, 19);
    EXPECT_EQ(e.loc().col, 1);
    EXPECT_CONTAINS(e.message(), "more data after the 1 patches");
    EXPECT_NO_THROW(loadScene(d.write("one.bpt", "1\n" + patch + "# trailing comment\n")));
    const InputError f = loadError(d.write("big.bpt", "1\n3 3\n1e39 0 0\n"));
    EXPECT_CONTAINS(f.message(), "\"1e39\" is not a finite number");
}

// A lone carriage return ends a line for tinyobjloader, so it does for the
// OBJ checks too: the face after it is checked (found by fuzzing, where
// tinyobjloader then read a normal the checks had not counted).
TEST(SceneErrors, ObjLinesEndAtALoneCarriageReturnAsTinyobjloaderReadsThem) {
    TempDir dir("cr");
    const std::string obj = dir.write("cr.obj", "v 0 0 0\rv 1 0 0\r\nv 0 1 0\rf 1//1 2//1 3//1\n");
    const InputError e = loadError(obj);
    EXPECT_EQ(e.loc().line, 4) << e.what();
    EXPECT_CONTAINS(e.message(), "normal index 1 out of range (the file has 0)");
}
