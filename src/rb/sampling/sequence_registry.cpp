#include "rb/sampling/sequences.h"

#include "rb/core/error.h"
#include "rb/core/text.h"

#include <functional>
#include <utility>

namespace rb {

namespace {

using Maker = std::function<std::unique_ptr<PointSequence>(uint64_t seed)>;

// One table: names, order of listing, constructors.
const std::vector<std::pair<std::string, Maker>>& registry() {
    static const std::vector<std::pair<std::string, Maker>> table = {
        {"pcg", [](uint64_t s) { return std::make_unique<PcgSequence>(s); }},
        {"rand", [](uint64_t s) { return std::make_unique<CRandSequence>(s); }},
        {"drand48", [](uint64_t s) { return std::make_unique<Drand48Sequence>(s); }},
        {"halton", [](uint64_t) { return std::make_unique<HaltonSequence>(); }},
        {"hammersley", [](uint64_t) { return std::make_unique<HammersleySequence>(10000); }},
        {"pin", [](uint64_t s) { return std::make_unique<PiFracSequence>(s); }},
        {"sobol-owen", [](uint64_t s) { return std::make_unique<SobolOwenSequence>(s); }},
        {"halton-cp", [](uint64_t s) { return std::make_unique<HaltonCpSequence>(s); }},
        {"strata",
         [](uint64_t s) { return std::make_unique<EpochStrataSequence>(s, kEpochStrataPerSide, kEpochStrataStreams); }},
    };
    return table;
}

}  // namespace

std::unique_ptr<PointSequence> makeSequence(const std::string& name, uint64_t seed) {
    for (const auto& [key, make] : registry())
        if (key == name) return make(seed);
    throw InputError("sequence: unknown sequence \"" + name + "\" (available: " + joined(sequenceNames()) + ")");
}

std::vector<std::string> sequenceNames() {
    std::vector<std::string> names;
    for (const auto& entry : registry()) names.push_back(entry.first);
    return names;
}

}  // namespace rb
