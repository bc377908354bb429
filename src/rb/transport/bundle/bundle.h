#pragma once
// Operator B of stochastic iteration: global ray-bundle transfer, the paper's
// main method [SK98 §5–6]. One uniformly random global direction
// per iteration; the radiance of every patch is transferred along it at once
// through a visibility map, reflected into the next direction, and reflected
// toward the eye for the image estimate. By default the light reflected once
// from small emitters is computed by shadow rays instead (direct_light.h), and
// the bundles carry only the rest.

#include "rb/core/memory.h"
#include "rb/core/option_table.h"
#include "rb/render/integrator.h"
#include "rb/render/iteration_scheme.h"
#include "rb/render/settings.h"
#include "rb/sampling/sequence.h"
#include "rb/scene/loader.h"
#include "rb/scene/scene.h"

#include <memory>
#include <string>

namespace rb {

struct BundleOptions {
    /// Visibility map is N×N in the iterations whose lines the eye's per-point
    /// gather reads; 0 = defaultMapResolution(patch count).
    int mapResolution = 0;
    /// The map of the other iterations, which only the patches read; 0 = half
    /// of mapResolution (at least 64). A patch's transfer is unbiased at any
    /// resolution and its noise per iteration changes little with it, while
    /// its cost is mostly the map's; the per-point gather resolves the image
    /// at its own map's resolution (docs/experiments.md).
    int transferMapResolution = 0;
    /// exact: per-pixel fragment lists sorted by depth; painter: the paper's
    /// centroid-sorted id buffer (approximate where patches overlap in depth).
    enum class Engine { Exact, Painter } engine = Engine::Exact;
    /// The exact engine's scratch memory in MiB (0 = 256): at most this much of
    /// fragments and sorted lines at once. A map whose fragments (its area
    /// times the depth complexity) need more is processed a stretch of rows at
    /// a time, with the same image to the bit, a little slower.
    float mapMemory = 0;
    /// true: transfer along +d and -d at once, weight 2π; false: along +d only, 4π.
    bool twoWay = true;
    /// Phong: BSDF and shading normal at each pixel's visible point (item buffer);
    /// PerPatch: one eye radiance per patch, smoothed over the vertices.
    enum class EyeEstimate { Phong, PerPatch } eye = EyeEstimate::Phong;
    /// Where the Phong estimate reads the incoming radiance from (eye_gather.h).
    /// Line: at each visible point, from the map's lines that pass within the
    /// gather radius of it, as a correction of the patch average (the exact
    /// engine; the painter's keeps Patch). Patch: the patch's average I_i,
    /// constant over the patch.
    enum class Gather { Line, Patch } gather = Gather::Line;
    /// The gather radius of the first estimate, in map pixels; it shrinks with
    /// the estimates (gatherRadius()). At 0.5 or less only the nearest line is
    /// read; above, the lines within it (the nearest where none is that close).
    float gatherRadius = 0.5f;
    /// The gather runs in every k-th estimate only, as a correction averaged on
    /// its own (EyeGatherPass). 0 = defaultGatherEvery(): by its cost, which
    /// grows with the pixels, against the iteration's, which grows with the map.
    int gatherEvery = 0;
    /// The gather's passes start at the gatherFrom-th estimate. Before it the
    /// correction would enter with a small weight (gatherShrink) while a pass
    /// costs about a sixth of the time (the Cornell box at 256²: 0.8 of
    /// 3.9 ms per iteration); starting later leaves the correction unbiased,
    /// because every pass estimates the same difference (docs/experiments.md).
    int gatherFrom = 1000;
    /// The image adds the correction's average with weight N/(N + n0), N the
    /// estimates since gatherFrom: early on, the correction's noise would cost more than the
    /// patch bias it removes; the weight tends to 1, so the image converges to
    /// the per-point estimate (docs/algorithms.md). 0 = weight 1 throughout.
    float gatherShrink = 1000;
    /// Item-buffer samples per pixel (jittered, stratified when a square).
    /// Where they stay fixed they are the antialiasing of the image: with 4,
    /// the light's and the blocks' edges keep the relative L1 of the Cornell
    /// box at 256² near 5% whatever the iteration count
    /// (docs/data/direct_light.csv); 16, one per iteration, cost the same per
    /// iteration and lower that floor, and eyeRetraceEvery removes it.
    int eyeSamplesPerPixel = 16;
    /// Every this many estimates, one layer of the item buffer (one sample
    /// per pixel) is traced again at fresh points of the same sub-pixel cells,
    /// the layers in turn; 0 keeps the first points for the whole run. With
    /// 16 fixed points the Cornell box at 256² stopped near 1% relative L1
    /// (mostly at the edges); retracing brings the points a pixel averages
    /// up with the iterations (docs/experiments.md).
    int eyeRetraceEvery = 16;
    /// Final gather (final_gather.h): from estimate `finalGatherFrom` on, in
    /// every k-th estimate, one ray per pixel from its visible point into the
    /// bundles' averaged irradiance, with the shadow emitters' light by a
    /// shadow ray where it lands. Its image enters with weight F/(F + n0)
    /// after F passes, the bundle estimate's with the rest, so the image tends
    /// to the final gather's, whose noise is per pixel and whose bias is only
    /// the patch average of light bounced twice. It lowers the error per
    /// iteration; per second it pays where a pass is cheap against an
    /// iteration (few pixels for the map's lines: the room at 64×48), not on
    /// the Cornell box at 256², where a pass costs three iterations. Auto:
    /// on where defaultFinalGather() says so (docs/experiments.md).
    enum class FinalGatherMode { Auto, On, Off } finalGather = FinalGatherMode::Auto;
    int finalGatherFrom = 1000;
    int finalGatherEvery = 1;
    float finalGatherShrink = 300;
    /// How many of them one iteration evaluates, rotating through the rest in
    /// later iterations (0 = all every iteration). The average over iterations
    /// still weights every sample equally once the iterations are a multiple of
    /// eyeSamplesPerPixel / this; 1 quarters the cost of the image estimate.
    int eyeSamplesPerIteration = 1;
    /// How the light reflected once from the emitters is found (direct_light.h).
    /// Shadow: by shadow rays ("first shot"): next-event estimation with MIS at the
    /// eye's visible points and one shadow ray per patch per iteration; the
    /// bundles carry only the rest. Bundle: the paper's pure method.
    enum class Direct { Shadow, Bundle } direct = Direct::Shadow;
    /// With Direct::Shadow, an emitting material is served by shadow rays when its
    /// area is at most this fraction of the scene's surface area, otherwise by the
    /// bundles (1 = every emitter by shadow rays). Why: a global line's hits are
    /// spread over the surfaces ∝ area, so an emitter with area fraction a is found
    /// by about a share a of the lines; at a ≥ 0.2 (the furnace: a = 1) the free
    /// bundle estimate is nearly as good as a shadow ray and the emitted power is
    /// everywhere, while a small light (Cornell: a ≈ 0.01) needs the shadow rays.
    float shadowAreaFraction = 0.2f;
    /// With Direct::Shadow: the eye's shadow rays run in every k-th estimate
    /// only, averaged on their own. They cost most of an iteration, and the
    /// direct light they find converges faster than the bundles' indirect
    /// light, so fewer of them lower the error per second (docs/experiments.md).
    int eyeDirectEvery = 8;
    /// With Direct::Shadow: diffuse patches send the average of all their
    /// shadow-ray estimates so far, not only this iteration's (DirectAverage).
    bool averageDirect = true;
    /// With Direct::Shadow and averageDirect: the patches' shadow rays run in
    /// every k-th source iteration only; in between the diffuse patches send
    /// their average as it is, the others their last light sample toward the
    /// new ±d (DirectAverage). It stays unbiased (an average of unbiased
    /// estimates whatever their number; a sample drawn independently of d),
    /// and the rays cost a third of an iteration where the map is small
    /// (docs/experiments.md), and half of the sphere-flake's (docs/performance.md).
    int patchDirectEvery = 8;
    /// How the iterations are combined [SK98 §2.1; docs/algorithms.md].
    /// Normal: L_n = Le + T*_n L_{n-1}, the image is the average of the n estimates.
    /// Semi: the radiance carried on is itself the running average,
    ///   L_n = α_n (Le + T*_n L_{n-1}) + (1-α_n) L_{n-1}, α_n = 1/n; it needs the
    ///   complete radiance, which is finite (one value per patch side) only when
    ///   every material is diffuse (semi_iteration.h).
    /// DStep: walks of walkLength iterations; Le enters only at a walk's start,
    ///   together with the last bounce of the previous walk [SK98 eq. 23].
    using Scheme = IterationScheme;
    Scheme scheme = Scheme::Normal;
    /// D of Scheme::DStep (D = 1 is normal iteration).
    int walkLength = 8;

