#pragma once
// The method table: every rendering method declares here its parameters,
// its default iteration count, what it asks of the scene and how it builds
// itself. The CLI makes its flags and `--help-method` from this table, and
// every way of naming parameters (flags, the scene's render block, Python
// keywords) goes through the same checks (docs/architecture.md).

#include "rb/core/memory.h"
#include "rb/core/parameters.h"
#include "rb/render/integrator.h"
#include "rb/render/settings.h"
#include "rb/scene/loader.h"
#include "rb/scene/scene.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rb {

struct Method {
    std::string name;
    std::string doc;  ///< one line
    /// Iterations when neither iterations nor time is given.
    int64_t defaultIterations = 0;
    /// Its parameters, besides the run's (runParameters()).
    std::vector<ParameterSpec> parameters;
    /// What the method asks of the scene on top of the user's load options
    /// (the bundle method: prepareBundleScene); `edgeFractionGiven` says the
    /// user set maxEdgeFraction. Point-sampling methods see the scene as
    /// modelled.
    std::function<void(LoadOptions&, bool edgeFractionGiven)> prepareScene;
    /// Builds the integrator from `parameters` (each read through its spec;
    /// InputError at the value's origin).
    std::function<std::unique_ptr<Integrator>(const Scene&, const RenderSettings&, const ParameterSet&)> create;
    /// The memory a render will take, the scene's included, estimated before
    /// the scene is built (core/memory.h; limitMemory).
    std::function<MemoryEstimate(const SceneSize&, const ParameterSet&)> estimateMemory;
};

/// Every method, "bundle" (the default) first.
const std::vector<Method>& methods();
std::vector<std::string> methodNames();
/// The method called `name`; InputError listing the valid ones otherwise.
const Method& findMethod(const std::string& name);

/// The run's settings from `parameters` (runParameters(), checked), over
/// `settings`' values for the ones it does not have.
RenderSettings applyRunParameters(const ParameterSet& parameters, RenderSettings settings = {});

/// Reads every parameter of the run and of `method` (each checked by its
/// spec) and fails on the first one neither takes, naming the methods it
/// belongs to: what can be checked before the scene loads.
void checkParameters(const Method& method, const ParameterSet& parameters);

/// findMethod(settings.method).create(...) with the seed of settings.rank's
/// chain (streams::rankSeed), then every parameter that neither the run nor
/// the method read is an InputError at its origin that names the methods it
/// belongs to.
std::unique_ptr<Integrator> createIntegrator(const Scene& scene, const RenderSettings& settings,
                                             const ParameterSet& parameters);

/// One line per parameter of `method`: "--name <default>: doc" (the CLI's
/// `--help-method`).
/// How a memory refusal names its limit: "--max-memory allows" (as its author
/// spelled it) or "available to this process".
std::string memoryLimitSource(const ParameterSet& parameters, const RenderSettings& settings);

struct RunParameters;
/// Makes loading refuse, before it builds anything, a scene that the run's
/// method would not fit into the run's --max-memory or the memory available
/// (LoadOptions::memoryCheck).
void limitMemory(LoadOptions& options, const Method& method, const RunParameters& run);

std::string describeParameters(const Method& method);

/// The run's settings and the method's parameters for a scene: the values
/// given (CLI flags, Python keywords) over the scene file's render block
/// (the given ones win; a given iterations or time replaces the scene's
/// budget as a whole), every value checked before the scene loads.
struct RunParameters {
    RenderSettings settings;
    ParameterSet parameters;
};
RunParameters resolveRun(ParameterSet given, bool quiet, const std::string& scene);
/// The two halves of resolveRun, for a resumed run that adds the
/// checkpoint's parameters beneath (transport/resume.h): the given values
/// over the scene's render block, unchecked; then the settings from a set,
/// every value checked.
ParameterSet layerSceneParameters(ParameterSet given, const std::string& scene);
RunParameters checkRun(ParameterSet parameters, bool quiet);

/// A render's budget: the method's default iterations when neither
/// iterations nor time is set; InputError at burn-in's origin when it would
/// discard every iteration (a black image).
void completeBudget(RunParameters& run);

}  // namespace rb
