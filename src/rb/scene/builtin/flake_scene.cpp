// The paper's second test scene [SK98 §7, 56745 patches]: a golden
// sphere-flake on a glossy floor under two area lights. Mirrors
// scenes/flake.json (the scene tests compare their patches).
#include "rb/scene/builtin/builtin_scenes.h"

#include "rb/scene/builtin/scene_kit.h"
#include "rb/scene/builtin/sphere_flake.h"

namespace rb {

SceneDesc flakeSceneDesc() {
    using namespace kit;
    SceneDesc d;
    d.name = "flake";
    CameraDesc c;
    c.position = {0, 2.6f, 6.0f};
    c.lookAt = {0, 1.0f, 0};
    c.up = {0, 1, 0};
    c.vfovDegrees = 40;
    c.width = c.height = 384;
    d.camera = c;
    d.environment = Rgb(0.03f, 0.035f, 0.05f);

    const uint32_t gold = conductor(d, "gold", "gold", 0.15f);
    const uint32_t floor = phong(d, "floor", Rgb(0.35f), Rgb(0.25f), 30);
    const uint32_t lamp = lambert(d, "lamp", Rgb(0.8f), Rgb(12));

    const Vec3 ax(1, 0, 0);
    addQuad(d, floor, "floor", place({0, 0, 0}, {8, 8, 1}, ax, -90));
    addQuad(d, lamp, "key_light", place({-2, 5, 2}, {0.8f, 0.8f, 1}, ax, 90));
    addQuad(d, lamp, "fill_light", place({3, 4, -1.5f}, {0.6f, 0.6f, 1}, ax, 90));
    add(d, makeSphereFlake(gold, SphereFlakeParams{}), "sphereflake");
    return d;
}

}  // namespace rb
