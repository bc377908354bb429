#pragma once
// Progress on stderr: units done, rate, elapsed time and ETA. On a terminal
// one line redrawn in place; elsewhere (a job queue's log, a pipe) one plain
// line every few seconds, so a long run is not silent until it ends; with
// --quiet nothing.

#include <chrono>
#include <cstdint>
#include <string>

namespace rb {

enum class ProgressMode {
    Off,
    Terminal,   ///< redrawn in place, ~10 times a second
    Lines,      ///< a new line every kLinePeriodSeconds, and one at the end
};

/// Off when quiet, else Terminal or Lines by whether stderr is a terminal.
ProgressMode progressMode(bool quiet);

class Progress {
public:
    static constexpr double kLinePeriodSeconds = 5;
    /// total: units to do (0 if unknown); seconds: time limit (0 if none);
    /// secondsSoFar: the time of the units a resumed run starts with, so that
    /// the elapsed time, the rate and the ETA are those of the whole render.
    Progress(std::string unit, int64_t total, double seconds, ProgressMode mode, double secondsSoFar = 0);
    ~Progress();
    /// Redraws at most ~10 times a second (Lines: every kLinePeriodSeconds).
    void update(int64_t done);
    /// Draws the final state and ends the line.
    void finish(int64_t done);
    bool enabled() const { return m_mode != ProgressMode::Off; }
    double elapsedSeconds() const;

    /// The line update() draws, exposed for tests.
    static std::string format(const std::string& unit, int64_t done, int64_t total, double elapsed,
                              double timeLimit);

private:
    std::string m_unit;
    int64_t m_total;
    double m_seconds;
    ProgressMode m_mode;
    bool m_drawn = false;
    std::chrono::steady_clock::time_point m_start, m_lastDraw;
};

/// True if stderr is an interactive terminal.
bool stderrIsTerminal();

}  // namespace rb
