#pragma once
// Final gather: the image's reflected light at each visible point x from one
// BSDF-sampled ray per pixel and pass, into the radiance the bundles have
// converged to, instead of from this iteration's one global direction.
//
// The bundle estimate reads I(±d) for one d per iteration, the same d for every
// pixel, so its noise moves whole regions together and falls slowly, and what
// it reads is constant over each sender patch. The classic remedy of radiosity
// (a "final gather") is to look from x itself: a ray leaves x along a direction
// ω drawn from x's BSDF and hits y; the light y sends back toward x is
//   Le_B(y) + (T Le_S)(y → x) + f_y · Ē_y,
// with (T Le_S)(y → x) by a shadow ray at the exact point y (direct_light.h)
// and Ē_y the irradiance the bundles carried to y's patch and side, averaged
// over all iterations so far (IndirectAverage). Only light that has bounced
// twice or more is read from patch averages. (Reading y's direct light from
// the patches' averaged shadow rays, DirectAverage, instead saves 30% of the
// time, but on a coarse reflector lit from close by it left the floor below
// 2-3% too bright: indirect_test.cpp.) Where y is not diffuse, its reflection depends on the
// direction, which no per-patch average keeps, so the ray goes on by BSDF
// sampling to the next vertex, as a path tracer would, until it reaches a
// diffuse one (or leaves the scene, or Russian roulette ends it).
//
// Each pixel's rays are independent, so this estimate's noise is per pixel
// and falls as 1/√n; its only bias is the patch average of the twice-bounced
// light, and that of Ē's start-up transient (SK98 §2.1), which fades as 1/n.
// The image blends it with the bundle estimate (bundle_iteration.h).

#include "rb/core/rgb.h"
#include "rb/sampling/rng.h"
#include "rb/transport/bundle/direct_light.h"
#include "rb/transport/bundle/item_buffer.h"
#include "rb/transport/bundle/patch_state.h"

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

namespace rb {

/// Running sums of w·Σ I_i(ωi) over the iterations, per side (geometric
/// normal) of each diffuse patch: the irradiance the bundles carry to it
/// (everything but the shadow emitters' direct light), estimated once per
/// iteration. f·Ē is then the patch's reflected radiance toward any direction
/// on that side.
///
/// Most patches take light on their front alone (a closed solid's faces, a
/// room's walls), so the front's sums are per diffuse patch (12 B; the
/// sphere-flake's glossy spheres keep none) and a back's sum is given only
/// where light first arrives behind a patch (a thin panel lit from both
/// sides). Both lists are in patch order and found through a bit per patch
/// and a count of the set bits before each 64 patches (PatchBits): the
/// layout depends on the materials and the light alone, not on the threads,
/// and a mean reads the same bits as from a sum per side and patch.
struct IndirectAverage {
    std::vector<Rgb> front;          ///< per diffuse patch, in patch order
    std::vector<Rgb> back;           ///< the back sums, in the order of their patches (backPatches())
    int64_t count = 0;
    /// Adds this iteration's I(±d) (d the current direction, w the transfer
    /// weight). With walks of D > 1 iterations (D-step), iteration k of a walk
    /// holds only bounce k + 1, so a mean read in the middle of a walk would
    /// over-weigh the first bounces: the walk's iterations are held apart and
    /// enter the mean together when it is complete.
    /// Zero sums for the diffuse patches of `geometry` (and the walk's, per
    /// patch, with walks of D > 1); add() expects them sized.
    void resize(const PatchGeometry& geometry, int walkLength);
    void add(const PatchGeometry& geometry, const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay,
             int walkLength = 1);
    /// Ē on the side of patch i that `toward` points out of (black before the first add).
    Rgb mean(const PatchGeometry& geometry, uint32_t patch, Vec3 toward) const;
    /// Patch i's back sum, or nullptr where it has none.
    const Rgb* backOf(uint32_t patch) const;
    /// The patches with a back sum, increasing (a checkpoint's list of them).
    std::vector<uint32_t> backPatches() const;
    /// Gives exactly `patches` their back sums, `back` (a checkpoint's);
    /// false where they are not increasing ids of the patches, one per sum.
    bool setBacks(std::span<const uint32_t> patches);
    size_t bytes() const;

    std::vector<Rgb> walkFront, walkBack;  ///< the current walk's iterations (D-step), per patch
    int64_t walkCount = 0;

private:
    /// A set of patches, bit i % 64 of word i / 64 for patch i, with the
    /// rank of each member: its place among the members in patch order.
    struct PatchBits {
        std::vector<uint64_t> words;
        std::vector<uint32_t> before;  ///< per word: the members before it
        /// Empty for `patches` patches.
        void clear(size_t patches);
        void count();  ///< `before` from `words`
        /// Patch i's rank, or -1 where it is not a member.
        int64_t rank(size_t patch) const {
            const uint64_t word = words[patch / 64], bit = uint64_t(1) << (patch % 64);
            if (!(word & bit)) return -1;
            return int64_t(before[patch / 64]) + std::popcount(word & (bit - 1));
        }
        size_t bytes() const { return words.capacity() * sizeof(uint64_t) + before.capacity() * sizeof(uint32_t); }
        /// f(patch, rank) for the members in words [word0, word1), in
        /// patch order: 64 non-members are skipped at a time.
        template <class F>
        void each(size_t word0, size_t word1, F&& f) const {
            for (size_t w = word0; w != word1; ++w) {
                size_t r = before[w];
                for (uint64_t bits = words[w]; bits != 0; bits &= bits - 1, ++r)
                    f(w * 64 + size_t(std::countr_zero(bits)), r);
            }
        }
    };
    /// Gives a back to each patch marked in m_newBacks, with the sum
    /// sumOf(patch), keeping `back` in patch order; clears the marks.
    template <class SumOf>
    void giveBacks(SumOf&& sumOf);
    size_t m_patches = 0;
    PatchBits m_diffuse;               ///< the patches with a front sum
    PatchBits m_hasBack;               ///< the patches with a back sum
    std::vector<uint64_t> m_newBacks;  ///< as m_hasBack.words: light reached the back this time (add())
};

class FinalGather {
public:
    /// `direct`: the shadow-ray direct light, or nullptr when every emitter is
    /// left to the bundles (then nothing is served by shadow rays).
    FinalGather(const Scene& scene, const PatchGeometry& geometry, const DirectLight* direct);

    /// Le(x) toward the eye plus the light reflected at x toward the eye, less
    /// the shadow emitters' direct light at x (the eye's direct pass adds that):
    /// the quantity the bundle estimate P(x) estimates. One BSDF-sampled ray
    /// from x, and one shadow ray at each vertex it reaches. uFirst: the
    /// lobe choice and direction of the ray from x (uniform on [0,1)³);
    /// rng: everything after.
    Rgb estimate(const ItemSample& s, const IndirectAverage& cache, Vec3 uFirst, Rng& rng) const;

private:
    const Scene& m_scene;
    const PatchGeometry& m_geometry;
    const DirectLight* m_direct;
};

}  // namespace rb
