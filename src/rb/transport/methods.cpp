#include "rb/transport/methods.h"

#include "rb/core/error.h"
#include "rb/core/text.h"
#include "rb/sampling/sequences.h"
#include "rb/sampling/streams.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/light/light.h"
#include "rb/transport/path_tracer/path_tracer.h"

namespace rb {

namespace {

/// The randomization points of bundle (its global directions) and light
/// (then one chain, the paper's single walk), for the sequence experiment.
ParameterSpec sequenceSpec(const std::string& defaultText) {
    return {"sequence", ParameterType::String, 0, 0, sequenceNames(), defaultText,
            "source of randomization points (SK98 §6.1; docs/experiments.md)"};
}

/// Its seed, apart from the run's: a reference run draws other points with
/// the same image samples (`converge`).
const ParameterSpec kSequenceSeed{"sequence-seed", ParameterType::Int, 0, 0x1p62, {}, "the run's seed",
                                  "seed of the sequence's points alone"};

std::unique_ptr<PointSequence> sequenceFrom(const ParameterSet& p, const RenderSettings& r) {
    std::optional<ParameterValue> name = p.read(sequenceSpec("")), seed = p.read(kSequenceSeed);
    if (seed && !name) p.fail("sequence-seed", "needs a sequence");
    return name ? makeSequence(std::get<std::string>(*name), seed ? uint64_t(std::get<int64_t>(*seed)) : r.seed)
                : nullptr;
}

void asModelled(LoadOptions& o, bool) { o.splitContacts = false; }

/// The light method's D (its walkLength): of the iteration schemes a chain of
/// single points takes normal and dstep; semi-iteration needs the complete
/// radiance, which it never has.
int lightWalkLength(const ParameterSet& p) {
    const SchemeChoice choice = readOptions(schemeParameters(), p);
    if (choice.scheme == IterationScheme::Semi)
        p.fail("scheme", "semi-iteration is implemented for the bundle method only (a chain of single points "
                         "never has the complete radiance it needs)");
    return choice.scheme == IterationScheme::DStep ? choice.walkLength : 1;
}

/// The point-sampling methods allocate per pixel only: the film and its
/// ImageSum (path), and the light methods' emitter image and splat sums too.
constexpr double kPathBytesPerPixel = 12 + 24 + 24;
constexpr double kLightBytesPerPixel = 12 + 3 * 24 + 12;

std::function<MemoryEstimate(const SceneSize&, const ParameterSet&)> imageMemory(double bytesPerPixel) {
    return [bytesPerPixel](const SceneSize& s, const ParameterSet&) {
        const double pixels = double(s.width) * double(s.height);
        MemoryEstimate m;
        m.add("scene (" + std::to_string(s.patches) + " patches x " + formatNumber(kSceneBytesPerPatch) + " B)",
              double(s.patches) * kSceneBytesPerPatch);
        m.add("image (" + std::to_string(int64_t(pixels)) + " pixels x " + formatNumber(bytesPerPixel) + " B)",
              pixels * bytesPerPixel);
        return m;
    };
}

std::vector<Method> makeMethods() {
    std::vector<Method> out;
    {
        Method m{"bundle", "global ray-bundles (SK98 §5), the main method", 500, specsOf(bundleParameters()),
                 [](LoadOptions& o, bool edgeFractionGiven) { prepareBundleScene(o, edgeFractionGiven); }, nullptr};
        m.parameters.push_back(sequenceSpec("strata"));
        m.parameters.push_back(kSequenceSeed);
        m.create = [](const Scene& s, const RenderSettings& r, const ParameterSet& p) {
            return makeBundleIntegrator(s, r, readOptions(bundleParameters(), p), sequenceFrom(p, r));
        };
        m.estimateMemory = [](const SceneSize& s, const ParameterSet& p) {
            return estimateBundleMemory(s, readOptions(bundleParameters(), p));
        };
        out.push_back(std::move(m));
    }
    {
        Method m{"path", "unbiased path tracer with next-event estimation and MIS, the reference", 64,
                 specsOf(pathTracerParameters()), asModelled, nullptr};
        m.create = [](const Scene& s, const RenderSettings& r, const ParameterSet& p) {
            return makePathTracer(s, r, readOptions(pathTracerParameters(), p));
        };
        m.estimateMemory = imageMemory(kPathBytesPerPixel);
        out.push_back(std::move(m));
    }
    {
        Method m{"light", "a single ray per iteration (SK98 §4): light tracing with Russian roulette", 200,
                 specsOf(lightParameters()), asModelled, nullptr};
        for (const ParameterSpec& spec : specsOf(schemeParameters())) m.parameters.push_back(spec);
        m.parameters.push_back(sequenceSpec("pcg"));
        m.parameters.push_back(kSequenceSeed);
        m.create = [](const Scene& s, const RenderSettings& r, const ParameterSet& p) {
            LightOptions o = readOptions(lightParameters(), p);
            o.walkLength = lightWalkLength(p);
            return makeSingleRayIntegrator(s, r, o, sequenceFrom(p, r));
        };
        m.estimateMemory = imageMemory(kLightBytesPerPixel);
        out.push_back(std::move(m));
    }
    {
        Method m{"lighttrace", "classic light tracing, independent paths with Russian roulette", 200,
                 specsOf(lightParameters()), asModelled, nullptr};
        m.create = [](const Scene& s, const RenderSettings& r, const ParameterSet& p) {
            return makeLightTracer(s, r, readOptions(lightParameters(), p));
        };
        m.estimateMemory = imageMemory(kLightBytesPerPixel);
        out.push_back(std::move(m));
    }
    return out;
}

}  // namespace

const std::vector<Method>& methods() {
    static const std::vector<Method> table = makeMethods();
    return table;
}

std::vector<std::string> methodNames() {
    std::vector<std::string> names;
    for (const Method& m : methods()) names.push_back(m.name);
    return names;
}

const Method& findMethod(const std::string& name) {
    for (const Method& m : methods())
        if (m.name == name) return m;
    throw ParameterError("method", "unknown method \"" + name + "\" (available: " + joined(methodNames()) + ")");
}

RenderSettings applyRunParameters(const ParameterSet& parameters, RenderSettings settings) {
    settings = readOptions(runParameters(), parameters, settings);
    try {
        findMethod(settings.method);
    } catch (const ParameterError& e) {
        parameters.rethrow(e);
    }
    return settings;
}

namespace {
void reportUnused(const Method& method, const ParameterSet& parameters) {
    parameters.reportUnused([&](const std::string& name) {
        std::vector<std::string> owners;
        for (const Method& m : methods())
            for (const ParameterSpec& s : m.parameters)
                if (s.name == name) owners.push_back(m.name);
        if (owners.empty()) return std::string("unknown parameter (neither the run's nor any method's)");
        return "not a parameter of method " + method.name + " (it is one of " + joined(owners) + ")";
    });
}
}  // namespace

void checkParameters(const Method& method, const ParameterSet& parameters) {
    for (const auto& row : runParameters()) parameters.read(row.spec);
    for (const ParameterSpec& spec : method.parameters) parameters.read(spec);
    reportUnused(method, parameters);
}

std::unique_ptr<Integrator> createIntegrator(const Scene& scene, const RenderSettings& settings,
                                             const ParameterSet& parameters) {
    const Method& method = findMethod(settings.method);
    for (const auto& row : runParameters()) parameters.read(row.spec);
    // Every stream of the chain is drawn under its rank's seed (streams.h).
    RenderSettings chain = settings;
    chain.seed = streams::rankSeed(settings.seed, uint64_t(settings.rank));
    std::unique_ptr<Integrator> integrator;
    try {
        integrator = method.create(scene, chain, parameters);
    } catch (const ParameterError& e) {
        parameters.rethrow(e);
    }
    reportUnused(method, parameters);
    return integrator;
}

std::string memoryLimitSource(const ParameterSet& parameters, const RenderSettings& settings) {
    if (!(settings.maxMemoryGiB > 0)) return "available to this process";
    const ParameterOrigin* origin = parameters.origin("max-memory");
    return (origin ? origin->field("max-memory") : std::string("max-memory")) + " allows";
}

void limitMemory(LoadOptions& options, const Method& method, const RunParameters& run) {
    if (!method.estimateMemory) return;
    options.memoryCheck = [estimate = method.estimateMemory, parameters = run.parameters,
                           limit = memoryLimitBytes(run.settings.maxMemoryGiB),
                           source = memoryLimitSource(run.parameters, run.settings)](const SceneSize& size) {
        try {
            return memoryShortfall(estimate(size, parameters), limit, source, "the render");
        } catch (const ParameterError& e) {
            parameters.rethrow(e);
        }
    };
}

std::string describeParameters(const Method& method) {
    std::string out = method.name + ": " + method.doc + "\n";
    for (const ParameterSpec& s : method.parameters) {
        out += "  --" + s.name + " " + s.valueName() + " (default " + (s.defaultText.empty() ? "none" : s.defaultText) +
               "): " + s.doc + "\n";
    }
    return out;
}

ParameterSet layerSceneParameters(ParameterSet given, const std::string& scene) {
    ParameterSet fromScene = loadRenderParameters(scene);
    // The budget is one choice: iterations or time given replace the scene's as a whole.
    if (given.has("iterations") || given.has("time")) {
        fromScene.erase("iterations");
        fromScene.erase("time");
    }
    given.addMissing(fromScene);
    return given;
}

RunParameters checkRun(ParameterSet parameters, bool quiet) {
    RunParameters run;
    run.parameters = std::move(parameters);
    // The loader applies the scene's own patch count (LoadOptions).
    run.parameters.markRead("patches");
    run.settings = applyRunParameters(run.parameters);
    run.settings.quiet = quiet;
    checkParameters(findMethod(run.settings.method), run.parameters);
    return run;
}

RunParameters resolveRun(ParameterSet given, bool quiet, const std::string& scene) {
    return checkRun(layerSceneParameters(std::move(given), scene), quiet);
}

void completeBudget(RunParameters& run) {
    RenderSettings& s = run.settings;
    if (s.iterations == 0 && s.timeSeconds == 0) s.iterations = findMethod(s.method).defaultIterations;
    if (s.iterations > 0 && s.burnIn >= s.iterations)
        run.parameters.fail("burn-in", std::to_string(s.burnIn) + " discards all " + std::to_string(s.iterations) +
                                           " iterations; give more iterations or less burn-in");
}

}  // namespace rb
