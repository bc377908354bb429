#include "rb/render/merge.h"

#include "rb/core/error.h"
#include "rb/core/version.h"
#include "rb/image/image_io.h"
#include "rb/image/image_sum.h"
#include "rb/sampling/streams.h"

#include <nlohmann/json.hpp>

#include <map>
#include <set>

namespace rb {

MergePart readMergePart(const std::string& path) {
    MergePart part;
    part.path = path;
    ImageAttributes attributes;
    part.image = readImage(path, &attributes);
    std::optional<Provenance> p = readProvenance(attributes, path);
    if (!p)
        throw InputError(FileLoc{path}, "no raybundle provenance in the image's header; merge takes the OpenEXR "
                                        "images raybundle render wrote");
    part.provenance = std::move(*p);
    return part;
}

namespace {

/// The parameters runs that merge may differ in (the method has a check of its own).
bool isFree(const std::string& name) {
    static const std::set<std::string> free = {"seed", "rank", "iterations", "time", "threads", "method"};
    return free.count(name) > 0;
}

/// The parameters that must agree, as a JSON object.
nlohmann::json boundParameters(const Provenance& p) {
    nlohmann::json all = nlohmann::json::parse(p.parameters), bound = nlohmann::json::object();
    for (const auto& [name, value] : all.items())
        if (!isFree(name)) bound[name] = value;
    return bound;
}

std::string size(const Film& f) { return std::to_string(f.width()) + "x" + std::to_string(f.height()); }

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
    throw InputError(FileLoc{path}, what + "; merge combines runs of one render");
}

}  // namespace

void RunMerge::add(const MergePart& part) {
    const Provenance& p = part.provenance;
    if (m_merge.empty()) {
        m_firstPath = part.path;
        m_first = p;
        m_width = part.image.width();
        m_height = part.image.height();
    }
    const Provenance& f = m_first;
    const std::string& first = m_firstPath;
    // The method and the image size first: each builds another scene too
    // (the camera's resolution, the bundle method's patches), which would hide them.
    if (p.method != f.method) refuse(part.path, "method " + p.method + ", but " + first + "'s is " + f.method);
    if (part.image.width() != m_width || part.image.height() != m_height)
        refuse(part.path, "image is " + size(part.image) + ", but " + first + " is " + std::to_string(m_width) + "x" +
                              std::to_string(m_height));
    if (p.sceneHash != f.sceneHash)
        refuse(part.path, "another scene (hash " + p.sceneHash + ") than " + first + " (hash " + f.sceneHash + ")");
    const nlohmann::json mine = boundParameters(p), theirs = boundParameters(f);
    const auto shown = [](const nlohmann::json& set, const std::string& name) {
        return set.contains(name) ? set[name].dump() : std::string("not given");
    };
    std::set<std::string> names;
    for (const auto& [name, value] : mine.items()) names.insert(name);
    for (const auto& [name, value] : theirs.items()) names.insert(name);
    for (const std::string& name : names)
        if (!mine.contains(name) || !theirs.contains(name) || mine[name] != theirs[name])
            refuse(part.path, "parameter " + name + " is " + shown(mine, name) + ", but " + first + "'s is " +
                                  shown(theirs, name));
    for (const ChainRecord& c : p.chains) {
        auto [it, fresh] = m_chains.try_emplace(streams::rankSeed(c.seed, uint64_t(c.rank)), part.path);
        if (!fresh)
            throw InputError(FileLoc{part.path}, "the chain of seed " + std::to_string(c.seed) + " rank " +
                                                     std::to_string(c.rank) + " is also in " + it->second +
                                                     "; the same chain twice is not an independent run");
    }
    m_records.insert(m_records.end(), p.chains.begin(), p.chains.end());
    m_merge.add(part.image, p.estimates());
    m_seconds += p.seconds;
    m_parts.push_back(part.path);
}

Merged RunMerge::result() const {
    Merged out;
    out.image = m_merge.result();
    Provenance& m = out.provenance;
    m.version = projectVersion();
    m.method = m_first.method;
    m.scene = m_first.scene;
    m.sceneHash = m_first.sceneHash;
    m.commandLine = m_commandLine;
    m.parameters = boundParameters(m_first).dump();
    m.seconds = m_seconds;
    m.chains = m_records;
    m.parts = m_parts;
    return out;
}

}  // namespace rb
