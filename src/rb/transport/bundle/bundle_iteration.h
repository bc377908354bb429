#pragma once
// One chain of ray-bundle stochastic iteration (SK98 §5), with its state and
// per-phase timing. The Integrator (bundle_integrator.cpp) is a thin wrapper;
// tests and benchmarks use this class directly.

#include "rb/sampling/rng.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/direct_light.h"
#include "rb/transport/bundle/eye_estimate.h"
#include "rb/transport/bundle/patch_state.h"
#include "rb/transport/bundle/semi_iteration.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <memory>
#include <vector>

namespace rb {

/// The scene's materials as the bundle method evaluates them; with
/// Direct::Shadow the shadow emitters' Le is not transported (BundleMaterial::transported).
std::vector<BundleMaterial> bundleMaterials(const Scene& scene, const std::vector<uint8_t>& shadowMaterial);

class BundleIteration {
public:
    /// Draws the first direction d_1 and sets L(±d_1) = Le(±d_1).
    BundleIteration(const Scene& scene, const RenderSettings& settings, const BundleOptions& options,
                    std::unique_ptr<PointSequence> directions = nullptr);

    /// One iteration along the current d: transfer L(±d) into I(±d); if
    /// `estimateImage`, add the image estimate from I to the running sum; draw
    /// d' and reflect I into L(±d'). [SK98 §5, the algorithm box]
    /// The scheme (BundleOptions::scheme) decides what is carried into L(±d'):
    /// semi-iteration averages it over the estimated iterations (α = 1 before
    /// the first estimate, so burn-in iterations are normal ones); D-step adds
    /// the source only at walk starts and, so that burn-in never cuts a walk,
    /// starts estimating at the first walk start at or after the first request.
    void step(bool estimateImage);

    /// The average of the image estimates so far (black before the first).
    Film image() const;
    int64_t estimates() const { return m_bundleSum.count; }
    /// The additive parts of the image, each the sum of the estimates that
    /// included it with their count: the bundle estimate with emission, then,
    /// where present, the eye's direct light, the per-point gather's
    /// correction and the final gather. The image is the sum of their averages
    /// (the correction's and the final gather's weighted, image()).
    std::vector<const ImageSum*> imageSums() const;
    /// The weight of each of imageSums()' averages in the limit of many
    /// estimates: 1 for every part, except that with the final gather its part
    /// takes the place of the bundle estimate and its correction (weight 0).
    std::vector<double> limitWeights() const;
    int imageWidth() const { return m_eye.width(); }
    int imageHeight() const { return m_eye.height(); }
    int64_t iterations() const { return m_iterations; }

    Vec3 direction() const { return m_d; }
    const PatchRadiance& radiance() const { return m_L; }
    const PatchIncoming& incoming() const { return m_I; }
    const PatchGeometry& geometry() const { return m_geometry; }
    const BundleOptions& options() const { return m_options; }
    int mapResolution() const { return m_mapResolution; }
    int transferMapResolution() const { return m_transferMapResolution; }
    /// The shadow-ray direct light, or nullptr (Direct::Bundle, or no emitter small enough).
    const DirectLight* directLight() const { return m_direct.get(); }

    /// The chain's whole state: L, I and D along ±d, d itself, the direct
    /// and semi-iteration averages, the image sums, the directions' sequence
    /// and the raster generator (docs/checkpoint.md). The rest is rebuilt
    /// from the scene and the settings (geometry, item buffer, the emitter
    /// sampler) or lives within one step (the engine's lines, the per-patch
    /// eye values). Loading needs an iteration of the same scene and options.
    void saveState(StateWriter& out) const;
    void loadState(StateReader& in);

    const PhaseTimes& times() const { return m_times; }
    /// The final gather's irradiance sums (empty where it is off).
    const IndirectAverage& indirectAverage() const { return m_indirect; }
    /// Whether the eye defers the samples of flat diffuse patches (EyeEstimator::accumulate).
    bool eyeDefers() const { return m_eye.defers(); }
    void resetTimes() { m_times = {}; }
    /// Memory that grows with the patch count, per patch: the iteration state
    /// plus the static data the iteration reads (normal, 1/A, material: 20 B).
    double bytesPerPatch() const;
    /// The iteration state alone, per patch: what changes from one iteration
    /// to the next. L for ±d (packed, 8 B) and I for ±d (24 B), the shadow rays' slots and second
    /// sums (DirectAverage), semi-iteration's and the final gather's averages.
    double stateBytesPerPatch() const;
    /// Fragment lists / id buffer, which scale with the map, not the patches.
    size_t engineScratchBytes() const { return m_engine->scratchBytes(); }
    /// How many stretches the last transfer cut the map into (1: none; BundleOptions::mapMemory).
    int mapStretches() const { return m_engine->stretches(); }
    size_t imageBytes() const {
        return m_eye.bytes() +
               (m_bundleSum.sums.capacity() + m_directSum.sums.capacity() + m_gatherSum.sums.capacity() +
                m_finalSum.sums.capacity()) *
                   sizeof(double);
    }

private:
    MapFrame nextMapFrame(int resolution);
    DirectAverage* directAverage() { return m_options.averageDirect ? &m_directAverage : nullptr; }

    const Scene& m_scene;
    BundleOptions m_options;
    float m_weight;
    uint64_t m_seed;
    int m_mapResolution;
    int m_transferMapResolution;   ///< BundleOptions::transferMapResolution
    std::vector<uint8_t> m_shadowMaterial;  ///< shadowMaterials(): before m_geometry, which uses it
    PatchGeometry m_geometry;
    std::unique_ptr<PointSequence> m_directions;
    Rng m_rasterRng;
    std::unique_ptr<VisibilityEngine> m_engine;
    EyeEstimator m_eye;
    std::unique_ptr<DirectLight> m_direct;  ///< null unless some emitter is served by shadow rays
    DirectAverage m_directAverage;          ///< BundleOptions::averageDirect
    IndirectAverage m_indirect;             ///< BundleOptions::finalGather: Ē per patch side
    std::unique_ptr<FinalGather> m_finalGather;
    SideRadiance m_average;                 ///< Scheme::Semi: the running average L_n, per side

    Vec3 m_d;
    PatchRadiance m_L;
    PatchIncoming m_I;
    ImageSum m_bundleSum;  ///< the bundle estimate (with emission) of every pixel; count = estimates
    /// m_bundleSum with the eye's deferred samples' share that it does not hold yet.
    ImageSum bundleSum() const;
    mutable ImageSum m_bundleView;  ///< imageSums()' copy of bundleSum()
    ImageSum m_directSum;  ///< the eye's shadow-ray direct light, its own count
    ImageSum m_gatherSum;  ///< the per-point gather's corrections, their own count
    ImageSum m_finalSum;   ///< the final gather's estimates, their own count
    int64_t m_iterations = 0;
    PhaseTimes m_times;
};

}  // namespace rb
