#include "rb/transport/resume.h"

#include "rb/core/error.h"
#include "rb/scene/scene_hash.h"

namespace rb {

namespace {

bool isBudget(const std::string& name) { return name == "iterations" || name == "time"; }

/// InputError when `run` has `spec` from a source other than the checkpoint
/// with another value than the checkpoint's (its default where it has none).
void requireSaved(const ParameterSet& run, const ParameterSpec& spec, const Checkpoint& checkpoint) {
    if (isBudget(spec.name)) return;
    const ParameterOrigin* origin = run.origin(spec.name);
    if (!origin || origin->kind == ParameterOrigin::Kind::Checkpoint) return;
    const std::string here = ParameterSpec::text(*run.read(spec));
    const std::optional<ParameterValue> saved = checkpoint.info().settings.read(spec);
    const std::string there = saved ? ParameterSpec::text(*saved) : spec.defaultText;
    if (here != there)
        throw InputError(FileLoc{checkpoint.path()},
                         origin->field(spec.name) + ": " + here + " differs from the checkpoint's " + there +
                             " (a resumed run keeps the checkpoint's settings; only --iterations and --time may change)");
}

}  // namespace

RunParameters resolveResumedRun(ParameterSet given, bool quiet, const std::string& scene, const Checkpoint& checkpoint) {
    const CheckpointInfo& info = checkpoint.info();
    ParameterSet beneath = info.settings;
    const bool budgetGiven = given.has("iterations") || given.has("time");
    for (const auto& row : runParameters()) {
        if (!isBudget(row.spec.name)) continue;
        if (!budgetGiven)
            if (std::optional<ParameterValue> v = info.settings.read(row.spec))
                given.set(row.spec.name, *v, *info.settings.origin(row.spec.name));
        beneath.erase(row.spec.name);
    }
    ParameterSet layered = layerSceneParameters(std::move(given), scene);
    // The method first: under another method the checkpoint's parameters would read as foreign ones.
    requireSaved(layered, specNamed(runParameters(), "method"), checkpoint);
    layered.addMissing(beneath);
    RunParameters run = checkRun(std::move(layered), quiet);
    for (const auto& row : runParameters()) requireSaved(run.parameters, row.spec, checkpoint);
    for (const ParameterSpec& spec : findMethod(run.settings.method).parameters)
        requireSaved(run.parameters, spec, checkpoint);
    return run;
}

void checkResumedBudget(const RunParameters& run, const Checkpoint& checkpoint) {
    const int64_t done = checkpoint.info().iterations;
    if (run.settings.iterations > 0 && run.settings.iterations < done)
        run.parameters.fail("iterations", std::to_string(run.settings.iterations) + " is fewer than the " +
                                              std::to_string(done) + " iterations of the checkpoint " +
                                              checkpoint.path());
}

void checkResumedScene(const Scene& scene, const Checkpoint& checkpoint) {
    const std::string hash = sceneHashHex(scene);
    if (hash != checkpoint.info().sceneHash)
        throw InputError(FileLoc{checkpoint.path()},
                         "the scene differs from the checkpoint's (scene hash " + hash + ", the checkpoint's " +
                             checkpoint.info().sceneHash + "): resume with the scene and scene flags it was rendered with");
}

ParameterSet checkpointSettings(const RunParameters& run) {
    ParameterSet settings = run.parameters;
    settings.erase("iterations");
    settings.erase("time");
    if (run.settings.iterations > 0) settings.set("iterations", run.settings.iterations, ParameterOrigin::commandLine());
    if (run.settings.timeSeconds > 0) settings.set("time", run.settings.timeSeconds, ParameterOrigin::commandLine());
    return settings;
}

}  // namespace rb
