#include "rb/transport/path_tracer/path_tracer.h"

#include "rb/core/check.h"
#include "rb/sampling/rng.h"
#include "rb/transport/path_tracer/path_integrator.h"
#include "rb/transport/path_tracer/path_kernel.h"
#include "rb/sampling/streams.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <sstream>

namespace rb {

std::string PathTracerOptions::describe() const {
    std::ostringstream os;
    os << "maxDepth=" << maxDepth << (maxDepth == 0 ? " (unlimited, RR)" : "") << " rrStartDepth=" << rrStartDepth
       << " nee=" << (nee ? "on" : "off");
    return os.str();
}

PathTracer::PathTracer(const Scene& scene, const RenderSettings& settings, const PathTracerOptions& options)
    : m_scene(scene), m_options(options), m_seed(settings.seed) {
    RB_CHECK(m_options.maxDepth >= 0 && m_options.rrStartDepth >= 0);
    m_width = scene.camera().width();
    m_height = scene.camera().height();
    m_tilesX = (m_width + kTileSize - 1) / kTileSize;
    m_tilesY = (m_height + kTileSize - 1) / kTileSize;
    m_image = ImageSum(size_t(m_width) * size_t(m_height));
    m_tileRays.assign(size_t(m_tilesX) * size_t(m_tilesY), 0);
}

void PathTracer::iterate(int64_t index) {
    RB_CHECK(index >= 0);
    const int numTiles = m_tilesX * m_tilesY;
    const Camera& camera = m_scene.camera();
    // Fixed tiles with simple_partitioner: a tile's pixels are always computed by
    // one task from the stream (seed, index·numTiles + tile), whatever the thread
    // count, and each tile writes only its own pixels, so no reduction is needed.
    tbb::parallel_for(
        tbb::blocked_range<int>(0, numTiles, 1),
        [&](const tbb::blocked_range<int>& range) {
            for (int tile = range.begin(); tile != range.end(); ++tile) {
                Rng rng(m_seed, streams::pathTile(uint64_t(index), uint64_t(numTiles), uint64_t(tile)));
                PathStats stats;
                const int x0 = (tile % m_tilesX) * kTileSize, y0 = (tile / m_tilesX) * kTileSize;
                const int x1 = std::min(x0 + kTileSize, m_width), y1 = std::min(y0 + kTileSize, m_height);
                for (int y = y0; y < y1; ++y) {
                    for (int x = x0; x < x1; ++x) {
                        // Box filter: a uniform point in the pixel.
                        Vec2 u = rng.next2D();
                        Ray ray = camera.generateRay(Vec2(float(x) + u.x, float(y) + u.y));
                        Rgb L = estimateRadiance(m_scene, ray, m_options, rng, stats);
                        // A NaN or Inf radiance is a bug in a BSDF or here, never input.
                        RB_CHECK(L.isFinite());
                        double* s = &m_image.sums[3 * (size_t(y) * size_t(m_width) + size_t(x))];
                        s[0] += double(L.r);
                        s[1] += double(L.g);
                        s[2] += double(L.b);
                    }
                }
                m_tileRays[size_t(tile)] = stats.rays;
            }
        },
        tbb::simple_partitioner());
    for (uint64_t r : m_tileRays) m_rays += r;
    ++m_image.count;
}

Film PathTracer::image() const {
    if (m_image.count == 0) return Film(m_width, m_height);
    return weightedImage(m_width, m_height, {{&m_image, 1.0 / double(m_image.count)}});
}

void PathTracer::saveState(StateWriter& out) const {
    out.state("image", m_image);
    out.value("rays", m_rays);
}

void PathTracer::loadState(StateReader& in) {
    in.state("image", m_image);
    m_rays = in.value<uint64_t>("rays");
}

std::string PathTracer::describe() const {
    std::ostringstream os;
    os << "path tracer: BSDF sampling" << (m_options.nee ? " + NEE, MIS power heuristic" : " only") << ", "
       << m_options.describe() << " safetyDepth=" << kSafetyDepth << " seed=" << m_seed << " tile=" << kTileSize
       << " filter=box " << m_width << "x" << m_height;
    return os.str();
}

std::unique_ptr<Integrator> makePathTracer(const Scene& scene, const RenderSettings& settings,
                                           const PathTracerOptions& options) {
    return std::make_unique<PathTracer>(scene, settings, options);
}

}  // namespace rb
