#include "rb/transport/bundle/bundle.h"

#include "rb/core/parameters.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rb {

std::string BundleOptions::describe() const {
    // Every parameter by its row, so the log names them as the user does.
    std::ostringstream os;
    os << "bundle:";
    for (const auto& row : bundleParameters()) os << " " << row.spec.name << "=" << row.show(*this);
    os << " eye-samples-per-iteration="
       << (eyeSamplesPerIteration > 0 ? std::to_string(eyeSamplesPerIteration) : std::string("all"));
    return os.str();
}

void prepareBundleScene(LoadOptions& options, bool edgeFractionGiven) {
    options.minimumPatches = kBundleMinimumPatches;
    if (!edgeFractionGiven) options.maxEdgeFraction = float(kBundleMaxEdgeFraction);
    options.splitContacts = true;
}

size_t mapMemoryBytes(const BundleOptions& options) {
    return options.mapMemory > 0 ? size_t(double(options.mapMemory) * 1048576.0) : kDefaultMapBytes;
}

int defaultMapResolution(size_t patches) {
    double n = std::round(4.0 * std::sqrt(double(patches)));
    return int(std::clamp(n, 128.0, 1024.0));
}

int defaultTransferMapResolution(int mapResolution) { return std::max(64, mapResolution / 2); }

int defaultGatherEvery(size_t pixels, int mapResolution) {
    const double lines = double(mapResolution) * double(mapResolution);
    return int(std::clamp(std::ceil(20.0 * double(pixels) / std::max(lines, 1.0)), 1.0, 8.0));
}

bool defaultFinalGather(size_t pixels, int mapResolution, size_t patches) {
    return double(pixels) <= 0.1 * double(mapResolution) * double(mapResolution) ||
           double(pixels) >= 16.0 * double(patches);
}

}  // namespace rb
