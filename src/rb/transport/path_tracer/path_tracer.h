#pragma once
// The reference path tracer (docs/algorithms.md): an independent, unbiased
// estimator to check the stochastic-iteration operators against. BSDF sampling
// and next-event estimation on the area emitters, combined by MIS with the power
// heuristic [Veach 1997, §9.2]; Russian roulette ends paths.

#include "rb/core/option_table.h"
#include "rb/render/integrator.h"
#include "rb/render/settings.h"
#include "rb/scene/scene.h"

#include <memory>
#include <string>

namespace rb {

struct PathTracerOptions {
    /// Longest path in segments (the camera ray is segment 1, so 1 = emitters seen
    /// directly, 2 = direct light). 0: unlimited; Russian roulette ends paths.
    int maxDepth = 0;
    /// Russian roulette applies before tracing segment rrStartDepth + 1 and on.
    int rrStartDepth = 3;
    /// Next-event estimation on the area emitters. Off: BSDF sampling only (for tests).
    bool nee = true;

    /// "maxDepth=0 rrStartDepth=3 nee=on".
    std::string describe() const;
};

/// The path tracer's parameters (CLI --NAME, render block, keywords).
inline const OptionTable<PathTracerOptions>& pathTracerParameters() {
    using O = PathTracerOptions;
    static const OptionTable<O> table = {
        numberOption<O>("max-depth", &O::maxDepth, 0, 1000000,
                        "maximum path length in segments (0 = Russian roulette only)"),
        switchOption<O>("nee", &O::nee, "next-event estimation on the emitters (off: BSDF sampling only)"),
    };
    return table;
}

/// One iteration = one sample per pixel over the whole image ("spp"). Uses
/// settings.seed and options.maxDepth (0: unlimited). The
/// scene must outlive the integrator. settings.burnIn is ignored: every pass is
/// an unbiased estimate on its own, so discarding passes would only waste them.
std::unique_ptr<Integrator> makePathTracer(const Scene& scene, const RenderSettings& settings,
                                           const PathTracerOptions& options = {});

}  // namespace rb
