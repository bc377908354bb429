#include "rb/core/stop_signals.h"

namespace rb {

namespace {
std::atomic<std::atomic<int>*> g_into{nullptr};
static_assert(std::atomic<std::atomic<int>*>::is_always_lock_free, "read in a signal handler");
static_assert(std::atomic<int>::is_always_lock_free, "set in a signal handler");

extern "C" void onStopSignal(int signal) {
    if (std::atomic<int>* into = g_into.load(std::memory_order_relaxed)) {
        int none = 0;
        into->compare_exchange_strong(none, signal, std::memory_order_relaxed);
    }
}
}  // namespace

StopSignalCatch::StopSignalCatch(std::atomic<int>& signal) : m_outer(g_into.exchange(&signal)) {
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, &m_previousInt);
    sigaction(SIGTERM, &action, &m_previousTerm);
}

StopSignalCatch::~StopSignalCatch() {
    sigaction(SIGINT, &m_previousInt, nullptr);
    sigaction(SIGTERM, &m_previousTerm, nullptr);
    g_into.store(m_outer);
}

}  // namespace rb
