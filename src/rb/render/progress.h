#pragma once
// A one-line progress display on stderr: units done, rate and ETA. It draws
// only when stderr is a terminal and the user did not ask for --quiet, so logs
// and CI output stay clean.

#include <chrono>
#include <cstdint>
#include <string>

namespace rb {

class Progress {
public:
    /// total: units to do (0 if unknown); seconds: time limit (0 if none).
    Progress(std::string unit, int64_t total, double seconds, bool enabled);
    ~Progress();
    /// Redraws at most ~10 times a second.
    void update(int64_t done);
    /// Draws the final state and ends the line.
    void finish(int64_t done);
    bool enabled() const { return m_enabled; }
    double elapsedSeconds() const;

    /// The line update() draws, exposed for tests.
    static std::string format(const std::string& unit, int64_t done, int64_t total, double elapsed,
                              double timeLimit);

private:
    std::string m_unit;
    int64_t m_total;
    double m_seconds;
    bool m_enabled;
    bool m_drawn = false;
    std::chrono::steady_clock::time_point m_start, m_lastDraw;
};

/// True if stderr is an interactive terminal.
bool stderrIsTerminal();

}  // namespace rb
