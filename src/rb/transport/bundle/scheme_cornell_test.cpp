// Semi- and D-step iteration on a diffuse scene [SK98 §2.1]: the
// Cornell box, whose materials are all Lambertian, must come out as with normal
// iteration, wall by wall, with the shadow-ray direct light on. The box glows
// (every surface emits, bundle_test_util.h): under its small light the
// worst wall's paired difference was resolved to only ±5% (semi) and ±8.8%
// (D-step) by the same chains. The furnace checks of the schemes are in
// scheme_test.cpp.

#include "rb/testing/statistics.h"
#include "rb/transport/bundle/bundle_test_util.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace rb {
namespace {

using Scheme = BundleOptions::Scheme;

TEST(Schemes, SemiAndDStepAgreeWithNormalIterationOnTheCornellBox) {
    LoadOptions lo;
    lo.width = lo.height = 32;
    lo.targetPatches = 1500;
    auto scene = test::glowingBox("cornell", lo);
    // The pixels that see a whole object, each wall's and all of them pooled.
    const std::vector<int> obj = test::pixelObjects(*scene);
    int objects = 0;
    for (int o : obj) objects = std::max(objects, o + 1);
    std::vector<int> walls(obj.size(), -1);
    for (size_t p = 0; p < obj.size(); ++p)
        if (obj[p] >= 0) walls[p] = 0;

    const int chains = 16, K = 64, M = 256, D = 4;
    auto options = [&](Scheme s) {
        BundleOptions o;
        o.scheme = s;
        o.walkLength = D;
        return o;
    };
    auto run = [&](Scheme s) {
        std::vector<Film> films;
        for (int c = 0; c < chains; ++c) films.push_back(test::runChain(*scene, options(s), 300 + c, K, M));
        return films;
    };
    // Chain c of every scheme has the same seed, hence the same directions and
    // raster: the per-chain differences are paired, and their spread is the
    // honest (and smaller) error of the difference of the means.
    auto compare = [&](const std::vector<Film>& a, const std::vector<Film>& b, const std::vector<int>& ids,
                       int object) {
        std::vector<double> diff;
        double base = 0;
        for (int c = 0; c < chains; ++c) {
            double ma = test::wallMean(a[size_t(c)], ids, object);
            diff.push_back(test::wallMean(b[size_t(c)], ids, object) - ma);
            base += ma / chains;
        }
        return std::make_pair(test::meanAndError(diff), base);
    };
    const std::vector<Film> normal = run(Scheme::Normal);
    for (Scheme s : {Scheme::Semi, Scheme::DStep}) {
        const std::vector<Film> other = run(s);
        std::vector<test::Comparison> objectComparisons;
        for (int object = 0; object < objects; ++object) {
            auto [d, base] = compare(normal, other, obj, object);
            if (!(base > 0)) continue;  // not seen whole by any pixel
            objectComparisons.push_back({schemeName(s) + " " + scene->objects()[size_t(object)].name, base, d.stdError});
            // k = 5 standard errors (t with 15 d.o.f.: two-sided p ≈ 2e-4 per object).
            EXPECT_NEAR(d.mean, 0.0, 5 * d.stdError) << schemeName(s) << " object " << object;
            std::printf("%-6s object %d: normal %.4f  %s %+.2f%% ± %.2f%%\n", schemeName(s).c_str(), object, base,
                        schemeName(s).c_str(), 100 * d.mean / base, 100 * d.stdError / base);
        }
        test::expectResolves(test::weakest(objectComparisons), 5);
        // All walls pooled, and the power of that comparison: it resolves 4%.
        // (Semi-iteration's chains are the wider: a fluctuation of the first
        // estimates after burn-in, when α = 1/n is large, stays in the carried
        // average and reaches every later estimate through T*.)
        auto [d, base] = compare(normal, other, walls, 0);
        EXPECT_NEAR(d.mean, 0.0, 5 * d.stdError) << schemeName(s);
        EXPECT_LT(5 * d.stdError, 0.04 * base) << schemeName(s);
        std::printf("%-6s all walls: normal %.4f  %s %+.2f%% ± %.2f%%\n", schemeName(s).c_str(), base,
                    schemeName(s).c_str(), 100 * d.mean / base, 100 * d.stdError / base);
    }
}

}  // namespace
}  // namespace rb
