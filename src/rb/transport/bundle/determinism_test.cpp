// Same seed → bit-identical images, whatever the thread count (notes: TBB over
// fixed chunks, RNG per task, reductions in a fixed order).

#include "rb/scene/loader.h"
#include "rb/transport/bundle/bundle_iteration.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

namespace rb {
namespace {

Film render(const Scene& scene, const BundleOptions& options, uint64_t seed, int threads, int iterations) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    RenderSettings settings;
    settings.seed = seed;
    auto integrator = makeBundleIntegrator(scene, settings, options);
    for (int i = 0; i < iterations; ++i) integrator->iterate(i);
    return integrator->image();
}

void expectIdentical(const Film& a, const Film& b, const char* what) {
    ASSERT_EQ(a.size(), b.size());
    size_t differ = 0;
    for (size_t p = 0; p < a.size(); ++p) differ += !(a[p] == b[p]);
    EXPECT_EQ(differ, 0u) << what;
}

TEST(Determinism, SameSeedGivesBitIdenticalImagesForAnyThreadCount) {
    LoadOptions lo;
    lo.targetPatches = 3000;
    lo.width = lo.height = 24;
    auto scene = loadScene("cornell-glossy", lo);
    for (auto engine : {BundleOptions::Engine::Exact, BundleOptions::Engine::Painter})
        for (auto eye : {BundleOptions::EyeEstimate::Phong, BundleOptions::EyeEstimate::PerPatch})
        for (auto direct : {BundleOptions::Direct::Shadow, BundleOptions::Direct::Bundle})
        for (bool finalGather : {false, true}) {
            if (finalGather && eye == BundleOptions::EyeEstimate::PerPatch) continue;
            BundleOptions o;
            o.engine = engine;
            o.eye = eye;
            o.direct = direct;
            o.finalGather = finalGather ? BundleOptions::FinalGatherMode::On : BundleOptions::FinalGatherMode::Off;
            o.finalGatherFrom = 0;
            Film one = render(*scene, o, 5, 1, 12);
            Film two = render(*scene, o, 5, 2, 12);
            Film again = render(*scene, o, 5, 2, 12);
            Film other = render(*scene, o, 6, 2, 12);
            expectIdentical(one, two, "1 vs 2 threads");
            expectIdentical(two, again, "same seed twice");
            size_t differ = 0;
            for (size_t p = 0; p < one.size(); ++p) differ += !(one[p] == other[p]);
            EXPECT_GT(differ, 0u) << "another seed must give another image";
            EXPECT_TRUE(one.allFinite());
        }
}

TEST(Determinism, TheEyesDeferredSumsGiveBitIdenticalImagesForAnyThreadCount) {
    // More pixels than patches, so that the eye defers the walls' samples;
    // a retrace (and its flush) every other estimate.
    LoadOptions lo;
    lo.targetPatches = 600;
    lo.width = lo.height = 48;
    auto scene = loadScene("cornell-glossy", lo);
    BundleOptions o;
    o.eyeRetraceEvery = 2;
    EXPECT_TRUE(BundleIteration(*scene, RenderSettings(), o).eyeDefers());
    const Film one = render(*scene, o, 5, 1, 12);
    expectIdentical(one, render(*scene, o, 5, 2, 12), "1 vs 2 threads");
    EXPECT_TRUE(one.allFinite());
}

TEST(Determinism, TheMapsScratchBudgetDoesNotChangeABit) {
    // 10 KiB of scratch (about 280 fragments) cuts the 219² map of 3000
    // patches into hundreds of stretches, and its rows into spans of pixels;
    // the image must be the one from the whole map at once, with the
    // per-point gather at the nearest line and over a radius of 2 map pixels.
    LoadOptions lo;
    lo.targetPatches = 3000;
    lo.width = lo.height = 24;
    auto scene = loadScene("cornell-glossy", lo);
    for (float radius : {0.5f, 2.0f}) {
        BundleOptions o;
        o.gatherRadius = radius;
        o.gatherEvery = 1;
        o.gatherFrom = 0;
        o.gatherShrink = 0;  // the correction at full weight, so that a change shows
        const Film once = render(*scene, o, 5, 2, 8);
        o.mapMemory = 0.01f;
        RenderSettings settings;
        BundleIteration it(*scene, settings, o);
        it.step(true);
        EXPECT_GT(it.mapStretches(), 219);  // rows cut into spans
        expectIdentical(once, render(*scene, o, 5, 2, 8), "stretches vs at once");
        expectIdentical(once, render(*scene, o, 5, 1, 8), "stretches, 1 thread");
    }
}

TEST(Determinism, IterationSchemesAreBitIdenticalForAnyThreadCount) {
    LoadOptions lo;
    lo.targetPatches = 3000;
    lo.width = lo.height = 24;
    auto scene = loadScene("cornell", lo);  // diffuse: semi-iteration applies
    for (auto scheme : {BundleOptions::Scheme::Semi, BundleOptions::Scheme::DStep})
        for (auto direct : {BundleOptions::Direct::Shadow, BundleOptions::Direct::Bundle}) {
            BundleOptions o;
            o.scheme = scheme;
            o.walkLength = 3;
            o.direct = direct;
            Film one = render(*scene, o, 5, 1, 12);
            Film two = render(*scene, o, 5, 2, 12);
            expectIdentical(one, two, schemeName(scheme).c_str());
            EXPECT_TRUE(one.allFinite());
        }
}

}  // namespace
}  // namespace rb
