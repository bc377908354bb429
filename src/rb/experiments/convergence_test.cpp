#include "rb/core/error.h"
#include "rb/experiments/convergence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace rb {

namespace {

/// Noise-free stand-in: after n iterations every pixel is 1 + scale/n, so
/// against a reference of ones the relative L1 error is exactly scale/n
/// (up to the float rounding of the pixel value).
class FakeIntegrator final : public Integrator {
public:
    explicit FakeIntegrator(double scale) : m_scale(scale) {}
    void iterate(int64_t index) override {
        EXPECT_EQ(index, m_done) << "iterations must come in order";
        ++m_done;
    }
    Film image() const override {
        Film f(4, 3);
        const float v = float(1.0 + m_scale / double(m_done));
        for (Rgb& p : f.pixels()) p = Rgb(v, v, v);
        return f;
    }
    std::vector<const ImageSum*> imageSums() const override { return {}; }  // an image by formula
    int64_t estimateCount() const override { return m_done; }
    std::string describe() const override { return "fake scale=" + std::to_string(m_scale); }

private:
    double m_scale;
    int64_t m_done = 0;
};

Film ones(int w, int h) {
    Film f(w, h);
    for (Rgb& p : f.pixels()) p = Rgb(1.0f, 1.0f, 1.0f);
    return f;
}

std::unique_ptr<Integrator> makeFake(const std::string& sequence) {
    return std::make_unique<FakeIntegrator>(sequence == "half" ? 0.5 : 1.0);
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string tempPath(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / ("rb_experiments_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

}  // namespace

TEST(LogSchedule, TenPerDecadeIsRoundedPowersOfTenToTheTenthDeduplicated) {
    // round(10^(k/10)), k = 0..20, by hand: 1 1 2 2 3 3 4 5 6 8 10 13 16 20 25 32 40 50 63 79 100.
    const std::vector<int64_t> expected = {1, 2, 3, 4, 5, 6, 8, 10, 13, 16, 20, 25, 32, 40, 50, 63, 79, 100};
    EXPECT_EQ(logSpacedSchedule(100, 10), expected);
}

TEST(LogSchedule, StartsAtOneEndsAtNStrictlyIncreasingWithFullDecades) {
    for (int64_t n : {int64_t(1), int64_t(2), int64_t(7), int64_t(10), int64_t(1500), int64_t(123457)}) {
        for (int perDecade : {1, 4, 10}) {
            auto s = logSpacedSchedule(n, perDecade);
            ASSERT_FALSE(s.empty());
            EXPECT_EQ(s.front(), 1) << n;
            EXPECT_EQ(s.back(), n) << n;
            for (size_t i = 1; i < s.size(); ++i) ASSERT_LT(s[i - 1], s[i]) << n << " " << i;
            // Above 10 the rounding no longer merges points: each whole decade
            // [10^d, 10^(d+1)) below n holds exactly perDecade of them.
            for (int64_t lo = 10; lo * 10 <= n; lo *= 10) {
                int64_t count = 0;
                for (int64_t c : s) count += (c >= lo && c < lo * 10);
                EXPECT_EQ(count, perDecade) << "n " << n << " decade " << lo;
            }
        }
    }
}

TEST(LogSchedule, RejectsFewerThanOneIteration) {
    EXPECT_THROW(logSpacedSchedule(0), InputError);
    EXPECT_THROW(logSpacedSchedule(10, 0), InputError);
}

TEST(Convergence, RecordsRelativeL1OfKnownFakeErrorAtEveryScheduledCount) {
    const int64_t n = 100;
    std::vector<std::string> asked;
    auto make = [&](const std::string& seq) {
        asked.push_back(seq);
        return makeFake(seq);
    };
    ConvergenceResult r = runConvergence({"one", "half"}, n, ones(4, 3), make, {10, true});
    EXPECT_EQ(asked, (std::vector<std::string>{"one", "half"}));
    ASSERT_EQ(r.series.size(), 2u);
    const auto schedule = logSpacedSchedule(n, 10);
    // Pixel value 1 + s/n is rounded to float: error ≤ half an ulp at [1,2), 2^-24.
    const double tol = 0x1p-24 * 1.01;
    for (size_t s = 0; s < 2; ++s) {
        const double scale = s == 0 ? 1.0 : 0.5;
        ASSERT_EQ(r.series[s].points.size(), schedule.size());
        EXPECT_EQ(r.series[s].description, s == 0 ? "fake scale=1.000000" : "fake scale=0.500000");
        double lastSeconds = 0;
        for (size_t i = 0; i < schedule.size(); ++i) {
            const ConvergencePoint& p = r.series[s].points[i];
            EXPECT_EQ(p.iterations, schedule[i]);
            EXPECT_NEAR(p.relativeL1, scale / double(p.iterations), tol) << s << " " << i;
            EXPECT_GE(p.seconds, lastSeconds);
            lastSeconds = p.seconds;
        }
    }
}

TEST(Convergence, CsvHasHeaderAndOneRowPerPointWithParsableNumbers) {
    ConvergenceResult r = runConvergence({"one", "half"}, 1000, ones(4, 3), makeFake, {10, true});
    std::istringstream csv(convergenceCsv(r));
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line, "sequence,iterations,seconds,relative_l1");
    size_t rows = 0;
    while (std::getline(csv, line)) {
        std::istringstream row(line);
        std::string seq, it, sec, err;
        std::getline(row, seq, ',');
        std::getline(row, it, ',');
        std::getline(row, sec, ',');
        std::getline(row, err, ',');
        const double scale = seq == "half" ? 0.5 : 1.0;
        EXPECT_TRUE(seq == "one" || seq == "half") << line;
        EXPECT_GE(std::stod(sec), 0.0);
        // %.9g keeps 9 significant digits: relative rounding ≤ 5e-9, plus the float pixel.
        EXPECT_NEAR(std::stod(err), scale / std::stod(it), 0x1p-24 * 1.01 + 5e-9) << line;
        ++rows;
    }
    EXPECT_EQ(rows, 2 * logSpacedSchedule(1000).size());
}

TEST(Convergence, WritesCsvAndSvgAtomicallyAndRejectsMissingFolder) {
    ConvergenceResult r = runConvergence({"one", "half"}, 50, ones(4, 3), makeFake, {10, true});
    const std::string csvPath = tempPath("conv.csv"), svgPath = tempPath("conv.svg");
    writeConvergenceCsv(csvPath, r);
    EXPECT_EQ(readFile(csvPath), convergenceCsv(r));
    writeConvergenceSvg(svgPath, r, "test");
    const std::string svg = readFile(svgPath);
    size_t polylines = 0;
    for (size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++polylines;
    EXPECT_EQ(polylines, 2u);
    EXPECT_THROW(writeConvergenceCsv(tempPath("no_such_folder/conv.csv"), r), InputError);
    std::filesystem::remove_all(std::filesystem::path(csvPath).parent_path());
}

TEST(Convergence, PlotCapsTheErrorAxisAtTen) {
    // scale 1e8: errors from 1e8 down to 1e6, like a diverging Hammersley run.
    auto make = [](const std::string& seq) -> std::unique_ptr<Integrator> {
        return std::make_unique<FakeIntegrator>(seq == "wild" ? 1e8 : 1.0);
    };
    ConvergenceResult r = runConvergence({"one", "wild"}, 100, ones(4, 3), make, {10, true});
    const std::string path = tempPath("capped.svg");
    writeConvergenceSvg(path, r);
    const std::string svg = readFile(path);
    EXPECT_NE(svg.find(">10</text>"), std::string::npos);
    EXPECT_EQ(svg.find(">1e8</text>"), std::string::npos);
    EXPECT_EQ(svg.find(">100</text>", svg.find(">0.01</text>")), std::string::npos) << "y axis goes 0.01..10";
    std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

TEST(Convergence, RejectsEmptySequenceListAndMismatchedReference) {
    EXPECT_THROW(runConvergence({}, 10, ones(4, 3), makeFake, {10, true}), InputError);
    EXPECT_THROW(runConvergence({"one"}, 10, ones(5, 3), makeFake, {10, true}), InputError);
}

}  // namespace rb
