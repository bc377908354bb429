#include "rb/experiments/svg_plot.h"

#include "rb/core/check.h"
#include "rb/core/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace rb {

namespace {

// Margins around the plot area, in user units: room for tick labels on the
// left and bottom, the title on top.
constexpr double kLeft = 80, kRight = 20, kTop = 40, kBottom = 60;
constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                    "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

bool plottable(double x, double y) { return std::isfinite(x) && std::isfinite(y) && x > 0 && y > 0; }

std::string escapeXml(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

/// "0.01", "1", "1000" for moderate exponents, "1e-7" beyond.
std::string decadeLabel(int k) {
    char buf[32];
    if (k >= -4 && k <= 5)
        std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -k), std::pow(10.0, k));
    else
        std::snprintf(buf, sizeof buf, "1e%d", k);
    return buf;
}

/// Maps a value on a log axis [range.lo, range.hi] to [p0, p1].
struct LogMap {
    double l0, l1, p0, p1;
    LogMap(LogRange r, double a, double b) : l0(std::log10(r.lo)), l1(std::log10(r.hi)), p0(a), p1(b) {}
    double operator()(double v) const { return p0 + (std::log10(v) - l0) / (l1 - l0) * (p1 - p0); }
};

void text(std::string& svg, double x, double y, const std::string& anchor, const std::string& s,
          const std::string& extra = "") {
    svg += "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" text-anchor=\"" + anchor + "\"" + extra + ">" +
           escapeXml(s) + "</text>\n";
}

void line(std::string& svg, double x0, double y0, double x1, double y1, const std::string& style) {
    svg += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(x1) + "\" y2=\"" + num(y1) +
           "\" " + style + "/>\n";
}

/// Grid, ticks and labels of one axis; `horizontal` is the x axis.
void drawAxis(std::string& svg, LogRange range, const LogMap& map, bool horizontal, double left,
              double right, double top, double bottom) {
    const int k0 = int(std::lround(std::log10(range.lo))), k1 = int(std::lround(std::log10(range.hi)));
    const int decades = k1 - k0;
    const int labelStep = std::max(1, (decades + 9) / 10);  // at most ~10 labels
    for (int k = k0; k <= k1; ++k) {
        const double p = map(std::pow(10.0, k));
        if (horizontal) {
            line(svg, p, top, p, bottom, "stroke=\"#dddddd\"");
            line(svg, p, bottom, p, bottom + 6, "stroke=\"black\"");
            if ((k - k0) % labelStep == 0) text(svg, p, bottom + 20, "middle", decadeLabel(k));
        } else {
            line(svg, left, p, right, p, "stroke=\"#dddddd\"");
            line(svg, left - 6, p, left, p, "stroke=\"black\"");
            if ((k - k0) % labelStep == 0) text(svg, left - 9, p + 4, "end", decadeLabel(k));
        }
        // Minor ticks at 2..9 × 10^k while they stay readable.
        if (k < k1 && decades <= 6) {
            for (int m = 2; m <= 9; ++m) {
                const double q = map(m * std::pow(10.0, k));
                if (horizontal)
                    line(svg, q, bottom, q, bottom + 3, "stroke=\"black\"");
                else
                    line(svg, left - 3, q, left, q, "stroke=\"black\"");
            }
        }
    }
}

}  // namespace

LogRange decadeRange(double minValue, double maxValue) {
    if (!(minValue > 0) || !(maxValue >= minValue) || !std::isfinite(maxValue)) return {};
    double lo = std::pow(10.0, std::floor(std::log10(minValue)));
    double hi = std::pow(10.0, std::ceil(std::log10(maxValue)));
    if (hi <= lo) hi = lo * 10;
    return {lo, hi};
}

