// Indirect light only (scenes/indirect.json): the lamp faces up into a
// reflector just above it and lights nothing the camera sees, so every visible
// pixel is light that the bundles carried from the reflector's underside and
// the eye gathered per point; the block's shadow from that small secondary
// source is sharp near its foot. The method's defaults and scene preparation,
// but a coarse tessellation (below), against the path tracer in 8×8 blocks of the image (the 32×32
// blocks of a 256² image), within the noise measured from independent chains:
// a finite-element or gather bias in the indirect light fails it where it is.
// Measured: the image-wide criterion fails --gather patch (relative L1 0.064
// against a bound of 1.1 × 0.056) and passes the default line gather (0.048
// against 1.1 × 0.065); a block criterion of 5 σ resolves a bias of 4–16%
// (median 9%) in the blocks at least as bright as the image mean.
// Heavy: in the slow binary.

#include "rb/image/image_io.h"
#include "rb/scene/loader.h"
#include "rb/transport/bundle/bundle_test_util.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rb {
namespace {

constexpr int kSize = 64;               ///< image kSize², blocks of kBlock² pixels
constexpr int kBlock = 8;
/// Independent seeds per method. 8 chains of 2000 estimates gave one block
/// at 4.5 σ that another 8 seeds did not repeat: the chain means' tails are
/// heavier than a normal's far from the reflector, and 16 chains estimate
/// their spread better.
constexpr int kChains = 16;
constexpr int kBurnIn = 20;
constexpr int kBundleEstimates = 4000;  ///< per chain
constexpr int kPathSpp = 1024;          ///< per chain
/// A block fails beyond this many standard errors of the difference. With the
/// standard errors from 16 chains each (≈ 30 degrees of freedom), a bias-free
/// block exceeds 5 with probability ≈ 2·10⁻⁵, about 0.2% over the 64 blocks.
constexpr double kSigmas = 5.0;

void checkEveryBlock(const BundleOptions& options) {
    LoadOptions lo;
    lo.width = lo.height = kSize;
    prepareBundleScene(lo);
    // Coarse on purpose: patches about 2.5 pixels across (1156), so that the
    // shadows are sharp against the patches and only the per-point gather
    // resolves them. At the default 10k the patches are smaller than the
    // pixels, and --gather patch passes too.
    lo.targetPatches = 600;
    auto scene = loadScene("scenes/indirect.json", lo);

    std::vector<Film> bundle, path;
    for (int c = 0; c < kChains; ++c)
        bundle.push_back(test::runChain(*scene, options, uint64_t(300 + c), kBurnIn, kBundleEstimates));
    for (int c = 0; c < kChains; ++c) {
        RenderSettings settings;
        settings.seed = uint64_t(400 + c);
        auto p = makePathTracer(*scene, settings);
        for (int i = 0; i < kPathSpp; ++i) p->iterate(i);
        path.push_back(p->image());
    }
    const Film b = test::average(bundle, 0, kChains), p = test::average(path, 0, kChains);

    // Image-wide: the relative L1 within what the noise alone gives (the
    // half-average bound of CornellSlow, cornell_test.cpp).
    const size_t half = kChains / 2;
    const double noiseB =
        compareImages(test::average(bundle, 0, half), test::average(bundle, half, kChains)).relativeL1;
    const double noiseP = compareImages(test::average(path, 0, half), test::average(path, half, kChains)).relativeL1;
    const double l1 = compareImages(b, p).relativeL1, l1Bound = 0.5 * noiseB + 0.5 * noiseP;
    std::printf("  %zu patches; relative L1 %.4f (noise-only expectation <= %.4f: bundle %.4f, path %.4f)\n",
                scene->patches().size(), l1, l1Bound, 0.5 * noiseB, 0.5 * noiseP);
    EXPECT_LE(l1, 1.1 * l1Bound) << "bias beyond the noise";

    // Block by block, where a gather or finite-element bias would show.
    const std::vector<int> blocks = test::pixelBlocks(kSize, kSize, kBlock);
    const int blockCount = (kSize / kBlock) * (kSize / kBlock);
    const double imageMean = double(p.mean().average());
    ASSERT_GT(imageMean, 0.0) << "the scene is dark: the reflector lights nothing";
    double worst = 0;
    std::vector<double> resolution;
    for (int k = 0; k < blockCount; ++k) {
        test::WallStats wb = test::wallStats(bundle, blocks, k), wp = test::wallStats(path, blocks, k);
        const double se = std::hypot(wb.standardError, wp.standardError);
        // A block that no light reaches must stay exactly dark.
        const double sigmas = se > 0 ? (wb.mean - wp.mean) / se : (wb.mean == wp.mean ? 0.0 : HUGE_VAL);
        if (std::fabs(sigmas) > 3 || k % 9 == 0)  // the diagonal, and the worst
            std::printf("  block (%d, %d): bundle %.5f ± %.5f  path %.5f ± %.5f  (%+.2f%%, %+.1f σ)\n", k % 8, k / 8,
                        wb.mean, wb.standardError, wp.mean, wp.standardError,
                        wp.mean > 0 ? 100 * (wb.mean / wp.mean - 1) : 0.0, sigmas);
        EXPECT_LE(std::fabs(sigmas), kSigmas) << "block " << k % 8 << ", " << k / 8 << " (from the top left)";
        worst = std::max(worst, std::fabs(sigmas));
        // What the test resolves in the lit blocks: the relative bias that
        // would fail them.
        if (wp.mean >= imageMean) resolution.push_back(kSigmas * se / wp.mean);
    }
    std::sort(resolution.begin(), resolution.end());
    const double median = resolution[resolution.size() / 2];
    std::printf("  worst block %.1f σ; in the %zu blocks at least as bright as the image mean, a bias of %.0f%% "
                "(median; %.0f%% to %.0f%%) fails the block\n",
                worst, resolution.size(), 100 * median, 100 * resolution.front(), 100 * resolution.back());
    // The test has teeth only if its noise is small against the light it checks.
    EXPECT_LE(median, 0.2);
}

TEST(IndirectSlow, EveryBlockMatchesThePathTracerWhereAllVisibleLightIsIndirect) {
    // The per-point gather at full weight from the first estimate: the
    // default's weight N/(N + gatherShrink) keeps a share of the patch
    // average for the first thousands of estimates.
    BundleOptions options;
    options.gatherShrink = 0;
    options.finalGather = BundleOptions::FinalGatherMode::Off;
    checkEveryBlock(options);
}

// The final gather alone (weight 1 from the first estimate): its rays from the
// floor land on the reflector's underside, take its direct light by a shadow
// ray there and its averaged irradiance from the bundles, so only light
// bounced twice is patch-averaged. Measured: worst block 3.1 σ; with the
// reflector's patch-averaged direct light instead of the shadow ray (an
// option not kept) the blocks below it were +2.1% and +2.9% (4.4 and 5.7 σ).
TEST(IndirectSlow, TheFinalGatherMatchesThePathTracerInEveryBlock) {
    BundleOptions options;
    options.finalGather = BundleOptions::FinalGatherMode::On;
    options.finalGatherFrom = 0;
    options.finalGatherShrink = 0;
    checkEveryBlock(options);
}

}  // namespace
}  // namespace rb
