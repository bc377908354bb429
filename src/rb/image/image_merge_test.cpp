// ImageMerge, the one arithmetic of MPI ranks and `raybundle merge`: the
// estimate-weighted mean of the images, exactly as defined.
#include "rb/image/image_sum.h"

#include <gtest/gtest.h>

#include <random>

namespace rb {
namespace {

Film noise(int w, int h, uint32_t seed) {
    std::mt19937 g(seed);
    std::uniform_real_distribution<float> u(0.0f, 20.0f);
    Film f(w, h);
    for (Rgb& p : f.pixels()) p = Rgb(u(g), u(g), u(g));
    return f;
}

TEST(ImageMerge, IsTheEstimateWeightedMeanInDoubleRoundedOnce) {
    const std::vector<Film> images = {noise(7, 5, 1), noise(7, 5, 2), noise(7, 5, 3)};
    const std::vector<int64_t> counts = {300, 17, 4096};
    ImageMerge merge;
    for (size_t r = 0; r < images.size(); ++r) merge.add(images[r], counts[r]);
    EXPECT_EQ(merge.estimates(), 300 + 17 + 4096);
    const Film m = merge.result();
    for (size_t p = 0; p < m.size(); ++p)
        for (int c = 0; c < 3; ++c) {
            double sum = 0;
            for (size_t r = 0; r < images.size(); ++r) sum += double(counts[r]) * double(images[r][p][c]);
            EXPECT_EQ(m[p][c], float(sum / double(300 + 17 + 4096))) << p;
        }
}

TEST(ImageMerge, OneImageIsItselfWhateverItsCount) {
    const Film a = noise(9, 4, 7);
    for (int64_t n : {int64_t(1), int64_t(3), int64_t(1) << 40, int64_t(0)}) {
        ImageMerge merge;
        merge.add(a, n);
        EXPECT_EQ(merge.result().pixels(), a.pixels()) << n;
    }
}

TEST(ImageMerge, WithoutEstimatesTheFirstImageStands) {
    // Every run ended in burn-in: the light methods' images are then their M·Le alone.
    const Film a = noise(4, 4, 1), b = noise(4, 4, 2);
    ImageMerge merge;
    merge.add(a, 0);
    merge.add(b, 0);
    EXPECT_EQ(merge.result().pixels(), a.pixels());
    merge.add(b, 5);  // and a run with estimates outweighs them
    EXPECT_EQ(merge.result().pixels(), b.pixels());
}

}  // namespace
}  // namespace rb
