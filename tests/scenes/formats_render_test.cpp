// One scene in two file formats renders the same within the noise of the
// path tracer, and a mesh without a camera gets a view that shows the scene.
#include "rb/scene/loader.h"
#include "rb/testing/statistics.h"
#include "rb/transport/path_tracer/path_tracer.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

using namespace rb;

namespace {

const std::string kSource = RB_SOURCE_DIR;
constexpr int kSize = 32, kBlock = 8;
/// Renders per file and samples per pixel each: 24 × 64 resolve ±3.7% of the
/// glTF's weakest block (the light's), where 12 × 16 resolved ±14%.
constexpr int kRenders = 24, kSpp = 64;

Film render(const Scene& scene, uint64_t seed, int spp) {
    RenderSettings rs;
    rs.iterations = spp;
    rs.seed = seed;
    rs.quiet = true;
    auto pt = makePathTracer(scene, rs);
    for (int64_t i = 0; i < spp; ++i) pt->iterate(i);
    return pt->image();
}

// Luminance of each kBlock² block, one vector per block over the renders.
std::vector<std::vector<double>> blockSamples(const Scene& scene, uint64_t seedBase, int renders) {
    const int n = kSize / kBlock;
    std::vector<std::vector<double>> out(size_t(n * n));
    for (int r = 0; r < renders; ++r) {
        const Film f = render(scene, seedBase + uint64_t(r), kSpp);
        std::vector<double> blocks(out.size());
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) blocks[size_t((y / kBlock) * n + x / kBlock)] += double(f.at(x, y).luminance());
        for (size_t i = 0; i < out.size(); ++i) out[i].push_back(blocks[i]);
    }
    return out;
}

class SameSceneTwoFormats : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

}  // namespace

// kRenders renders of kSpp each per file, render r of both with the same seed: the
// same scene gives the same paths up to the float rounding of differently
// ordered triangles, so the per-render differences of a block's luminance
// cancel most of the noise (common random numbers), and their spread is the
// standard error of the difference. Every 8x8 block agrees within 4.5 of them
// (16 blocks: a false alarm at this level is below 1% even for t-distributed
// means). Independent seeds and 12 × 16 spp resolved only ±13% of the
// weakest block; the same seeds ±14% of the glTF's (its triangles differ, so
// its paths part from the OBJ's) and 0 of the pbrt's (the same scene, the
// same image).
TEST_P(SameSceneTwoFormats, EveryBlockAgreesWithinNoise) {
    LoadOptions lo;
    lo.width = lo.height = kSize;
    auto a = loadScene(kSource + "/" + GetParam().first, lo);
    auto b = loadScene(kSource + "/" + GetParam().second, lo);
    const auto sa = blockSamples(*a, 100, kRenders), sb = blockSamples(*b, 100, kRenders);
    double total = 0;
    std::vector<test::Comparison> blocks;
    for (size_t i = 0; i < sa.size(); ++i) {
        std::vector<double> difference;
        for (size_t r = 0; r < sa[i].size(); ++r) difference.push_back(sa[i][r] - sb[i][r]);
        const test::MeanAndError d = test::meanAndError(difference), ma = test::meanAndError(sa[i]);
        EXPECT_LE(std::fabs(d.mean), 4.5 * d.stdError + 1e-9 * ma.mean) << "block " << i << ": " << ma.mean << " vs "
                                                                         << ma.mean - d.mean;
        total += ma.mean;
        blocks.push_back({"block " + std::to_string(i), ma.mean, d.stdError});
    }
    EXPECT_GT(total, 0.0);
    // Blocks under a quarter of the mean block (the dark corners outside the
    // box) are not asserted.
    test::expectResolves(test::weakest(blocks, 0.25 * total / double(sa.size())), 4.5);
}

INSTANTIATE_TEST_SUITE_P(Formats, SameSceneTwoFormats,
                         ::testing::Values(std::make_pair("data/cornell-box.gltf", "data/cornell-box.obj"),
                                           std::make_pair("scenes/cornell.pbrt", "data/cornell-box.obj")),
                         [](const auto& p) {
                             const std::string ext = std::filesystem::path(p.param.first).extension().string();
                             return ext.substr(1) + "_vs_obj";
                         });

// The Cornell OBJ without its side-car camera: the default view looks in
// through the open side, so the red wall (x = 556) fills the left of the
// image and the green one the right, as with the side-car.
TEST(DefaultViewRender, TheCornellObjWithoutItsCameraShowsRedLeftAndGreenRight) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("rb_view_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(kSource + "/data/cornell-box.obj", dir / "box.obj",
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::copy_file(kSource + "/data/cornell-box.mtl", dir / "cornell-box.mtl",
                               std::filesystem::copy_options::overwrite_existing);
    LoadOptions lo;
    lo.width = lo.height = kSize;
    auto scene = loadScene((dir / "box.obj").string(), lo);
    std::filesystem::remove_all(dir);
    const Film f = render(*scene, 1, 64);
    // The side walls span about 16% to 27% of the width from each edge
    // (the box fills 68% of the film, its back wall 45%).
    Rgb left, right;
    for (int y = kSize / 4; y < 3 * kSize / 4; ++y)
        for (int x = 6; x < 8; ++x) {
            left += f.at(x, y);
            right += f.at(kSize - 1 - x, y);
        }
    EXPECT_GT(left.r, 2 * left.g) << "the red wall is on the left";
    EXPECT_GT(right.g, 1.5f * right.r) << "the green wall is on the right";
}
