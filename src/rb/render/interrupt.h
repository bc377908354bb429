#pragma once
// SIGINT and SIGTERM as a request to stop: while an InterruptGuard lives, the
// first such signal only sets a flag, which the render loop reads after each
// iteration, so the run ends between iterations, never inside a write, and
// the caller decides what to write. A second signal acts as usual, so a stuck
// run can still be killed (rb/core/stop_signals.h).

#include "rb/core/stop_signals.h"

namespace rb {

class InterruptGuard {
public:
    InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

private:
    StopSignalCatch m_catch;
};

/// The signal that asked to stop (SIGINT or SIGTERM), 0 if none.
int interruptSignal();

/// "SIGINT" or "SIGTERM", for the line that says why a command stopped.
const char* interruptName(int signal);

}  // namespace rb
