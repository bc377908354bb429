// The per-point gather (eye_gather.h) against visibility worked out by hand:
// three stacked squares, so that what a point on the bottom one sees along ±d
// follows from plane intersections.

#include "rb/geometry/patch.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/eye_gather.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rb {
namespace {

struct Square {
    float x0, y0, size, z;
    bool up;
    bool contains(float x, float y, float margin) const {
        return x > x0 + margin && x < x0 + size - margin && y > y0 + margin && y < y0 + size - margin;
    }
};

const Square kSquares[] = {
    {-1.0f, -1.0f, 2.0f, 0.0f, true},   // floor, seen from above
    {-0.3f, -0.2f, 0.5f, 0.6f, false},  // occluder, its underside toward the floor
    {-1.0f, -1.0f, 2.0f, 1.5f, false},  // ceiling, facing down
};

TEST(EyeGather, ReadsWhatThePointSeesAlongBothDirections) {
    std::vector<Patch> patches;
    std::vector<int> squareOf;
    for (int s = 0; s < 3; ++s) {
        const Square& q = kSquares[s];
        Vec3 a(q.x0, q.y0, q.z), b(q.x0 + q.size, q.y0, q.z), c(q.x0 + q.size, q.y0 + q.size, q.z),
            d(q.x0, q.y0 + q.size, q.z);
        patches.push_back(q.up ? makeFlatPatch(a, b, c, 0, 0) : makeFlatPatch(a, c, b, 0, 0));
        patches.push_back(q.up ? makeFlatPatch(a, c, d, 0, 0) : makeFlatPatch(a, d, c, 0, 0));
        squareOf.insert(squareOf.end(), {s, s});
    }
    PatchGeometry geometry = PatchGeometry::build(patches);
    // One value per square and side, distinct, so that a wrong neighbour shows.
    auto sendsPlus = [](int s) { return Rgb(1.0f + float(s), 2.0f + float(s), 3.0f + float(s)); };
    auto sendsMinus = [](int s) { return Rgb(10.0f + float(s), 20.0f + float(s), 30.0f + float(s)); };
    PatchRadiance radiance;
    radiance.resize(patches.size());
    for (size_t i = 0; i < patches.size(); ++i) {
        radiance.set(i, sendsPlus(squareOf[i]), sendsMinus(squareOf[i]));
        // Small integers: packed exactly, whatever the rounding.
        ASSERT_EQ(radiance.plusOf(i), sendsPlus(squareOf[i]));
        ASSERT_EQ(radiance.minusOf(i), sendsMinus(squareOf[i]));
    }
    const Rgb env(0.25f, 0.5f, 0.75f);
    auto engine = makeExactEngine();
    Rng rng(3, 1);
    int checked = 0, occluded = 0;
    for (int iteration = 0; iteration < 80; ++iteration) {
        Vec3 d = uniformSphere(rng.next2D());
        if (std::fabs(d.z) < 0.5f) continue;  // keep the crossings short
        MapFrame map = makeMapFrame(d, geometry.center, geometry.radius, 512, kTwoPi * rng.next1D(), rng.next2D());
        // The points gather while the transfer shows them the lines.
        GatherLines g{map, geometry, radiance, env, 0.5f};
        PointGathers gathers;
        std::vector<PointGathers::Point>& points = gathers.points(50);
        for (PointGathers::Point& p : points)
            p = {Vec3(-0.9f + 1.8f * rng.next1D(), -0.9f + 1.8f * rng.next1D(), 0.0f), geometry.normals[0]};
        gathers.begin(g);
        PatchIncoming incoming;
        PhaseTimes times;
        engine->transfer({geometry, map, radiance, env, true, &gathers}, incoming, times);
        // The nearest line passes within δ/√2 of x: stay a few δ (and the
        // tilt's shift) away from every edge that could change the answer.
        const float margin = float(map.delta) * 4 / std::fabs(d.z) + 0.01f;
        for (int k = 0; k < 50; ++k) {
            const Vec3 x = points[size_t(k)].x;
            // Along -d (smaller depth) and +d from x: the first square crossed.
            auto seen = [&](float sign, bool& hit) {
                int best = -1;
                float bestT = 1e30f;
                for (int s = 1; s < 3; ++s) {
                    const float t = (kSquares[s].z - x.z) / (sign * d.z);
                    if (t <= 0) continue;
                    const float px = x.x + sign * t * d.x, py = x.y + sign * t * d.y;
                    const float m = margin * (1 + t);
                    if (kSquares[s].contains(px, py, m) && t < bestT) best = s, bestT = t;
                    else if (kSquares[s].contains(px, py, -m) && !kSquares[s].contains(px, py, m))
                        best = -2;  // too near an edge to tell
                    if (best == -2) break;
                }
                hit = best >= 0;
                return best;
            };
            bool hitMinus, hitPlus;
            const int before = seen(-1, hitMinus), after = seen(+1, hitPlus);
            if (before == -2 || after == -2) continue;
            const PointIncoming at = gathers.result(size_t(k));
            ASSERT_EQ(at.lines, 1);
            const float w = std::fabs(d.z);
            // Light going along +d reaches x from its predecessor, which sends L(+d).
            const Rgb wantMinus = w * (hitMinus ? sendsPlus(before) : env);
            const Rgb wantPlus = w * (hitPlus ? sendsMinus(after) : env);
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(at.minus[c], wantMinus[c], 1e-4f * wantMinus[c]) << "d=" << d.x << "," << d.y << "," << d.z;
                EXPECT_NEAR(at.plus[c], wantPlus[c], 1e-4f * wantPlus[c]) << "d=" << d.x << "," << d.y << "," << d.z;
            }
            ++checked;
            occluded += (d.z > 0 ? hitPlus && after == 1 : hitMinus && before == 1);
        }
    }
    // Power: enough points, and some of them in the occluder's shadow, which a
    // patch average over the floor could not tell from the lit ones.
    EXPECT_GT(checked, 1000);
    EXPECT_GT(occluded, 20);
}

