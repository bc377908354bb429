#pragma once
// Direct light by shadow rays ("first shot"), indirect light by ray-bundles.
//
// Uniformly random global directions rarely find a small emitter (the Cornell
// light covers < 2% of the floor's directions), so its direct light dominates
// the noise of the pure method. As in Szirmay-Kalos' Incoming First-Shot and
// Hermes et al. (VMV 2010), the light reflected once from the "shadow" emitters
// S is computed explicitly and only the rest is left to stochastic iteration.
// With Le = Le_S + Le_B (B: emitters left to the bundles) and L = Le + T L,
//   L' := L − Le_S   solves   L' = Le_B + T Le_S + T L',
// so the bundles transport L' (a patch of S sends only its reflected light and
// Le_B), each iteration adds a fresh estimate D = T Le_S to the reflected
// radiance, and the eye sees P = Le + (T Le_S)(x) + (bundle part from L'). No
// term is counted twice and none is missing; the furnace test checks this with
// every patch an emitter.

#include "rb/sampling/rng.h"
#include "rb/scene/emitters.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/item_buffer.h"
#include "rb/transport/bundle/patch_state.h"

#include "rb/sampling/mis.h"
#include "rb/scene/emitters.h"

#include <bit>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace rb {

/// Light-leak guard as in the path tracer: a direction counts only if it lies on
/// the same side of the surface for the shading and the geometric normal.
inline bool sidesAgree(Vec3 wWorld, Vec3 ng, float cosShading) { return dot(wWorld, ng) * cosShading > 0; }

/// The light-sample point of the `visit`-th evaluation of one item-buffer
/// sample: point `visit` of the R3 rank-1 sequence (Roberts' generalised golden
/// ratio), Cranley–Patterson rotated by an offset hashed from (seed, key). Each
/// point alone is uniform on [0,1)³, so every estimate stays unbiased; over the
/// visits of one sample the points are well spread on the light, so the direct
/// light (penumbrae, the light's solid angle) converges faster than with
/// independent points, at no cost.
Vec3 eyeLightPoint(uint64_t seed, uint64_t key, int64_t visit);


/// Running sums of the patches' shadow-ray irradiance, per side of each
/// diffuse patch. A diffuse patch's direct light is f·E whatever the
/// direction, and E does not change between iterations, so the average of all
/// its estimates so far is as unbiased as a fresh one and far less noisy: the
/// lines then carry less of the senders' shadow-ray noise to the receivers.
/// (The average is fixed by the first n estimates, not by the chain, so no
/// energy defect comes with it, unlike semi-iteration's.)
///
/// A non-diffuse patch's direct light depends on the direction it is sent in,
/// so it cannot be averaged into E. It keeps its last shadow-ray sample instead
/// (the incident direction and |cos θ|/pdf, with its emitter's Le), and in the iterations that cast
/// no shadow ray (BundleOptions::patchDirectEvery) it sends f(ωl, ±d) times
/// that sample toward the new ±d. Each iteration's estimate stays unbiased,
/// because d is drawn independently of the sample; only consecutive iterations
/// become correlated.
struct DirectAverage {
    /// 16 bytes per patch, read by the patch's material:
    /// - diffuse: in `v`, the Σ of the E estimates on its first side; in
    ///   `word`, which side that is (bit 0: the back; the one the shadow
    ///   emitters lie on, DirectLight::emptyAverage) and, above bit 1, 1 +
    ///   the place of its other side's Σ in `second`, given when that side
    ///   first receives light (0: not yet; a block's inner faces never do);
    ///   or kUnlit: every shadow emitter lies in its plane, and it takes no light;
    /// - non-diffuse: in `v`, its last sample's ωl in the patch frame; in
    ///   `word`, the bits of s = |cos θ_i| / pdfW, and G = Le s (s = 0:
    ///   occluded or no light).
    struct Slot {
        float v[3] = {0, 0, 0};
        uint32_t word = 0;
    };
    static constexpr uint32_t kUnlit = 2;
    std::vector<Slot> slots;
    std::vector<Rgb> second;             ///< the diffuse patches' other side's Σ E, in the order they were given
    std::vector<uint32_t> lastEmission;  ///< non-diffuse: the last sample's Le (DirectLight's table), where Le differs between shadow emitters; else empty
    int64_t count = 0;

    /// A diffuse patch's Σ E on one side.
    Rgb sum(size_t i, bool front) const {
        const Slot& s = slots[i];
        if (front == !(s.word & 1u)) return {s.v[0], s.v[1], s.v[2]};
        return s.word >= 4 ? second[(s.word >> 2) - 1] : Rgb();
    }
    /// Adds E to a diffuse patch's side (nothing where kUnlit); false where
    /// that side has no Σ yet (addSecond()).
    bool add(size_t i, bool front, Rgb E);
    /// Gives diffuse patch i its other side's Σ, E.
    void addSecond(size_t i, Rgb E);
    Vec3 lastIn(size_t i) const { return {slots[i].v[0], slots[i].v[1], slots[i].v[2]}; }
    float lastS(size_t i) const { return std::bit_cast<float>(slots[i].word); }
    void keep(size_t i, Vec3 in, float s) { slots[i] = {{in.x, in.y, in.z}, std::bit_cast<uint32_t>(s)}; }
    size_t bytes() const {
        return slots.capacity() * sizeof(Slot) + second.capacity() * sizeof(Rgb) +
               lastEmission.capacity() * sizeof(uint32_t);
    }
};
static_assert(sizeof(DirectAverage::Slot) == 16);

