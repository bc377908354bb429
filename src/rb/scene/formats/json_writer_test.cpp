// `raybundle convert`'s writer: a scene from any format, written as JSON and
// read back, builds the same patches bit for bit, with the same materials
// and camera.
#include "rb/scene/builder.h"
#include "rb/scene/formats/json_scene.h"
#include "rb/scene/loader.h"
#include "rb/testing/errors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <array>
#include <tuple>

using namespace rb;

namespace {

const std::string kSource = RB_SOURCE_DIR;

// Each patch as its vertices and its material's parameters, sorted: the
// writer groups a mesh's faces by material, so the order may change.
std::string hex(float v) {
    char b[32];
    std::snprintf(b, sizeof b, "%a ", double(v));
    return b;
}

std::vector<std::string> patchList(const Scene& s) {
    std::vector<std::string> out;
    for (uint32_t i = 0; i < s.patches().size(); ++i) {
        const Patch& p = s.patch(i);
        std::string t;
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c) t += hex(p.p[k][c]);
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c) t += hex(p.n[k][c]);
        const Material& m = s.materialOf(i);
        t += m.bsdf->describe() + " " + hex(m.emission.r) + hex(m.emission.g) + hex(m.emission.b);
        out.push_back(t);
    }
    std::sort(out.begin(), out.end());
    return out;
}

class ConvertRoundTrip : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(ConvertRoundTrip, TheJsonBuildsTheSamePatchesMaterialsAndCamera) {
    const std::string name = GetParam();
    const std::string path = name.find('.') == std::string::npos ? name : kSource + "/" + name;
    auto original = loadScene(path);
    std::vector<std::string> warnings;
    auto copy = buildScene(parseJsonScene("converted.json", sceneAsJson(path, warnings)), {});
    ASSERT_EQ(copy->patches().size(), original->patches().size());
    const auto a = patchList(*copy), b = patchList(*original);
    size_t differ = 0;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i] != b[i] && differ++ == 0) ADD_FAILURE() << "first differing patch:\n  " << a[i] << "\n  " << b[i];
    EXPECT_EQ(differ, 0u) << "patches that differ";
    const CameraDesc ca = copy->camera().desc(), cb = original->camera().desc();
    EXPECT_EQ(ca.position, cb.position);
    EXPECT_EQ(ca.lookAt, cb.lookAt);
    EXPECT_EQ(ca.up, cb.up);
    EXPECT_EQ(ca.vfovDegrees, cb.vfovDegrees);
    EXPECT_EQ(ca.width, cb.width);
    EXPECT_EQ(copy->environment(), original->environment());
}

INSTANTIATE_TEST_SUITE_P(Formats, ConvertRoundTrip,
                         ::testing::Values("cornell-glossy", "furnace", "data/cornell-box.obj", "data/cornell-box.gltf",
                                           "data/teapot.bpt", "data/beethoven.ply", "scenes/room.json", "scenes/cornell.pbrt",
                                           "scenes/shapes.json"),
                         [](const auto& p) {
                             std::string n;
                             for (char c : p.param) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                             return n;
                         });

// The inline mesh the writer uses is checked like every other value.
TEST(JsonInlineMesh, BadIndicesAndNumbersAreLocated) {
    const auto error = [](const std::string& object) {
        const std::string text = R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
"materials": [{"name": "m", "type": "lambert"}],
"objects": [)" + object + "]}";
        return test::inputErrorMessage([&] { parseJsonScene("s.json", text); });
    };
    EXPECT_EQ(error(R"({"type": "mesh", "material": "m", "positions": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0, 1, 3]]})"),
              "s.json:3:104: error: /objects/0/faces/0/2: 3 is above 2");
    EXPECT_EQ(error(R"({"type": "mesh", "material": "m", "positions": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0, 1.5, 2]]})"),
              "s.json:3:101: error: /objects/0/faces/0/1: an index must be a whole number");
    EXPECT_EQ(error(R"({"type": "mesh", "material": "m", "positions": [[0,0,0],[1,0,"x"],[0,1,0]], "faces": [[0, 1, 2]]})"),
              "s.json:3:74: error: /objects/0/positions/1/2: expected a number, got \"x\"");
    EXPECT_EQ(error(R"({"type": "mesh", "material": "m", "positions": [[0,0,0],[1,0,0],[0,1,0]], "normals": [[0,0,1]], "faces": [[0, 1, 2]]})"),
              "s.json:3:98: error: /objects/0/normals: 1 normals for 3 positions (one per position)");
    EXPECT_EQ(error(R"({"type": "mesh", "material": "m", "positions": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0, 1]]})"),
              "s.json:3:97: error: /objects/0/faces/0: expected an array of at least 3 position indices, got an array");
}