TEST(EyeGather, PassesAreAsRareAsTheirCostAgainstTheMapsAsks) {
    // ceil(20 P / N²) in [1, 8]: the Cornell box at 256² with its 408² map, a
    // 64×48 image, and the clamps.
    EXPECT_EQ(defaultGatherEvery(256 * 256, 408), 8);
    EXPECT_EQ(defaultGatherEvery(256 * 256, 1024), 2);
    EXPECT_EQ(defaultGatherEvery(64 * 48, 438), 1);
    EXPECT_EQ(defaultGatherEvery(4096 * 4096, 128), 8);
    EXPECT_EQ(defaultGatherEvery(1, 1), 8);
}

TEST(FinalGather, AutoIsOnWhereAPassIsCheapOrThePatchesAreCoarseForTheImage) {
    // The Cornell box at 256² with its default 10380 patches and 408² map: off.
    EXPECT_FALSE(defaultFinalGather(256 * 256, 408, 10380));
    // The same image at 2684 patches (a 207² map): 24 pixels per patch, on.
    EXPECT_TRUE(defaultFinalGather(256 * 256, 207, 2684));
    // The room at 64×48 with its 9528 patches: few pixels for the map, on.
    EXPECT_TRUE(defaultFinalGather(64 * 48, 390, 9528));
    // The thresholds themselves: P = 0.1 N², P = 16 per patch.
    EXPECT_TRUE(defaultFinalGather(1000, 100, 1000));
    EXPECT_FALSE(defaultFinalGather(1001, 100, 1000));
    EXPECT_TRUE(defaultFinalGather(16000, 100, 1000));
    EXPECT_FALSE(defaultFinalGather(15999, 100, 1000));
}

TEST(EyeGather, RadiusShrinksAsPhotonMappingsDoes) {
    EXPECT_FLOAT_EQ(gatherRadius(2.0f, 0), 2.0f);
    // r ∝ n^(-1/6) asymptotically: 64× the estimates halves it.
    EXPECT_NEAR(gatherRadius(2.0f, 64 * 4096 - 64) / gatherRadius(2.0f, 4096 - 64), 0.5f, 1e-4f);
}

}  // namespace
}  // namespace rb
