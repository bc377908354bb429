#include "rb/experiments/convergence.h"

#include "rb/core/check.h"
#include "rb/core/error.h"
#include "rb/experiments/svg_plot.h"
#include "rb/core/atomic_file.h"
#include "rb/image/image_io.h"
#include "rb/render/interrupt.h"
#include "rb/render/progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace rb {

/// Errors above this run off the top of the convergence plot.
static constexpr double kMaxPlottedError = 10.0;

std::vector<int64_t> logSpacedSchedule(int64_t n, int perDecade) {
    if (n < 1) throw InputError("iterations: must be at least 1 for a convergence run, got " + std::to_string(n));
    if (perDecade < 1) throw InputError("points per decade: must be at least 1, got " + std::to_string(perDecade));
    std::vector<int64_t> counts;
    for (int k = 0;; ++k) {
        const auto c = int64_t(std::llround(std::pow(10.0, double(k) / perDecade)));
        if (c >= n) break;
        if (counts.empty() || c > counts.back()) counts.push_back(c);
    }
    counts.push_back(n);  // the final image is always measured
    return counts;
}

namespace {

ConvergenceSeries runOne(const std::string& sequence, int64_t iterations, const Film& reference,
                         const IntegratorFactory& make, const std::vector<int64_t>& schedule, bool quiet) {
    using Clock = std::chrono::steady_clock;
    std::unique_ptr<Integrator> integrator = make(sequence);
    RB_CHECK(integrator != nullptr);
    ConvergenceSeries series{sequence, integrator->describe(), {}};
    Progress progress(sequence + " " + integrator->unitName(), iterations, 0, progressMode(quiet));
    double seconds = 0;
    int64_t done = 0;
    for (int64_t target : schedule) {
        // Only iterate() is timed: measuring the error is the experiment's cost, not the method's.
        const auto start = Clock::now();
        for (; done < target; ++done) {
            // A stop asked by SIGINT or SIGTERM (render/interrupt.h) ends the
            // experiment between iterations; its series is incomplete.
            if (interruptSignal() != 0) return series;
            integrator->iterate(done);
            progress.update(done + 1);
        }
        seconds += std::chrono::duration<double>(Clock::now() - start).count();
        const double err = compareImages(integrator->image(), reference).relativeL1;
        series.points.push_back({done, seconds, err});
    }
    progress.finish(done);
    if (!quiet) {
        const ConvergencePoint& last = series.points.back();
        std::fprintf(stderr, "converge: %s: %lld %s in %.3f s, relative L1 %.6g\n", sequence.c_str(),
                     static_cast<long long>(last.iterations), integrator->unitName().c_str(), last.seconds,
                     last.relativeL1);
    }
    return series;
}

}  // namespace

ConvergenceResult runConvergence(const std::vector<std::string>& sequences, int64_t iterations,
                                 const Film& reference, const IntegratorFactory& make,
                                 const ConvergenceOptions& options) {
    if (sequences.empty()) throw InputError("sequences: the list is empty");
    const std::vector<int64_t> schedule = logSpacedSchedule(iterations, options.pointsPerDecade);
    ConvergenceResult result;
    // One after another on this thread: "rand" is process-global state.
    for (const std::string& sequence : sequences) {
        result.series.push_back(runOne(sequence, iterations, reference, make, schedule, options.quiet));
        if ((result.signal = interruptSignal()) != 0) break;
    }
    return result;
}

std::string convergenceCsv(const ConvergenceResult& result) {
    std::string csv = "sequence,iterations,seconds,relative_l1\n";
    for (const ConvergenceSeries& s : result.series) {
        // Registry names never need quoting; quote anyway if a caller passes one that does.
        std::string name = s.sequence;
        if (name.find_first_of(",\"\n") != std::string::npos) {
            std::string q = "\"";
            for (char c : name) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
            name = q + "\"";
        }
        for (const ConvergencePoint& p : s.points) {
            char buf[96];
            // %.9g keeps the error to float-level precision and round-trips the ratios we plot.
            std::snprintf(buf, sizeof buf, ",%lld,%.6f,%.9g\n", static_cast<long long>(p.iterations), p.seconds,
                          p.relativeL1);
            csv += name + buf;
        }
    }
    return csv;
}

void writeConvergenceCsv(const std::string& path, const ConvergenceResult& result, AtomicFileSet* together) {
    writeTextAtomically(path, convergenceCsv(result), together);
}

void writeConvergenceSvg(const std::string& path, const ConvergenceResult& result, const std::string& title,
                         AtomicFileSet* together) {
    LogLogPlot plot;
    plot.title = title;
    plot.xLabel = "number of iterations";
    plot.yLabel = "relative L1 error";
    for (const ConvergenceSeries& s : result.series) {
        PlotSeries ps{s.sequence, {}, {}};
        for (const ConvergencePoint& p : s.points) {
            ps.x.push_back(double(p.iterations));
            ps.y.push_back(p.relativeL1);
        }
        plot.series.push_back(std::move(ps));
    }
    // Cap the y axis at an error of 10 (1000%): a diverging sequence
    // (Hammersley reaches 1e7) would otherwise squash every other curve.
    double yMin = kMaxPlottedError, yMax = 0;
    for (const PlotSeries& ps : plot.series)
        for (double y : ps.y)
            if (std::isfinite(y) && y > 0) yMin = std::min(yMin, y), yMax = std::max(yMax, y);
    yMax = std::min(yMax, kMaxPlottedError);
    if (yMax > 0) plot.yRange = decadeRange(std::min(yMin, yMax), yMax);
    writeLogLogSvg(path, plot, together);
}

}  // namespace rb
