#pragma once
// The sequence experiment of SK98 §6.1 (Figure 7): run one integrator per
// source of randomization points and record the relative L1 error against a
// reference image at log-spaced iteration counts [SK98 Figures 7 and 10].

#include "rb/core/atomic_file.h"
#include "rb/image/film.h"
#include "rb/render/integrator.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rb {

/// Iteration counts 1 ≤ c_0 < c_1 < ... = n at which to measure: round(10^(k/perDecade))
/// for k = 0, 1, ... up to n, duplicates dropped, and n itself always last.
/// Throws InputError if n < 1 or perDecade < 1.
std::vector<int64_t> logSpacedSchedule(int64_t n, int perDecade = 10);

/// One measurement: the image after `iterations` iterations.
struct ConvergencePoint {
    int64_t iterations = 0;
    double seconds = 0;     ///< wall time spent in iterate() so far (image() and error excluded)
    double relativeL1 = 0;  ///< compareImages(image, reference).relativeL1, the paper's L1 error
};

/// All measurements of one sequence, in schedule order.
struct ConvergenceSeries {
    std::string sequence;
    std::string description;  ///< the integrator's describe()
    std::vector<ConvergencePoint> points;
};

struct ConvergenceResult {
    std::vector<ConvergenceSeries> series;  ///< in the order the sequences were given
    int signal = 0;  ///< SIGINT or SIGTERM if one stopped the runs (under an InterruptGuard); 0: all ran
};

/// Makes a fresh integrator whose randomization points come from `sequence`.
using IntegratorFactory = std::function<std::unique_ptr<Integrator>(const std::string& sequence)>;

struct ConvergenceOptions {
    int pointsPerDecade = 10;  ///< schedule density, see logSpacedSchedule
    bool quiet = false;        ///< no progress bar and no per-sequence summary on stderr
};

/// For each sequence in turn (not in parallel: the "rand" sequence is global
/// state), makes an integrator, runs `iterations` iterations (index 0, 1, ...)
/// and measures at logSpacedSchedule(iterations). Unless quiet, prints one
/// summary line per sequence to stderr. Stops between iterations when
/// interruptSignal() is set, with result.signal saying so. Throws InputError for iterations < 1,
/// an empty sequence list, or an image whose size differs from the reference.
ConvergenceResult runConvergence(const std::vector<std::string>& sequences, int64_t iterations,
                                 const Film& reference, const IntegratorFactory& make,
                                 const ConvergenceOptions& options = {});

/// CSV with header "sequence,iterations,seconds,relative_l1", one row per point.
std::string convergenceCsv(const ConvergenceResult& result);
/// convergenceCsv written atomically (InputError naming the path on failure).
void writeConvergenceCsv(const std::string& path, const ConvergenceResult& result, AtomicFileSet* together = nullptr);
/// A Figure-7-style log-log SVG (iterations vs relative L1, one line per
/// sequence), atomically. The y axis stops at an error of 10; a diverging
/// series leaves the plot through its top edge.
void writeConvergenceSvg(const std::string& path, const ConvergenceResult& result,
                         const std::string& title = "Relative L1 error vs iterations", AtomicFileSet* together = nullptr);

}  // namespace rb
