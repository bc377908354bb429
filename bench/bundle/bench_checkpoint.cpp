// Writing and reading a ray-bundle checkpoint (render/checkpoint.h) of the
// Cornell box as `raybundle render cornell` runs it (512² image, the method's
// tessellation and contact cut), at its default 10k patches and at 100k:
//   bench_checkpoint --benchmark_min_time=2
// Counters: the file's size in MB. The file goes to the system's temporary
// folder (a page-cache write: what a checkpoint costs the render, not the disk).

#include "rb/render/checkpoint.h"
#include "rb/scene/loader.h"
#include "rb/scene/scene_hash.h"
#include "rb/transport/bundle/bundle.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <map>
#include <memory>

namespace rb {
namespace {

struct Run {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Integrator> integrator;
    CheckpointInfo info;
};

/// The box after 10 iterations, built once per patch count.
Run& cornell(int patches) {
    static std::map<int, Run> runs;
    Run& r = runs[patches];
    if (!r.scene) {
        LoadOptions lo;
        lo.targetPatches = patches;
        prepareBundleScene(lo);
        r.scene = loadScene("cornell", lo);
        r.integrator = makeBundleIntegrator(*r.scene, RenderSettings{});
        for (int i = 0; i < 10; ++i) r.integrator->iterate(i);
        r.info = {sceneHashHex(*r.scene), {}, 10, 1.0};
    }
    return r;
}

std::string file() { return (std::filesystem::temp_directory_path() / "rb_bench_checkpoint.rbck").string(); }

/// Args: target patches.
void BM_CheckpointWrite(benchmark::State& state) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    Run& r = cornell(int(state.range(0)));
    for (auto _ : state) writeCheckpoint(file(), r.info, *r.integrator);
    state.counters["patches"] = double(r.scene->patches().size());
    state.counters["MB"] = double(std::filesystem::file_size(file())) / 1e6;
}

/// Reading, checking and loading into a fresh integrator (its construction not timed).
void BM_CheckpointRead(benchmark::State& state) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    Run& r = cornell(int(state.range(0)));
    writeCheckpoint(file(), r.info, *r.integrator);
    auto fresh = makeBundleIntegrator(*r.scene, RenderSettings{});
    for (auto _ : state) Checkpoint(file()).restore(*fresh);
    state.counters["MB"] = double(std::filesystem::file_size(file())) / 1e6;
    std::filesystem::remove(file());
}

BENCHMARK(BM_CheckpointWrite)->ArgName("patches")->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CheckpointRead)->ArgName("patches")->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace rb

BENCHMARK_MAIN();
