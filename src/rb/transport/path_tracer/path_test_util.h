#pragma once
// Helpers shared by the path tracer's statistical tests.

#include "rb/image/film.h"
#include "rb/render/settings.h"
#include "rb/scene/scene.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include "rb/testing/statistics.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rb::test {

/// Renders `spp` samples per pixel with the given seed.
inline Film renderPath(const Scene& scene, uint64_t seed, int spp, const PathTracerOptions& options = {}) {
    RenderSettings settings;
    settings.method = "path";
    settings.seed = seed;
    settings.iterations = spp;
    auto integrator = makePathTracer(scene, settings, options);
    for (int i = 0; i < spp; ++i) integrator->iterate(i);
    return integrator->image();
}

/// Per-channel mean over all pixels, in double (channel 3: the channel average).
inline std::array<double, 4> channelMeans(const Film& film) {
    std::array<double, 4> m{};
    for (const Rgb& c : film.pixels())
        for (int k = 0; k < 3; ++k) m[size_t(k)] += double(c[k]);
    for (int k = 0; k < 3; ++k) m[size_t(k)] /= double(film.size());
    m[3] = (m[0] + m[1] + m[2]) / 3.0;
    return m;
}

}  // namespace rb::test
