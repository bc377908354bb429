#include "rb/render/interrupt.h"

#include <atomic>
#include <csignal>

namespace rb {

namespace {
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "set from a signal handler");

struct sigaction g_previousInt, g_previousTerm;

extern "C" void onInterrupt(int signal) { g_signal.store(signal, std::memory_order_relaxed); }
}  // namespace

InterruptGuard::InterruptGuard() {
    g_signal.store(0);
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;  // the second signal is the default one
    sigaction(SIGINT, &action, &g_previousInt);
    sigaction(SIGTERM, &action, &g_previousTerm);
}

InterruptGuard::~InterruptGuard() {
    sigaction(SIGINT, &g_previousInt, nullptr);
    sigaction(SIGTERM, &g_previousTerm, nullptr);
}

int interruptSignal() { return g_signal.load(std::memory_order_relaxed); }

const char* interruptName(int signal) { return signal == SIGINT ? "SIGINT" : "SIGTERM"; }

}  // namespace rb
