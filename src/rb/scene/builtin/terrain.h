#pragma once
// Fractal terrain by midpoint displacement (diamond-square, Fournier, Fussell
// & Carpenter 1982; Miller 1986) and a wavy water surface (a sum of sines on a
// regular grid), for the paper's third test scene: a landscape of 59.6k
// patches [SK98 §7].

#include "rb/scene/scene_desc.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace rb {

struct TerrainParams {
    uint64_t seed = 7;        ///< rb::Rng(seed, 0) drives the displacements
    int level = 7;            ///< grid of 2^level cells per side: 2·4^level triangles
    float size = 100;         ///< side of the square [-size/2, size/2]² in x, z
    float height = 12;        ///< amplitude of the first displacement (scene units)
    float roughness = 0.62f;  ///< amplitude factor per halving of the step (H = -log2)
    /// An island: adds height·island·(1 - 4 r²), r = distance from the centre / (size/2),
    /// so the middle rises and the edges sink below the water (0: off).
    float island = 0.5f;
    /// Material by height of a face's centroid: the last band whose `first`
    /// is <= the height; faces below every band use the first band's material.
    std::vector<std::pair<float, uint32_t>> bands = {{0.0f, 0}};
};

struct WaterParams {
    float size = 140;     ///< side of the square, centred on the origin
    int cells = 116;      ///< grid cells per side: 2·cells² triangles
    float level = 0;      ///< mean height y
    float waves = 0.5f;   ///< amplitude of the largest wave component (0: flat)
};

/// Heights on the (2^level + 1)² grid, row-major (z rows, x columns).
std::vector<float> diamondSquare(const TerrainParams& p);
/// Terrain mesh, smooth normals, fronts up (+y).
MeshDesc makeTerrain(const TerrainParams& p);
/// Height of the water surface at (x, z) and its analytic normal.
float waterHeight(const WaterParams& p, float x, float z);
/// Water mesh with analytic shading normals, fronts up (+y).
MeshDesc makeWater(uint32_t material, const WaterParams& p);

}  // namespace rb
