// Scene module: built-in scenes, tessellation, emitters.
#include "rb/core/math.h"
#include "rb/scene/builtin/builtin_scenes.h"
#include "rb/scene/loader.h"
#include "rb/scene/scene_hash.h"
#include "rb/scene/scene_info.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"
#include "rb/scene/tessellate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

using namespace rb;

namespace {

double totalArea(const Scene& s) {
    double a = 0;
    for (const Patch& p : s.patches()) a += double(p.area);
    return a;
}

}  // namespace

TEST(Cornell, LoadsThirtyTwoTrianglesWithTheDataBounds) {
    // 16 quads (5 room walls + floor... 6 room faces incl. light, 5 per block) -> 32 triangles.
    auto s = loadScene("cornell");
    EXPECT_EQ(s->patches().size(), 32u);
    EXPECT_EQ(s->inputTriangles(), 32u);
    EXPECT_FLOAT_EQ(s->bounds().lo.x, 0.0f);
    EXPECT_FLOAT_EQ(s->bounds().lo.y, 0.0f);
    EXPECT_FLOAT_EQ(s->bounds().lo.z, 0.0f);
    EXPECT_FLOAT_EQ(s->bounds().hi.x, 556.0f);
    EXPECT_FLOAT_EQ(s->bounds().hi.y, 548.8f);
    EXPECT_FLOAT_EQ(s->bounds().hi.z, 559.2f);
    EXPECT_EQ(s->camera().width(), 512);
    EXPECT_EQ(s->objects().size(), 8u);
}

TEST(Cornell, EmittedPowerIsPiLeTimesLightArea) {
    auto s = loadScene("cornell");
    const double area = 130.0 * 105.0;   // light quad, mm²
    const Rgb le(17, 12, 4);
    const Rgb phi = s->emittedPower();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(double(phi[c]), double(kPi) * double(le[c]) * area, 1e-5 * double(phi[c]));
    EXPECT_EQ(s->emitters().patchIndices().size(), 2u);
}

TEST(Furnace, SphereIsClosedWithInwardNormals) {
    auto s = loadScene("furnace");
    ASSERT_EQ(s->patches().size(), 1280u);
    // Every undirected edge is shared by exactly two triangles, traversed in
    // opposite directions (consistent orientation).
    std::map<std::pair<std::array<float, 3>, std::array<float, 3>>, int> directed;
    auto key = [](Vec3 v) { return std::array<float, 3>{v.x, v.y, v.z}; };
    for (const Patch& p : s->patches()) {
        for (int k = 0; k < 3; ++k) ++directed[{key(p.p[k]), key(p.p[(k + 1) % 3])}];
        // Inward: the normal points toward the centre.
        EXPECT_LT(dot(p.ng, p.centroid()), 0.0f);
        EXPECT_FLOAT_EQ(length(p.p[0]), 1.0f);
    }
    for (const auto& [e, n] : directed) {
        EXPECT_EQ(n, 1);
        auto rev = directed.find({e.second, e.first});
        ASSERT_NE(rev, directed.end());
        EXPECT_EQ(rev->second, 1);
    }
}

TEST(Furnace, ParametersSetAlbedoAndEmission) {
    auto s = loadScene("furnace:albedo=0.25,emission=2");
    ASSERT_EQ(s->materials().size(), 1u);
    EXPECT_EQ(s->materials()[0].emission, Rgb(2.0f));
    EXPECT_NEAR(double(s->materials()[0].bsdf->albedo(Vec3(0, 0, 1)).g), 0.25, 1e-3);
    EXPECT_EQ(s->camera().position(), Vec3(0, 0, 0));
}

TEST(Tessellation, TargetPatchesWithinFivePercent) {
    for (const char* name : {"cornell", "furnace"}) {
        LoadOptions o;
        o.targetPatches = 10000;
        auto s = loadScene(name, o);
        EXPECT_NEAR(double(s->patches().size()), 10000.0, 500.0) << name;
    }
}

