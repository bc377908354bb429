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
// against 1.1 × 0.065). Blocks of two sizes: 8×8 pixels, where a bias near
// the block's foot is least diluted, and 16×16, whose means the chains
// resolve to ±5% (8×8 blocks: ±4–16% from 16 chains of the line gather).
// Heavy: in the slow binary, both tests in one process, which path-traces the
// reference once.

#include "rb/image/image_io.h"
#include "rb/scene/loader.h"
#include "rb/testing/statistics.h"
#include "rb/transport/bundle/bundle_test_util.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rb {
namespace {

constexpr int kSize = 64;  ///< image kSize²
constexpr int kBurnIn = 20;
constexpr int kBundleEstimates = 4000;  ///< per chain
constexpr int kPathChains = 16;
constexpr int kPathSpp = 1024;  ///< per chain
/// A block fails beyond this many standard errors of the difference. With
/// the standard errors from ≥ 16 chains each (≈ 30 degrees of freedom), a
/// bias-free block exceeds 5 with probability ≈ 2·10⁻⁵, about 0.2% over the
/// 64 + 16 blocks.
constexpr double kSigmas = 5.0;

struct Reference {
    std::unique_ptr<Scene> scene;
    std::vector<Film> path;
};

const Reference& reference() {
    static const Reference r = [] {
        LoadOptions lo;
        lo.width = lo.height = kSize;
        prepareBundleScene(lo);
        // Coarse on purpose: patches about 2.5 pixels across (1156), so that the
        // shadows are sharp against the patches and only the per-point gather
        // resolves them. At the default 10k the patches are smaller than the
        // pixels, and --gather patch passes too.
        lo.targetPatches = 600;
        Reference out{loadScene("scenes/indirect.json", lo), std::vector<Film>(size_t(kPathChains))};
        tbb::parallel_for(0, kPathChains, [&](int c) {
            RenderSettings settings;
            settings.seed = uint64_t(400 + c);
            auto p = makePathTracer(*out.scene, settings);
            for (int i = 0; i < kPathSpp; ++i) p->iterate(i);
            out.path[size_t(c)] = p->image();
        });
        return out;
    }();
    return r;
}

/// Every block of `block`² pixels within kSigmas; returns the blocks at least
/// as bright as the image mean (the lit ones, which the power is stated for).
std::vector<test::Comparison> checkBlocks(const std::vector<Film>& bundle, const std::vector<Film>& path, int block) {
    const std::vector<int> blocks = test::pixelBlocks(kSize, kSize, block);
    const int across = kSize / block;
    const double imageMean = double(test::average(path, 0, path.size()).mean().average());
    std::vector<test::Comparison> lit;
    double worst = 0;
    for (int k = 0; k < across * across; ++k) {
        test::WallStats wb = test::wallStats(bundle, blocks, k), wp = test::wallStats(path, blocks, k);
        const double se = std::hypot(wb.standardError, wp.standardError);
        // A block that no light reaches must stay exactly dark.
        const double sigmas = se > 0 ? (wb.mean - wp.mean) / se : (wb.mean == wp.mean ? 0.0 : HUGE_VAL);
        if (std::fabs(sigmas) > 3 || k % (across + 1) == 0)  // the diagonal, and the worst
            std::printf("  %d² block (%d, %d): bundle %.5f ± %.5f  path %.5f ± %.5f  (%+.2f%%, %+.1f σ)\n", block,
                        k % across, k / across, wb.mean, wb.standardError, wp.mean, wp.standardError,
                        wp.mean > 0 ? 100 * (wb.mean / wp.mean - 1) : 0.0, sigmas);
        EXPECT_LE(std::fabs(sigmas), kSigmas)
            << block << "² block " << k % across << ", " << k / across << " (from the top left)";
        worst = std::max(worst, std::fabs(sigmas));
        if (wp.mean >= imageMean)
            lit.push_back({std::to_string(block) + "² block (" + std::to_string(k % across) + ", " +
                               std::to_string(k / across) + ")",
                           wp.mean, se});
    }
    std::printf("  %d² blocks: worst %.1f σ\n", block, worst);
    return lit;
}

/// `chains` independent bundle chains against the path tracer: the image-wide
/// L1 within the noise, every block, and the power on the lit 16² blocks.
void checkEveryBlock(const BundleOptions& options, int chains) {
    const Reference& ref = reference();
    const Scene& scene = *ref.scene;
    // The chains side by side: one chain's iterations keep two cores only
    // part busy at this size. Each is seeded alone, so the images do not
    // depend on the order.
    std::vector<Film> bundle(static_cast<size_t>(chains));
    tbb::parallel_for(0, chains, [&](int c) {
        bundle[size_t(c)] = test::runChain(scene, options, uint64_t(300 + c), kBurnIn, kBundleEstimates);
    });
    const std::vector<Film>& path = ref.path;
    ASSERT_GT(double(test::average(path, 0, path.size()).mean().average()), 0.0)
        << "the scene is dark: the reflector lights nothing";

    // Image-wide: the relative L1 within what the noise alone gives (the
    // half-average bound of CornellSlow, cornell_test.cpp).
    const Film b = test::average(bundle, 0, bundle.size()), p = test::average(path, 0, path.size());
    const double noiseB = compareImages(test::average(bundle, 0, bundle.size() / 2),
                                        test::average(bundle, bundle.size() / 2, bundle.size()))
                              .relativeL1;
    const double noiseP =
        compareImages(test::average(path, 0, path.size() / 2), test::average(path, path.size() / 2, path.size()))
            .relativeL1;
    const double l1 = compareImages(b, p).relativeL1, l1Bound = 0.5 * noiseB + 0.5 * noiseP;
    std::printf("  %zu patches, %d bundle chains; relative L1 %.4f (noise-only expectation <= %.4f: bundle %.4f, "
                "path %.4f)\n",
                scene.patches().size(), chains, l1, l1Bound, 0.5 * noiseB, 0.5 * noiseP);
    EXPECT_LE(l1, 1.1 * l1Bound) << "bias beyond the noise";

    // Block by block, where a gather or finite-element bias would show.
    checkBlocks(bundle, path, 8);
    test::expectResolves(test::weakest(checkBlocks(bundle, path, 16)), kSigmas);
}

TEST(IndirectSlow, EveryBlockMatchesThePathTracerWhereAllVisibleLightIsIndirect) {
    // The per-point gather at full weight from the first estimate: the
    // default's weight N/(N + gatherShrink) keeps a share of the patch
    // average for the first thousands of estimates.
    BundleOptions options;
    options.gatherFrom = 0;
    options.gatherShrink = 0;
    options.finalGather = BundleOptions::FinalGatherMode::Off;
    // 48 chains: with 16 the per-point gather's noise let the lit 16² blocks
    // resolve only ±4–8%.
    checkEveryBlock(options, 48);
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
    checkEveryBlock(options, 16);
}

}  // namespace
}  // namespace rb
