#pragma once
// Scenes built into the binary, named on the command line like files:
//   cornell          the Cornell box of data/cornell-box.obj (embedded at configure time)
//   cornell-glossy   the same box, floor glossy Phong, tall block rough gold
//   furnace[:albedo=ρ,emission=Le,level=l]
//                    camera at the centre of a closed icosphere (radius 1,
//                    20·4^l triangles, l = 3 → 1280), fronts facing inward,
//                    Lambert ρ and uniform emission Le: L = Le/(1-ρ) everywhere.
//   room             the paper's room: Beethoven bust, teapot, ball (docs/scenes.md)
//   flake            the paper's golden sphere-flake (docs/scenes.md)
//   terrain[:light=sun|overcast|dusk,waves=a]
//                    the paper's fractal landscape with a wavy sea (docs/scenes.md)

#include "rb/scene/scene_desc.h"

#include <optional>
#include <string>

namespace rb {

/// Description for `spec` ("name" or "name:key=value,..."); nullopt when the
/// name is not a built-in. Throws InputError for bad parameters.
std::optional<SceneDesc> builtinSceneDesc(const std::string& spec);

/// The Cornell box as in data/cornell-box.obj + .mtl, with the data's camera
/// (position (278,273,-800), looking at (278,273,0), up +y, vfov 39.3°, 512x512).
SceneDesc cornellBoxDesc();
CameraDesc cornellCamera();

/// Furnace parameters (defaults: ρ = 0.5, Le = 0.5, level 3, so L = 1).
struct FurnaceParams {
    float albedo = 0.5f;
    float emission = 0.5f;
    int level = 3;
};
SceneDesc furnaceDesc(const FurnaceParams& p);

/// The paper's three test scenes [SK98 §7], as in scenes/room.json,
/// scenes/flake.json and scenes/terrain*.json (docs/scenes.md).
SceneDesc roomSceneDesc();
SceneDesc flakeSceneDesc();
enum class TerrainLight { Sun, Overcast, Dusk };
struct TerrainSceneParams {
    TerrainLight light = TerrainLight::Sun;
    float waves = 0.5f;   ///< amplitude of the largest wave (scene units, 0 = flat sea)
};
SceneDesc terrainSceneDesc(const TerrainSceneParams& p);

}  // namespace rb