    std::string describe() const;
};

/// The method's parameters, one row per option above that a user may set
/// (CLI flag --NAME, the scene's render block, Python keywords). A new option
/// is a member above and a row here.
inline const OptionTable<BundleOptions>& bundleParameters() {
    using O = BundleOptions;
    static const OptionTable<O> table = {
        choiceOption<O>("engine", &O::engine, {{"exact", O::Engine::Exact}, {"painter", O::Engine::Painter}},
                        "visibility engine: exact fragment lists or the paper's painter's id buffer"),
        choiceOption<O>("transfer", &O::twoWay, {{"two-way", true}, {"one-way", false}},
                        "transfer along +d and -d at once (w = 2π) or along +d only (w = 4π)"),
        numberOption<O>("map-resolution", &O::mapResolution, 0, 8192,
                        "visibility map N x N of the iterations the per-point gather reads (0 = from the patch "
                        "count)"),
        numberOption<O>("transfer-map-resolution", &O::transferMapResolution, 0, 8192,
                        "visibility map of the other iterations, which only the patches read (0 = half of "
                        "map-resolution, at least 64)"),
        numberOption<O>("map-memory", &O::mapMemory, 0, 1e6,
                        "exact engine: MiB of the map's lines at once (0 = 256); a deeper map is processed a "
                        "stretch of rows at a time, with the same image"),
        choiceOption<O>("eye", &O::eye, {{"phong", O::EyeEstimate::Phong}, {"per-patch", O::EyeEstimate::PerPatch}},
                        "image estimate: per pixel (phong) or one radiance per patch"),
        choiceOption<O>("gather", &O::gather, {{"line", O::Gather::Line}, {"patch", O::Gather::Patch}},
                        "incoming light of the image estimate: at each visible point from the map's lines near it "
                        "(line), or the patch's average (patch)"),
        numberOption<O>("gather-radius", &O::gatherRadius, 0, 16,
                        "line gather: radius in map pixels of the first estimate; it shrinks as n^(-1/6)"),
        numberOption<O>("gather-every", &O::gatherEvery, 0, 1000000,
                        "line gather: at the visible points in every K-th iteration only (0: K from the image and "
                        "map sizes, 8 for the Cornell box at 256²)"),
        numberOption<O>("gather-from", &O::gatherFrom, 0, 1000000000,
                        "line gather: from the N-th estimated iteration on"),
        numberOption<O>("gather-shrink", &O::gatherShrink, 0, 1e9,
                        "line gather: its correction enters with weight N/(N+n0) N iterations after gather-from"),
        numberOption<O>("eye-samples", &O::eyeSamplesPerPixel, 1, 256, "item-buffer samples per pixel"),
        numberOption<O>("eye-retrace-every", &O::eyeRetraceEvery, 0, 1000000,
                        "one item-buffer sample per pixel traced again at a fresh sub-pixel point every K "
                        "iterations, in turn (0 = the first points throughout)"),
        choiceOption<O>("final-gather", &O::finalGather,
                        {{"auto", O::FinalGatherMode::Auto}, {"on", O::FinalGatherMode::On},
                         {"off", O::FinalGatherMode::Off}},
                        "one ray per pixel from its visible point into the bundles' averaged light (on), the "
                        "bundle estimate alone (off), or on where a pass is cheap against an iteration (auto)"),
        numberOption<O>("final-gather-from", &O::finalGatherFrom, 0, 1000000000,
                        "final gather: from the N-th estimated iteration on"),
        numberOption<O>("final-gather-every", &O::finalGatherEvery, 1, 1000000,
                        "final gather: in every K-th iteration only"),
        numberOption<O>("final-gather-shrink", &O::finalGatherShrink, 0, 1e9,
                        "final gather: its image enters with weight F/(F+n0) after F passes (0: weight 1)"),
        choiceOption<O>("direct", &O::direct, {{"shadow", O::Direct::Shadow}, {"bundle", O::Direct::Bundle}},
                        "direct light by shadow rays (shadow) or by the bundles alone (bundle, the paper's pure "
                        "method)"),
        numberOption<O>("shadow-area-fraction", &O::shadowAreaFraction, 0, 1,
                        "direct shadow: emitters of at most this share of the surface area get shadow rays, larger "
                        "ones the bundles"),
        numberOption<O>("eye-direct-every", &O::eyeDirectEvery, 1, 1000000,
                        "direct shadow: the eye's shadow rays run in every K-th iteration only"),
        switchOption<O>("average-direct", &O::averageDirect,
                        "direct shadow: diffuse patches send the average of their shadow-ray estimates (on) or "
                        "only this iteration's (off)"),
        numberOption<O>("patch-direct-every", &O::patchDirectEvery, 1, 1000000,
                        "direct shadow, average-direct on: the patches' shadow rays run in every K-th iteration "
                        "only; in between diffuse patches send their average, others their last sample"),
        schemeRow<O>(&O::scheme),
        walkLengthRow<O>(&O::walkLength),
    };
    return table;
}


/// The exact engine's scratch budget in bytes: BundleOptions::mapMemory MiB,
/// or kDefaultMapBytes (visibility_engine.h) where it is 0.
size_t mapMemoryBytes(const BundleOptions& options);

/// N for a scene of `patches` patches: clamp(round(4·√patches), 128, 1024), i.e.
/// 16 map pixels per patch over the map's square (≈ 512 at 16k patches). The
/// square is about 2–4× the projected area of a closed room, and a patch is seen
/// from both sides, so a typical patch is hit by a few lines per iteration.
int defaultMapResolution(size_t patches);

/// transferMapResolution = 0: max(64, N / 2) for the gather's map N.
int defaultTransferMapResolution(int mapResolution);

/// k for gatherEvery = 0: ceil(20 P / N²) in [1, 8] for P pixels and an N×N map.
/// One gather pass costs about 3.5 P/N² of an iteration (76 ns per pixel
/// against 22 ns per map line, docs/performance.md), so it takes at most about
/// a sixth of the time: every 8th iteration for the Cornell box at 256², every
/// iteration for a 64×48 image, whose few pixels are otherwise the noisiest part.
int defaultGatherEvery(size_t pixels, int mapResolution);

/// finalGather = Auto: on when P ≤ 0.1 N² for P pixels and an N×N map. A pass
/// costs about 0.29 µs per pixel and an iteration about 36 ns per map line at
/// 2 threads (bench_bundle, docs/performance.md), so a pass costs about 8 P/N²
/// iterations: at most 0.8 here. The room at 64×48 (P/N² = 0.016) is on, and
/// its error at 60 s fell from 2.5% to 1.2%; the Cornell box at 256² (0.41)
/// is off, where a pass costs three iterations and did not pay.
/// Also on when the patches are coarse for the image, P ≥ 16 per patch: the
/// per-point gather then reads senders whose direct light is averaged over
/// patches many pixels wide, and only the final gather's shadow ray at the
/// sender resolves it. The Cornell box at 256² with 2684 patches (24 pixels
/// each) kept 32×32 blocks of the floor before the short block 1.5–2.3%
/// bright after 64k iterations without it, and none beyond 1% with it; at
/// 10380 patches (6.3 each) no block is beyond 1% without it (docs/experiments.md).
bool defaultFinalGather(size_t pixels, int mapResolution, size_t patches);

/// The method's default tessellation for coarsely modelled scenes: a
/// finite-element method needs patches smaller than the features of the light,
/// and 10k patches is where the Cornell box stops looking faceted.
inline constexpr int kBundleMinimumPatches = 10000;
/// ... and no patch edge longer than this fraction of the scene's bounding
/// diameter: a sender's radiance is one value per patch, and the room's walls,
/// modelled as one patch each, left 5.5% of finite-element bias at 64×48
/// (docs/experiments.md). The Cornell box at 10k patches is far below it.
inline constexpr double kBundleMaxEdgeFraction = 1.0 / 16.0;

/// What the method asks of the scene on top of `options`: kBundleMinimumPatches,
/// kBundleMaxEdgeFraction unless `edgeFractionGiven`, and the contact cut
/// (contact_split.h; a patch average would mix a buried part in).
void prepareBundleScene(LoadOptions& options, bool edgeFractionGiven = false);

/// What the method keeps per patch: radiance L (packed, 8 B) and incoming I
/// (24 B) for ±d (the direct light D is computed into L), the direct light's
/// running average or kept sample (16 B), the normal, area and material, and
/// per-iteration tables (patch_state.h).
inline constexpr double kBundleBytesPerPatch = 104;

/// The memory a render of a scene of `size` will take, the scene's own
/// included (patch state, item buffer, image, visibility map), before anything
/// is made (core/memory.h).
MemoryEstimate estimateBundleMemory(const SceneSize& size, const BundleOptions& options);

/// The ray-bundle integrator. `directions` supplies the global directions
/// (uniformSphere(next2D())); nullptr = the stratified epochs of
/// EpochStrataSequence(settings.seed) (sequences.h). The raster
/// rotation and shift come from a separate Rng(settings.seed, own stream), so
/// that sequence experiments change only the directions (SK98 §6.1).
std::unique_ptr<Integrator> makeBundleIntegrator(const Scene& scene, const RenderSettings& settings,
                                                 const BundleOptions& options = {},
                                                 std::unique_ptr<PointSequence> directions = nullptr);

}  // namespace rb
