#include "rb/sampling/warp.h"
#include "rb/transport/bundle/bundle_test_util.h"
#include "rb/transport/bundle/final_gather.h"

#include <gtest/gtest.h>

namespace rb {
namespace {

/// The sums as they were kept before the backs were made sparse: one per
/// patch and side, from 0, in the same order of additions.
struct SumsPerSide {
    std::vector<Rgb> front, back, walkFront, walkBack;
    int64_t count = 0, walkCount = 0;
    void add(const PatchGeometry& g, const PatchIncoming& in, Vec3 d, float w, bool twoWay, int walk) {
        std::vector<Rgb>& toFrontSums = walk > 1 ? walkFront : front;
        std::vector<Rgb>& toBackSums = walk > 1 ? walkBack : back;
        for (size_t i = 0; i < g.size(); ++i) {
            if (!g.materials[g.material[i]].diffuse) continue;
            const bool minusOnFront = dot(g.normals[i], d) < 0;
            Rgb toFront = minusOnFront ? in.minus[i] : Rgb();
            Rgb toBack = minusOnFront ? Rgb() : in.minus[i];
            if (twoWay) (minusOnFront ? toBack : toFront) += in.plus[i];
            toFrontSums[i] += w * toFront;
            toBackSums[i] += w * toBack;
        }
        if (walk <= 1) {
            ++count;
            return;
        }
        if (++walkCount < walk) return;
        for (size_t i = 0; i < g.size(); ++i) {
            front[i] += walkFront[i];
            back[i] += walkBack[i];
            walkFront[i] = walkBack[i] = Rgb();
        }
        count += walkCount;
        walkCount = 0;
    }
};

/// Random light along ±d, black on about 70% of the patch sides, so that
/// new backs are reached over many iterations, not all in the first.
PatchIncoming sparseLight(size_t n, Rng& rng) {
    PatchIncoming in;
    in.plus.resize(n);
    in.minus.resize(n);
    const auto one = [&] { return rng.next1D() < 0.7f ? Rgb() : Rgb(rng.next1D(), rng.next1D(), rng.next1D()); };
    for (size_t i = 0; i < n; ++i) {
        in.plus[i] = one();
        in.minus[i] = one();
    }
    return in;
}

// A front sum per patch and a back sum only where light reached a back: the
// means are those of a sum per patch and side to the bit, after every
// iteration, in one-way and two-way transfer and over D-step's walks, and
// the backs are exactly the diffuse patch sides that light has reached.
TEST(IndirectAverage, ReadsTheSumsOfEverySideBitForBit) {
    const auto scene = test::litOnBothSides(600);
    PatchGeometry g = PatchGeometry::build(scene->patches());
    g.materials = bundleMaterials(*scene, std::vector<uint8_t>(scene->materials().size(), 0));
    const size_t n = g.size();
    size_t diffuse = 0;
    for (size_t i = 0; i < n; ++i) diffuse += g.materials[g.material[i]].diffuse;
    ASSERT_LT(diffuse, n);
    for (const bool twoWay : {false, true})
        for (const int walk : {1, 3}) {
            IndirectAverage average;
            average.resize(g, walk);
            ASSERT_EQ(average.front.size(), diffuse);  // the gold plate keeps no sums
            SumsPerSide reference;
            reference.front.assign(n, Rgb());
            reference.back.assign(n, Rgb());
            reference.walkFront.assign(walk > 1 ? n : 0, Rgb());
            reference.walkBack.assign(walk > 1 ? n : 0, Rgb());
            Rng rng(7, uint64_t(twoWay) * 2 + uint64_t(walk));
            size_t backsSeen = 0;
            bool grewLate = false;
            for (int k = 0; k < 30; ++k) {
                const Vec3 d = uniformSphere(rng.next2D());
                const float w = 0.5f + rng.next1D();
                const PatchIncoming in = sparseLight(n, rng);
                average.add(g, in, d, w, twoWay, walk);
                reference.add(g, in, d, w, twoWay, walk);
                ASSERT_EQ(average.count, reference.count);
                size_t reached = 0;
                for (uint32_t i = 0; i < n; ++i) {
                    const Vec3 ng = g.normals[i];
                    const Rgb c = reference.count > 0 ? reference.front[i] / float(reference.count) : Rgb();
                    const Rgb b = reference.count > 0 ? reference.back[i] / float(reference.count) : Rgb();
                    ASSERT_EQ(average.mean(g, i, ng), c) << i << " after " << k;
                    ASSERT_EQ(average.mean(g, i, -ng), b) << i << " after " << k;
                    // Every light value is > 0 or 0: a back is reached where its sum is not 0.
                    ASSERT_EQ(average.backOf(i) != nullptr, !reference.back[i].isBlack()) << i << " after " << k;
                    reached += !reference.back[i].isBlack();
                }
                EXPECT_EQ(average.back.size(), reached);
                grewLate = grewLate || (k > 0 && reached > backsSeen && backsSeen > 0);
                backsSeen = reached;
            }
            EXPECT_TRUE(grewLate) << "the backs were all given at once";
            EXPECT_LE(backsSeen, diffuse);
            EXPECT_GT(backsSeen, diffuse / 2);
            EXPECT_TRUE(average.setBacks(average.backPatches()));
        }
}

// A checkpoint's backs are taken only as increasing numbers of the scene's
// patches, one per sum, and read back as they were given.
TEST(IndirectAverage, IndexesOnlyIncreasingPatchNumbers) {
    const auto scene = test::litOnBothSides(100);
    PatchGeometry g = PatchGeometry::build(scene->patches());
    g.materials = bundleMaterials(*scene, std::vector<uint8_t>(scene->materials().size(), 0));
    const uint32_t n = uint32_t(g.size());
    ASSERT_GT(n, 65u);
    IndirectAverage average;
    average.resize(g, 1);
    average.back.assign(3, Rgb(1.0f));
    const std::vector<uint32_t> good{3, 64, n - 1};
    ASSERT_TRUE(average.setBacks(good));
    EXPECT_EQ(average.backPatches(), good);
    EXPECT_EQ(average.backOf(64), &average.back[1]);
    EXPECT_EQ(average.backOf(63), nullptr);
    for (const std::vector<uint32_t>& bad : {std::vector<uint32_t>{3, 3, n - 1}, {64, 3, n - 1}, {3, 64, n}})
        EXPECT_FALSE(average.setBacks(bad)) << bad[0] << " " << bad[1] << " " << bad[2];
    EXPECT_FALSE(average.setBacks(std::vector<uint32_t>{3, 64})) << "a sum without its patch";
}

}  // namespace
}  // namespace rb
