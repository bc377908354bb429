#include "rb/render/progress.h"
#include "rb/render/render_loop.h"

#include <gtest/gtest.h>

namespace rb {

namespace {
/// Counts iterations; its image is one pixel holding the count.
class CountingIntegrator final : public Integrator {
public:
    void iterate(int64_t index) override {
        EXPECT_EQ(index, m_count);
        ++m_count;
    }
    Film image() const override {
        Film f(1, 1);
        f[0] = Rgb(float(m_count));
        return f;
    }
    std::vector<const ImageSum*> imageSums() const override { return {}; }  // no sums: a count
    int64_t estimateCount() const override { return m_count; }
    std::string describe() const override { return "counting"; }
    int64_t m_count = 0;
};
}  // namespace

TEST(RenderLoop, RunsExactlyTheRequestedIterationsAndCheckpoints) {
    CountingIntegrator it;
    RenderSettings s;
    s.iterations = 10;
    s.writeEveryIterations = 3;
    s.quiet = true;
    std::vector<int64_t> written;
    RenderStats stats = runProgressive(it, s, [&](const Film& f, int64_t n) {
        EXPECT_EQ(f[0].r, float(n));
        written.push_back(n);
    });
    EXPECT_EQ(stats.iterations, 10);
    EXPECT_EQ(it.m_count, 10);
    EXPECT_EQ(written, (std::vector<int64_t>{3, 6, 9}));
}

TEST(RenderLoop, TimeLimitStopsTheRun) {
    CountingIntegrator it;
    RenderSettings s;
    s.timeSeconds = 0.05;
    s.quiet = true;
    RenderStats stats = runProgressive(it, s);
    EXPECT_GE(stats.seconds, 0.05);
    EXPECT_GE(stats.iterations, 1);
}

TEST(Progress, LineShowsCountRateAndEta) {
    std::string line = Progress::format("iterations", 50, 200, 2.0, 0);
    EXPECT_NE(line.find("50/200 iterations"), std::string::npos) << line;
    EXPECT_NE(line.find("25.0 iterations/s"), std::string::npos) << line;
    EXPECT_NE(line.find("ETA 6.0s"), std::string::npos) << line;
    // A time limit that comes first shortens the ETA.
    EXPECT_NE(Progress::format("spp", 50, 200, 2.0, 3.0).find("ETA 1.0s"), std::string::npos);
}

}  // namespace rb
