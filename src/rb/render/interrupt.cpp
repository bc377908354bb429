#include "rb/render/interrupt.h"

#include <atomic>
#include <csignal>

namespace rb {

namespace {
std::atomic<int> g_signal{0};

std::atomic<int>& cleared() {
    g_signal.store(0);
    return g_signal;
}
}  // namespace

InterruptGuard::InterruptGuard() : m_catch(cleared()) {}

int interruptSignal() { return g_signal.load(std::memory_order_relaxed); }

const char* interruptName(int signal) { return signal == SIGINT ? "SIGINT" : "SIGTERM"; }

}  // namespace rb
