#include "rb/transport/bundle/item_buffer.h"

#include "rb/core/check.h"
#include "rb/sampling/rng.h"
#include "rb/transport/bundle/visibility_engine.h"
#include "rb/sampling/streams.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace rb {

namespace {
int gridSide(int samplesPerPixel) {
    const int k = int(std::lround(std::sqrt(double(samplesPerPixel))));
    return k * k == samplesPerPixel ? k : 1;
}

/// The camera ray of pixel (x, y) at offset u of cell c of the k×k grid.
Ray cameraRay(const Scene& scene, int x, int y, int k, int c, Vec2 u) {
    u = {(float(c % k) + u.x) / float(k), (float(c / k) + u.y) / float(k)};
    return scene.camera().generateRay({float(x) + u.x, float(y) + u.y});
}

/// Writes the sample field by field in place: built whole in a temporary and
/// copied, the copy's wide loads waited on the narrow stores just made
/// (store-to-load forwarding), a fifth of a retrace's own time (not Embree's).
void setSample(ItemSample& out, const Scene& scene, const Ray& ray, const std::optional<Hit>& hit) {
    out.toEye = -ray.d;
    if (hit) {
        out.patch = hit->patch;
        out.bary = hit->bary;
        out.normal = scene.patch(hit->patch).shadingNormal(hit->bary);
    } else {
        out.patch = kNoPatch;
        out.bary = {0, 0};
        out.normal = {0, 0, 1};
    }
}

/// The camera rays of a row's samples (build) or of a band of rows (retrace)
/// traced together: neighbouring pixels' rays are coherent, and Embree's
/// packets trace them 2.4 times as fast as one at a time (bench_ray_caster)
/// with the same hits.
struct RowTracer {
    std::vector<Ray> rays;
    std::vector<std::optional<Hit>> hits;
    void trace(const Scene& scene) {
        hits.resize(rays.size());
        scene.rays().intersect(rays, hits, RayCaster::Coherence::Coherent);
    }
};
}  // namespace

ItemBuffer ItemBuffer::build(const Scene& scene, int samplesPerPixel, uint64_t seed) {
    RB_CHECK(samplesPerPixel >= 1 && samplesPerPixel <= 256);
    const Camera& camera = scene.camera();
    ItemBuffer buf;
    buf.width = camera.width();
    buf.height = camera.height();
    buf.samplesPerPixel = samplesPerPixel;
    buf.samples.resize(buf.pixels() * size_t(samplesPerPixel));
    buf.strata.resize(buf.samples.size());
    const int k = gridSide(samplesPerPixel);
    tbb::parallel_for(tbb::blocked_range<int>(0, buf.height, 1), [&](const tbb::blocked_range<int>& r) {
        RowTracer row;
        for (int y = r.begin(); y != r.end(); ++y) {
            Rng rng(seed, streams::itemBufferRow(uint64_t(y)));
            std::vector<uint32_t> stratum(static_cast<size_t>(samplesPerPixel));
            row.rays.resize(size_t(buf.width) * size_t(samplesPerPixel));  // assigned below, as retrace() does
            for (int x = 0; x < buf.width; ++x) {
                size_t pixel = size_t(y) * size_t(buf.width) + size_t(x);
                // Layer s holds a random stratum of each pixel, not the same one
                // everywhere: estimates rotate through the layers, and after a
                // partial cycle the layers visited once more must not be the
                // same sub-pixel rows in every pixel, which on an edge between a
                // lit and a dark face biases the pixel toward one of them.
                randomPermutation(stratum, rng);
                for (int s = 0; s < samplesPerPixel; ++s) {
                    Vec2 u = rng.next2D();
                    const int c = k > 1 ? int(stratum[size_t(s)]) : 0;
                    row.rays[size_t(x) * size_t(samplesPerPixel) + size_t(s)] = cameraRay(scene, x, y, k, c, u);
                    buf.strata[size_t(s) * buf.pixels() + pixel] = uint8_t(c);
                }
            }
            row.trace(scene);
            for (int x = 0; x < buf.width; ++x)
                for (int s = 0; s < samplesPerPixel; ++s) {
                    const size_t i = size_t(x) * size_t(samplesPerPixel) + size_t(s);
                    const size_t at = size_t(s) * buf.pixels() + size_t(y) * size_t(buf.width) + size_t(x);
                    setSample(buf.samples[at], scene, row.rays[i], row.hits[i]);
                }
        }
    }, tbb::simple_partitioner());
    return buf;
}

void ItemBuffer::retrace(const Scene& scene, int layer, uint64_t retrace, uint64_t seed) {
    RB_CHECK(layer >= 0 && layer < samplesPerPixel);
    const int k = gridSide(samplesPerPixel);
    const size_t first = size_t(layer) * pixels();
    // A task traces a band of kTileSide rows, its rays in tiles of
    // kTileSide × kTileSide pixels: Embree's coherent streams form packets
    // of consecutive rays, and a square's rays stay closer together than a
    // row's. Each row keeps its own random stream, in x order.
    constexpr int kTileSide = 4;
    tbb::parallel_for(tbb::blocked_range<int>(0, (height + kTileSide - 1) / kTileSide, 1),
                      [&](const tbb::blocked_range<int>& r) {
        RowTracer band;
        for (int b = r.begin(); b != r.end(); ++b) {
            const int y0 = b * kTileSide, rows = std::min(kTileSide, height - y0);
            // Ray of (x, y0 + j): the tiles before x's, then rows of its tile.
            const auto at = [&](int x, int j) {
                const int x0 = x - x % kTileSide, across = std::min(kTileSide, width - x0);
                return size_t(x0) * size_t(rows) + size_t(j * across + (x - x0));
            };
            // Assigned, not pushed: push_back's reference put each ray in a
            // temporary first (the same stall as setSample's).
            band.rays.resize(size_t(width) * size_t(rows));
            for (int j = 0; j < rows; ++j) {
                Rng rng(seed, streams::itemBufferRetrace(retrace, uint64_t(y0 + j)));
                const size_t rowStart = first + size_t(y0 + j) * size_t(width);
                for (int x = 0; x < width; ++x)
                    band.rays[at(x, j)] = cameraRay(scene, x, y0 + j, k, strata[rowStart + size_t(x)], rng.next2D());
            }
            band.trace(scene);
            for (int j = 0; j < rows; ++j) {
                const size_t rowStart = first + size_t(y0 + j) * size_t(width);
                for (int x = 0; x < width; ++x)
                    setSample(samples[rowStart + size_t(x)], scene, band.rays[at(x, j)], band.hits[at(x, j)]);
            }
        }
    }, tbb::simple_partitioner());
}

}  // namespace rb
