// Exact vs painter's engine on hand-built patch sets (SK98 §5).

#include "rb/core/math.h"
#include "rb/geometry/patch.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"
#include "rb/image/image_io.h"
#include "rb/scene/loader.h"
#include "rb/testing/statistics.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/eye_gather.h"
#include "rb/transport/bundle/transfer.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace rb {
namespace {

struct PatchSet {
    std::vector<Patch> patches;
    PatchGeometry geometry;
    PatchRadiance radiance;
};

/// An axis-aligned square at height z, facing up or down, as two patches.
void addSquare(std::vector<Patch>& out, float x0, float y0, float size, float z, bool up) {
    Vec3 a(x0, y0, z), b(x0 + size, y0, z), c(x0 + size, y0 + size, z), d(x0, y0 + size, z);
    if (up) {
        out.push_back(makeFlatPatch(a, b, c, 0, 0));
        out.push_back(makeFlatPatch(a, c, d, 0, 0));
    } else {
        out.push_back(makeFlatPatch(a, c, b, 0, 0));
        out.push_back(makeFlatPatch(a, d, c, 0, 0));
    }
}

void finish(PatchSet& s) {
    s.geometry = PatchGeometry::build(s.patches);
    s.radiance.resize(s.patches.size());
    for (size_t i = 0; i < s.patches.size(); ++i) {
        // Distinct radiance per patch and side, so that any swapped pair
        // shows: integers below 256 with a brightest channel of at least
        // 128, which L's packing keeps exactly (a quantum of 1), for up to
        // 2^14 patches.
        const float lo = float(i % 128), hi = float((i / 128) % 128);
        const Rgb plus(128 + lo, hi, 7), minus(3, 128 + hi, lo);
        s.radiance.set(i, plus, minus);
        ASSERT_EQ(s.radiance.plusOf(i), plus);
        ASSERT_EQ(s.radiance.minusOf(i), minus);
    }
}

PatchIncoming run(VisibilityEngine& engine, const PatchSet& s, const MapFrame& map, Rgb env, bool twoWay) {
    PatchIncoming in;
    PhaseTimes t;
    engine.transfer({s.geometry, map, s.radiance, env, twoWay}, in, t);
    return in;
}

TEST(Engines, ExactAndPainterAgreeWhenCentroidOrderIsDepthOrder) {
    // Small parallel squares in layers with partial overlaps: for any d with
    // d.z > 0 that is not too oblique, the centroid order along d equals the
    // depth order on every line (the layers are far apart compared to the
    // squares' extent times the tilt).
    PatchSet s;
    for (int layer = 0; layer < 4; ++layer)
        for (int k = 0; k < 3; ++k)
            addSquare(s.patches, -0.9f + 0.55f * float(k) + 0.13f * float(layer), -0.5f + 0.2f * float(layer % 2),
                      0.5f, 2.0f * float(layer) - 3.0f, layer % 2 == 0);
    finish(s);
    auto exact = makeExactEngine();
    auto painter = makePainterEngine();
    Rng rng(11, 2);
    for (int r = 0; r < 8; ++r) {
        Vec3 d = normalize(Vec3(0.2f * (rng.next1D() - 0.5f), 0.2f * (rng.next1D() - 0.5f), 1.0f));
        if (r % 2) d = -d;
        MapFrame map = makeMapFrame(d, s.geometry.center, s.geometry.radius, 200, kTwoPi * rng.next1D(), rng.next2D());
        for (bool twoWay : {true, false}) {
            PatchIncoming a = run(*exact, s, map, Rgb(0.7f), twoWay);
            PatchIncoming b = run(*painter, s, map, Rgb(0.7f), twoWay);
            for (size_t i = 0; i < s.patches.size(); ++i)
                for (int c = 0; c < 3; ++c) {
                    // Same pixels, same pairs; only the summation order differs.
                    EXPECT_NEAR(a.minus[i][c], b.minus[i][c], 1e-5f * (1 + std::fabs(a.minus[i][c])));
                    EXPECT_NEAR(a.plus[i][c], b.plus[i][c], 1e-5f * (1 + std::fabs(a.plus[i][c])));
                }
        }
    }
}

TEST(Engines, PainterMisordersTiltedPatchesThatOverlapInDepth) {
    // Along d = +z: patch A is a large triangle tilted steeply (depth 0 … 8,
    // centroid depth 8/3); patch B is a small horizontal triangle at depth 2
    // above the part of A whose depth is below 1. Every line through B hits A
    // first (depth < 1), then B: A lights B. But B's centroid (2) is nearer
    // than A's (2.67), so the painter draws B first and has B light A.
    PatchSet s;
    s.patches.push_back(makeFlatPatch({-1, -1, 0}, {1, -1, 0}, {0, 1, 8}, 0, 0));        // A
    s.patches.push_back(makeFlatPatch({-0.2f, -0.9f, 2}, {0.2f, -0.9f, 2}, {0, -0.8f, 2}, 0, 0));  // B
    finish(s);
    s.radiance.set(0, Rgb(1, 0, 0), Rgb(0, 0, 1));  // A red along +d, blue along -d
    s.radiance.set(1, Rgb(0, 1, 0), Rgb(0, 0, 0));  // B green along +d, dark along -d
    auto exact = makeExactEngine();
    auto painter = makePainterEngine();
    // Average over random rasters: the estimate of I_B(-d) = A(B,A,-d)/A_B · L_A(+d)
    // = 1 · red (A covers all of B's projection; B faces d).
    Rng rng(5, 9);
    const int rasters = 64;
    double sum = 0, sum2 = 0;
    for (int r = 0; r < rasters; ++r) {
        MapFrame map = makeMapFrame({0, 0, 1}, s.geometry.center, s.geometry.radius, 256, kTwoPi * rng.next1D(),
                                    rng.next2D());
        PatchIncoming e = run(*exact, s, map, Rgb(), true);
        PatchIncoming p = run(*painter, s, map, Rgb(), true);
        // Exact: B receives A's red from -d, A receives B's darkness from +d.
        EXPECT_GT(e.minus[1].r, 0.0f);
        EXPECT_EQ(e.minus[0].g, 0.0f);
        // Painter: the pair is reversed — A is lit by B's green, B sees nothing behind it.
        EXPECT_GT(p.minus[0].g, 0.0f);
        EXPECT_EQ(p.minus[1].r, 0.0f);
        EXPECT_GT(p.plus[1].b, 0.0f);  // B receives A's -d light, which in truth goes elsewhere
        sum += double(e.minus[1].r);
        sum2 += double(e.minus[1].r) * double(e.minus[1].r);
    }
    double mean = sum / rasters;
    double se = std::sqrt(std::max(0.0, sum2 / rasters - mean * mean) / (rasters - 1));
    // k = 4.5 standard errors of the mean over independent rasters.
    EXPECT_NEAR(mean, 1.0, 4.5 * se + 1e-6);
    test::expectResolves({"exact engine's I_B(-d)", 1.0, se}, 4.5);
}


TEST(Engines, ExactGivesTheSameBitsInStretchesAsAtOnce) {
    // Deep lines: 24 layers of overlapping squares and a tilted triangle that
    // crosses them. A budget of a few hundred fragments cuts the map into
    // stretches of rows; one of a few dozen cuts rows into spans of pixels,
    // and one fragment gives every line a stretch of its own. I and what the
    // eye's points gather (nearest line, and a radius of 2.5 map pixels whose
    // footprints straddle the stretches) must not change by a bit.
    PatchSet s;
    Rng layout(17, 3);
    for (int layer = 0; layer < 24; ++layer)
        addSquare(s.patches, -1.0f + 0.6f * layout.next1D(), -1.0f + 0.6f * layout.next1D(), 1.2f,
                  0.1f * float(layer) - 1.2f, layer % 3 != 0);
    s.patches.push_back(makeFlatPatch({-1, -1, -1.5f}, {1, -0.8f, 1.3f}, {-0.7f, 1, 0.2f}, 0, 0));
    finish(s);
    // At N = 60 a row holds up to a few hundred fragments, the map a few thousand.
    std::vector<std::unique_ptr<VisibilityEngine>> engines;
    for (size_t fragments : {size_t(1) << 24, size_t(600), size_t(20), size_t(1)})
        engines.push_back(makeExactEngine(fragments * kExactBytesPerFragment));
    Rng rng(23, 5);
    for (int r = 0; r < 6; ++r) {
        // Not near edge-on to the layers, so that the lines are deep.
        Vec3 d = normalize(Vec3(rng.next1D() - 0.5f, rng.next1D() - 0.5f, 0.8f));
        if (r % 2) d = -d;
        MapFrame map = makeMapFrame(d, s.geometry.center, s.geometry.radius, 60, kTwoPi * rng.next1D(), rng.next2D());
        std::vector<PointGathers::Point> points;
        for (int k = 0; k < 400; ++k) {
            const size_t i = size_t(rng.next1D() * float(s.patches.size() - 1));
            points.push_back({s.patches[i].point({0.3f * rng.next1D(), 0.3f * rng.next1D()}), s.geometry.normals[i]});
        }
        for (float radius : {0.5f, 2.5f}) {
            GatherLines g{map, s.geometry, s.radiance, Rgb(0.7f), radius};
            PatchIncoming first;
            std::vector<PointIncoming> firstAt;
            for (size_t e = 0; e < engines.size(); ++e) {
                PointGathers gathers;
                gathers.points(points.size()) = points;
                gathers.begin(g);
                PatchIncoming in;
                PhaseTimes t;
                engines[e]->transfer({s.geometry, map, s.radiance, Rgb(0.7f), true, &gathers}, in, t);
                std::vector<PointIncoming> at;
                for (size_t k = 0; k < points.size(); ++k) at.push_back(gathers.result(k));
                if (e == 0) {
                    EXPECT_EQ(engines[e]->stretches(), 1);
                    first = in;
                    firstAt = at;
                    continue;
                }
                EXPECT_GT(engines[e]->stretches(), engines[e - 1]->stretches());
                EXPECT_TRUE(in.plus == first.plus && in.minus == first.minus) << "engine " << e;
                int gathered = 0;
                for (size_t k = 0; k < points.size(); ++k) {
                    EXPECT_TRUE(at[k].minus == firstAt[k].minus && at[k].plus == firstAt[k].plus &&
                                at[k].lines == firstAt[k].lines)
                        << "engine " << e << " point " << k;
                    gathered += at[k].lines > 0;
                }
                EXPECT_GT(gathered, 300);  // most points found their own surface on a line
            }
        }
    }
    // Rows cut into spans: more stretches than rows.
    EXPECT_GT(engines[2]->stretches(), 60);
}

// A few large patches first (a floor) and many small ones after them: the
// chunks close by area, so the large ones do not share one task with
// hundreds of others, and every chunk is consecutive, at most kPatchChunk
// long, and within 1/kAreaChunks of the area but for its last patch.
PatchSet floorAndPebbles() {
    PatchSet s;
    for (int k = 0; k < 4; ++k)
        addSquare(s.patches, -2.0f + 2.0f * float(k % 2), -2.0f + 2.0f * float(k / 2), 2.0f, -1, true);
    Rng layout(29, 1);
    for (int k = 0; k < 1500; ++k)
        addSquare(s.patches, -1.5f + 3.0f * layout.next1D(), -1.5f + 3.0f * layout.next1D(), 0.02f,
                  -0.9f + 1.8f * layout.next1D(), layout.next1D() < 0.5f);
    finish(s);
    return s;
}

TEST(Engines, ChunksCloseByCountOrByArea) {
    const PatchSet s = floorAndPebbles();
    const std::vector<uint32_t>& start = s.geometry.chunkStart;
    ASSERT_GE(start.size(), 2u);
    EXPECT_EQ(start.front(), 0u);
    EXPECT_EQ(start.back(), s.patches.size());
    double total = 0;
    for (const Patch& p : s.patches) total += double(p.area);
    for (size_t c = 0; c + 1 < start.size(); ++c) {
        ASSERT_LT(start[c], start[c + 1]);
        EXPECT_LE(start[c + 1] - start[c], kPatchChunk);
        double area = 0;
        for (uint32_t i = start[c]; i + 1 < start[c + 1]; ++i) area += double(s.patches[i].area);
        EXPECT_LT(area, total / double(kAreaChunks)) << "chunk " << c;  // open until its last patch
    }
    EXPECT_LE(s.geometry.chunks(), maxChunks(s.patches.size()));
    // The floor's 8 patches (16 m² of 16.6) take a chunk each or so;
    // by count alone they would share the first chunk with 504 pebbles.
    EXPECT_LE(start[1], 2u);
    EXPECT_GT(s.geometry.chunks(), (s.patches.size() + kPatchChunk - 1) / kPatchChunk + 4);
}

TEST(Engines, ExactGivesTheSameBitsWhateverTheChunks) {
    // The chunks are only how the work is cut: every I_i sums its
    // fragments in raster order, and every line sorts by (depth, id), with
    // the chunks by area, by count alone (as before them), of 7 patches, and
    // of one, at once and in stretches.
    PatchSet s = floorAndPebbles();
    const std::vector<uint32_t> byArea = s.geometry.chunkStart;
    const auto every = [&](size_t k) {
        std::vector<uint32_t> start;
        for (size_t i = 0; i < s.patches.size(); i += k) start.push_back(uint32_t(i));
        start.push_back(uint32_t(s.patches.size()));
        return start;
    };
    Rng rng(31, 7);
    for (int r = 0; r < 4; ++r) {
        Vec3 d = normalize(Vec3(rng.next1D() - 0.5f, rng.next1D() - 0.5f, 0.7f));
        if (r % 2) d = -d;
        MapFrame map = makeMapFrame(d, s.geometry.center, s.geometry.radius, 96, kTwoPi * rng.next1D(), rng.next2D());
        for (size_t fragments : {size_t(1) << 24, size_t(500)}) {
            s.geometry.chunkStart = byArea;
            auto reference = makeExactEngine(fragments * kExactBytesPerFragment);
            const PatchIncoming first = run(*reference, s, map, Rgb(0.4f), true);
            for (size_t k : {kPatchChunk, size_t(7), size_t(1)}) {
                s.geometry.chunkStart = every(k);
                auto engine = makeExactEngine(fragments * kExactBytesPerFragment);
                const PatchIncoming in = run(*engine, s, map, Rgb(0.4f), true);
                EXPECT_EQ(engine->stretches(), reference->stretches());
                EXPECT_TRUE(in.plus == first.plus && in.minus == first.minus)
                    << "chunks of " << k << ", budget " << fragments << ", direction " << r;
            }
        }
    }
}

// On whole scenes the painter's centroid order is wrong only where patches
// overlap in depth along d (contacts, intersections), so with the same seed,
// directions and raster shifts as the exact engine its image differs by that
// visibility error alone; the chains' own noise cancels. The bound is a
// fraction of the noise between two seeds of the exact engine, so it scales
// with the run; a painter that ordered back to front, or dropped fragments,
// differs by more than the noise itself.
struct EngineComparison {
    double painterVsExact, seedToSeed;
};

EngineComparison compareEngines(const std::string& sceneName, int width, int height, int iterations) {
    LoadOptions lo;
    lo.width = width, lo.height = height;
    prepareBundleScene(lo);
    auto scene = loadScene(sceneName, lo);
    const auto render = [&](BundleOptions::Engine engine, uint64_t seed) {
        RenderSettings settings;
        settings.seed = seed;
        BundleOptions options;
        options.engine = engine;
        options.gather = BundleOptions::Gather::Patch;  // the painter has no line index
        auto it = makeBundleIntegrator(*scene, settings, options);
        for (int i = 0; i < iterations; ++i) it->iterate(i);
        return it->image();
    };
    const Film exact = render(BundleOptions::Engine::Exact, 3), painter = render(BundleOptions::Engine::Painter, 3),
               other = render(BundleOptions::Engine::Exact, 4);
    EngineComparison c{compareImages(painter, exact).relativeL1, compareImages(other, exact).relativeL1};
    std::printf("%s: %zu patches, %d iterations: painter vs exact (same seed) %.4f, exact seed 3 vs 4 %.4f\n",
                sceneName.c_str(), scene->patches().size(), iterations, c.painterVsExact, c.seedToSeed);
    return c;
}

TEST(EnginesOnScenes, PainterAgreesWithExactOnTheCornellBoxAndTheRoom) {
    for (const auto& [name, w, h] : {std::tuple<std::string, int, int>{"cornell", 48, 48}, {"room", 48, 36}}) {
        const EngineComparison c = compareEngines(name, w, h, 60);
        EXPECT_LT(c.painterVsExact, 0.1 * c.seedToSeed) << name;
    }
}

}  // namespace
}  // namespace rb
