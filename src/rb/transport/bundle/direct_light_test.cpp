// The eye's shadow-ray direct light (direct_light.h) against the independent
// path tracer limited to one bounce (maxDepth = 2: camera segment + one
// segment to the light, i.e. Le + direct light): with the bundles' incoming
// radiance set to zero, the eye estimate P = Le + (T Le_S)(x) is exactly that
// quantity. Glossy box: NEE and BSDF sampling are combined by MIS, so a wrong
// weight or pdf shows as a bias on the glossy floor and block.

#include "rb/core/math.h"
#include "rb/scene/loader.h"
#include "rb/testing/statistics.h"
#include "rb/transport/bundle/bundle_test_util.h"
#include "rb/transport/bundle/direct_light.h"
#include "rb/transport/bundle/eye_estimate.h"
#include "rb/transport/bundle/reflection.h"
#include "rb/sampling/warp.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

namespace rb {
namespace {

/// Independent batches (eye) / seeds (path tracer); 12: with 6 the short
/// block's direct light was resolved to ±5.3%.
constexpr int kBatches = 12;
constexpr int kRounds = 24;        ///< eye rounds per batch, 16 samples per pixel each
constexpr int kPathSpp = 384;      ///< per seed, = kRounds × 16 points per pixel
constexpr int kRes = 32;

void checkEyeDirect(const std::string& sceneName) {
    LoadOptions lo;
    lo.width = lo.height = kRes;
    lo.targetPatches = 2000;
    auto scene = loadScene(sceneName, lo);
    BundleOptions options;
    options.eyeSamplesPerPixel = 16;
    options.eyeSamplesPerIteration = 0;  // all 16 every round
    PatchGeometry geometry = PatchGeometry::build(scene->patches());
    geometry.materials = bundleMaterials(*scene, shadowMaterials(*scene, options));
    PatchIncoming none;
    none.resize(geometry.size());

    std::vector<Film> eyeBatches, pathBatches;
    const size_t pixels = size_t(kRes) * size_t(kRes);
    for (int b = 0; b < kBatches; ++b) {
        // A fresh item buffer per batch: its fixed jitter is a quadrature error
        // of each pixel (large where a pixel spans two faces of a block), which
        // only independent buffers put into the standard error.
        DirectLight direct(*scene, geometry, shadowMaterials(*scene, options), uint64_t(10 + b));
        ASSERT_TRUE(direct.active()) << "the Cornell light is small: shadow rays must serve it";
        EyeEstimator eye(*scene, geometry, EyeSampling::from(options), uint64_t(10 + b));
        std::vector<double> sums(3 * pixels, 0.0);
        for (int r = 0; r < kRounds; ++r)
            eye.accumulate(none, {0, 0, 1}, kTwoPi, true, r, sums, EyeDirectPass{&direct, r});
        eye.addPending(sums);  // the emitters' and walls' Le of the deferred samples
        Film f(kRes, kRes);
        for (size_t p = 0; p < pixels; ++p)
            for (int c = 0; c < 3; ++c) f[p][c] = float(sums[3 * p + c] / kRounds);
        eyeBatches.push_back(f);

        RenderSettings settings;
        settings.seed = uint64_t(300 + b);
        PathTracerOptions po;
        po.maxDepth = 2;
        auto pt = makePathTracer(*scene, settings, po);
        for (int i = 0; i < kPathSpp; ++i) pt->iterate(i);
        pathBatches.push_back(pt->image());
    }

    std::vector<int> obj = test::pixelObjects(*scene);
    int walls = 0;
    std::vector<test::Comparison> lit;
    for (size_t o = 0; o < scene->objects().size(); ++o) {
        int count = 0;
        for (int x : obj) count += x == int(o);
        if (count < 10) continue;  // too few whole pixels for a mean
        ++walls;
        test::WallStats we = test::wallStats(eyeBatches, obj, int(o)), wp = test::wallStats(pathBatches, obj, int(o));
        double se = std::sqrt(we.standardError * we.standardError + wp.standardError * wp.standardError);
        if (wp.mean == 0) {  // the ceiling does not see the light: no direct light at all
            EXPECT_EQ(we.mean, 0.0) << sceneName << " " << scene->objects()[o].name;
            continue;
        }
        std::printf("  %s %-12s %4d px  eye %.5f ± %.5f  path(depth 2) %.5f ± %.5f  (%+.2f%%)\n", sceneName.c_str(),
                    scene->objects()[o].name.c_str(), count, we.mean, we.standardError, wp.mean, wp.standardError,
                    100 * (we.mean / wp.mean - 1));
        EXPECT_GT(se, 0.0);
        // k = 4.5 with se from 12 batches per method (22 d.o.f. Welch): p ≈ 2e-4 per wall.
        EXPECT_LE(std::fabs(we.mean - wp.mean), 4.5 * se) << sceneName << " " << scene->objects()[o].name;
        lit.push_back({sceneName + " " + scene->objects()[o].name, wp.mean, se});
    }
    EXPECT_GE(walls, 6);
    test::expectResolves(test::weakest(lit), 4.5);
}

TEST(EyeDirect, ShadowRaysMatchOneBouncePathTracerOnDiffuseBox) { checkEyeDirect("cornell"); }

TEST(EyeDirect, ShadowRaysWithMisMatchOneBouncePathTracerOnGlossyBox) { checkEyeDirect("cornell-glossy"); }

/// The glossy Cornell box at size² pixels and about 600 patches, with its
/// patch geometry and shadow-ray direct light (the default options).
struct GlossyBox {
    std::unique_ptr<Scene> scene;
    PatchGeometry geometry;
    DirectLight direct;
    GlossyBox(int size, uint64_t seed)
        : scene(load(size)), geometry(geometryOf(*scene)),
          direct(*scene, geometry, shadowMaterials(*scene, BundleOptions()), seed) {}
    static std::unique_ptr<Scene> load(int size) {
        LoadOptions lo;
        lo.width = lo.height = size;
        lo.targetPatches = 600;
        return loadScene("cornell-glossy", lo);
    }
    static PatchGeometry geometryOf(const Scene& s) {
        PatchGeometry g = PatchGeometry::build(s.patches());
        g.materials = bundleMaterials(s, shadowMaterials(s, BundleOptions()));
        return g;
    }
};

// Between their shadow rays (patch-direct-every), non-diffuse patches send
// their last light sample toward the new ±d (DirectAverage). Over random
// directions the power they send must have the mean of fresh estimates. Both
// run on the same directions and, at the iterations that cast rays, the same
// light samples, so their difference is paired; consecutive iterations share
// a sample, so the standard error is of batch means over kEvery iterations,
// which are independent.
TEST(DirectLight, GlossyPatchesSendTheirLastSampleWithoutBias) {
    constexpr int kEvery = 8, kSampleBatches = 500;
    GlossyBox box(8, 7);
    const PatchGeometry& geometry = box.geometry;
    const DirectLight& direct = box.direct;
    std::vector<size_t> glossy;
    for (size_t i = 0; i < geometry.size(); ++i)
        if (!geometry.materials[geometry.material[i]].diffuse) glossy.push_back(i);
    ASSERT_GT(glossy.size(), 20u);

    // Power sent along ±d by the glossy patches: Σ A_i (D_i(+d) + D_i(−d)).
    auto power = [&](const PatchRadiance& D) {
        double sum = 0;
        for (size_t i : glossy) sum += double((D.plusOf(i) + D.minusOf(i)).average()) / double(geometry.invArea[i]);
        return sum;
    };
    DirectAverage freshAverage, keptAverage;
    PatchRadiance freshD, keptD;
    Rng directions(3);
    std::vector<double> fresh, difference;
    for (int b = 0; b < kSampleBatches; ++b) {
        double f = 0, k = 0;
        for (int j = 0; j < kEvery; ++j) {
            const int64_t iteration = int64_t(b) * kEvery + j;
            const Vec3 d = uniformSphere(directions.next2D());
            direct.patchDirect(d, iteration, freshD, &freshAverage, true);
            direct.patchDirect(d, iteration, keptD, &keptAverage, j == 0);
            f += power(freshD);
            k += power(keptD);
        }
        fresh.push_back(f / kEvery);
        difference.push_back((k - f) / kEvery);
    }
    const test::MeanAndError mean = test::meanAndError(fresh), diff = test::meanAndError(difference);
    std::printf("glossy patches' direct power: fresh %.2f, last sample kept − fresh %+.2f ± %.2f\n", mean.mean,
                diff.mean, diff.stdError);
    EXPECT_LE(std::fabs(diff.mean), 4.0 * diff.stdError);
    test::expectResolves(test::Comparison{"glossy patches' direct power", mean.mean, diff.stdError}, 4.0);
}

/// test::litOnBothSides with its patch geometry and shadow-ray direct light.
struct LitOnBothSides {
    std::unique_ptr<Scene> scene;
    PatchGeometry geometry;
    DirectLight direct;
    LitOnBothSides()
        : scene(test::litOnBothSides()), geometry(GlossyBox::geometryOf(*scene)),
          direct(*scene, geometry, shadowMaterials(*scene, BundleOptions()), 3) {}
};

// A diffuse patch's averaged direct light is, after every iteration, the mean
// of its fresh estimates so far on each side (the same light samples: the RNG
// is per iteration; a fresh estimate is what an empty average holds after
// that one iteration), up to the rounding of a sum of up to kIterations
// floats (2^-24 each, ~4e-6 in all), the iteration that gives a side its
// second sum included. D sends f times that mean, packed: within one quantum
// of it (less than 1/127.5 of its brightest channel, packed_rgb_test.cpp),
// besides the float rounding of f/n·Σ against f·(Σ/n) (a few 2^-24, here 1e-6).
TEST(DirectLight, DiffusePatchesAverageTheLightOnBothSides) {
    constexpr int kIterations = 64;
    const LitOnBothSides s;
    const size_t n = s.geometry.size();
    DirectAverage average;
    PatchRadiance averaged, fresh;
    std::vector<Rgb> freshFront(n), freshBack(n);
    const Vec3 d(0, 0.6f, 0.8f);  // +d leaves the panel's front (+z), −d its back
    size_t off = 0, sentOff = 0;
    const auto within = [](Rgb got, Rgb want) {
        const float q = want.maxComponent() * (1 / 127.5f + 1e-6f);
        return std::fabs(got.r - want.r) <= q && std::fabs(got.g - want.g) <= q && std::fabs(got.b - want.b) <= q;
    };
    for (int k = 0; k < kIterations; ++k) {
        s.direct.patchDirect(d, k, averaged, &average, true);
        DirectAverage one = s.direct.emptyAverage();
        s.direct.patchDirect(d, k, fresh, &one, true);
        ASSERT_EQ(average.count, k + 1);
        for (size_t i = 0; i < n; ++i) {
            const BundleMaterial& m = s.geometry.materials[s.geometry.material[i]];
            if (!m.diffuse) continue;
            freshFront[i] += one.sum(i, true);
            freshBack[i] += one.sum(i, false);
            const Rgb front = freshFront[i] / float(k + 1), back = freshBack[i] / float(k + 1);
            const Rgb meanFront = average.sum(i, true) / float(k + 1), meanBack = average.sum(i, false) / float(k + 1);
            for (int c = 0; c < 3; ++c)
                off += std::fabs(meanFront[c] - front[c]) > 1e-5f * front[c] ||
                       std::fabs(meanBack[c] - back[c]) > 1e-5f * back[c];
            // +d leaves the side that it points out of.
            const bool plusFront = dot(s.geometry.normals[i], d) > 0;
            sentOff += !within(averaged.plusOf(i), m.diffuseF * (plusFront ? meanFront : meanBack)) ||
                       !within(averaged.minusOf(i), m.diffuseF * (plusFront ? meanBack : meanFront));
        }
    }
    EXPECT_EQ(off, 0u);
    EXPECT_EQ(sentOff, 0u);
    size_t panel = 0, bothLit = 0;
    for (size_t i = 0; i < n; ++i) {
        const bool isPanel = s.scene->patch(uint32_t(i)).object == 0;
        panel += isPanel;
        bothLit += isPanel && freshFront[i].average() > 0 && freshBack[i].average() > 0;
    }
    EXPECT_GT(panel, 50u);
    EXPECT_EQ(bothLit, panel);
    // Every panel patch has its second sum; besides them, only lamp patches
    // may (a light point in their own plane, at a cosine of rounding), and
    // not the gold plate's (not diffuse).
    size_t panelSeconds = 0, lampPatches = 0;
    for (size_t i = 0; i < n; ++i) {
        const uint32_t object = s.scene->patch(uint32_t(i)).object;
        panelSeconds += object == 0 && average.slots[i].word >= 4;
        lampPatches += object >= 2;
    }
    EXPECT_EQ(panelSeconds, panel);
    EXPECT_LE(average.second.size(), panel + lampPatches);
}

// The Cornell box's shadow-ray state is one 16-byte slot a patch: no wall is
// lit on both sides (the blocks' inner faces see the light, but their rays
// hit the block), and its light's own patches, in whose plane the light
// lies, take none of the rounding noise of their cosines (kUnlit).
TEST(DirectLight, TheCornellBoxKeepsOneSlotAPatch) {
    LoadOptions lo;
    lo.width = lo.height = 8;
    lo.targetPatches = 4000;
    const auto box = loadScene("cornell", lo);
    PatchGeometry geometry = GlossyBox::geometryOf(*box);
    const DirectLight direct(*box, geometry, shadowMaterials(*box, BundleOptions()), 1);
    DirectAverage average;
    PatchRadiance D;
    Rng rng(2);
    for (int k = 0; k < 32; ++k) direct.patchDirect(uniformSphere(rng.next2D()), k, D, &average, true);
    size_t unlit = 0, emitters = 0;
    for (size_t i = 0; i < geometry.size(); ++i) {
        const bool emits = box->emitters().pdfA(uint32_t(i)) > 0;
        emitters += emits;
        unlit += average.slots[i].word == DirectAverage::kUnlit;
        if (emits) {
            EXPECT_EQ(average.slots[i].word, DirectAverage::kUnlit) << i;
        }
    }
    EXPECT_GT(emitters, 10u);
    EXPECT_EQ(unlit, emitters);
    EXPECT_TRUE(average.second.empty());
    EXPECT_TRUE(average.lastEmission.empty());
    EXPECT_EQ(average.bytes(), 16 * geometry.size());
}

// Issue 13's goal is at most 64 bytes of iteration state per patch: 48 with
// shadow rays, glossy patches or not (L for ±d packed, 8 B, I for ±d, 24 B,
// and the one slot, 16 B), 32 without; the
// final gather's irradiance averages add 12 per diffuse patch where it runs
// (Auto turns it on for an image small against the map, as these 8² ones),
// 12 more per patch whose back light has reached, and 32 per 64 patches for
// the indexes of both. The lamps of two
// colours add the kept samples' emitter index (4 B) and the panel's second
// sums (12 B per panel patch).
TEST(DirectLight, IterationStateIsFortyEightBytesAPatch) {
    LoadOptions lo;
    lo.width = lo.height = 8;
    lo.targetPatches = 2000;
    BundleOptions shadow, pure, withFinal;
    shadow.finalGather = pure.finalGather = BundleOptions::FinalGatherMode::Off;
    pure.direct = BundleOptions::Direct::Bundle;
    for (const std::string name : {"cornell", "cornell-glossy"}) {
        const auto scene = loadScene(name, lo);
        BundleIteration it(*scene, RenderSettings(), shadow);
        for (int k = 0; k < 10; ++k, it.step(true))  // past a patch-direct-every of 8
            EXPECT_EQ(it.stateBytesPerPatch(), 48.0) << name << " after " << k;
        EXPECT_EQ(BundleIteration(*scene, RenderSettings(), pure).stateBytesPerPatch(), 32.0) << name;
        BundleIteration final(*scene, RenderSettings(), withFinal);
        for (int k = 0; k < 10; ++k) final.step(true);
        const std::vector<uint32_t> backs = final.indirectAverage().backPatches();
        const size_t n = scene->patches().size(), words = (n + 63) / 64;
        size_t diffuse = 0;
        for (const Patch& p : scene->patches()) diffuse += scene->materials()[p.material].bsdf->isDiffuse();
        EXPECT_EQ(final.stateBytesPerPatch(),
                  double(48 * n + 12 * diffuse + 12 * backs.size() + 32 * words) / double(n))
            << name;
        if (name == "cornell-glossy") {
            EXPECT_LT(diffuse, n) << "the glossy blocks keep no front sums";
        }
        // The backs are the light's top, lit by the ceiling, and the blocks'
        // insides, which take a trace of light (0.04% of the fronts', docs/performance.md).
        std::map<std::string, size_t> reached;
        for (uint32_t p : backs) ++reached[scene->objects()[scene->patches()[p].object].name];
        for (const auto& [object, count] : reached)
            EXPECT_TRUE(object == "short_block" || object == "tall_block" || object == "light")
                << name << ": " << count << " backs of " << object;
        EXPECT_GT(backs.size(), 0u) << name;
    }
    // A shadow ray per patch in each of 33 iterations: each panel patch has
    // then drawn both lamps but for a chance of about 2·0.57^33 (the red one
    // has 57% of the power).
    const auto twoSided = test::litOnBothSides();
    BundleOptions everyIteration = shadow;
    everyIteration.patchDirectEvery = 1;
    BundleIteration it(*twoSided, RenderSettings(), everyIteration);
    for (int j = 0; j < 32; ++j) it.step(true);
    size_t panel = 0, lamps = 0;
    for (const Patch& p : twoSided->patches()) {
        panel += p.object == 0;
        lamps += p.object >= 2;
    }
    const double n = double(twoSided->patches().size());
    EXPECT_GE(it.stateBytesPerPatch(), 52.0 + 12.0 * double(panel) / n);
    // Lamp patches may get a second sum too (DiffusePatchesAverageTheLightOnBothSides).
    EXPECT_LE(it.stateBytesPerPatch(), 52.0 + 12.0 * double(panel + lamps) / n);
}

// A checkpoint's direct average is read back only with a layout this scene
// gives: its diffuse patches' first sides, one patch per second sum, kept
// samples with a finite s ≥ 0 from one of the emitters.
TEST(DirectLight, FitsOnlyALayoutOfItsScene) {
    const LitOnBothSides s;
    DirectAverage average;
    PatchRadiance D;
    for (int k = 0; k < 4; ++k) s.direct.patchDirect(Vec3(0, 0.6f, 0.8f), k, D, &average, true);
    ASSERT_TRUE(s.direct.fits(average));
    size_t diffuse = 0, glossy = 0;
    for (size_t i = 0; i < s.geometry.size(); ++i)
        (s.geometry.materials[s.geometry.material[i]].diffuse ? diffuse : glossy) = i;
    DirectAverage bad = average;
    bad.slots[diffuse].word ^= 1u;  // the other first side
    EXPECT_FALSE(s.direct.fits(bad));
    bad = average;
    bad.second.emplace_back();  // a sum no patch owns
    EXPECT_FALSE(s.direct.fits(bad));
    bad = average;
    bad.keep(glossy, Vec3(0, 0, 1), -1.0f);
    EXPECT_FALSE(s.direct.fits(bad));
    bad = average;
    bad.lastEmission[glossy] = 2;  // two lamps' Le
    EXPECT_FALSE(s.direct.fits(bad));
}

// Between shadow rays a non-diffuse patch sends its kept sample, G = Le s
// with the Le of the emitter it came from (DirectAverage::lastEmission where
// they differ): toward a new direction it must give the bits of a fresh
// estimate with the same light sample.
TEST(DirectLight, KeptSamplesRememberTheirEmitter) {
    const LitOnBothSides s;
    const size_t n = s.geometry.size();
    DirectAverage average;
    PatchRadiance kept, fresh;
    Rng rng(9);
    size_t glossy = 0, lit = 0, differ = 0;
    for (int64_t k = 0; k < 4; ++k) {
        s.direct.patchDirect(uniformSphere(rng.next2D()), k, kept, &average, true);
        const Vec3 next = uniformSphere(rng.next2D());
        s.direct.patchDirect(next, k + 1, kept, &average, false);
        s.direct.patchDirect(next, k, fresh, nullptr);  // iteration k's light samples
        for (size_t i = 0; i < n; ++i) {
            if (s.geometry.materials[s.geometry.material[i]].diffuse) continue;
            ++glossy;
            lit += !fresh.plusOf(i).isBlack() || !fresh.minusOf(i).isBlack();
            differ += kept.plus[i] != fresh.plus[i] || kept.minus[i] != fresh.minus[i];
        }
    }
    EXPECT_FALSE(average.lastEmission.empty());
    EXPECT_GT(lit, glossy / 4);
    EXPECT_EQ(differ, 0u);
}

// BundleIteration computes the patches' D into L itself and the reflection
// adds to it (reflect's `direct` may be &radiance). That must give the bits
// of a D kept apart, for the glossy patches' deferred batch and for the
// patches that no light reaches along ±d (noLight) as well; a reflection that
// cleared or wrote L before reading D would lose the light.
TEST(DirectLight, ReflectionAddsDComputedIntoTheRadianceItself) {
    GlossyBox box(8, 11);
    const size_t n = box.geometry.size();
    Rng rng(5);
    PatchIncoming incoming;
    incoming.resize(n);
    std::vector<uint8_t> dark(n);
    for (size_t i = 0; i < n; ++i) {
        dark[i] = rng.next1D() < 0.4f;
        incoming.plus[i] = dark[i] ? Rgb() : Rgb(rng.next1D(), rng.next1D(), rng.next1D());
        incoming.minus[i] = dark[i] ? Rgb() : Rgb(rng.next1D(), rng.next1D(), rng.next1D());
    }
    const Vec3 d = uniformSphere(rng.next2D()), dNext = uniformSphere(rng.next2D());
    for (bool twoWay : {true, false}) {
        DirectAverage apartAverage, inPlaceAverage;
        PatchRadiance D, apart, inPlace;
        box.direct.patchDirect(dNext, 1, D, &apartAverage);
        box.direct.patchDirect(dNext, 1, inPlace, &inPlaceAverage);
        reflect(box.geometry, incoming, d, dNext, transferWeight(twoWay), twoWay, apart, &D);
        reflect(box.geometry, incoming, d, dNext, transferWeight(twoWay), twoWay, inPlace, &inPlace);
        size_t lit = 0, differ = 0, litDark = 0;
        for (size_t i = 0; i < n; ++i) {
            lit += !D.plusOf(i).isBlack();
            differ += apart.plus[i] != inPlace.plus[i] || apart.minus[i] != inPlace.minus[i];
            if (!dark[i] || box.scene->materials()[box.scene->patch(i).material].isEmitter()) continue;
            // Nothing to reflect: L is D alone (two-way; one-way, L(-d') is
            // 0), D's own packed bits, not packed again.
            litDark += !D.plusOf(i).isBlack();
            EXPECT_EQ(apart.plus[i], D.plus[i]) << i;
            EXPECT_EQ(apart.minus[i], twoWay ? D.minus[i] : PackedRgb()) << i;
        }
        EXPECT_GT(lit, n / 4) << "twoWay " << twoWay;
        EXPECT_GT(litDark, n / 10) << "twoWay " << twoWay;
        EXPECT_EQ(differ, 0u) << "twoWay " << twoWay;
    }
}

// The batched eye estimate traces its rays together; it must give every
// sample the single-sample estimate's bits and draw the RNG in its order.
TEST(EyeDirect, BatchesGiveTheSingleSamplesBits) {
    GlossyBox box(24, 5);
    const DirectLight& direct = box.direct;
    const ItemBuffer items = ItemBuffer::build(*box.scene, 4, 5);
    std::vector<const ItemSample*> samples;
    std::vector<Vec3> uLight;
    Rng u(9);
    for (const ItemSample& s : items.samples) {
        samples.push_back(&s);
        uLight.push_back({u.next1D(), u.next1D(), u.next1D()});
    }
    Rng batchRng(4, 4), singleRng(4, 4);
    std::vector<Rgb> batch(samples.size());
    direct.eyeDirect(samples, uLight, batchRng, batch);
    int mismatches = 0, lit = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
        const Rgb single = direct.eyeDirect(*samples[i], uLight[i], singleRng);
        mismatches += std::memcmp(&single, &batch[i], sizeof(Rgb)) != 0;
        lit += !single.isBlack();
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(lit, int(samples.size()) / 4);
    EXPECT_EQ(batchRng.next1D(), singleRng.next1D()) << "the batch drew the RNG differently";
}

// The shadow rays sample the shadow emitters alone: where every emitter is
// one, with the scene's own sampler (no copy); where some stay on the
// bundles, with a sampler of their own that never picks those.
TEST(DirectLight, SamplesTheShadowEmittersAlone) {
    LoadOptions lo;
    lo.width = lo.height = 8;
    lo.targetPatches = 600;
    const auto lightOf = [](const Scene& scene) {
        std::vector<uint8_t> shadow = shadowMaterials(scene, BundleOptions());
        PatchGeometry g = PatchGeometry::build(scene.patches());
        g.materials = bundleMaterials(scene, shadow);
        return std::make_pair(g, shadow);
    };
    auto box = loadScene("cornell", lo);
    auto [boxGeometry, boxShadow] = lightOf(*box);
    const DirectLight boxLight(*box, boxGeometry, boxShadow, 1);
    EXPECT_EQ(&boxLight.sampler(), &box->emitters());

    // Every material glows: the small ones go to shadow rays, the white one
    // (most of the surface) stays on the bundles.
    auto glowing = test::glowingBox("cornell", lo);
    auto [geometry, shadow] = lightOf(*glowing);
    const DirectLight light(*glowing, geometry, shadow, 1);
    EXPECT_NE(&light.sampler(), &glowing->emitters());
    size_t onShadowRays = 0, onBundles = 0;
    for (uint32_t i = 0; i < glowing->patches().size(); ++i) {
        ASSERT_GT(glowing->emitters().pdfA(i), 0.0f);
        if (shadow[glowing->patch(i).material]) {
            ++onShadowRays;
            EXPECT_GT(light.sampler().pdfA(i), 0.0f) << i;
        } else {
            ++onBundles;
            EXPECT_EQ(light.sampler().pdfA(i), 0.0f) << i;
        }
    }
    EXPECT_GT(onShadowRays, 0u);
    EXPECT_GT(onBundles, 0u);
}

TEST(DirectLight, LargeEmittersStayOnTheBundles) {
    LoadOptions lo;
    lo.width = lo.height = 8;
    auto scene = loadScene("furnace:albedo=0.5,emission=1", lo);
    BundleOptions options;
    EXPECT_EQ(shadowMaterials(*scene, options)[0], 0);  // area fraction 1 > 0.2
    options.shadowAreaFraction = 1.0f;
    bool any = false;
    for (uint8_t s : shadowMaterials(*scene, options)) any = any || s;
    EXPECT_TRUE(any);
    options.direct = BundleOptions::Direct::Bundle;
    for (uint8_t s : shadowMaterials(*scene, options)) EXPECT_EQ(s, 0);
}

}  // namespace
}  // namespace rb
