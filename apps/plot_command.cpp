#include "commands.h"

#include "rb/core/error.h"
#include "rb/experiments/svg_plot.h"
#include "rb/core/text.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace rb::cli {

namespace {
std::vector<std::string> splitCsvLine(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    return fields;
}

size_t columnIndex(const std::vector<std::string>& header, const std::string& name, const std::string& file) {
    for (size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return i;
    throw InputError(FileLoc{file, 1}, "no column \"" + name + "\" (columns: " + joined(header) + ")");
}
}  // namespace

int PlotCommand::run() {
    std::ifstream in(csv);
    if (!in) throw InputError(FileLoc{csv}, "cannot open the file");
    checkOutputPath("--output", output, ".svg");
    std::string line;
    if (!std::getline(in, line)) throw InputError(FileLoc{csv}, "empty file: expected a header row");
    std::vector<std::string> header = splitCsvLine(line);
    size_t xi = columnIndex(header, xColumn, csv), yi = columnIndex(header, yColumn, csv),
           gi = columnIndex(header, groupColumn, csv);
    LogLogPlot plot;
    plot.title = title.empty() ? yColumn + " against " + xColumn : title;
    plot.xLabel = xColumn;
    plot.yLabel = yColumn;
    std::map<std::string, size_t> seriesOf;  // group value -> index, in order of first appearance
    for (int lineNo = 2; std::getline(in, line); ++lineNo) {
        if (line.empty()) continue;
        std::vector<std::string> f = splitCsvLine(line);
        if (f.size() != header.size())
            throw InputError(FileLoc{csv, lineNo}, std::to_string(f.size()) + " fields, the header has " +
                                                      std::to_string(header.size()));
        double x, y;
        try {
            x = std::stod(f[xi]);
            y = std::stod(f[yi]);
        } catch (const std::exception&) {
            throw InputError(FileLoc{csv, lineNo}, xColumn + "/" + yColumn + ": not a number");
        }
        auto [it, added] = seriesOf.try_emplace(f[gi], plot.series.size());
        if (added) plot.series.push_back(PlotSeries{f[gi], {}, {}});
        plot.series[it->second].x.push_back(x);
        plot.series[it->second].y.push_back(y);
    }
    writeLogLogSvg(output, plot);
    return 0;
}

}  // namespace rb::cli
