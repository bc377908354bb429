#include "rb/transport/bundle/bundle.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rb {

std::string BundleOptions::describe() const {
    std::ostringstream os;
    os << "bundle: engine=" << (engine == Engine::Exact ? "exact" : "painter")
       << " transfer=" << (twoWay ? "two-way(w=2pi)" : "one-way(w=4pi)")
       << " map=" << (mapResolution > 0 ? std::to_string(mapResolution) : std::string("auto"))
       << " eye=" << (eye == EyeEstimate::Phong ? "phong" : "per-patch") << " eye-samples=" << eyeSamplesPerPixel
       << " eye-samples-per-iteration="
       << (eyeSamplesPerIteration > 0 ? std::to_string(eyeSamplesPerIteration) : std::string("all"))
       << " direct=" << (direct == Direct::Shadow ? "shadow" : "bundle");
    if (direct == Direct::Shadow) os << " shadow-area-fraction=" << shadowAreaFraction;
    return os.str();
}

int defaultMapResolution(size_t patches) {
    double n = std::round(4.0 * std::sqrt(double(patches)));
    return int(std::clamp(n, 128.0, 1024.0));
}

}  // namespace rb
