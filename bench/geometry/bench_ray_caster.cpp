// Embree through RayCaster, one ray at a time against the batched queries,
// on the sphere-flake (57k patches) at 512²: the camera rays of the item
// buffer (coherent), and shadow rays from their visible points to a point on
// the lights (coherent in pixel order, as the eye's direct light casts them)
// or in shuffled order (incoherent). One thread; counter: rays per second.
//   bench_ray_caster --benchmark_filter=Camera

#include "rb/scene/emitters.h"
#include "rb/scene/loader.h"
#include "rb/sampling/rng.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <vector>

namespace rb {
namespace {

struct Rays {
    std::unique_ptr<Scene> scene;
    std::vector<Ray> camera, shadow, shuffled;
};

const Rays& flakeRays() {
    static Rays r = [] {
        Rays out;
        LoadOptions lo;
        lo.width = lo.height = 512;
        out.scene = loadScene("flake", lo);
        const Scene& s = *out.scene;
        EmitterSampler lights(s.patches(), s.materials());
        Rng rng(1);
        for (int y = 0; y < 512; ++y)
            for (int x = 0; x < 512; ++x) {
                Ray ray = s.camera().generateRay({float(x) + 0.5f, float(y) + 0.5f});
                out.camera.push_back(ray);
                std::optional<Hit> hit = s.rays().intersect(ray);
                if (!hit) continue;
                const Patch& p = s.patch(hit->patch);
                const Vec3 at = p.point(hit->bary);
                EmitterConnection e = connectToEmitter(lights, at, rng);
                if (e.valid()) out.shadow.push_back(spawnRayTo(at, p.ng, e.sample.p, e.sample.n));
            }
        out.shuffled = out.shadow;
        for (size_t i = out.shuffled.size(); i > 1; --i) std::swap(out.shuffled[i - 1], out.shuffled[rng.nextBelow(uint32_t(i))]);
        return out;
    }();
    return r;
}

enum Query { kSingle, kIncoherent, kCoherent };

void run(benchmark::State& state, const std::vector<Ray>& rays, bool closest) {
    const RayCaster& caster = flakeRays().scene->rays();
    const auto query = Query(state.range(0));
    std::vector<std::optional<Hit>> hits(rays.size());
    std::vector<uint8_t> blocked(rays.size());
    const auto coherence = query == kCoherent ? RayCaster::Coherence::Coherent : RayCaster::Coherence::Incoherent;
    for (auto _ : state) {
        if (query == kSingle) {
            for (size_t i = 0; i < rays.size(); ++i) {
                if (closest) hits[i] = caster.intersect(rays[i]);
                else blocked[i] = caster.occluded(rays[i]);
            }
        } else if (closest) {
            caster.intersect(rays, hits, coherence);
        } else {
            caster.occluded(rays, blocked, coherence);
        }
        benchmark::DoNotOptimize(hits.data());
        benchmark::DoNotOptimize(blocked.data());
    }
    state.counters["rays/s"] =
        benchmark::Counter(double(rays.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_CameraRays(benchmark::State& state) { run(state, flakeRays().camera, true); }
void BM_ShadowRays(benchmark::State& state) { run(state, flakeRays().shadow, false); }
void BM_ShadowRaysShuffled(benchmark::State& state) { run(state, flakeRays().shuffled, false); }

// Arg: 0 one ray at a time, 1 a batch marked incoherent, 2 a batch marked coherent.
BENCHMARK(BM_CameraRays)->ArgName("query")->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadowRays)->ArgName("query")->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadowRaysShuffled)->ArgName("query")->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace rb

BENCHMARK_MAIN();
