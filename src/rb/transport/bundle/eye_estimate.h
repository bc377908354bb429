#pragma once
// Step 4 of a ray-bundle iteration (SK98 §5): the image estimate
//   P(x) = Le_i(ωeye) + w Σ_{ωi ∈ {+d,-d}} f_i(x; ωi, ωeye) I_i(ωi)
// for the visible point x of each pixel sample, on patch i, from the incoming
// radiance of this iteration's transfer (before it is reflected into d').
// With Direct::Shadow (direct_light.h) the transfer carries no light of the
// shadow emitters' Le, and P also gets (T Le_S)(x) from shadow rays.

#include "rb/core/state_archive.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/direct_light.h"
#include "rb/transport/bundle/eye_gather.h"
#include "rb/transport/bundle/final_gather.h"
#include "rb/transport/bundle/item_buffer.h"
#include "rb/transport/bundle/patch_state.h"

#include <cstdint>
#include <vector>

namespace rb {

/// One pass of the eye's shadow-ray direct light. It has its own count, so that
/// it can run in fewer iterations than the bundle estimate (the direct light
/// converges faster than the indirect); its samples rotate through the item
/// buffer by that count, RNG per (seed, round, row task).
struct EyeDirectPass {
    const DirectLight* light = nullptr;  ///< nullptr: no direct light in this call
    int64_t round = 0;                   ///< direct passes made before this one
    std::vector<double>* sums = nullptr;  ///< where it adds; nullptr = the estimate's own sums
};

/// One pass of the per-point gather (eye_gather.h), as a correction of the
/// patch-average estimate: it adds P_line - P_patch of every sample to its own
/// sums. The image is the patch estimate's average plus the corrections'
/// average, unbiased for the line estimate whatever fraction of the
/// iterations the pass runs in; the difference is much less noisy than P_line
/// itself, because both halves see the same direction (docs/algorithms.md).
struct EyeGatherPass {
    const GatherLines* lines = nullptr;   ///< nullptr: no gather in this call (else beginLineGather first)
    std::vector<double>* sums = nullptr;
    int64_t round = 0;                    ///< gather passes made before this one (its item-buffer samples)
};

/// One pass of the final gather (final_gather.h): the estimate of every
/// pixel from its own ray, added to its own sums. Its samples rotate through
/// the item buffer by its own count, RNG per (seed, round, row task).
struct EyeFinalGatherPass {
    const FinalGather* gather = nullptr;  ///< nullptr: no final gather in this call
    const IndirectAverage* cache = nullptr;
    std::vector<double>* sums = nullptr;
    int64_t round = 0;
    uint64_t seed = 0;
};

/// What the image estimate takes of BundleOptions: the estimate and its
/// item-buffer samples (BundleOptions::eye, eyeSamplesPerPixel,
/// eyeSamplesPerIteration).
struct EyeSampling {
    BundleOptions::EyeEstimate estimate = BundleOptions::EyeEstimate::Phong;
    int samplesPerPixel = 16;
    int samplesPerIteration = 1;  ///< 0 = all every iteration
    int retraceEvery = 0;         ///< one layer traced again every this many estimates (0 = never)
    bool defer = true;            ///< false: every sample per pixel (the tests compare the two)
    static EyeSampling from(const BundleOptions& o) {
        return {o.eye, o.eyeSamplesPerPixel, o.eyeSamplesPerIteration, o.eyeRetraceEvery, true};
    }
};

class EyeEstimator {
public:
    EyeEstimator(const Scene& scene, const PatchGeometry& geometry, const EyeSampling& sampling, uint64_t seed);

    /// Before estimate `round` (and its gather pass): traces one item-buffer
    /// layer again where the schedule says so (every retraceEvery estimates,
    /// the layers in turn). Each sample stays uniform in its sub-pixel cell,
    /// so every estimate stays unbiased, while the points a pixel averages
    /// keep growing and its antialiasing converges with the rest
    /// (docs/algorithms.md).
    /// A retrace first credits the pending sums of the samples it replaces
    /// to `sums` (the estimate's own; see accumulate()).
    void beginEstimate(int64_t round, std::vector<double>& sums);
    /// The item buffer as it is after `rounds` estimates (a resumed run).
    void restore(int64_t rounds);

    /// The deferred samples' share not yet in the estimate's sums: adds it to
    /// `sums` (a copy of them; the estimate's own sums change only on
    /// accumulate()'s and beginEstimate()'s schedule, so that reading the
    /// image never changes the bits of a later one).
    void addPending(std::vector<double>& sums) const;
    void saveState(StateWriter& out) const;
    void loadState(StateReader& in);

