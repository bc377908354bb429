// Transport rays per second of --method light and --method lighttrace on the
// Cornell box. One benchmark iteration = one Integrator::iterate() (64 chains,
// ~pixels rays); the "rays/s" counter counts transport rays only (each also
// costs up to one shadow ray to the eye, counted in "eye/s").
#include "rb/scene/loader.h"
#include "rb/transport/light/light.h"

#include <benchmark/benchmark.h>

#include <memory>

namespace {

const rb::Scene& cornell() {
    static std::unique_ptr<rb::Scene> scene = [] {
        rb::LoadOptions load;
        load.width = load.height = 128;
        return rb::loadScene("cornell", load);
    }();
    return *scene;
}

template <bool kSingleRay>
void lightIterations(benchmark::State& state) {
    rb::RenderSettings settings;
    settings.seed = 1;
    auto integrator = kSingleRay ? rb::makeSingleRayIntegrator(cornell(), settings)
                                 : rb::makeLightTracer(cornell(), settings);
    int64_t index = 0;
    for (auto _ : state) integrator->iterate(index++);
    rb::ChainStats stats = rb::lightChainStats(*integrator);
    state.counters["rays/s"] = benchmark::Counter(double(stats.rays), benchmark::Counter::kIsRate);
    state.counters["eye/s"] = benchmark::Counter(double(stats.eyeConnections), benchmark::Counter::kIsRate);
    state.SetLabel(integrator->describe());
}

BENCHMARK(lightIterations<true>)->Name("SingleRay/cornell128")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(lightIterations<false>)->Name("LightTrace/cornell128")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
