// Each built-in paper scene renders with the ray-bundle method without NaN or
// Inf, and gives a non-black image (every scene is lit).
#include "rb/scene/loader.h"
#include "rb/transport/bundle/bundle.h"

#include <gtest/gtest.h>

#include <cctype>
#include <string>

using namespace rb;

namespace {

class PaperSceneRender : public ::testing::TestWithParam<std::string> {};

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
    std::string n;
    for (char c : info.param) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return n;
}

}  // namespace

TEST_P(PaperSceneRender, BundleGivesAFiniteLitImageIn20Iterations) {
    LoadOptions lo;
    lo.width = 48;
    lo.height = 32;
    auto scene = loadScene(GetParam(), lo);
    RenderSettings rs;
    rs.iterations = 20;
    rs.seed = 1;
    rs.quiet = true;
    auto integrator = makeBundleIntegrator(*scene, rs);
    for (int64_t i = 0; i < rs.iterations; ++i) integrator->iterate(i);
    const Film img = integrator->image();
    ASSERT_EQ(img.width(), 48);
    EXPECT_TRUE(img.allFinite());
    const Rgb m = img.mean();
    EXPECT_GT(m.r + m.g + m.b, 0.0f);
}

INSTANTIATE_TEST_SUITE_P(Scenes, PaperSceneRender,
                         ::testing::Values("room", "flake", "terrain:light=sun", "terrain:light=overcast",
                                           "terrain:light=dusk,waves=1"),
                         testName);
