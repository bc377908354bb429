// The default camera of a scene that brings none sees its lit front faces.
#include "rb/scene/default_view.h"
#include "rb/scene/builder.h"
#include "rb/scene/loader.h"
#include "rb/scene/shapes.h"
#include "rb/testing/temp_dir.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace rb;

namespace {

const std::string kData = std::string(RB_SOURCE_DIR) + "/data/";

}  // namespace

// The Cornell OBJ without its side-car camera: from +z (the old default) the
// camera saw the back wall's outside and the image was black; the chosen view
// looks in through the open side at -z.
TEST(DefaultView, TheCornellObjWithoutItsCameraIsSeenThroughItsOpenSide) {
    rb::test::TempDir dir("view");
    std::filesystem::copy_file(kData + "cornell-box.obj", dir.path("box.obj"));
    std::filesystem::copy_file(kData + "cornell-box.mtl", dir.path("cornell-box.mtl"));
    auto scene = loadScene(dir.path("box.obj"));
    const Bounds3& b = scene->bounds();
    EXPECT_EQ(litFrontFraction(*scene, axisView(b, 0)), 0.0) << "from +z only the outside of the back wall shows";
    const CameraDesc& cam = scene->camera().desc();
    EXPECT_LT(cam.position.z, b.lo.z);
    EXPECT_GT(cam.lookAt.z, cam.position.z);
    // A third of the view is the lit inside (the box fills about half of the
    // film, and the ceiling, level with the light, gets none directly).
    EXPECT_GT(litFrontFraction(*scene, cam), 0.25);
    for (int axis = 0; axis < 6; ++axis) EXPECT_GE(litFrontFraction(*scene, cam), litFrontFraction(*scene, axisView(b, axis)));
}

// Seen the same from every side (a sphere in a uniform environment), the
// first axis wins: +z, as before the choice existed.
TEST(DefaultView, ATieKeepsThePlusZView) {
    SceneDesc d;
    d.name = "ball";
    d.materials.push_back(MaterialDesc{});
    d.meshes.push_back(makeIcosphere(0, 2, /*inward=*/false, /*smooth=*/true));
    d.environment = Rgb(1.0f);
    auto scene = buildScene(d, {});
    const CameraDesc& cam = scene->camera().desc();
    EXPECT_GT(litFrontFraction(*scene, cam), 0.1);
    EXPECT_GT(cam.position.z, scene->bounds().hi.z);
}
