// The chains of ranks, merged, estimate what one long chain does (label
// stat): for every method, k ranks of one seed with unequal lengths,
// combined by ImageMerge (the arithmetic of MPI and `raybundle merge`),
// against one chain of another seed as long as all of them together, within
// the noise the ranks' own spread shows (as transport/bundle/cornell_test.cpp
// derives it). A merge that normalised wrongly, or ranks that drew the same
// numbers (measured: ratios 2.2 to 3.7), fails it; the weights themselves are
// checked exactly (image/image_merge_test.cpp, tests/merge_test.cpp).
#include "rb/image/image_io.h"
#include "rb/image/image_sum.h"
#include "rb/scene/loader.h"
#include "rb/transport/methods.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace rb {
namespace {

/// Iterations of rank r, in units: the halves {0, 1} and {2, 3} hold equal totals.
constexpr int kUnits[4] = {1, 3, 2, 2};
constexpr int kRanks = 4;

struct Run {
    Film image;
    int64_t estimates;
};

Run run(const Scene& scene, const std::string& method, uint64_t seed, int64_t rank, int64_t iterations,
        int64_t burnIn) {
    ParameterSet p;
    p.set("method", method, ParameterOrigin::commandLine());
    RenderSettings r = applyRunParameters(p);
    r.seed = seed;
    r.rank = rank;
    r.burnIn = burnIn;
    auto it = createIntegrator(scene, r, p);
    for (int64_t i = 0; i < iterations; ++i) it->iterate(i);
    return {it->image(), it->estimateCount()};
}

Film merged(const std::vector<Run>& runs, size_t from, size_t to) {
    ImageMerge m;
    for (size_t r = from; r < to; ++r) m.add(runs[r].image, runs[r].estimates);
    return m.result();
}

/// `unit` iterations per unit of kUnits; burn-in for the chains of stochastic iteration.
void expectMergedRanksMatchOneLongChain(const std::string& method, int64_t unit, int64_t burnIn) {
    LoadOptions lo;
    lo.width = lo.height = 32;
    const Method& m = findMethod(method);
    if (m.prepareScene) m.prepareScene(lo, false);
    auto scene = loadScene("cornell", lo);
    std::vector<Run> ranks;
    int64_t total = 0;
    for (int r = 0; r < kRanks; ++r) {
        ranks.push_back(run(*scene, method, 11, r, burnIn + kUnits[r] * unit, burnIn));
        total += kUnits[r] * unit;
    }
    const Run longChain = run(*scene, method, 12, 0, burnIn + total, burnIn);
    // Without bias, per pixel E|M - L| = sqrt(2/4) E|A - B| for Gaussian
    // noise: M, L hold all the estimates, A and B half each (L's noise taken
    // as M's). So L1(M, L) ≈ 0.71 L1(A, B); the bound L1(A, B) is that of the
    // triangle inequality, E|M - t| + E|L - t| ≈ E|A - B|, and leaves room
    // for L1(A, B)'s own fluctuation over 1024 pixels.
    const Film M = merged(ranks, 0, kRanks), A = merged(ranks, 0, 2), B = merged(ranks, 2, kRanks);
    const double l1 = compareImages(M, longChain.image).relativeL1, noise = compareImages(A, B).relativeL1;
    std::printf("%s: %d ranks x {1,3,2,2} x %lld iterations: L1(merged, long chain) %.4f, L1(half, half) %.4f, "
                "ratio %.2f (0.71 expected)\n",
                method.c_str(), kRanks, (long long)unit, l1, noise, l1 / noise);
    EXPECT_LE(l1, noise) << method << ": the merged ranks differ from one long chain beyond their noise";
    // Ranks that drew the same numbers would make the halves near copies.
    EXPECT_GT(noise, 0) << method;
}

TEST(RankMerge, BundleRanksMergedMatchOneLongChain) { expectMergedRanksMatchOneLongChain("bundle", 20, 10); }
TEST(RankMerge, PathRanksMergedMatchOneLongChain) { expectMergedRanksMatchOneLongChain("path", 8, 0); }
TEST(RankMerge, LightRanksMergedMatchOneLongChain) { expectMergedRanksMatchOneLongChain("light", 40, 10); }
TEST(RankMerge, LightTraceRanksMergedMatchOneLongChain) { expectMergedRanksMatchOneLongChain("lighttrace", 40, 0); }

}  // namespace
}  // namespace rb
