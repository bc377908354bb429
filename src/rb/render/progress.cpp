#include "rb/render/progress.h"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace rb {

bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressMode progressMode(bool quiet) {
    if (quiet) return ProgressMode::Off;
    return stderrIsTerminal() ? ProgressMode::Terminal : ProgressMode::Lines;
}

Progress::Progress(std::string unit, int64_t total, double seconds, ProgressMode mode, double secondsSoFar)
    : m_unit(std::move(unit)), m_total(total), m_seconds(seconds), m_mode(mode),
      m_start(std::chrono::steady_clock::now() -
              std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(secondsSoFar))),
      m_lastDraw(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
    // A line redrawn in place has no newline of its own yet.
    if (m_drawn && m_mode == ProgressMode::Terminal) std::fputc('\n', stderr);
}

double Progress::elapsedSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
}

static std::string formatSeconds(double s) {
    char buf[32];
    if (s < 60) std::snprintf(buf, sizeof buf, "%.1fs", s);
    else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
    else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) / 60) % 60);
    return buf;
}

std::string Progress::format(const std::string& unit, int64_t done, int64_t total, double elapsed,
                             double timeLimit) {
    double rate = elapsed > 0 ? double(done) / elapsed : 0.0;
    // The ETA is whichever limit is reached first.
    double eta = -1;
    if (total > 0 && rate > 0) eta = double(total - done) / rate;
    if (timeLimit > 0) eta = eta < 0 ? timeLimit - elapsed : std::min(eta, timeLimit - elapsed);
    char buf[160];
    if (total > 0)
        std::snprintf(buf, sizeof buf, "%lld/%lld %s  %.1f %s/s", (long long)done, (long long)total,
                      unit.c_str(), rate, unit.c_str());
    else
        std::snprintf(buf, sizeof buf, "%lld %s  %.1f %s/s", (long long)done, unit.c_str(), rate, unit.c_str());
    std::string line = buf;
    line += "  elapsed " + formatSeconds(elapsed);
    if (eta >= 0) line += "  ETA " + formatSeconds(std::max(eta, 0.0));
    return line;
}

void Progress::update(int64_t done) {
    if (m_mode == ProgressMode::Off) return;
    auto now = std::chrono::steady_clock::now();
    if (m_mode == ProgressMode::Lines) {
        // The first line after one period, not at once: a short run prints only its final line.
        if (now - m_lastDraw < std::chrono::duration<double>(kLinePeriodSeconds)) return;
        m_lastDraw = now;
        std::fprintf(stderr, "raybundle: %s\n", format(m_unit, done, m_total, elapsedSeconds(), m_seconds).c_str());
        std::fflush(stderr);
        return;
    }
    if (m_drawn && now - m_lastDraw < std::chrono::milliseconds(100)) return;
    m_lastDraw = now;
    std::fprintf(stderr, "\r\033[K%s", format(m_unit, done, m_total, elapsedSeconds(), m_seconds).c_str());
    std::fflush(stderr);
    m_drawn = true;
}

void Progress::finish(int64_t done) {
    if (m_mode == ProgressMode::Off) return;
    const std::string line = format(m_unit, done, m_total, elapsedSeconds(), 0);
    if (m_mode == ProgressMode::Lines) {
        std::fprintf(stderr, "raybundle: %s\n", line.c_str());
    } else {
        m_drawn = true;
        m_lastDraw = {};
        std::fprintf(stderr, "\r\033[K%s", line.c_str());
    }
    std::fflush(stderr);
}

}  // namespace rb
