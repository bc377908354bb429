#pragma once
// A small SVG writer for log-log line plots like SK98 Figure 7: decade ticks
// and labels on both axes, one polyline per series, a legend, a title and
// axis labels. No dependencies; output is plain SVG 1.1.

#include "rb/core/atomic_file.h"

#include <optional>
#include <string>
#include <vector>

namespace rb {

struct PlotSeries {
    std::string label;
    std::vector<double> x, y;  ///< same length; points with x ≤ 0 or y ≤ 0 or non-finite are skipped
};

/// An axis range; decadeRange() rounds data out to whole decades.
struct LogRange {
    double lo = 1, hi = 10;
};
/// [10^floor(log10 minValue), 10^ceil(log10 maxValue)], at least one decade
/// wide; [1, 10] if there is no positive data.
LogRange decadeRange(double minValue, double maxValue);

struct LogLogPlot {
    std::string title, xLabel, yLabel;
    std::vector<PlotSeries> series;
    int width = 720, height = 480;  ///< viewBox size in user units
    /// Fixed axis ranges (whole decades, lo > 0); unset = decadeRange of the
    /// data. Lines leaving a fixed range are clipped at the plot area's edge.
    std::optional<LogRange> xRange, yRange;
};

/// The plot as an SVG document.
std::string renderLogLogSvg(const LogLogPlot& plot);
/// renderLogLogSvg written atomically (InputError naming the path on failure).
void writeLogLogSvg(const std::string& path, const LogLogPlot& plot, AtomicFileSet* together = nullptr);

}  // namespace rb
