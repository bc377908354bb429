// The paper's three test scenes (docs/scenes.md): patch counts near SK98 §7,
// the bounds and emitted power the docs state, JSON exports equal to the
// built-ins, and parameter errors.
#include "rb/core/error.h"
#include "rb/core/math.h"
#include "rb/scene/builtin/builtin_scenes.h"
#include "rb/scene/loader.h"
#include "rb/scene/builtin/sphere_flake.h"
#include "rb/scene/builtin/terrain.h"
#include "rb/testing/temp_dir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace rb;

namespace {

const std::string kScenes = std::string(RB_SOURCE_DIR) + "/scenes/";

// Within 5% of the paper's count [issue: "the paper's scenes"].
void expectNearPaper(size_t patches, double paper) {
    EXPECT_GE(double(patches), 0.95 * paper);
    EXPECT_LE(double(patches), 1.05 * paper);
}

// Bit-identical geometry: same patches in the same order, same materials.
void expectSamePatches(const Scene& a, const Scene& b) {
    ASSERT_EQ(a.patches().size(), b.patches().size());
    ASSERT_EQ(a.materials().size(), b.materials().size());
    for (size_t m = 0; m < a.materials().size(); ++m) {
        EXPECT_EQ(a.materials()[m].name, b.materials()[m].name);
        EXPECT_EQ(a.materials()[m].emission, b.materials()[m].emission);
    }
    size_t differing = 0;
    for (size_t i = 0; i < a.patches().size(); ++i) {
        const Patch &p = a.patches()[i], &q = b.patches()[i];
        bool same = p.material == q.material && p.object == q.object;
        for (int k = 0; k < 3; ++k) same = same && p.p[k] == q.p[k] && p.n[k] == q.n[k];
        differing += same ? 0 : 1;
    }
    EXPECT_EQ(differing, 0u);
    EXPECT_EQ(a.environment(), b.environment());
    EXPECT_EQ(a.camera().width(), b.camera().width());
    EXPECT_EQ(a.camera().height(), b.camera().height());
}

// |x - want| <= 1e-4 |want| per component (float sums over ~60k patches).
[[maybe_unused]] void expectNear(Vec3 got, Vec3 want, float tol) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], tol) << "component " << i;
}
void expectPower(Rgb got, Rgb want) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-4f * want[c] + 1e-6f) << "channel " << c;
}

// Bounds of the patches of one material (the object of interest inside its room).
Bounds3 materialBounds(const Scene& s, const std::string& material) {
    Bounds3 b;
    for (const Patch& p : s.patches())
        if (s.materials()[p.material].name == material)
            for (const Vec3& v : p.p) b.extend(v);
    return b;
}

void expectInputError(const std::string& spec) {
    EXPECT_THROW(loadScene(spec), InputError) << spec;
}

}  // namespace

TEST(PaperScenes, RoomHasAboutThePapersPatchCount) {
    auto s = loadScene("room");
    expectNearPaper(s->patches().size(), 9519);
}

TEST(PaperScenes, FlakeHasAboutThePapersPatchCount) {
    auto s = loadScene("flake");
    expectNearPaper(s->patches().size(), 56745);
    EXPECT_EQ(sphereFlakeSpheres(3), 820u);
    EXPECT_EQ(sphereFlakeTriangles(SphereFlakeParams{}), 57140u);
}

TEST(PaperScenes, TerrainHasAboutThePapersPatchCount) {
    auto s = loadScene("terrain");
    expectNearPaper(s->patches().size(), 59600);
}

TEST(PaperScenes, PatchOptionSubdividesTheBuiltins) {
    LoadOptions o;
    o.targetPatches = 20000;
    auto s = loadScene("room", o);
    EXPECT_GT(s->patches().size(), 19000u);
    EXPECT_LT(s->patches().size(), 21000u);
}

