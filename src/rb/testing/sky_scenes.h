#pragma once
// Two JSON scenes under a uniform sky, for the environment tests of every
// method: a plane that sees only the sky (L = ρ Le, analytic), and an open
// box where the sky's light also bounces between the walls.

namespace rb::test {

// The quad [-1,1]² (z = 0, front +z); a 60° camera 1.5 m above it sees only
// the plane (half-width 0.87 m at the plane).
inline constexpr const char* kPlaneUnderTheSky = R"({
  "camera": { "position": [0, 0, 1.5], "look_at": [0, 0, 0], "up": [0, 1, 0], "vfov": 60, "resolution": [16, 16] },
  "materials": [ { "name": "ground", "type": "lambert", "reflectance": 0.5 } ],
  "objects": [ { "name": "ground", "type": "quad", "material": "ground" } ],
  "environment": 1
})";

// An open box (no top), 2 m wide, under the sky; the camera looks in from above.
inline constexpr const char* kOpenBoxUnderTheSky = R"({
  "camera": { "position": [0, 0, 3.2], "look_at": [0, 0, 0], "up": [0, 1, 0], "vfov": 40, "resolution": [16, 16] },
  "materials": [ { "name": "white", "type": "lambert", "reflectance": 0.7 },
                 { "name": "red", "type": "lambert", "reflectance": [0.7, 0.2, 0.1] } ],
  "objects": [
    { "name": "floor", "type": "quad", "material": "white" },
    { "name": "left", "type": "quad", "material": "red",
      "transform": { "rotate": { "axis": [0, 1, 0], "angle": 90 }, "translate": [-1, 0, 1] } },
    { "name": "right", "type": "quad", "material": "white",
      "transform": { "rotate": { "axis": [0, 1, 0], "angle": -90 }, "translate": [1, 0, 1] } },
    { "name": "back", "type": "quad", "material": "white",
      "transform": { "rotate": { "axis": [1, 0, 0], "angle": -90 }, "translate": [0, 1, 1] } },
    { "name": "front", "type": "quad", "material": "white",
      "transform": { "rotate": { "axis": [1, 0, 0], "angle": 90 }, "translate": [0, -1, 1] } }
  ],
  "environment": [0.9, 0.95, 1.0]
})";

}  // namespace rb::test
