#pragma once
// When a run's budget is spent: after its iterations, after its time, at
// whichever comes first when both are set, after one iteration when neither
// is. The CLI's render loop and the Python module's Render stop the same way.

#include "rb/render/settings.h"

#include <cstdint>

namespace rb {

/// `done` iterations (at least one) have run in `elapsedSeconds`.
inline bool budgetReached(const RenderSettings& s, int64_t done, double elapsedSeconds) {
    if (s.iterations > 0 && done >= s.iterations) return true;
    if (s.timeSeconds > 0 && elapsedSeconds >= s.timeSeconds) return true;
    return s.iterations <= 0 && s.timeSeconds <= 0;
}

}  // namespace rb
