// The stream map of streams.h: within a run no two uses share a stream.
#include "rb/sampling/streams.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace rb {
namespace {

struct Range {
    const char* use;
    uint64_t first, last;  ///< inclusive
};

void expectDisjoint(const std::vector<Range>& uses) {
    for (size_t a = 0; a < uses.size(); ++a)
        for (size_t b = a + 1; b < uses.size(); ++b)
            EXPECT_TRUE(uses[a].last < uses[b].first || uses[b].last < uses[a].first)
                << uses[a].use << " and " << uses[b].use << " overlap";
}

TEST(Streams, TheUsesOfOneRunHaveDisjointRanges) {
    // The largest counts a run may reach: 2^20 chunks or row tasks per
    // iteration, 2^32 iterations, 2^24 image rows, 2^20 pixels twice over,
    // 2^28 retraces of the item buffer.
    const uint64_t iterations = uint64_t(1) << 32, perIteration = uint64_t(1) << 20;
    // A bundle run: one of the sequences, and its own streams.
    expectDisjoint({
        {"pcg", streams::kPcgSequence, streams::kPcgSequence},
        {"strata", streams::kEpochStrata, streams::kEpochStrata},
        {"sobol-owen", streams::kSobolOwen, streams::kSobolOwen},
        {"halton-cp", streams::kHaltonCp, streams::kHaltonCp},
        {"raster", streams::kRaster, streams::kRaster},
        {"item buffer", streams::itemBufferRow(0), streams::itemBufferRow((uint64_t(1) << 24) - 1)},
        {"patch direct", streams::patchDirect(0, 0), streams::patchDirect(iterations - 1, perIteration - 1)},
        {"eye direct", streams::eyeDirect(0, 0), streams::eyeDirect(iterations - 1, perIteration - 1)},
        {"final gather", streams::finalGather(0, 0), streams::finalGather(iterations - 1, perIteration - 1)},
        {"item retraces", streams::itemBufferRetrace(0, 0),
         streams::itemBufferRetrace((uint64_t(1) << 28) - 1, (uint64_t(1) << 24) - 1)},
        // A key of mix64 rather than a pcg32 stream, kept apart all the same.
        {"radiance rounding", streams::kRadianceRounding, streams::kRadianceRounding + 2 * iterations - 1},
    });
    // A light run: up to 65536 chains (or, with a sequence, one chain drawing
    // from the sequence alone) and the emitter image.
    expectDisjoint({
        {"light chains", streams::lightChain(0), streams::lightChain(65535)},
        {"direct view", streams::directView(0), streams::directView((uint64_t(1) << 21) - 1)},
    });
    // A path run uses its tiles only; they stay below 2^40 up to 2^24 spp of
    // 2^16 tiles.
    EXPECT_LT(streams::pathTile((uint64_t(1) << 24) - 1, uint64_t(1) << 16, (uint64_t(1) << 16) - 1),
              streams::kDirectView);
}

TEST(Streams, RankZeroKeepsTheSeedAndNoTwoRanksShareOne) {
    EXPECT_EQ(streams::rankSeed(7, 0), 7u);
    // The ranks of a few runs with small seeds, and those seeds themselves: all distinct.
    std::vector<uint64_t> seeds;
    for (uint64_t seed = 0; seed < 16; ++seed)
        for (uint64_t rank = 0; rank < 256; ++rank) seeds.push_back(streams::rankSeed(seed, rank));
    std::sort(seeds.begin(), seeds.end());
    EXPECT_EQ(std::adjacent_find(seeds.begin(), seeds.end()), seeds.end());
}

}  // namespace
}  // namespace rb