TEST(Tessellation, MaxPatchEdgeBoundHoldsAndAreaIsPreserved) {
    auto coarse = loadScene("cornell");
    LoadOptions o;
    o.maxPatchEdge = 50;
    auto fine = loadScene("cornell", o);
    EXPECT_GT(fine->patches().size(), coarse->patches().size());
    for (const Patch& p : fine->patches())
        for (int k = 0; k < 3; ++k) EXPECT_LE(length(p.p[(k + 1) % 3] - p.p[k]), 50.0f * (1 + 1e-5f));
    EXPECT_NEAR(totalArea(*fine), totalArea(*coarse), 1e-5 * totalArea(*coarse));
    EXPECT_EQ(fine->inputTriangles(), 32u);
    // Emitted power follows the area.
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(double(fine->emittedPower()[c]), double(coarse->emittedPower()[c]),
                    1e-5 * double(coarse->emittedPower()[c]));
}

TEST(Tessellation, MaxEdgeFractionCapsEdgesUnlessAnEdgeIsGiven) {
    double longest = 0;
    LoadOptions o;
    o.maxEdgeFraction = 0.05f;
    auto capped = loadScene("cornell", o);
    const double cap = 0.05 * 2 * double(capped->bounds().boundingRadius());
    for (const Patch& p : capped->patches())
        for (int k = 0; k < 3; ++k) longest = std::max(longest, double(length(p.p[(k + 1) % 3] - p.p[k])));
    EXPECT_LE(longest, cap * (1 + 1e-5));
    EXPECT_GT(longest, 0.5 * cap);  // subdivided by about ceil(edge / cap), not far below
    // An explicit edge wins over the fraction.
    o.maxPatchEdge = 100;
    auto explicitEdge = loadScene("cornell", o);
    longest = 0;
    for (const Patch& p : explicitEdge->patches())
        for (int k = 0; k < 3; ++k) longest = std::max(longest, double(length(p.p[(k + 1) % 3] - p.p[k])));
    EXPECT_GT(longest, cap);
    EXPECT_LE(longest, 100 * (1 + 1e-5));
}

TEST(Emitters, PdfIntegratesToOneAndSamplesLieOnEmitters) {
    LoadOptions o;
    o.maxPatchEdge = 30;
    auto s = loadScene("cornell", o);
    const EmitterSampler& e = s->emitters();
    ASSERT_GT(e.patchIndices().size(), 2u);
    double sum = 0;
    for (uint32_t i : e.patchIndices()) sum += double(e.pdfA(i)) * double(s->patch(i).area);
    EXPECT_NEAR(sum, 1.0, 1e-5);
    for (uint32_t i = 0; i < s->patches().size(); ++i) {
        if (!s->materialOf(i).isEmitter()) {
            EXPECT_EQ(e.pdfA(i), 0.0f);
        }
    }
    for (int k = 0; k < 1000; ++k) {
        const float u1 = (float(k) + 0.5f) / 1000.0f;
        const EmitterSample es = e.sample(u1, Vec2(float(k % 31) / 31.0f, float(k % 17) / 34.0f));
        ASSERT_TRUE(s->materialOf(es.patch).isEmitter());
        const Patch& p = s->patch(es.patch);
        EXPECT_NEAR(double(dot(es.p - p.p[0], p.ng)), 0.0, 1e-3);
        EXPECT_FLOAT_EQ(es.p.y, 548.7f);
        EXPECT_GE(es.p.x, 213.0f - 1e-3f);
        EXPECT_LE(es.p.x, 343.0f + 1e-3f);
        EXPECT_EQ(es.pdfA, e.pdfA(es.patch));
        EXPECT_EQ(es.n, p.ng);
    }
}

TEST(SceneInfo, DescribesPatchesMaterialsAndPower) {
    auto s = loadScene("cornell");
    const std::string d = describeScene(*s);
    EXPECT_NE(d.find("patches: 32"), std::string::npos) << d;
    EXPECT_NE(d.find("light"), std::string::npos);
    EXPECT_NE(d.find("emitted power"), std::string::npos);
}

