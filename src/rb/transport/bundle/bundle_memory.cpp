// The ray-bundle method's memory, estimated from the scene and the options
// before BundleIteration allocates (core/memory.h). The figures are the
// sizes of the structures that grow with the scene, the image and the map;
// docs/reliability.md compares the estimate with measured peaks.

#include "rb/core/text.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/eye_gather.h"
#include "rb/transport/bundle/item_buffer.h"
#include "rb/transport/bundle/transfer.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace rb {

namespace {

/// Image accumulators (three ImageSums), the Film and the eye's per-pixel state.
constexpr double kBytesPerPixel = 3 * 24 + 12 + 44;

std::string times(double count, const std::string& unit, double bytes) {
    return std::to_string(int64_t(count)) + " " + unit + " x " + formatNumber(bytes) + " B";
}

}  // namespace

MemoryEstimate estimateBundleMemory(const SceneSize& size, const BundleOptions& options) {
    MemoryEstimate m;
    const double patches = double(size.patches);
    m.add("scene (" + times(patches, "patches", kSceneBytesPerPatch) + ")", patches * kSceneBytesPerPatch);
    double perPatch = kBundleBytesPerPatch;
    if (options.scheme == BundleOptions::Scheme::Semi) perPatch += 24;  // the running average L_n
    // The final gather's IndirectAverage (counted for Auto too: a bound): a
    // front's sums (a bound: only diffuse patches have one), a back's where
    // light reaches it (12), the indexes of both (32 B per 64 patches);
    // D-step's walk, per side.
    const bool finalGather = options.finalGather != BundleOptions::FinalGatherMode::Off;
    if (finalGather) perPatch += 12 + 12 + 32.0 / 64;
    if (finalGather && options.scheme == BundleOptions::Scheme::DStep) perPatch += 24;
    // The eye's side and slot of each patch (EyeEstimator; its deferred sums below).
    if (options.eye == BundleOptions::EyeEstimate::Phong) perPatch += 1 + 4;
    // A diffuse patch's second side's sum (12 B), where it is lit on both,
    // and a kept sample's emitter (4 B), where their Le differ (DirectAverage;
    // a bound: the slot itself is in kBundleBytesPerPatch).
    if (options.direct == BundleOptions::Direct::Shadow && options.averageDirect) perPatch += 16;
    m.add("patch state (" + times(patches, "patches", perPatch) + ")", patches * perPatch);

    const double pixels = double(size.width) * double(size.height);
    const double samples = double(options.eyeSamplesPerPixel);
    // The samples per pixel one estimate reads.
    const double k =
        options.eyeSamplesPerIteration > 0 ? std::min(samples, double(options.eyeSamplesPerIteration)) : samples;
    if (options.eye == BundleOptions::EyeEstimate::Phong) {
        // The deferred patches' sums and their list (24 + 4 B each): deferral
        // runs only where they are at most the samples an estimate reads (a bound).
        const double deferred = std::min(patches, pixels * k);
        m.add("eye's deferred patches (" + times(deferred, "patches", 28) + ")", deferred * 28);
    }
    // A sample, its sub-pixel cell (ItemBuffer::strata) and its deferred slot
    // (EyeEstimator; a bound).
    constexpr size_t perSample = sizeof(ItemSample) + sizeof(uint8_t) + sizeof(uint32_t);
    m.add("item buffer (" + times(pixels * samples, "samples", perSample) + ")", pixels * samples * double(perSample));
    const double perPixel = kBytesPerPixel + (finalGather ? 24 : 0);  // the final gather's sums
    m.add("image (" + times(pixels, "pixels", perPixel) + ")", pixels * perPixel);

    const double n = options.mapResolution > 0 ? options.mapResolution : defaultMapResolution(size.patches);
    if (options.engine == BundleOptions::Engine::Exact) {
        // A line crosses every patch in its way, so one direction d makes
        // n² Σ A_i |n_i · d| / (2r)² fragments on a map of side 2r: the depth
        // complexity, which no bound on n alone captures (1000 coincident
        // triangles make 1000 fragments per line). The engine keeps at most
        // its budget of them at once (BundleOptions::mapMemory) and processes
        // a deeper map a stretch at a time; its per-line tables scale with
        // the map and the patches: where a pixel's line ends, the fragments
        // per chunk of patches and row (twice: rows, and the pixels of a row
        // cut into spans), the rows of each patch.
        const double r = size.radius;
        const double fragments = r > 0 ? n * n * size.maxProjectedArea / (4 * r * r) : 0;
        const double bytes = double(mapMemoryBytes(options));
        // A map that fits is taken at once with its raster-order lists; one
        // that does not, a stretch of the budget's fragments at a time (after
        // a first try at once that takes up to the budget).
        const double atOnce = std::floor(bytes / double(kExactBytesPerFragmentAtOnce));
        const double stretch = std::floor(bytes / double(kExactBytesPerFragment));
        const std::string what =
            fragments <= atOnce
                ? times(fragments, "fragments", double(kExactBytesPerFragmentAtOnce)) + " at once"
                : times(std::min(fragments, stretch), "fragments", double(kExactBytesPerFragment)) +
                      " at a time, of up to " + std::to_string(int64_t(fragments));
        const double chunks = double(maxChunks(size_t(patches)));
        m.add("visibility map (" + what + "; " + formatNumber(n) + "^2 lines)",
              std::max(std::min(fragments, atOnce) * double(kExactBytesPerFragmentAtOnce),
                       std::min(fragments, stretch) * double(kExactBytesPerFragment)) +
                  n * n * 4 + 2 * chunks * n * 4 + 2 * n * 8 + patches * 8);
        if (options.gather == BundleOptions::Gather::Line && options.eye == BundleOptions::EyeEstimate::Phong) {
            // The gather pass's points, while the transfer shows them its lines.
            m.add("line gather (" + times(pixels * k, "points", double(PointGathers::kBytesPerPoint)) + ")",
                  pixels * k * double(PointGathers::kBytesPerPoint));
        }
    } else {
        m.add("visibility map (" + formatNumber(n) + "^2 lines)", n * n * 4 + patches * 40);
    }
    return m;
}

}  // namespace rb
