// The ray-bundle method's memory, estimated from the scene and the options
// before BundleIteration allocates (core/memory.h). The figures are the
// sizes of the structures that grow with the scene, the image and the map;
// docs/reliability.md compares the estimate with measured peaks.

#include "rb/core/text.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/item_buffer.h"
#include "rb/transport/bundle/transfer.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <cstdint>
#include <string>

namespace rb {

namespace {

/// Bytes of one fragment of the exact engine: its raster-order and band-order
/// copies (LineFragment), its entry in the sorted line (LineHit), and the
/// vectors' growth slack.
constexpr double kFragmentBytes = 2 * sizeof(LineFragment) + sizeof(LineHit) + 8;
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
    // The final gather's IndirectAverage (counted for Auto too: a bound).
    const bool finalGather = options.finalGather != BundleOptions::FinalGatherMode::Off;
    if (finalGather) perPatch += 24;
    m.add("patch state (" + times(patches, "patches", perPatch) + ")", patches * perPatch);

    const double pixels = double(size.width) * double(size.height);
    const double samples = double(options.eyeSamplesPerPixel);
    m.add("item buffer (" + times(pixels * samples, "samples", sizeof(ItemSample)) + ")",
          pixels * samples * double(sizeof(ItemSample)));
    const double perPixel = kBytesPerPixel + (finalGather ? 24 : 0);  // the final gather's sums
    m.add("image (" + times(pixels, "pixels", perPixel) + ")", pixels * perPixel);

    const double n = options.mapResolution > 0 ? options.mapResolution : defaultMapResolution(size.patches);
    if (options.engine == BundleOptions::Engine::Exact) {
        // A line crosses every patch in its way, so one direction d makes
        // n² Σ A_i |n_i · d| / (2r)² fragments on a map of side 2r: the depth
        // complexity, which no bound on n alone captures (1000 coincident
        // triangles make 1000 fragments per line). The engine keeps its
        // buffers at the largest iteration's size, so take the largest d.
        const double r = size.radius;
        const double fragments = r > 0 ? n * n * size.maxProjectedArea / (4 * r * r) : 0;
        m.add("visibility map (up to " + times(fragments, "fragments", kFragmentBytes) + ", " + formatNumber(n) + "^2 lines)",
              fragments * kFragmentBytes + n * n * 4);
    } else {
        m.add("visibility map (" + formatNumber(n) + "^2 lines)", n * n * 4 + patches * 40);
    }
    return m;
}

}  // namespace rb
