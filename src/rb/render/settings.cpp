#include "rb/render/settings.h"

#include <sstream>

namespace rb {

std::string RenderSettings::describe() const {
    std::ostringstream os;
    os << "method=" << method << " iterations=" << iterations << " time=" << timeSeconds << "s seed=" << seed;
    if (rank != 0) os << " rank=" << rank;
    os << " threads=" << (threads > 0 ? std::to_string(threads) : std::string("all")) << " burn-in=" << burnIn;
    return os.str();
}

}  // namespace rb
