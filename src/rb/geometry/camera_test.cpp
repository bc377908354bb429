#include "rb/geometry/camera.h"

#include "rb/core/frame.h"
#include "rb/core/math.h"
#include "rb/sampling/rng.h"
#include "rb/testing/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace rb {
namespace {

CameraDesc cornellCamera() {
    CameraDesc desc;
    desc.position = Vec3(278, 273, -800);
    desc.lookAt = Vec3(278, 273, 0);
    desc.up = Vec3(0, 1, 0);
    desc.vfovDegrees = 39.3f;
    desc.width = 64;
    desc.height = 48;
    return desc;
}

TEST(Camera, GenerateRayThenProjectReturnsTheRasterPoint) {
    Camera camera(cornellCamera());
    Rng rng(5);
    for (int i = 0; i < 1000; ++i) {
        Vec2 raster(rng.next1D() * float(camera.width()), rng.next1D() * float(camera.height()));
        Ray ray = camera.generateRay(raster);
        EXPECT_NEAR(length(ray.d), 1.0f, 1e-5f);
        auto back = camera.project(ray.o + ray.d * (100.0f + 1000.0f * rng.next1D()));
        ASSERT_TRUE(back.has_value());
        EXPECT_NEAR(back->x, raster.x, 2e-3f);
        EXPECT_NEAR(back->y, raster.y, 2e-3f);
    }
}

TEST(Camera, CentrePixelLooksAlongForward) {
    Camera camera(cornellCamera());
    Ray ray = camera.generateRay(Vec2(0.5f * float(camera.width()), 0.5f * float(camera.height())));
    EXPECT_NEAR(length(ray.d - Vec3(0, 0, 1)), 0.0f, 1e-6f);
    EXPECT_EQ(ray.o, Vec3(278, 273, -800));
}

TEST(Camera, CornellRedWallAtX556IsOnTheLeft) {
    // Looking +z with up +y, screen right is -x (right-handed world), so the
    // wall at x = 556 appears on the left of the image [Cornell box data].
    Camera camera(cornellCamera());
    auto left = camera.project(Vec3(556, 273, 559.2f));
    auto right = camera.project(Vec3(0, 273, 559.2f));
    ASSERT_TRUE(left && right);
    EXPECT_LT(left->x, 0.5f * float(camera.width()));
    EXPECT_GT(right->x, 0.5f * float(camera.width()));
    // Raster y grows downwards: the ceiling is near the top.
    auto ceiling = camera.project(Vec3(278, 548.8f, 559.2f));
    ASSERT_TRUE(ceiling);
    EXPECT_LT(ceiling->y, 0.5f * float(camera.height()));
}

TEST(Camera, OpenGlConventionCameraSeesPlusXOnTheRight) {
    // The OpenGL default view (looking -z, up +y) has +x to the right.
    CameraDesc desc;
    desc.position = Vec3(0, 0, 0);
    desc.lookAt = Vec3(0, 0, -1);
    Camera camera(desc);
    auto p = camera.project(Vec3(0.1f, 0, -1));
    ASSERT_TRUE(p);
    EXPECT_GT(p->x, 0.5f * float(camera.width()));
    EXPECT_NEAR(p->y, 0.5f * float(camera.height()), 1e-3f);
    // Raster x increases to the right in generateRay too.
    Ray a = camera.generateRay(Vec2(10, 128)), b = camera.generateRay(Vec2(200, 128));
    EXPECT_LT(a.d.x, b.d.x);
}

/// Monte Carlo integral of We(ω) cosθ over directions in a cone around forward
/// that contains the film, split by film block. A pixel must integrate to 1
/// (∫_pixel We cosθ dω = 1, the normalisation the light tracer relies on), so
/// each block must integrate to its pixel count. Tolerance: 4 standard errors
/// estimated from the samples themselves; 17 checks × 2 cameras at 4σ give a
/// false-failure probability below 3e-3 (and the seed is fixed).
void expectImportanceIntegratesToPixelCount(const CameraDesc& desc) {
    Camera camera(desc);
    constexpr int kBlocks = 4;
    float tanHalfV = std::tan(0.5f * desc.vfovDegrees * kPi / 180.0f);
    float tanHalfH = tanHalfV * float(desc.width) / float(desc.height);
    // Cone through the film corners, slightly widened.
    double cosMax = std::cos(std::atan(1.01 * std::sqrt(double(sqr(tanHalfH) + sqr(tanHalfV)))));
    double coneSolidAngle = 2.0 * double(kPi) * (1.0 - cosMax);
    Frame frame(camera.forward());
    Rng rng(31, 7);
    constexpr int kSamples = 1 << 20;
    std::vector<double> sum(kBlocks * kBlocks, 0.0), sumSq(kBlocks * kBlocks, 0.0);
    double all = 0, allSq = 0;  // every sample, with no project() test: We itself must vanish off the film
    for (int i = 0; i < kSamples; ++i) {
        double cosTheta = 1.0 - rng.next1Dd() * (1.0 - cosMax);
        double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
        double phi = 2.0 * double(kPi) * rng.next1Dd();
        Vec3 dir = frame.toWorld(Vec3(float(std::cos(phi) * sinTheta), float(std::sin(phi) * sinTheta), float(cosTheta)));
        double f = double(camera.importance(dir)) * double(dot(dir, camera.forward())) * coneSolidAngle;
        all += f;
        allSq += f * f;
        auto raster = camera.project(desc.position + dir);
        if (!raster) continue;
        int bx = std::min(kBlocks - 1, int(raster->x * kBlocks / float(desc.width)));
        int by = std::min(kBlocks - 1, int(raster->y * kBlocks / float(desc.height)));
        sum[size_t(by * kBlocks + bx)] += f;
        sumSq[size_t(by * kBlocks + bx)] += f * f;
    }
    double pixelsPerBlock = double(desc.width) * double(desc.height) / (kBlocks * kBlocks);
    std::vector<test::Comparison> blocks;
    auto expectMean = [&](double s, double sSq, double expected, const std::string& what) {
        double mean = s / kSamples;
        double stdError = std::sqrt((sSq / kSamples - mean * mean) / kSamples);
        EXPECT_NEAR(mean, expected, 4.0 * stdError) << what;
        blocks.push_back({what, expected, stdError});
    };
    for (size_t b = 0; b < sum.size(); ++b) expectMean(sum[b], sumSq[b], pixelsPerBlock, "block " + std::to_string(b));
    test::expectResolves(test::weakest(blocks), 4.0);
    expectMean(all, allSq, double(desc.width) * double(desc.height), "whole cone");
    test::expectResolves(blocks.back(), 4.0);
}

TEST(Camera, ImportanceIsZeroOutsideTheFilm) {
    Camera camera(cornellCamera());
    EXPECT_GT(camera.importance(Vec3(0, 0, 1)), 0.0f);
    EXPECT_EQ(camera.importance(Vec3(0, 0, -1)), 0.0f);
    // 30° off axis horizontally is outside a 39.3° x 52° (4:3) field of view.
    EXPECT_EQ(camera.importance(normalize(Vec3(std::tan(0.5236f), 0, 1))), 0.0f);
    EXPECT_EQ(camera.importance(normalize(Vec3(0, std::tan(0.35f), 1))), 0.0f);
}

TEST(Camera, ImportanceTimesCosineIntegratesToOnePerPixel) {
    expectImportanceIntegratesToPixelCount(cornellCamera());
    // Wide, non-square film: cos^4 falls to 0.03 at the corners here, so a wrong
    // power of cosθ would fail the corner blocks by far more than 4σ.
    CameraDesc wide;
    wide.position = Vec3(1, 2, 3);
    wide.lookAt = Vec3(2, 2, 4);
    wide.vfovDegrees = 90.0f;
    wide.width = 64;
    wide.height = 32;
    expectImportanceIntegratesToPixelCount(wide);
}

}  // namespace
}  // namespace rb
