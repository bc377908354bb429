#pragma once
// The path tracer as an Integrator: one sample per pixel per iteration over
// fixed tiles, so the image is bit-identical for any thread count.

#include "rb/render/integrator.h"
#include "rb/render/settings.h"
#include "rb/scene/scene.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <cstdint>
#include <vector>

namespace rb {

class PathTracer final : public Integrator {
public:
    /// Tile edge in pixels. Tiles, not threads, own RNG streams.
    static constexpr int kTileSize = 16;

    PathTracer(const Scene& scene, const RenderSettings& settings, const PathTracerOptions& options);

    void iterate(int64_t index) override;
    Film image() const override;
    std::vector<const ImageSum*> imageSums() const override { return {&m_image}; }
    /// Samples per pixel (the path tracer has no burn-in).
    int64_t estimateCount() const override { return m_image.count; }
    std::string unitName() const override { return "spp"; }
    std::string describe() const override;
    /// The sums and the ray count: iteration i draws from streams of (seed, i) alone.
    void saveState(StateWriter& out) const override;
    void loadState(StateReader& in) override;

    /// Iterations (samples per pixel) folded into the image so far.
    int64_t samplesPerPixel() const { return m_image.count; }
    /// Rays traced so far (closest-hit and shadow), for throughput figures.
    uint64_t raysTraced() const { return m_rays; }
    const PathTracerOptions& options() const { return m_options; }

private:
    const Scene& m_scene;
    PathTracerOptions m_options;
    uint64_t m_seed;
    int m_width, m_height;
    int m_tilesX, m_tilesY;
    ImageSum m_image;                   // the samples' sums; count = samples per pixel
    std::vector<uint64_t> m_tileRays;   // per tile, for the current iteration
    uint64_t m_rays = 0;
};

}  // namespace rb
