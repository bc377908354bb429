#pragma once
// Continuing a render from its checkpoint (render/checkpoint.h,
// docs/checkpoint.md). A resumed run takes the checkpoint's parameters where
// it is given none, so that `--resume FILE` alone goes on as before; a value
// given again must be the checkpoint's, but for the budget (iterations,
// time), which may grow; and the scene must be the checkpoint's, by its hash.
// Output names, progressive writes, the checkpoint's own period and --quiet
// are no parameters of the run and may change freely.

#include "rb/render/checkpoint.h"
#include "rb/transport/methods.h"

namespace rb {

/// resolveRun() for a run that continues `checkpoint`: the given values over
/// the scene's render block over the checkpoint's parameters; a budget given
/// replaces the checkpoint's, otherwise the checkpoint's replaces the
/// scene's. InputError at the checkpoint naming the first parameter whose
/// value differs from the checkpoint's, the method first.
RunParameters resolveResumedRun(ParameterSet given, bool quiet, const std::string& scene, const Checkpoint& checkpoint);

/// After completeBudget(): InputError when the budget's iterations are fewer
/// than the checkpoint has already run.
void checkResumedBudget(const RunParameters& run, const Checkpoint& checkpoint);

/// After the scene has loaded: InputError unless it is the checkpoint's
/// (sceneHash(): the same patches, materials, camera and environment).
void checkResumedScene(const Scene& scene, const Checkpoint& checkpoint);

/// The settings a checkpoint of `run` records: its parameters, with the
/// budget as completeBudget() resolved it.
ParameterSet checkpointSettings(const RunParameters& run);

}  // namespace rb