/// Which emitters the shadow rays serve, and the two direct-light estimators.
class DirectLight {
public:
    /// `shadowMaterial`: shadowMaterials(), computed once by the caller.
    DirectLight(const Scene& scene, const PatchGeometry& geometry, std::vector<uint8_t> shadowMaterial, uint64_t seed);

    /// True when some emitter is served by shadow rays.
    bool active() const { return !m_sampler.empty(); }
    /// Per material: its emission is served by shadow rays (and not transported by the bundles).
    bool shadowMaterial(uint32_t material) const { return m_shadowMaterial[material] != 0; }
    const EmitterSampler& sampler() const { return m_sampler; }

    /// D_i(±d) for every patch: one uniform point x on patch i, one point y on
    /// the shadow emitters, one shadow ray:
    ///   D_i(ωo) = f_i(ωl, ωo) Le |cos θ_i| cos θ_l / (|x−y|² pdfA(y)),
    /// unbiased for the patch average of T Le_S (x has density 1/A_i). RNG per
    /// (seed, iteration, chunk of kPatchChunk patches).
    /// With `average`, diffuse patches add this estimate of E to it and send
    /// the average instead (DirectAverage); others keep the fresh estimate.
    /// With `average` and not `sampleAveraged`, no patch casts a shadow ray:
    /// the diffuse ones send the average as it is, the others their last
    /// sample toward ±d (BundleOptions::patchDirectEvery).
    void patchDirect(Vec3 d, int64_t iteration, PatchRadiance& out, DirectAverage* average = nullptr,
                     bool sampleAveraged = true) const;
    /// An empty average for this scene: no estimate yet, each diffuse
    /// patch's first side the one that the shadow emitters' box lies on
    /// (the front where it lies on both).
    DirectAverage emptyAverage() const;
    /// Whether `average` has emptyAverage()'s layout (a checkpoint's, read back).
    bool fits(const DirectAverage& average) const;

    /// (T Le_S) at the visible point of item sample s toward the eye: NEE on the
    /// shadow emitters, and for non-diffuse BSDFs also one BSDF-sampled ray,
    /// combined by the power heuristic. A BSDF ray that hits a non-shadow
    /// surface adds nothing: that light is in the bundle part.
    /// uLight: the NEE point (patch choice, point on it); rng: the BSDF sample.
    Rgb eyeDirect(const ItemSample& s, Vec3 uLight, Rng& rng) const;
    /// out[i] = eyeDirect(*samples[i], uLight[i], rng) for every i, to the bit
    /// and with rng drawn in the same order, but the shadow and BSDF rays of
    /// up to 64 samples at a time traced together (RayCaster's batches: about
    /// 1.5 times as fast as one at a time for the eye's shadow rays).
    void eyeDirect(std::span<const ItemSample* const> samples, std::span<const Vec3> uLight, Rng& rng,
                   std::span<Rgb> out) const;

    /// Stream base of the eye RNG: Rng(seed, eyeStream(round, task)).
    uint64_t seed() const { return m_seed; }

private:
    /// eyeDirect() of up to kBatch samples at a time: its stack arrays are
    /// kBatch long, so that the single-sample call (the final gather's, at
    /// every vertex) does not set up a batch's worth of them.
    template <size_t kBatch>
    void eyeDirectInBatches(std::span<const ItemSample* const> samples, std::span<const Vec3> uLight, Rng& rng,
                            std::span<Rgb> out) const;

    const Scene& m_scene;
    const PatchGeometry& m_geometry;
    std::vector<uint8_t> m_shadowMaterial;
    /// A sampler of the shadow emitters alone where some emitter stays on the
    /// bundles; none where they all go to shadow rays, and m_sampler is then
    /// the scene's own (the same one, which a million patches make 5 MB).
    std::optional<EmitterSampler> m_ownSampler;
    const EmitterSampler& m_sampler;
    /// The shadow emitters alone (the sampler's patches, in its order): a BSDF
    /// ray that misses them adds nothing, so only those that reach one are
    /// tested against the whole scene, and then for occlusion before it.
    std::vector<Patch> m_emitterPatches;
    std::unique_ptr<RayCaster> m_emitterRays;
    uint64_t m_seed;
    bool m_anyNonDiffuse = false;  ///< some patch is not diffuse: DirectAverage keeps last samples
    /// The shadow emitters' distinct Le, and per material its place there: a
    /// kept sample's G is Le s, and where one Le serves every emitter the
    /// sample does not say which.
    std::vector<Rgb> m_emissions;
    std::vector<uint32_t> m_emissionOf;
};

/// Which materials' emission goes to shadow rays: with Direct::Shadow, emitting
/// materials whose area is at most options.shadowAreaFraction of the scene's
/// surface area; none with Direct::Bundle.
std::vector<uint8_t> shadowMaterials(const Scene& scene, const BundleOptions& options);

}  // namespace rb
