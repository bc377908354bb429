#pragma once
// Step 4 of a ray-bundle iteration (DESIGN §3.4): the image estimate
//   P(x) = Le_i(ωeye) + w Σ_{ωi ∈ {+d,-d}} f_i(x; ωi, ωeye) I_i(ωi)
// for the visible point x of each pixel sample, on patch i, from the incoming
// radiance of this iteration's transfer (before it is reflected into d').
// With Direct::Shadow (direct_light.h) the transfer carries no light of the
// shadow emitters' Le, and P also gets (T Le_S)(x) from shadow rays.

#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/direct_light.h"
#include "rb/transport/bundle/item_buffer.h"
#include "rb/transport/bundle/patch_state.h"

#include <vector>

namespace rb {

class EyeEstimator {
public:
    EyeEstimator(const Scene& scene, const PatchGeometry& geometry, const BundleOptions& options, uint64_t seed);

    /// Adds this iteration's estimate of every pixel to sums (r, g, b per pixel,
    /// row-major). `round` counts the estimates added before (it picks which
    /// item-buffer samples this one evaluates). With `direct`, each sample also
    /// gets the shadow-ray direct light at its visible point (one shadow ray, two
    /// rays on non-diffuse BSDFs), RNG per (seed, round, row task).
    void accumulate(const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay, int64_t round,
                    std::vector<double>& sums, const DirectLight* direct = nullptr);

    int width() const { return m_items.width; }
    int height() const { return m_items.height; }
    size_t bytes() const;

private:
    Rgb phong(const ItemSample& s, const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay) const;
    void computePatchEye(const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay);
    void buildCornerNeighbours();

    const Scene& m_scene;
    const PatchGeometry& m_geometry;
    BundleOptions m_options;
    ItemBuffer m_items;
    int m_samplesPerIteration = 1;
    // Per-patch estimate (EyeEstimate::PerPatch).
    std::vector<Rgb> m_patchEye;          ///< Leye[i]
    std::vector<Rgb> m_cornerEye;         ///< smoothed value at corner 3i+k
    std::vector<uint32_t> m_cornerStart;  ///< CSR over corners: neighbours sharing the vertex
    std::vector<uint32_t> m_cornerList;
};

}  // namespace rb
