#include "rb/transport/bundle/item_buffer.h"

#include "rb/core/check.h"
#include "rb/sampling/rng.h"
#include "rb/transport/bundle/visibility_engine.h"
#include "rb/sampling/streams.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <vector>

namespace rb {

ItemBuffer ItemBuffer::build(const Scene& scene, int samplesPerPixel, uint64_t seed) {
    RB_CHECK(samplesPerPixel >= 1);
    const Camera& camera = scene.camera();
    ItemBuffer buf;
    buf.width = camera.width();
    buf.height = camera.height();
    buf.samplesPerPixel = samplesPerPixel;
    buf.samples.resize(buf.pixels() * size_t(samplesPerPixel));
    const int strata = int(std::lround(std::sqrt(double(samplesPerPixel))));
    const bool stratified = strata * strata == samplesPerPixel;
    tbb::parallel_for(tbb::blocked_range<int>(0, buf.height, 1), [&](const tbb::blocked_range<int>& r) {
        for (int y = r.begin(); y != r.end(); ++y) {
            Rng rng(seed, streams::itemBufferRow(uint64_t(y)));
            std::vector<uint32_t> stratum(static_cast<size_t>(samplesPerPixel));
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
                    const int c = int(stratum[size_t(s)]);
                    if (stratified)
                        u = {(float(c % strata) + u.x) / float(strata), (float(c / strata) + u.y) / float(strata)};
                    Ray ray = camera.generateRay({float(x) + u.x, float(y) + u.y});
                    ItemSample& out = buf.samples[size_t(s) * buf.pixels() + pixel];
                    out = {kNoPatch, {0, 0, 1}, -ray.d, {0, 0}, 0.0f};
                    if (std::optional<Hit> hit = scene.rays().intersect(ray)) {
                        out.patch = hit->patch;
                        out.bary = hit->bary;
                        out.normal = scene.patch(hit->patch).shadingNormal(hit->bary);
                        out.cosEye = dot(out.normal, out.toEye);
                    }
                }
            }
        }
    }, tbb::simple_partitioner());
    return buf;
}

}  // namespace rb