TEST(Furnace, SubdividedSphereStaysClosedForRays) {
    // Neighbouring triangles may get different subdivision factors (T-junctions);
    // edge points are computed canonically, so rays from the centre must not leak.
    LoadOptions o;
    o.targetPatches = 5000;
    auto s = loadScene("furnace", o);
    ASSERT_GT(s->patches().size(), 4000u);
    Rng rng(7, 0);
    int misses = 0;
    for (int i = 0; i < 100000; ++i) {
        const Ray r{Vec3(0, 0, 0), uniformSphere(rng.next2D())};
        auto hit = s->rays().intersect(r);
        if (!hit) {
            ++misses;
            continue;
        }
        EXPECT_LT(dot(r.d, s->patch(hit->patch).ng), 0.0f) << "rays meet the fronts";
    }
    EXPECT_EQ(misses, 0);
}

TEST(SceneHash, SameSceneSameHashAndAnyChangeMovesIt) {
    auto a = loadScene("cornell");
    auto b = loadScene("cornell");
    EXPECT_EQ(sceneHash(*a), sceneHash(*b));
    EXPECT_EQ(sceneHashHex(*a).size(), 16u);
    LoadOptions finer;
    finer.targetPatches = 2000;
    EXPECT_NE(sceneHash(*a), sceneHash(*loadScene("cornell", finer)));
    EXPECT_NE(sceneHash(*loadScene("furnace:albedo=0.5")), sceneHash(*loadScene("furnace:albedo=0.25")));
    CameraDesc moved = a->camera().desc();
    moved.width += 1;
    uint64_t before = sceneHash(*a);
    a->setCamera(Camera(moved));
    EXPECT_NE(before, sceneHash(*a));
}

TEST(SceneSize, MaxProjectedAreaBoundsTheLargestShadowFromAbove) {
    // One triangle of area A: A, seen face on.
    std::vector<Vec3> one{{0, 0, 0.5f}};
    EXPECT_GE(maxProjectedArea(one), 0.5);
    EXPECT_LE(maxProjectedArea(one), 0.5 / 0.985 + 1e-12);
    // A closed unit cube: Σ|a·d| = 2(|dx| + |dy| + |dz|), largest along a diagonal.
    std::vector<Vec3> cube{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    EXPECT_GE(maxProjectedArea(cube), 2 * std::sqrt(3.0));
    EXPECT_LE(maxProjectedArea(cube), 2 * std::sqrt(3.0) / 0.985 + 1e-9);
    // Random normals: at least the largest of 20,000 random directions.
    Rng rng(7, 0);
    std::vector<Vec3> normals(50);
    for (Vec3& a : normals) a = uniformSphere(rng.next2D()) * (0.1f + rng.next1D());
    double brute = 0;
    for (int k = 0; k < 20000; ++k) {
        const Vec3 d = uniformSphere(rng.next2D());
        double sum = 0;
        for (const Vec3& a : normals) sum += std::fabs(double(dot(a, d)));
        brute = std::max(brute, sum);
    }
    EXPECT_GE(maxProjectedArea(normals), brute);
    EXPECT_LE(maxProjectedArea(normals), brute / 0.985 + 1e-9);
}

TEST(SceneSize, TheCheckBeforeBuildingSeesTheBuiltScenesSize) {
    LoadOptions o;
    o.targetPatches = 3000;
    o.width = 40, o.height = 30;
    SceneSize seen;
    o.memoryCheck = [&](const SceneSize& s) { seen = s; return std::string(); };
    auto scene = loadScene("cornell", o);
    const SceneSize built = sceneSize(*scene);
    EXPECT_EQ(seen.patches, built.patches);  // no contact cut by default
    EXPECT_NEAR(seen.maxProjectedArea, built.maxProjectedArea, 1e-4 * built.maxProjectedArea);
    EXPECT_NEAR(seen.radius, built.radius, 1e-5 * built.radius);
    EXPECT_EQ(seen.width, 40);
    EXPECT_EQ(seen.height, 30);
    o.memoryCheck = [](const SceneSize&) { return std::string("too big"); };
    EXPECT_THROW(loadScene("cornell", o), InputError);
}
