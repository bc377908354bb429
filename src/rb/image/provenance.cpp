#include "rb/image/provenance.h"

#include "rb/core/error.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace rb {

namespace {
constexpr const char* kPrefix = "raybundle:";

std::string key(const char* name) { return std::string(kPrefix) + name; }
}  // namespace

int64_t Provenance::estimates() const {
    int64_t n = 0;
    for (const ChainRecord& c : chains) n += c.estimates;
    return n;
}

int64_t Provenance::iterations() const {
    int64_t n = 0;
    for (const ChainRecord& c : chains) n += c.iterations;
    return n;
}

ImageAttributes provenanceAttributes(const Provenance& p) {
    ImageAttributes a;
    a[key("version")] = p.version;
    a[key("method")] = p.method;
    a[key("scene")] = p.scene;
    a[key("sceneHash")] = p.sceneHash;
    a[key("commandLine")] = p.commandLine;
    a[key("parameters")] = p.parameters;
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.3f", p.seconds);
    a[key("seconds")] = seconds;
    nlohmann::json chains = nlohmann::json::array();
    for (const ChainRecord& c : p.chains)
        chains.push_back({{"seed", c.seed}, {"rank", c.rank}, {"iterations", c.iterations}, {"estimates", c.estimates}});
    a[key("chains")] = chains.dump();
    if (!p.parts.empty()) a[key("parts")] = nlohmann::json(p.parts).dump();
    a[key("estimates")] = std::to_string(p.estimates());
    a[key("iterations")] = std::to_string(p.iterations());
    a[key("ranks")] = std::to_string(p.chains.size());
    bool oneSeed = !p.chains.empty();
    for (const ChainRecord& c : p.chains) oneSeed = oneSeed && c.seed == p.chains.front().seed;
    if (oneSeed) a[key("seed")] = std::to_string(p.chains.front().seed);
    if (p.chains.size() == 1) a[key("rank")] = std::to_string(p.chains.front().rank);
    return a;
}

std::optional<Provenance> readProvenance(const ImageAttributes& attributes, const std::string& path) {
    if (!attributes.count(key("version"))) return std::nullopt;
    const auto text = [&](const char* name) {
        auto it = attributes.find(key(name));
        if (it == attributes.end()) throw InputError(FileLoc{path}, "provenance lacks " + key(name));
        return it->second;
    };
    const auto malformed = [&](const char* name) {
        return InputError(FileLoc{path}, "provenance: " + key(name) + " is malformed");
    };
    Provenance p;
    p.version = text("version");
    p.method = text("method");
    p.scene = text("scene");
    p.sceneHash = text("sceneHash");
    p.commandLine = text("commandLine");
    p.parameters = text("parameters");
    if (!nlohmann::json::accept(p.parameters) || !nlohmann::json::parse(p.parameters).is_object())
        throw malformed("parameters");
    try {
        size_t end = 0;
        const std::string seconds = text("seconds");
        p.seconds = std::stod(seconds, &end);
        if (end != seconds.size() || !(p.seconds >= 0)) throw malformed("seconds");
    } catch (const std::logic_error&) {  // std::invalid_argument, std::out_of_range
        throw malformed("seconds");
    }
    const nlohmann::json chains = nlohmann::json::parse(text("chains"), nullptr, false);
    if (!chains.is_array() || chains.empty()) throw malformed("chains");
    for (const nlohmann::json& c : chains) {
        const auto field = [&](const char* name) {
            if (!c.is_object() || !c.contains(name) || !c[name].is_number_integer() || c[name].get<int64_t>() < 0)
                throw malformed("chains");
            return c[name];
        };
        p.chains.push_back(
            {field("seed").get<uint64_t>(), field("rank").get<int64_t>(), field("iterations").get<int64_t>(),
             field("estimates").get<int64_t>()});
    }
    if (attributes.count(key("parts"))) {
        const nlohmann::json parts = nlohmann::json::parse(text("parts"), nullptr, false);
        if (!parts.is_array()) throw malformed("parts");
        for (const nlohmann::json& f : parts) {
            if (!f.is_string()) throw malformed("parts");
            p.parts.push_back(f.get<std::string>());
        }
    }
    return p;
}

}  // namespace rb
