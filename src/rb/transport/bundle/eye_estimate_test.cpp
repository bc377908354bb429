// The eye's deferred estimate (EyeEstimator::accumulate): a flat diffuse
// patch's Phong estimate is the same at every point, so its samples enter
// through a per-patch sum that the retraces credit to the pixels. It must be
// the per-pixel estimate, to float rounding, where the two read the same
// samples: every sample every estimate, across retraces (each of which
// flushes the sums); and one sample per estimate over a whole cycle of the
// layers. The glossy box has samples of both kinds.

#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"
#include "rb/scene/loader.h"
#include "rb/transport/bundle/bundle_iteration.h"
#include "rb/transport/bundle/eye_estimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rb {
namespace {

constexpr int kRes = 32;  // 1024 pixels: more than the deferrable patches, so that deferring pays

struct EyeScene {
    std::unique_ptr<Scene> scene;
    PatchGeometry geometry;
};

EyeScene eyeScene() {
    LoadOptions lo;
    lo.width = lo.height = kRes;
    lo.targetPatches = 600;
    EyeScene s;
    s.scene = loadScene("cornell-glossy", lo);
    s.geometry = PatchGeometry::build(s.scene->patches());
    s.geometry.materials = bundleMaterials(*s.scene, shadowMaterials(*s.scene, BundleOptions()));
    return s;
}

/// Incoming radiance of estimate `round`: random per patch and side.
PatchIncoming incomingOf(size_t patches, int round) {
    Rng rng(7, uint64_t(round));
    PatchIncoming in;
    in.resize(patches);
    for (size_t i = 0; i < patches; ++i) {
        in.plus[i] = Rgb(rng.next1D(), rng.next1D(), rng.next1D());
        in.minus[i] = Rgb(rng.next1D(), rng.next1D(), rng.next1D());
    }
    return in;
}

/// The largest difference between a and b relative to b's largest value.
double largestDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double diff = 0, scale = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        diff = std::max(diff, std::fabs(a[i] - b[i]));
        scale = std::max(scale, std::fabs(b[i]));
    }
    return diff / scale;
}

/// Runs `rounds` estimates of a deferring and a per-pixel estimator of the
/// same item buffer; returns their sums (the deferred with its pending share)
/// and how many pixels' sums the pending share changed.
struct Pair {
    std::vector<double> deferred, perPixel;
    size_t pixelsPending = 0;
};

Pair run(const EyeScene& s, EyeSampling sampling, int rounds, bool varyInput) {
    EyeSampling plain = sampling;
    plain.defer = false;
    EyeEstimator deferring(*s.scene, s.geometry, sampling, 3), perPixel(*s.scene, s.geometry, plain, 3);
    const size_t pixels = size_t(kRes) * size_t(kRes);
    Pair out{std::vector<double>(3 * pixels, 0.0), std::vector<double>(3 * pixels, 0.0)};
    Rng rng(11, 0);
    const PatchIncoming fixed = incomingOf(s.geometry.size(), 0);
    const Vec3 fixedD = uniformSphere(rng.next2D());
    for (int r = 0; r < rounds; ++r) {
        const PatchIncoming in = varyInput ? incomingOf(s.geometry.size(), r) : fixed;
        const Vec3 d = varyInput ? uniformSphere(rng.next2D()) : fixedD;
        deferring.beginEstimate(r, out.deferred);
        perPixel.beginEstimate(r, out.perPixel);
        deferring.accumulate(in, d, kTwoPi, true, r, out.deferred);
        perPixel.accumulate(in, d, kTwoPi, true, r, out.perPixel);
    }
    const std::vector<double> before = out.deferred;
    deferring.addPending(out.deferred);
    for (size_t p = 0; p < pixels; ++p) out.pixelsPending += out.deferred[3 * p] != before[3 * p];
    return out;
}

TEST(EyeEstimator, DeferredSamplesGiveThePerPixelEstimateAcrossRetraces) {
    const EyeScene s = eyeScene();
    EyeSampling sampling;
    sampling.samplesPerPixel = 4;
    sampling.samplesPerIteration = 0;  // every sample every estimate
    sampling.retraceEvery = 1;         // a flush before every estimate but the first
    const Pair p = run(s, sampling, 9, true);
    // Most pixels see the diffuse walls and the light: deferred.
    EXPECT_GT(p.pixelsPending, size_t(kRes * kRes) / 2);
    EXPECT_LT(largestDifference(p.deferred, p.perPixel), 1e-5);
}

