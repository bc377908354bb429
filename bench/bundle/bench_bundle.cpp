// One ray-bundle iteration (transfer, image estimate, reflection) on the
// tessellated Cornell box, 512² map and 512² image, per engine and thread count.
//   bench_bundle --benchmark_filter='scheme:[12]'   (the iteration schemes only)
// Counters: ms per phase per iteration, iterations/s (wall clock), bytes per
// patch of the iteration state and static data (B/patch) and of the state
// alone (stateB/patch).

#include "rb/scene/loader.h"
#include "rb/transport/bundle/bundle_iteration.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <map>
#include <string>
#include <tuple>
#include <memory>

namespace rb {
namespace {

/// A built-in scene at an image resolution, tessellated as `raybundle render`
/// tessellates it for the method (prepareBundleScene); patches 0 = the
/// method's own minimum.
const Scene& builtin(const std::string& name, int patches, int resolution) {
    static std::map<std::tuple<std::string, int, int>, std::unique_ptr<Scene>> cache;
    auto& s = cache[{name, patches, resolution}];
    if (!s) {
        LoadOptions lo;
        lo.targetPatches = patches;
        lo.width = lo.height = resolution;
        prepareBundleScene(lo);
        s = loadScene(name, lo);
    }
    return *s;
}

const Scene& cornell(int patches, int resolution = 512) { return builtin("cornell", patches, resolution); }

void report(benchmark::State& state, const BundleIteration& it, int64_t n);

/// Times state's iterations of one chain, after 3 that warm the buffers.
void measure(benchmark::State& state, const Scene& scene, const RenderSettings& settings,
             const BundleOptions& options) {
    BundleIteration it(scene, settings, options);
    for (int i = 0; i < 3; ++i) it.step(true);
    it.resetTimes();
    int64_t n = 0;
    for (auto _ : state) {
        it.step(true);
        ++n;
    }
    report(state, it, n);
}

/// Args: target patches, threads, engine (0 exact, 1 painter), eye samples per iteration (0 = all 4),
/// direct light (0 shadow rays, the default; 1 bundles only), iteration scheme (0 normal, 1 semi,
/// 2 dstep with D = 8).
void BM_BundleIteration(benchmark::State& state) {
    const Scene& scene = cornell(int(state.range(0)));
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(1)));
    RenderSettings settings;
    BundleOptions options;
    options.mapResolution = 512;
    options.engine = state.range(2) == 0 ? BundleOptions::Engine::Exact : BundleOptions::Engine::Painter;
    options.eyeSamplesPerIteration = int(state.range(3));
    options.direct = state.range(4) == 0 ? BundleOptions::Direct::Shadow : BundleOptions::Direct::Bundle;
    const BundleOptions::Scheme schemes[] = {BundleOptions::Scheme::Normal, BundleOptions::Scheme::Semi,
                                             BundleOptions::Scheme::DStep};
    options.scheme = schemes[state.range(5)];
    options.walkLength = 8;
    measure(state, scene, settings, options);
}

/// The Cornell box as `raybundle render cornell --resolution 256x256` runs it
/// (10k patches, its own map resolution, 2 threads). Args: gather (0 line, the
/// default; 1 patch), eye direct light every K-th iteration, final gather (0
/// off; 1 in every iteration, as the default runs from the 1000th estimate on),
/// oneMap (1: the defaults before the transfer map and patch-direct-every: one
/// map for every iteration, the patches' shadow rays in every one).
void BM_DefaultCornell256(benchmark::State& state) {
    const Scene& scene = cornell(10000, 256);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    RenderSettings settings;
    BundleOptions options;
    options.gather = state.range(0) == 0 ? BundleOptions::Gather::Line : BundleOptions::Gather::Patch;
    options.gatherFrom = 0;  // the gather's passes as they run after the default's 1000th estimate
    options.eyeDirectEvery = int(state.range(1));
    options.finalGather = state.range(2) == 1 ? BundleOptions::FinalGatherMode::On : BundleOptions::FinalGatherMode::Off;
    options.finalGatherFrom = 0;
    if (state.range(3) == 1) {
        options.transferMapResolution = defaultMapResolution(scene.patches().size());
        options.patchDirectEvery = 1;
    }
    measure(state, scene, settings, options);
}

