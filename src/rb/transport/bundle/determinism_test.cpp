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
