#include "rb/transport/methods.h"

#include "rb/core/error.h"
#include "rb/sampling/sequences.h"

namespace rb {

namespace {
struct MethodEntry {
    const char* name;
    std::unique_ptr<Integrator> (*create)(const Scene&, const RenderSettings&, const MethodOptions&);
};

const MethodEntry kMethods[] = {
    {"bundle", [](const Scene& s, const RenderSettings& r, const MethodOptions& o) {
         return makeBundleIntegrator(s, r, o.bundle, o.sequence.empty() ? nullptr : makeSequence(o.sequence, r.seed));
     }},
    {"path", [](const Scene& s, const RenderSettings& r, const MethodOptions& o) {
         return makePathTracer(s, r, o.path);
     }},
    {"light", [](const Scene& s, const RenderSettings& r, const MethodOptions& o) {
         return makeSingleRayIntegrator(s, r, o.light, o.sequence.empty() ? nullptr : makeSequence(o.sequence, r.seed));
     }},
    {"lighttrace", [](const Scene& s, const RenderSettings& r, const MethodOptions& o) {
         return makeLightTracer(s, r, o.light);
     }},
};
}  // namespace

std::vector<std::string> methodNames() {
    std::vector<std::string> names;
    for (const MethodEntry& m : kMethods) names.emplace_back(m.name);
    return names;
}

void checkMethodOptions(const RenderSettings& settings, const MethodOptions& options) {
    if (options.sequence.empty()) return;
    if (settings.method != "bundle" && settings.method != "light")
        throw InputError("--sequence: only --method bundle and light draw from a sequence, not " + settings.method);
    makeSequence(options.sequence, 0);  // InputError naming the valid ones
}

std::unique_ptr<Integrator> createIntegrator(const Scene& scene, const RenderSettings& settings,
                                             const MethodOptions& options) {
    checkMethodOptions(settings, options);
    for (const MethodEntry& m : kMethods)
        if (settings.method == m.name) return m.create(scene, settings, options);
    std::string list;
    for (const std::string& n : methodNames()) list += (list.empty() ? "" : ", ") + n;
    throw InputError("--method: unknown method \"" + settings.method + "\" (available: " + list + ")");
}

}  // namespace rb