/// The paper's sphere-flake (57k patches, gold conductors on a Phong floor) as
/// `raybundle render flake --map-resolution 512 --resolution 512x512` runs it
/// (issue 13's goal 1). Args: threads, direct light (0 shadow rays, the
/// default; 1 bundles only, the pure method), gather (1: its passes as they
/// run after the default's 1000th estimate; 0: as before it, when the CLI's
/// rate line of a shorter run is measured).
void BM_SphereFlake(benchmark::State& state) {
    const Scene& scene = builtin("flake", 0, 512);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
    RenderSettings settings;
    BundleOptions options;
    options.mapResolution = 512;
    options.direct = state.range(1) == 0 ? BundleOptions::Direct::Shadow : BundleOptions::Direct::Bundle;
    if (state.range(2) == 1) options.gatherFrom = 0;
    measure(state, scene, settings, options);
}

/// The exact engine's scratch budget (BundleOptions::mapMemory): 50k
/// patches, 512² map, the pure method (the transfer's share is largest).
/// Args: budget in KiB (0 = the default: the map at once), threads. The
/// image is the same whatever the budget.
void BM_MapStretches(benchmark::State& state) {
    const Scene& scene = cornell(50000);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(1)));
    RenderSettings settings;
    BundleOptions options;
    options.mapResolution = 512;
    options.direct = BundleOptions::Direct::Bundle;
    options.mapMemory = float(double(state.range(0)) / 1024.0);
    measure(state, scene, settings, options);
}

/// Issue 13's goal 2: the Cornell box at 10k, 100k and 1M patches as
/// `raybundle render cornell --patches P --map-resolution 1024 --resolution
/// 256x256` runs it, 2 threads (the final gather on, as Auto turns it on for
/// this image, but before its first pass at estimate 1000). Args: patches,
/// direct light (0 shadow rays, the default; 1 the pure method).
void BM_CornellScale(benchmark::State& state) {
    const Scene& scene = cornell(int(state.range(0)), 256);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    RenderSettings settings;
    BundleOptions options;
    options.mapResolution = 1024;
    options.direct = state.range(1) == 0 ? BundleOptions::Direct::Shadow : BundleOptions::Direct::Bundle;
    measure(state, scene, settings, options);
}

void report(benchmark::State& state, const BundleIteration& it, int64_t n) {
    const PhaseTimes& t = it.times();
    state.counters["patches"] = double(it.geometry().size());
    state.counters["raster_ms"] = 1e3 * t.raster / double(n);
    state.counters["transfer_ms"] = 1e3 * t.transfer / double(n);
    state.counters["reflect_ms"] = 1e3 * t.reflection / double(n);
    state.counters["image_ms"] = 1e3 * t.image / double(n);
    state.counters["direct_ms"] = 1e3 * t.direct / double(n);
    state.counters["it/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
    state.counters["B/patch"] = it.bytesPerPatch();
    state.counters["stateB/patch"] = it.stateBytesPerPatch();
    state.counters["scratchMB"] = double(it.engineScratchBytes()) / 1e6;
    state.counters["stretches"] = double(it.mapStretches());  // the last iteration's
}

BENCHMARK(BM_DefaultCornell256)
    ->ArgNames({"patchGather", "directEvery", "finalGather", "oneMap"})
    ->ArgsProduct({{0, 1}, {1, 8}, {0, 1}, {0}})
    ->Args({0, 8, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

BENCHMARK(BM_BundleIteration)
    ->ArgNames({"patches", "threads", "painter", "eyeSpi", "pureBundle", "scheme"})
    ->ArgsProduct({{10000, 50000}, {1, 2}, {0, 1}, {1}, {0, 1}, {0}})
    ->Args({50000, 2, 0, 0, 0, 0})
    ->ArgsProduct({{50000}, {2}, {0}, {1}, {0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

BENCHMARK(BM_SphereFlake)
    ->ArgNames({"threads", "pureBundle", "gather"})
    ->ArgsProduct({{1, 2}, {0, 1}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

BENCHMARK(BM_CornellScale)
    ->ArgNames({"patches", "pureBundle"})
    ->ArgsProduct({{10000, 100000, 1000000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

BENCHMARK(BM_MapStretches)
    ->ArgNames({"mapKiB", "threads"})
    ->ArgsProduct({{0, 32768, 8192, 1024, 128}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

}  // namespace
}  // namespace rb

BENCHMARK_MAIN();
