// The one image accumulator across methods: every integrator's image is its
// sums weighted, and two runs merge by adding their sums.
#include "rb/scene/loader.h"
#include "rb/transport/methods.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rb {
namespace {

std::unique_ptr<Integrator> run(const Scene& scene, const std::string& method, uint64_t seed, int iterations) {
    ParameterSet p;
    p.set("method", method, ParameterOrigin::commandLine());
    RenderSettings r = applyRunParameters(p);
    r.seed = seed;
    auto it = createIntegrator(scene, r, p);
    for (int i = 0; i < iterations; ++i) it->iterate(i);
    return it;
}

TEST(ImageSum, MergedRunsOfThePathTracerAreTheAverageOfTheirImages) {
    LoadOptions lo;
    lo.width = lo.height = 16;
    auto scene = loadScene("cornell", lo);
    auto a = run(*scene, "path", 1, 4), b = run(*scene, "path", 2, 4);
    ASSERT_EQ(a->imageSums().size(), 1u);
    ImageSum merged = *a->imageSums()[0];
    merged.merge(*b->imageSums()[0]);
    EXPECT_EQ(merged.count, 8);
    const Film m = weightedImage(16, 16, {{&merged, 1.0 / double(merged.count)}});
    const Film fa = a->image(), fb = b->image();
    for (size_t p = 0; p < m.size(); ++p)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(m[p][c], 0.5f * (fa[p][c] + fb[p][c]), 1e-5f * (1 + m[p][c])) << p;
}

TEST(ImageSum, EveryMethodExposesItsSums) {
    LoadOptions lo;
    lo.width = lo.height = 8;
    auto scene = loadScene("furnace", lo);
    for (const std::string& method : methodNames()) {
        auto it = run(*scene, method, 3, 2);
        const auto sums = it->imageSums();
        ASSERT_FALSE(sums.empty()) << method;
        EXPECT_EQ(sums[0]->sums.size(), 3u * 64u) << method;
        EXPECT_GT(sums[0]->count, 0) << method;
    }
}

}  // namespace
}  // namespace rb
