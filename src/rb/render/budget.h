#pragma once
// When a run's budget is spent: after its iterations, after its time, at
// whichever comes first when both are set, after one iteration when neither
// is. The CLI's render loop and the Python module's Render stop the same way.

#include "rb/render/settings.h"

#include <cstdint>

namespace rb {

/// The iterations are spent after `done` (at least one): all of them, or the
/// one a run without a budget gets.
inline bool iterationsSpent(const RenderSettings& s, int64_t done) {
    return s.iterations > 0 ? done >= s.iterations : s.timeSeconds <= 0;
}
/// The time is spent after `elapsedSeconds`.
inline bool timeSpent(const RenderSettings& s, double elapsedSeconds) {
    return s.timeSeconds > 0 && elapsedSeconds >= s.timeSeconds;
}
/// `done` iterations (at least one) have run in `elapsedSeconds`.
inline bool budgetReached(const RenderSettings& s, int64_t done, double elapsedSeconds) {
    return iterationsSpent(s, done) || timeSpent(s, elapsedSeconds);
}

}  // namespace rb