    /// Adds this iteration's estimate of every pixel to sums (r, g, b per pixel,
    /// row-major). `round` counts the estimates added before (it picks which
    /// item-buffer samples this one evaluates). The Phong estimate reads each
    /// patch's average incoming radiance. Where that estimate is the same at
    /// every point of a patch (a flat diffuse patch, or no patch: the
    /// environment), it is deferred: every such sample enters every
    /// estimate, with weight 1/S, through a per-patch sum that the retraces
    /// credit to the pixels (flush()); the other samples are evaluated per
    /// pixel, samplesPerIteration of them in turn, with weight 1/k; a gather pass also adds, to its own
    /// sums, the correction for the incoming radiance at each visible point
    /// (EyeGatherPass). A direct pass adds, to its own sums, the shadow-ray
    /// direct light at each visible point (one shadow ray, two on non-diffuse
    /// BSDFs). A final-gather pass adds, to its own sums, the final gather's
    /// estimate of every pixel (EyeFinalGatherPass).
    void accumulate(const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay, int64_t round,
                    std::vector<double>& sums, const EyeDirectPass& direct = {}, const EyeGatherPass& gather = {},
                    const EyeFinalGatherPass& final = {});

    /// Starts gather pass `gather` at the visible points of its item-buffer
    /// samples: returns what the transfer shows its lines to (TransferJob::
    /// lineVisitor), or nullptr where the estimate reads no lines (per patch).
    /// accumulate() then reads what the points gathered.
    LineVisitor* beginLineGather(const EyeGatherPass& gather);
    /// Seconds the last gather pass spent reading the transfer's lines.
    double lineGatherSeconds() const { return m_lineGathers.seconds(); }

    /// Whether some samples are deferred (accumulate()).
    bool defers() const { return m_defer; }
    int width() const { return m_items.width; }
    int height() const { return m_items.height; }
    size_t bytes() const;

private:
    /// Le + w Σ f I at the sample's point, from the incoming radiance I(ωi = -d)
    /// and I(ωi = +d) there (both already weighted by |cos|).
    Rgb phong(const ItemSample& s, Rgb Iminus, Rgb Iplus, Vec3 d, float weight, bool twoWay) const;
    /// out[i] = phong(*samples[i], I of its patch) to the bit (samples on a
    /// patch, none leaving the scene), with the f of
    /// the samples on opaque point-symmetric BSDFs (the one of f(±in, wo) that
    /// can be nonzero) evaluated in batches by material (Bsdf::evalMany).
    void phongMany(std::span<const ItemSample* const> samples, const PatchIncoming& incoming, Vec3 d, float weight,
                   bool twoWay, std::span<Rgb> out) const;
    /// The Le the eye sees at the sample: one-sided about the geometric normal.
    /// Here, so that the per-pixel loops inline it (it was a call per sample).
    Rgb emittedAt(const ItemSample& s, const BundleMaterial& m) const {
        return !m.emission.isBlack() && dot(s.toEye, m_geometry.normals[s.patch]) > 0 ? m.emission : Rgb();
    }
    void computePatchEye(const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay);
    void buildCornerNeighbours();
    /// Which patches may be deferred, and whether deferring pays (m_defer).
    void findDeferrable();
    /// Which samples of `layer` are deferred, by what the item buffer holds now.
    void classify(int layer);
    /// This estimate's Le + w f I of every deferred patch, into m_pending.
    void accumulateDeferred(const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay);
    /// Credits m_pending to every pixel's samples in `sums`, and clears it.
    void flush(std::vector<double>& sums);

    const Scene& m_scene;
    const PatchGeometry& m_geometry;
    bool m_perPatch = false;
    bool m_mayDefer = true;
    ItemBuffer m_items;
    int m_samplesPerIteration = 1;
    int m_retraceEvery = 0;
    uint64_t m_seed;
    int64_t m_retraces = 0;  ///< retraces the item buffer has had
    PointGathers m_lineGathers;           ///< the gather pass's points, sample j of pixel p at p·k + j
    // Deferred samples (accumulate()). Slot 0 is the environment, slot k + 1
    // the k-th deferrable patch (m_deferrable[k]); m_pending holds each
    // slot's sum of its estimates since the last flush. By rank, not by
    // patch: the flake defers its two lamps' few patches, and 24 B for
    // every patch were 22 MB of its 914k-patch depth-4 version.
    static constexpr uint32_t kNotDeferred = UINT32_MAX;
    bool m_defer = false;                 ///< false: every sample per pixel, as without deferral
    std::vector<int8_t> m_patchSide;      ///< per patch: 0 not deferrable, else the eye's side of its constant normal
    std::vector<uint32_t> m_deferrable;   ///< the patches with m_patchSide ≠ 0, in order
    std::vector<uint32_t> m_patchSlot;    ///< per patch: its slot where deferrable (classify() reads it per sample)
    std::vector<uint32_t> m_slot;         ///< per item-buffer sample (as samples): its slot, or kNotDeferred
    std::vector<double> m_pending;        ///< r, g, b per slot
    std::vector<std::vector<uint32_t>> m_perPixel;  ///< per layer, the pixels whose sample is not deferred
    // Per-patch estimate (EyeEstimate::PerPatch).
    std::vector<Rgb> m_patchEye;          ///< Leye[i]
    std::vector<Rgb> m_cornerEye;         ///< smoothed value at corner 3i+k
    std::vector<uint32_t> m_cornerStart;  ///< CSR over corners: neighbours sharing the vertex
    std::vector<uint32_t> m_cornerList;
};

}  // namespace rb
