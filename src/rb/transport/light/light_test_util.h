#pragma once
// Helpers shared by the light module's statistical tests.

#include "rb/image/film.h"
#include "rb/render/settings.h"
#include "rb/scene/scene.h"
#include "rb/transport/light/light.h"

#include "rb/testing/statistics.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace rb::test {

enum class LightMethod { SingleRay, LightTrace };

inline std::unique_ptr<Integrator> makeLight(LightMethod method, const Scene& scene, uint64_t seed,
                                             const LightOptions& options, int64_t burnIn = 0) {
    RenderSettings settings;
    settings.method = method == LightMethod::SingleRay ? "light" : "lighttrace";
    settings.seed = seed;
    settings.burnIn = burnIn;
    return method == LightMethod::SingleRay ? makeSingleRayIntegrator(scene, settings, options)
                                            : makeLightTracer(scene, settings, options);
}

/// Runs `iterations` iterations and returns the image.
inline Film renderLight(LightMethod method, const Scene& scene, uint64_t seed, const LightOptions& options,
                        int iterations) {
    auto integrator = makeLight(method, scene, seed, options);
    for (int i = 0; i < iterations; ++i) integrator->iterate(i);
    return integrator->image();
}

/// Channel-average mean over the pixels where `select(x, y)` holds.
inline double regionMean(const Film& film, const std::function<bool(int, int)>& select) {
    double sum = 0;
    int64_t n = 0;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x)
            if (select(x, y)) {
                sum += double(film.at(x, y).average());
                ++n;
            }
    return n ? sum / double(n) : 0.0;
}

}  // namespace rb::test
