// Path tracer throughput: one benchmark iteration = one pass of one sample per
// pixel over the image. Reports rays/s (closest-hit + shadow, wall clock),
// rays per CPU-second of the whole process, and samples/s.
//
//   bench_path_tracer [--threads=N] [--res=R] [--scene=NAME] [benchmark flags]
#include "rb/scene/loader.h"
#include "rb/transport/path_tracer/path_integrator.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <ctime>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

int gThreads = 2;
int gRes = 256;
std::string gScene = "cornell";

void runPasses(benchmark::State& state, bool nee) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(gThreads));
    auto scene = rb::loadScene(gScene, rb::LoadOptions{.width = gRes, .height = gRes});
    rb::RenderSettings settings;
    settings.method = "path";
    rb::PathTracerOptions options;
    options.nee = nee;
    rb::PathTracer tracer(*scene, settings, options);
    int64_t index = 0;
    // Process CPU time (all threads): on a shared machine, rays per CPU-second is
    // the figure that does not depend on how much of the machine we were given.
    const std::clock_t cpuStart = std::clock();
    for (auto _ : state) tracer.iterate(index++);
    const double cpuSeconds = double(std::clock() - cpuStart) / double(CLOCKS_PER_SEC);
    const double pixels = double(gRes) * double(gRes);
    state.counters["rays/s"] = benchmark::Counter(double(tracer.raysTraced()), benchmark::Counter::kIsRate);
    state.counters["samples/s"] = benchmark::Counter(pixels * double(index), benchmark::Counter::kIsRate);
    state.counters["rays/cpu-s"] = cpuSeconds > 0 ? double(tracer.raysTraced()) / cpuSeconds : 0.0;
    state.counters["rays/sample"] = double(tracer.raysTraced()) / (pixels * double(index));
    state.SetLabel(gScene + " " + std::to_string(gRes) + "^2, " + std::to_string(gThreads) + " threads");
}

void BM_PathTracerPassNee(benchmark::State& state) { runPasses(state, true); }
void BM_PathTracerPassBsdfOnly(benchmark::State& state) { runPasses(state, false); }

BENCHMARK(BM_PathTracerPassNee)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_PathTracerPassBsdfOnly)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    // Our flags first; the rest goes to Google Benchmark.
    std::vector<char*> rest{argv[0]};
    for (int i = 1; i < argc; ++i) {
        if (std::strncmp(argv[i], "--threads=", 10) == 0) gThreads = std::atoi(argv[i] + 10);
        else if (std::strncmp(argv[i], "--res=", 6) == 0) gRes = std::atoi(argv[i] + 6);
        else if (std::strncmp(argv[i], "--scene=", 8) == 0) gScene = argv[i] + 8;
        else rest.push_back(argv[i]);
    }
    int n = int(rest.size());
    benchmark::Initialize(&n, rest.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
