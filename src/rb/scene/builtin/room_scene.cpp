// The paper's first test scene [SK98 §7, 9519 patches]: a room with the
// Beethoven bust and the Newell teapot. Mirrors scenes/room.json object for
// object (the scene tests compare their patches).
#include "rb/scene/builtin/builtin_scenes.h"

#include "rb/scene/formats/bpt_reader.h"
#include "rb/scene/formats/ply_import.h"
#include "rb/scene/builtin/room_data.h"
#include "rb/scene/builtin/scene_kit.h"

namespace rb {

SceneDesc roomSceneDesc() {
    using namespace kit;
    SceneDesc d;
    d.name = "room";
    CameraDesc c;
    c.position = {0, 1.3f, 1.9f};
    c.lookAt = {0, 0.55f, -0.4f};
    c.up = {0, 1, 0};
    c.vfovDegrees = 55;
    c.width = 400;
    c.height = 300;
    d.camera = c;

    const uint32_t wall = lambert(d, "wall", Rgb(0.65f, 0.63f, 0.6f));
    const uint32_t floor = phong(d, "floor", Rgb(0.3f, 0.25f, 0.2f), Rgb(0.35f), 40);
    const uint32_t lamp = lambert(d, "lamp", Rgb(0.8f), Rgb(10, 9.5f, 8.5f));
    const uint32_t gold = conductor(d, "gold", "gold", 0.25f);
    const uint32_t silver = conductor(d, "silver", "silver", 0.1f);
    const uint32_t porcelain = phong(d, "porcelain", Rgb(0.55f, 0.5f, 0.35f), Rgb(0.35f), 60);
    const uint32_t stone = lambert(d, "stone", Rgb(0.45f, 0.45f, 0.5f));

    // Room 4 x 3 x 4 m from six quads, fronts inward (a quad's front is +z).
    const Vec3 ax(1, 0, 0), ay(0, 1, 0);
    addQuad(d, floor, "floor", place({0, 0, 0}, {2, 2, 1}, ax, -90));
    addQuad(d, wall, "ceiling", place({0, 3, 0}, {2, 2, 1}, ax, 90));
    addQuad(d, wall, "back_wall", place({0, 1.5f, -2}, {2, 1.5f, 1}));
    addQuad(d, wall, "front_wall", place({0, 1.5f, 2}, {2, 1.5f, 1}, ay, 180));
    addQuad(d, wall, "left_wall", place({-2, 1.5f, 0}, {2, 1.5f, 1}, ay, 90));
    addQuad(d, wall, "right_wall", place({2, 1.5f, 0}, {2, 1.5f, 1}, ay, -90));
    addQuad(d, lamp, "lamp", place({0, 2.99f, 0}, {0.4f, 0.4f, 1}, ax, 90));
    add(d, makeBox(stone, false), "pedestal", place({-0.65f, 0.25f, -0.5f}, {0.3f, 0.25f, 0.3f}));

    MeshDesc bust = plyToMesh(parsePly("<built-in>/beethoven.ply", kBeethovenPly), gold, "beethoven");
    computeSmoothNormals(bust);
    add(d, std::move(bust), "beethoven", place({-0.65f, 1.0428f, -0.5f}, {0.09f, 0.09f, 0.09f}));
    add(d, parseBpt("<built-in>/teapot.bpt", kTeapotBpt, porcelain, 8, "teapot"), "teapot",
        place({0.65f, 0, -0.2f}, {0.2f, 0.2f, 0.2f}, ax, -90));
    add(d, makeUvSphere(silver, 20, 12, false, true), "ball", place({0.05f, 0.25f, 0.35f}, {0.25f, 0.25f, 0.25f}));
    return d;
}

}  // namespace rb
