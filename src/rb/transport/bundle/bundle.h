#pragma once
// Operator B of stochastic iteration: global ray-bundle transfer, the paper's
// main method [SK98 §5–6; DESIGN §3]. One uniformly random global direction
// per iteration; the radiance of every patch is transferred along it at once
// through a visibility map, reflected into the next direction, and reflected
// toward the eye for the image estimate.

#include "rb/render/integrator.h"
#include "rb/render/settings.h"
#include "rb/sampling/sequence.h"
#include "rb/scene/scene.h"

#include <memory>
#include <string>

namespace rb {

struct BundleOptions {
    /// Visibility map is N×N; 0 = defaultMapResolution(patch count).
    int mapResolution = 0;
    /// exact: per-pixel fragment lists sorted by depth; painter: the paper's
    /// centroid-sorted id buffer (approximate where patches overlap in depth).
    enum class Engine { Exact, Painter } engine = Engine::Exact;
    /// true: transfer along +d and -d at once, weight 2π; false: along +d only, 4π.
    bool twoWay = true;
    /// Phong: BSDF and shading normal at each pixel's visible point (item buffer);
    /// PerPatch: one eye radiance per patch, smoothed over the vertices.
    enum class EyeEstimate { Phong, PerPatch } eye = EyeEstimate::Phong;
    /// Item-buffer samples per pixel (jittered, stratified when a square).
    int eyeSamplesPerPixel = 4;
    /// How many of them one iteration evaluates, rotating through the rest in
    /// later iterations (0 = all every iteration). The average over iterations
    /// still weights every sample equally once the iterations are a multiple of
    /// eyeSamplesPerPixel / this; 1 quarters the cost of the image estimate.
    int eyeSamplesPerIteration = 1;

    std::string describe() const;
};

/// N for a scene of `patches` patches: clamp(round(4·√patches), 128, 1024), i.e.
/// 16 map pixels per patch over the map's square (≈ 512 at 16k patches). The
/// square is about 2–4× the projected area of a closed room, and a patch is seen
/// from both sides, so a typical patch is hit by a few lines per iteration.
int defaultMapResolution(size_t patches);

/// The ray-bundle integrator. `directions` supplies the global directions
/// (uniformSphere(next2D())); nullptr = PcgSequence(settings.seed). The raster
/// rotation and shift come from a separate Rng(settings.seed, own stream), so
/// that sequence experiments change only the directions (DESIGN §4).
std::unique_ptr<Integrator> makeBundleIntegrator(const Scene& scene, const RenderSettings& settings,
                                                 const BundleOptions& options = {},
                                                 std::unique_ptr<PointSequence> directions = nullptr);

}  // namespace rb