TEST(EyeEstimator, DeferredSamplesAverageEveryLayerAsTheRotationDoesOverACycle) {
    const EyeScene s = eyeScene();
    EyeSampling sampling;
    sampling.samplesPerPixel = 4;
    sampling.samplesPerIteration = 1;  // the glossy samples in turn, the deferred all at 1/4
    const Pair p = run(s, sampling, 4, false);
    EXPECT_GT(p.pixelsPending, size_t(kRes * kRes) / 2);
    EXPECT_LT(largestDifference(p.deferred, p.perPixel), 1e-5);
    // After part of a cycle the two differ: the rotation has read some layers only.
    const Pair partial = run(s, sampling, 3, false);
    EXPECT_GT(largestDifference(partial.deferred, partial.perPixel), 1e-3);
}

// The dark skips test I's bits: +0 alone is dark. The smallest denormal is
// light (skipping it would drop a term isBlack() keeps), and so are -0 and
// NaN, which isBlack() would call black and non-black.
TEST(EyeEstimator, OnlyPlusZeroIsDark) {
    const float tiny = std::numeric_limits<float>::denorm_min();
    EXPECT_TRUE(zeroBits(Rgb()));
    EXPECT_FALSE(zeroBits(Rgb(0, 0, tiny)));
    EXPECT_FALSE(zeroBits(Rgb(tiny, 0, 0)));
    EXPECT_FALSE(zeroBits(Rgb(-0.0f, 0, 0)));
    EXPECT_FALSE(zeroBits(Rgb(0, std::numeric_limits<float>::quiet_NaN(), 0)));
    EXPECT_TRUE(noLight(Rgb(), Rgb(1.0f), false));
    EXPECT_FALSE(noLight(Rgb(), Rgb(tiny), true));
    // A glossy sample's side test reads the same bits, on the side f weighs.
    EXPECT_TRUE((OneSided{Vec3(0, 0, 1), false}).dark(Rgb(), Rgb(1.0f), true));
    EXPECT_FALSE((OneSided{Vec3(0, 0, 1), true}).dark(Rgb(), Rgb(-0.0f, 0, 0), true));
}

// A glossy sample whose patch takes no light along ±d (or none on the side
// its f weighs) skips f: its estimate must be what a trace of light there
// gives, Le alone. Against the same incoming with each black I replaced by
// 1e-30, which nothing skips, the sums agree to float rounding; with the
// sides of the skip's test swapped they would differ by the light of the
// other side, about the whole estimate.
TEST(EyeEstimator, PatchesInTheDarkGiveWhatATraceOfLightWould) {
    const EyeScene s = eyeScene();
    EyeSampling sampling;
    sampling.samplesPerPixel = 4;
    sampling.samplesPerIteration = 0;
    sampling.defer = false;  // every sample through phongMany
    const size_t n = s.geometry.size(), pixels = size_t(kRes) * size_t(kRes);
    Rng rng(5, 0);
    size_t glossyDark = 0;
    for (int round = 0; round < 4; ++round) {
        PatchIncoming dark = incomingOf(n, round + 1), trace = dark;
        for (size_t i = 0; i < n; ++i) {
            const float u = rng.next1D();  // a quarter black on both sides, half on one
            if (u < 0.5f) dark.minus[i] = Rgb();
            if (u < 0.25f || u >= 0.75f) dark.plus[i] = Rgb();
            trace.minus[i] = dark.minus[i].isBlack() ? Rgb(1e-30f) : dark.minus[i];
            trace.plus[i] = dark.plus[i].isBlack() ? Rgb(1e-30f) : dark.plus[i];
            glossyDark += !s.geometry.materials[s.geometry.material[i]].diffuse && u < 0.75f;
        }
        const Vec3 d = uniformSphere(rng.next2D());
        for (bool twoWay : {true, false}) {
            EyeEstimator a(*s.scene, s.geometry, sampling, 3), b(*s.scene, s.geometry, sampling, 3);
            std::vector<double> skipped(3 * pixels, 0.0), traced(3 * pixels, 0.0);
            a.accumulate(dark, d, twoWay ? kTwoPi : kFourPi, twoWay, 0, skipped);
            b.accumulate(trace, d, twoWay ? kTwoPi : kFourPi, twoWay, 0, traced);
            EXPECT_LT(largestDifference(skipped, traced), 1e-6) << "round " << round << " two-way " << twoWay;
        }
    }
    EXPECT_GT(glossyDark, 0u) << "the glossy blocks have patches in the dark";
}

}  // namespace
}  // namespace rb