TEST(PaperScenes, MinimumPatchesRefinesOnlyFarCoarserScenes) {
    LoadOptions o;
    o.minimumPatches = 10000;
    // The room is modelled near its paper count: left alone.
    EXPECT_EQ(loadScene("room", o)->patches().size(), loadScene("room")->patches().size());
    // The Cornell box's 32 triangles are refined to about the minimum.
    size_t cornell = loadScene("cornell", o)->patches().size();
    EXPECT_GT(cornell, 9500u);
    EXPECT_LT(cornell, 10500u);
    // An explicit target wins over the minimum.
    o.targetPatches = 2000;
    EXPECT_LT(loadScene("cornell", o)->patches().size(), 2100u);
}

// ---- bounds and emitted power as stated in docs/scenes.md (Φ = π Le A per emitter).

TEST(PaperScenes, RoomBoundsAndPowerMatchTheDocs) {
    auto s = loadScene("room");
    expectNear(s->bounds().lo, Vec3(-2, 0, -2), 1e-5f);
    expectNear(s->bounds().hi, Vec3(2, 3, 2), 1e-5f);
    // Lamp: a 0.8 m square, Le = (10, 9.5, 8.5).
    expectPower(s->emittedPower(), Rgb(10, 9.5f, 8.5f) * (kPi * 0.64f));
    const Bounds3 bust = materialBounds(*s, "gold");
    expectNear(bust.lo, Vec3(-1.0684f, 0.5f, -0.7987f), 1e-3f);   // standing on the pedestal (top y = 0.5)
    expectNear(bust.hi, Vec3(-0.2316f, 1.5418f, -0.1987f), 1e-3f);
}

TEST(PaperScenes, FlakeBoundsAndPowerMatchTheDocs) {
    auto s = loadScene("flake");
    expectNear(s->bounds().lo, Vec3(-8, 0, -8), 1e-5f);
    expectNear(s->bounds().hi, Vec3(8, 5, 8), 1e-5f);
    // Two lamps, 1.6 m and 1.2 m squares, Le = 12: Φ = 12 π (2.56 + 1.44).
    expectPower(s->emittedPower(), Rgb(12 * kPi * 4));
    const Bounds3 flake = materialBounds(*s, "gold");
    expectNear(flake.lo, Vec3(-1.8756f, 0, -1.7525f), 1e-3f);   // resting on the floor
    expectNear(flake.hi, Vec3(1.8756f, 2.6831f, 1.7525f), 1e-3f);
}

TEST(PaperScenes, TerrainBoundsAndPowerMatchTheDocsForEachLight) {
    // Island and sea alone (overcast: no sun quad in the bounds); the sea is 140 m square.
    auto overcast = loadScene("terrain:light=overcast");
    expectNear(overcast->bounds().lo, Vec3(-70, -42, -70), 1e-3f);
    expectNear(overcast->bounds().hi, Vec3(70, 18.3541f, 70), 1e-3f);
    EXPECT_EQ(overcast->emittedPower(), Rgb());
    EXPECT_EQ(overcast->environment(), Rgb(0.9f, 0.92f, 0.95f));
    // Sun: a 24 m square, Le = (120, 112, 100); dusk: a 30 m square, Le = (150, 60, 20).
    auto sun = loadScene("terrain:light=sun");
    expectPower(sun->emittedPower(), Rgb(120, 112, 100) * (kPi * 576));
    auto dusk = loadScene("terrain:light=dusk");
    expectPower(dusk->emittedPower(), Rgb(150, 60, 20) * (kPi * 900));
    EXPECT_EQ(loadScene("terrain")->patches().size(), sun->patches().size());
    EXPECT_EQ(sun->patches().size(), overcast->patches().size() + 2);
}

TEST(PaperScenes, WavesParameterScalesTheSea) {
    WaterParams flat;
    flat.waves = 0;
    WaterParams big;
    big.waves = 1;
    float maxFlat = 0, maxBig = 0;
    for (float x = -50; x <= 50; x += 0.77f) {
        maxFlat = std::max(maxFlat, std::fabs(waterHeight(flat, x, 0.3f * x)));
        maxBig = std::max(maxBig, std::fabs(waterHeight(big, x, 0.3f * x)));
    }
    EXPECT_EQ(maxFlat, 0.0f);
    EXPECT_GT(maxBig, 0.5f);
    EXPECT_LE(maxBig, 1.0f + 0.6f + 0.35f + 0.5f);   // sum of the component amplitudes
    auto s = loadScene("terrain:waves=0,light=overcast");
    const Bounds3 sea = materialBounds(*s, "water");
    EXPECT_EQ(sea.lo.y, 0.0f);
    EXPECT_EQ(sea.hi.y, 0.0f);
}

