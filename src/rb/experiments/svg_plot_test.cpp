#include "rb/experiments/svg_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace rb {

namespace {

/// Minimal XML check: every start tag is closed in order (self-closing
/// allowed), skipping the <?xml ...?> prolog. Returns the root tag's name or
/// "" if unbalanced.
std::string balancedRoot(const std::string& xml) {
    std::vector<std::string> stack;
    std::string root;
    for (size_t at = xml.find('<'); at != std::string::npos; at = xml.find('<', at + 1)) {
        const size_t end = xml.find('>', at);
        if (end == std::string::npos) return "";
        const std::string tag = xml.substr(at + 1, end - at - 1);
        if (tag.empty() || tag[0] == '?') continue;
        if (tag[0] == '/') {
            if (stack.empty() || stack.back() != tag.substr(1)) return "";
            stack.pop_back();
        } else {
            const std::string name = tag.substr(0, tag.find_first_of(" \n/"));
            if (stack.empty() && !root.empty()) return "";  // a second root
            if (root.empty()) root = name;
            if (tag.back() != '/') stack.push_back(name);
        }
        at = end;
    }
    return stack.empty() ? root : "";
}

std::string attribute(const std::string& tag, const std::string& name) {
    const size_t at = tag.find(" " + name + "=\"");
    if (at == std::string::npos) return "";
    const size_t start = at + name.size() + 3;
    return tag.substr(start, tag.find('"', start) - start);
}

/// The points of each <polyline>, in order.
std::vector<std::vector<std::pair<double, double>>> polylines(const std::string& svg) {
    std::vector<std::vector<std::pair<double, double>>> out;
    for (size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) {
        std::istringstream pts(attribute(svg.substr(at, svg.find('>', at) - at), "points"));
        std::vector<std::pair<double, double>> line;
        std::string pair;
        while (pts >> pair) {
            const size_t comma = pair.find(',');
            line.emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
        }
        out.push_back(line);
    }
    return out;
}

LogLogPlot figure7Like() {
    LogLogPlot plot;
    plot.title = "Error of stochastic iteration in the Cornell box";
    plot.xLabel = "number of iterations";
    plot.yLabel = "L1 error";
    // One decade of x per half decade of y: mapped points must be equally spaced.
    plot.series.push_back({"rand", {1, 10, 100, 1000, 10000}, {1, std::sqrt(0.1), 0.1, std::sqrt(0.001), 0.01}});
    plot.series.push_back({"hammersley", {1, 10, 100}, {0.5, 0.2, 0.3}});
    return plot;
}

}  // namespace

TEST(SvgPlot, DecadeRangeRoundsOutToWholeDecades) {
    EXPECT_DOUBLE_EQ(decadeRange(0.013, 0.9).lo, 0.01);
    EXPECT_DOUBLE_EQ(decadeRange(0.013, 0.9).hi, 1.0);
    EXPECT_DOUBLE_EQ(decadeRange(3, 3000).lo, 1.0);
    EXPECT_DOUBLE_EQ(decadeRange(3, 3000).hi, 1e4);
    EXPECT_DOUBLE_EQ(decadeRange(10, 100).lo, 10.0);
    EXPECT_DOUBLE_EQ(decadeRange(10, 100).hi, 100.0);
    EXPECT_DOUBLE_EQ(decadeRange(1, 1).hi, 10.0);  // at least one decade
}

TEST(SvgPlot, IsBalancedSvgWithOnePolylinePerSeriesInsideViewBox) {
    LogLogPlot plot = figure7Like();
    const std::string svg = renderLogLogSvg(plot);
    EXPECT_EQ(balancedRoot(svg), "svg");
    EXPECT_NE(svg.find("viewBox=\"0 0 720.00 480.00\""), std::string::npos);
    auto lines = polylines(svg);
    ASSERT_EQ(lines.size(), plot.series.size());
    for (size_t s = 0; s < lines.size(); ++s) {
        EXPECT_EQ(lines[s].size(), plot.series[s].x.size());
        for (auto [x, y] : lines[s]) {
            EXPECT_GE(x, 0.0);
            EXPECT_LE(x, double(plot.width));
            EXPECT_GE(y, 0.0);
            EXPECT_LE(y, double(plot.height));
        }
    }
    for (const char* label : {">rand<", ">hammersley<", ">number of iterations<", ">L1 error<", ">0.01<", ">10000<"})
        EXPECT_NE(svg.find(label), std::string::npos) << label;
}

TEST(SvgPlot, MapsLogValuesLinearlyOntoThePlotArea) {
    auto lines = polylines(renderLogLogSvg(figure7Like()));
    const auto& p = lines[0];  // x = 10^0..10^4 on axis [1,1e4], y = 10^0..10^-2 on [0.01,1]
    ASSERT_EQ(p.size(), 5u);
    // Ends at the plot area's corners: left < right, top (y = 1) above bottom (y = 0.01).
    EXPECT_LT(p[0].first, p[4].first);
    EXPECT_LT(p[0].second, p[4].second);
    for (size_t i = 1; i < 4; ++i) {
        const double t = double(i) / 4;  // log-linear position
        EXPECT_NEAR(p[i].first, p[0].first + t * (p[4].first - p[0].first), 0.011) << i;
        EXPECT_NEAR(p[i].second, p[0].second + t * (p[4].second - p[0].second), 0.011) << i;
    }
}

TEST(SvgPlot, SkipsNonPositivePointsAndEscapesText) {
    LogLogPlot plot;
    plot.title = "a < b & \"c\"";
    plot.series.push_back({"s", {1, 10, 100, 1000}, {0.1, 0.0, -1, 0.01}});
    plot.series.push_back({"empty", {}, {}});
    const std::string svg = renderLogLogSvg(plot);
    EXPECT_EQ(balancedRoot(svg), "svg");
    EXPECT_NE(svg.find("a &lt; b &amp; &quot;c&quot;"), std::string::npos);
    auto lines = polylines(svg);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0].size(), 2u);
    EXPECT_EQ(lines[1].size(), 0u);
}

TEST(SvgPlot, FixedRangeKeepsAxesAndClipsPointsOutsideIt) {
    LogLogPlot plot = figure7Like();
    plot.series[1].y = {0.5, 100.0, 0.3};  // leaves a [0.01, 1] y axis at the top
    plot.yRange = LogRange{0.01, 1};
    const std::string svg = renderLogLogSvg(plot);
    EXPECT_EQ(balancedRoot(svg), "svg");
    EXPECT_EQ(svg.find(">100<", svg.find("<polyline")), std::string::npos) << "no y label beyond the range";
    auto lines = polylines(svg);
    ASSERT_EQ(lines.size(), 2u);
    // rand's y = 1 point is the top edge; hammersley's y = 100 lies two decades
    // (its y = 0.1 to 1 spacing twice) above it, clipped by the plot area.
    const double top = lines[0][0].second, decade = lines[0][2].second - lines[0][0].second;
    EXPECT_NEAR(lines[1][1].second, top - 2 * decade, 0.011);
    EXPECT_NE(svg.find("<clipPath id=\"plotArea\">"), std::string::npos);
    EXPECT_NE(svg.find("<polyline clip-path=\"url(#plotArea)\""), std::string::npos);
}

}  // namespace rb
