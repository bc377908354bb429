#pragma once
// SIGINT and SIGTERM as a request to stop: while an InterruptGuard lives, the
// first such signal only sets a flag, which the render loop reads after each
// iteration, so the run ends between iterations, never inside a write, and
// the caller decides what to write. A second signal acts as usual (the
// handler is reset on the first), so a stuck run can still be killed.

namespace rb {

class InterruptGuard {
public:
    InterruptGuard();
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;
};

/// The signal that asked to stop (SIGINT or SIGTERM), 0 if none.
int interruptSignal();

/// "SIGINT" or "SIGTERM", for the line that says why a command stopped.
const char* interruptName(int signal);

}  // namespace rb
