// The paper's third test scene [SK98 §7, 59.6k patches]: a fractal island in
// a glossy, wavy sea, under one of three skies. Mirrors scenes/terrain*.json
// (the scene tests compare their patches).
#include "rb/scene/builtin/builtin_scenes.h"

#include "rb/core/check.h"
#include "rb/scene/builtin/scene_kit.h"
#include "rb/scene/builtin/terrain.h"

#include <limits>

namespace rb {

// The island and its height bands; adds the band materials to d.
static TerrainParams terrainDefaults(SceneDesc& d) {
    using namespace kit;
    TerrainParams t;
    const uint32_t sand = lambert(d, "sand", Rgb(0.55f, 0.5f, 0.38f));
    const uint32_t grass = lambert(d, "grass", Rgb(0.16f, 0.3f, 0.1f));
    const uint32_t rock = lambert(d, "rock", Rgb(0.32f, 0.3f, 0.28f));
    const uint32_t snow = lambert(d, "snow", Rgb(0.85f));
    t.bands = {{-std::numeric_limits<float>::infinity(), sand}, {0.8f, grass}, {5, rock}, {10, snow}};
    return t;
}

SceneDesc terrainSceneDesc(const TerrainSceneParams& p) {
    using namespace kit;
    SceneDesc d;
    d.name = "terrain";
    CameraDesc c;
    c.position = {0, 45, 85};
    c.lookAt = {0, -5, -5};
    c.up = {0, 1, 0};
    c.vfovDegrees = 45;
    c.width = 480;
    c.height = 320;
    d.camera = c;

    const TerrainParams t = terrainDefaults(d);
    const uint32_t water = phong(d, "water", Rgb(0.02f, 0.05f, 0.07f), Rgb(0.6f), 200);
    add(d, makeTerrain(t), "terrain");
    WaterParams w;
    w.waves = p.waves;
    add(d, makeWater(water, w), "water");

    // The sun: a quad 150 away behind the island, facing it (a quad's front +z
    // turned about x by the elevation points at the origin), so the sea shows
    // its glitter toward the camera. It subtends 0.026 sr, not the real sun's
    // 7e-5: with the paper's pure bundle transfer (no shadow rays), a line
    // bundle lights a patch from the sun only when its direction falls inside
    // that solid angle [SK98 §5; docs/algorithms.md], so a real-sized sun would be mostly noise.
    const Vec3 ax(1, 0, 0);
    switch (p.light) {
    case TerrainLight::Sun: {
        d.environment = Rgb(0.2f, 0.25f, 0.32f);
        const uint32_t sun = lambert(d, "sun", Rgb(0), Rgb(120, 112, 100));
        addQuad(d, sun, "sun", place({0, 51.303f, -140.954f}, {12, 12, 1}, ax, 20));   // 20° up
        break;
    }
    case TerrainLight::Overcast: d.environment = Rgb(0.9f, 0.92f, 0.95f); break;
    case TerrainLight::Dusk: {
        d.environment = Rgb(0.02f, 0.03f, 0.08f);
        const uint32_t sun = lambert(d, "sun", Rgb(0), Rgb(150, 60, 20));
        // 5° up, 65° to the right of the view, so the quad stays out of the frame;
        // the axis is z x (-sun direction), the angle acos of their dot product.
        addQuad(d, sun, "sun", place({135.429f, 13.073f, -63.152f}, {15, 15, 1}, {0.0961f, -0.9954f, 0}, 65.102f));
        break;
    }
    }
    return d;
}

}  // namespace rb
