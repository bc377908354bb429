#pragma once
// The name table of rendering methods: one place maps a --method
// name to its integrator, and an unknown name lists every valid one.

#include "rb/render/integrator.h"
#include "rb/render/settings.h"
#include "rb/scene/scene.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/light/light.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <memory>
#include <string>
#include <vector>

namespace rb {

/// Per-method options; only the selected method's struct is read.
struct MethodOptions {
    PathTracerOptions path;
    BundleOptions bundle;
    LightOptions light;
    /// The source of randomization points (sequences.h) for bundle (its global
    /// directions) and light (then one chain, the paper's single walk); empty:
    /// each method's default (pcg directions; 64 independent chains).
    std::string sequence;
};

/// "bundle" (the default), "path", "light", "lighttrace".
std::vector<std::string> methodNames();

/// InputError for options the method does not take (a --sequence for path or
/// lighttrace) or an unknown sequence; createIntegrator() calls it too.
void checkMethodOptions(const RenderSettings& settings, const MethodOptions& options);

/// Throws InputError for an unknown settings.method.
std::unique_ptr<Integrator> createIntegrator(const Scene& scene, const RenderSettings& settings,
                                             const MethodOptions& options);

}  // namespace rb