std::string renderLogLogSvg(const LogLogPlot& plot) {
    const double w = plot.width, h = plot.height;
    const double left = kLeft, right = w - kRight, top = kTop, bottom = h - kBottom;

    // Data extent over plottable points only.
    double xMin = std::numeric_limits<double>::infinity(), xMax = 0, yMin = xMin, yMax = 0;
    for (const PlotSeries& s : plot.series)
        for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
            if (plottable(s.x[i], s.y[i])) {
                xMin = std::min(xMin, s.x[i]), xMax = std::max(xMax, s.x[i]);
                yMin = std::min(yMin, s.y[i]), yMax = std::max(yMax, s.y[i]);
            }
    const LogRange xr = plot.xRange.value_or(decadeRange(xMin, xMax));
    const LogRange yr = plot.yRange.value_or(decadeRange(yMin, yMax));
    RB_CHECK(xr.lo > 0 && xr.hi > xr.lo && yr.lo > 0 && yr.hi > yr.lo);
    const LogMap mx(xr, left, right), my(yr, bottom, top);

    std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + num(w) + "\" height=\"" +
           num(h) + "\" viewBox=\"0 0 " + num(w) + " " + num(h) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    svg += "<rect x=\"0\" y=\"0\" width=\"" + num(w) + "\" height=\"" + num(h) + "\" fill=\"white\"/>\n";
    drawAxis(svg, xr, mx, true, left, right, top, bottom);
    drawAxis(svg, yr, my, false, left, right, top, bottom);
    svg += "<rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(right - left) + "\" height=\"" +
           num(bottom - top) + "\" fill=\"none\" stroke=\"black\"/>\n";
    text(svg, w / 2, top / 2 + 6, "middle", plot.title, " font-size=\"15\"");
    text(svg, (left + right) / 2, h - 15, "middle", plot.xLabel);
    const std::string yc = num(18) + "," + num((top + bottom) / 2);
    text(svg, 18, (top + bottom) / 2, "middle", plot.yLabel, " transform=\"rotate(-90 " + yc + ")\"");

    // One polyline per series (empty if nothing is plottable), clipped to the
    // plot area for fixed ranges, then the legend.
    svg += "<clipPath id=\"plotArea\"><rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" +
           num(right - left) + "\" height=\"" + num(bottom - top) + "\"/></clipPath>\n";
    for (size_t s = 0; s < plot.series.size(); ++s) {
        const PlotSeries& ser = plot.series[s];
        std::string pts;
        for (size_t i = 0; i < std::min(ser.x.size(), ser.y.size()); ++i)
            if (plottable(ser.x[i], ser.y[i]))
                // append(), not `" " + num(...)`: GCC 12 flags that with a false -Wrestrict.
                pts.append(pts.empty() ? "" : " ").append(num(mx(ser.x[i]))).append(1, ',').append(num(my(ser.y[i])));
        const std::string colour = kPalette[s % std::size(kPalette)];
        svg += "<polyline clip-path=\"url(#plotArea)\" fill=\"none\" stroke=\"" + colour +
               "\" stroke-width=\"1.5\" points=\"" + pts + "\"/>\n";
    }
    // Wide enough for the longest label at ~7 units per 12-unit glyph.
    size_t longest = 0;
    for (const PlotSeries& ps : plot.series) longest = std::max(longest, ps.label.size());
    const double rowH = 18, legendW = std::max(150.0, 40.0 + 7.0 * double(longest));
    const double lx = right - legendW - 8, ly = top + 8;
    if (!plot.series.empty())
        svg += "<rect x=\"" + num(lx) + "\" y=\"" + num(ly) + "\" width=\"" + num(legendW) + "\" height=\"" +
               num(rowH * double(plot.series.size()) + 6) + "\" fill=\"white\" stroke=\"#888888\"/>\n";
    for (size_t s = 0; s < plot.series.size(); ++s) {
        const double y = ly + 3 + rowH * (double(s) + 0.5);
        line(svg, lx + 8, y, lx + 32, y,
             "stroke=\"" + std::string(kPalette[s % std::size(kPalette)]) + "\" stroke-width=\"2\"");
        text(svg, lx + 38, y + 4, "start", plot.series[s].label);
    }
    svg += "</svg>\n";
    return svg;
}

void writeLogLogSvg(const std::string& path, const LogLogPlot& plot, AtomicFileSet* together) {
    writeTextAtomically(path, renderLogLogSvg(plot), together);
}

}  // namespace rb
