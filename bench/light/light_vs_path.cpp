// Error against wall time on the Cornell box: --method light, --method
// lighttrace and the path tracer, each measured against one long path-traced
// reference (relative L1, the paper's error measure). Writes CSV:
//   method,iterations,seconds,transport_rays,rel_l1
// Usage: light_vs_path OUT.csv [resolution=64] [referenceSpp=2048] [secondsPerMethod=20] [threads=0]
// The reference is cached as OUT.csv.reference-<res>-<spp>.exr next to the CSV.
#include "rb/image/image_io.h"
#include "rb/scene/loader.h"
#include "rb/transport/light/light.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <string>

namespace {

using Clock = std::chrono::steady_clock;

rb::Film reference(const rb::Scene& scene, int spp, const std::string& cache) {
    if (std::filesystem::exists(cache)) return rb::readImage(cache);
    rb::RenderSettings settings;
    settings.seed = 12345;
    auto pt = rb::makePathTracer(scene, settings);
    auto t0 = Clock::now();
    for (int i = 0; i < spp; ++i) pt->iterate(i);
    std::fprintf(stderr, "reference: %d spp in %.1f s\n", spp,
                 std::chrono::duration<double>(Clock::now() - t0).count());
    rb::Film film = pt->image();
    rb::writeExr(cache, film);
    return film;
}

/// Runs one method, recording the error at roughly doubling times (image
/// assembly and the error computation are not counted as render time).
void measure(std::ostream& csv, const std::string& name, rb::Integrator& integrator, const rb::Film& ref,
             double seconds, const std::function<int64_t()>& rays) {
    double elapsed = 0, nextReport = 0.05;
    for (int64_t i = 0; elapsed < seconds; ++i) {
        auto t0 = Clock::now();
        integrator.iterate(i);
        elapsed += std::chrono::duration<double>(Clock::now() - t0).count();
        if (elapsed >= nextReport || elapsed >= seconds) {
            double err = rb::compareImages(integrator.image(), ref).relativeL1;
            csv << name << ',' << i + 1 << ',' << elapsed << ',' << rays() << ',' << err << '\n';
            std::fprintf(stderr, "%-10s it=%-7lld t=%7.2fs L1=%.4f\n", name.c_str(), static_cast<long long>(i + 1),
                         elapsed, err);
            nextReport = elapsed * 1.41421356;
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s OUT.csv [resolution=64] [referenceSpp=2048] [secondsPerMethod=20] [threads=0]\n",
                     argv[0]);
        return 2;
    }
    std::string out = argv[1];
    int res = argc > 2 ? std::atoi(argv[2]) : 64;
    int refSpp = argc > 3 ? std::atoi(argv[3]) : 2048;
    double seconds = argc > 4 ? std::atof(argv[4]) : 20.0;
    int threads = argc > 5 ? std::atoi(argv[5]) : 0;
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);

    rb::LoadOptions load;
    load.width = load.height = res;
    auto scene = rb::loadScene("cornell", load);
    rb::Film ref = reference(*scene, refSpp, out + ".reference-" + std::to_string(res) + "-" + std::to_string(refSpp) + ".exr");

    std::ofstream csv(out);
    csv << "method,iterations,seconds,transport_rays,rel_l1\n";
    rb::RenderSettings settings;
    settings.seed = 1;  // independent of the reference's seed 12345
    {
        auto light = rb::makeSingleRayIntegrator(*scene, settings);
        measure(csv, "light", *light, ref, seconds, [&] { return rb::lightChainStats(*light).rays; });
    }
    {
        auto lt = rb::makeLightTracer(*scene, settings);
        measure(csv, "lighttrace", *lt, ref, seconds, [&] { return rb::lightChainStats(*lt).rays; });
    }
    {
        auto pt = rb::makePathTracer(*scene, settings);
        measure(csv, "path", *pt, ref, seconds, [] { return int64_t(-1); });
    }
    std::fprintf(stderr, "wrote %s\n", out.c_str());
    return 0;
}
