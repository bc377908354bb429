// Rays that leave the scene pick up the environment radiance with weight 1.
#include "rb/scene/builder.h"
#include "rb/scene/shapes.h"
#include "rb/transport/path_tracer/path_test_util.h"

#include <gtest/gtest.h>

namespace rb {

// A planar Lambert quad under a uniform environment E, filling the view: its
// hemisphere sees only the environment, so L = ρ E exactly. Cosine sampling
// makes every sample's weight ρ, so the estimate has zero variance and only
// float rounding separates it from ρ E.
TEST(PathTracer, EscapingRaysAddEnvironmentRadiance) {
    const Rgb rho(0.5f, 0.25f, 0.8f), environment(0.7f, 1.0f, 0.4f);
    SceneDesc d;
    d.name = "environment-quad";
    MaterialDesc m;
    m.name = "white";
    m.reflectance = rho;
    d.materials.push_back(m);
    MeshDesc quad = makeQuad(0);
    quad.name = "quad";
    // [-4,4]² at z = 0 seen from z = 3 with a 40° field of view (half-width 1.1).
    Transform(Vec3(0, 0, 0), Vec3(0, 0, 1), 0, Vec3(4, 4, 1)).apply(quad);
    d.meshes.push_back(quad);
    d.environment = environment;
    d.camera = CameraDesc{.position = {0, 0, 3}, .lookAt = {0, 0, 0}, .up = {0, 1, 0}, .vfovDegrees = 40,
                          .width = 8, .height = 8};
    auto scene = buildScene(d, LoadOptions{});
    ASSERT_TRUE(scene->emitters().empty());
    for (bool nee : {true, false}) {
        PathTracerOptions options;
        options.nee = nee;
        Film film = test::renderPath(*scene, 3, 4, options);
        for (const Rgb& c : film.pixels())
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], rho[k] * environment[k], 1e-5f);
    }
}

}  // namespace rb