// ---- the exports under scenes/ are the built-ins.

TEST(PaperScenes, RoomJsonMakesTheBuiltinsPatches) {
    expectSamePatches(*loadScene("room"), *loadScene(kScenes + "room.json"));
}

TEST(PaperScenes, FlakeJsonMakesTheBuiltinsPatches) {
    expectSamePatches(*loadScene("flake"), *loadScene(kScenes + "flake.json"));
}

TEST(PaperScenes, TerrainJsonsMakeTheBuiltinsPatches) {
    expectSamePatches(*loadScene("terrain"), *loadScene(kScenes + "terrain.json"));
    expectSamePatches(*loadScene("terrain:light=overcast"), *loadScene(kScenes + "terrain-overcast.json"));
    expectSamePatches(*loadScene("terrain:light=dusk"), *loadScene(kScenes + "terrain-dusk.json"));
}

// ---- errors.

TEST(PaperScenes, BadBuiltinParametersAreInputErrors) {
    for (const char* spec : {"terrain:light=noon", "terrain:waves=abc", "terrain:waves=-0.1", "terrain:waves=3",
                             "terrain:sea=1", "terrain:light", "terrain:light=sun,light=dusk", "terrain:waves=nan",
                             "room:patches=1", "flake:depth=2"})
        expectInputError(spec);
}

TEST(PaperScenes, BadProceduralJsonObjectsAreInputErrors) {
    test::TempDir dir("procedural");
    const std::string head = R"({"camera": {"position": [0, 1, 5], "look_at": [0, 0, 0]},
        "materials": [{"name": "m", "type": "lambert"}], "objects": [)";
    for (const char* obj : {R"({"type": "sphereflake", "material": "m", "depth": 9})",
                            R"({"type": "sphereflake", "material": "m", "levels": []})",
                            R"({"type": "sphereflake", "material": "m", "levels": [1.5]})",
                            R"({"type": "sphereflake", "material": "m", "depth": 5, "levels": [6]})",
                            R"({"type": "sphereflake", "material": "m", "radius": 0})",
                            R"({"type": "terrain", "material": "m", "level": 0})",
                            R"({"type": "terrain", "material": "m", "roughness": 1.5})",
                            R"({"type": "terrain", "material": "m", "bands": [{"above": 5, "material": "m"}, {"above": 1, "material": "m"}]})",
                            R"({"type": "terrain", "material": "m", "bands": [{"above": 5, "material": "nope"}]})",
                            R"({"type": "terrain", "material": "m", "bands": [{"above": 5, "material": "m", "x": 1}]})",
                            R"({"type": "terrain"})",
                            R"({"type": "water", "material": "m", "cells": 0})",
                            R"({"type": "water", "material": "m", "waves": 5})",
                            R"({"type": "water", "material": "m", "wave": 1})"}) {
        const std::string path = dir.write("s.json", head + obj + "]}");
        EXPECT_THROW(loadScene(path), InputError) << obj;
    }
}

TEST(PaperScenes, ProceduralJsonObjectsUseTheirDefaults) {
    test::TempDir dir("procedural_ok");
    const std::string path = dir.write("s.json", R"({"camera": {"position": [0, 1, 5], "look_at": [0, 0, 0]},
        "materials": [{"name": "m", "type": "lambert"}],
        "objects": [{"type": "sphereflake", "material": "m", "depth": 1, "levels": [1]},
                    {"type": "water", "material": "m", "cells": 4}]})");
    auto s = loadScene(path);
    EXPECT_EQ(s->patches().size(), 10u * 80u + 2u * 16u);
}
