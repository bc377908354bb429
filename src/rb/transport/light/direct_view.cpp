#include "rb/transport/light/direct_view.h"

#include "rb/sampling/rng.h"
#include "rb/sampling/streams.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <cmath>

namespace rb {

namespace {

Rgb radianceSeen(const Scene& scene, const Ray& ray) {
    std::optional<Hit> hit = scene.rays().intersect(ray);
    if (!hit) return scene.environment();
    return scene.emitted(hit->patch, -ray.d);
}

}  // namespace

namespace {

/// Mean of Le over n = strata² jittered samples in pixel (x, y), one stream per pixel and pass.
Rgb pixelMean(const Scene& scene, int x, int y, int strata, uint64_t seed, uint64_t stream) {
    const Camera& camera = scene.camera();
    Rng rng(seed, stream);
    double sum[3] = {0, 0, 0};
    for (int s = 0; s < strata * strata; ++s) {
        Vec2 u = rng.next2D();
        u = Vec2((float(s % strata) + u.x) / float(strata), (float(s / strata) + u.y) / float(strata));
        Rgb L = radianceSeen(scene, camera.generateRay(Vec2(float(x) + u.x, float(y) + u.y)));
        for (int c = 0; c < 3; ++c) sum[c] += double(L[c]);
    }
    double inv = 1.0 / double(strata * strata);
    return Rgb(float(sum[0] * inv), float(sum[1] * inv), float(sum[2] * inv));
}

/// Rows [0, height) in parallel; every pixel has its own stream, so chunking cannot matter.
template <class F>
void forEachPixel(int width, int height, const F& f) {
    tbb::parallel_for(tbb::blocked_range<int>(0, height, 1), [&](const tbb::blocked_range<int>& rows) {
        for (int y = rows.begin(); y < rows.end(); ++y)
            for (int x = 0; x < width; ++x) f(x, y);
    }, tbb::simple_partitioner());
}

}  // namespace

Film directView(const Scene& scene, uint64_t seed, int samplesPerPixel) {
    const Camera& camera = scene.camera();
    const int width = camera.width(), height = camera.height();
    const uint64_t pixels = uint64_t(width) * uint64_t(height);
    const int strata = std::max(1, int(std::sqrt(double(std::max(samplesPerPixel, 1)))));
    Film coarse(width, height);
    forEachPixel(width, height, [&](int x, int y) {
        coarse.at(x, y) = pixelMean(scene, x, y, strata, seed, streams::directView(uint64_t(y) * uint64_t(width) + uint64_t(x)));
    });
    // Emitter edges: an emitter is ~100x brighter than what it borders, so a thin
    // sliver of it that the coarse strata miss is a large error in M·Le, which is
    // the same in every iteration and so never averages out. Pixels whose 3x3
    // neighbourhood is not uniform are re-estimated with kEdgeStrata² strata.
    Film film = coarse;
    forEachPixel(width, height, [&](int x, int y) {
        const Rgb& c = coarse.at(x, y);
        bool uniform = true;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                int nx = x + dx, ny = y + dy;
                if (nx >= 0 && ny >= 0 && nx < width && ny < height && !(coarse.at(nx, ny) == c)) uniform = false;
            }
        if (!uniform)
            film.at(x, y) = pixelMean(scene, x, y, kEdgeStrata, seed,
                                      streams::directView(pixels + uint64_t(y) * uint64_t(width) + uint64_t(x)));
    });
    return film;
}

}  // namespace rb
