#pragma once
// Every stream of Rng(seed, stream) the renderer draws from, in one place.
// A run's seed picks the generator; the stream number says what it is for,
// so that no two uses within a run share numbers (pcg32's streams are
// independent sequences), and a sequence experiment that swaps the
// directions changes nothing else (SK98 §6.1). The bases keep the numbers
// they had before they were gathered here: images stay bit-identical.
//
// Within one run the ranges are disjoint (streams_test.cpp):
//   [0, 2^40)                     light chains (chain c), or path tiles (spp · tiles + tile)
//   [2^40, 2^41)                  the light methods' emitter image, per pixel
//   0x5e9, 0x57a7, 0x50b, 0xc9    the pcg, strata, sobol-owen and halton-cp sequences
//   0xb0d1e5                      the bundle method's raster rotation and shift
//   [0x17e3b0000, +2^24)          the item buffer, per image row
//   [0x2d1 · 2^52, +2^52)         the patches' shadow rays: (iteration << 20) + chunk
//   [0x2e1 · 2^52, +2^52)         the eye's shadow rays: (round << 20) + row task
//   [0x2f1 · 2^52, +2^52)         the final gather's rays: (round << 20) + row task
//   [0x2c1 · 2^52, +2^52)         the item buffer's retraces: (retrace << 24) + image row
//   [0x2a1 · 2^52, +2^52)         the rounding of the patches' packed radiance: (iteration << 1) + pass
//                                 (a key of mix64, not a pcg32 stream: radianceRounding())
//
// Across the chains of one run (MPI ranks, `--rank`) the seed differs
// instead: rankSeed(seed, rank) seeds chain `rank`, and every stream above
// is drawn under it.

#include <cstdint>

namespace rb::streams {

inline constexpr uint64_t kDirectView = uint64_t(1) << 40;
inline constexpr uint64_t kPcgSequence = 0x5e9;
inline constexpr uint64_t kEpochStrata = 0x57a7;
inline constexpr uint64_t kSobolOwen = 0x50b;
inline constexpr uint64_t kHaltonCp = 0xc9;
inline constexpr uint64_t kRaster = 0xb0d1e5;
inline constexpr uint64_t kItemBuffer = 0x17e3b0000ull;
inline constexpr uint64_t kPatchDirect = 0x2d1ull << 52;
inline constexpr uint64_t kEyeDirect = 0x2e1ull << 52;
inline constexpr uint64_t kFinalGather = 0x2f1ull << 52;
inline constexpr uint64_t kItemRetrace = 0x2c1ull << 52;
inline constexpr uint64_t kRadianceRounding = 0x2a1ull << 52;
/// φ·2^64: consecutive integers times it are far apart for mix64.
inline constexpr uint64_t kGolden = 0x9e3779b97f4a7c15ull;

/// The splitmix64 finalizer: a bijection of 64-bit integers whose every
/// output bit depends on every input bit, for numbers that need a hash of a
/// key rather than a sequence.
constexpr uint64_t mix64(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// Light chain c of the light methods.
constexpr uint64_t lightChain(uint64_t chain) { return chain; }
/// Sample `index` (the spp counter) of path-tracer tile `tile` of `tiles`.
constexpr uint64_t pathTile(uint64_t index, uint64_t tiles, uint64_t tile) { return index * tiles + tile; }
/// Pixel `pixel` of the emitter image (and `pixel + pixels` for its refinement).
constexpr uint64_t directView(uint64_t pixel) { return kDirectView + pixel; }
/// Image row y of the item buffer.
constexpr uint64_t itemBufferRow(uint64_t y) { return kItemBuffer + y; }
/// Image row y of the item buffer's retrace number `retrace` (< 2^28) of a run.
constexpr uint64_t itemBufferRetrace(uint64_t retrace, uint64_t y) { return kItemRetrace + (retrace << 24) + y; }
/// The patches' shadow rays of one iteration, chunk by chunk.
constexpr uint64_t patchDirect(uint64_t iteration, uint64_t chunk) { return kPatchDirect + (iteration << 20) + chunk; }
/// The eye's shadow rays of one round, row task by row task.
constexpr uint64_t eyeDirect(uint64_t round, uint64_t task) { return kEyeDirect + (round << 20) + task; }
/// The final gather's rays of one round, row task by row task.
constexpr uint64_t finalGather(uint64_t round, uint64_t task) { return kFinalGather + (round << 20) + task; }

/// The seed of chain `rank` of a run seeded `seed` (its MPI rank, or
/// `--rank`). Rank 0 keeps the seed, so a run of one rank is a plain run bit
/// for bit; the others take a splitmix64 finalizer of seed + rank·φ·2^64,
/// a bijection of rank for each seed, so no two ranks of a run share a
/// generator.
constexpr uint64_t rankSeed(uint64_t seed, uint64_t rank) {
    if (rank == 0) return seed;
    return mix64(seed + rank * kGolden);
}

/// The key of the rounding of the patches' packed radiance (PatchRadiance)
/// written by pass `pass` of iteration `iteration` (0: the direct light D,
/// 1: the reflection) in a run seeded `seed`.
constexpr uint64_t radianceRounding(uint64_t seed, uint64_t iteration, uint64_t pass) {
    return mix64(seed ^ mix64(kRadianceRounding + (iteration << 1) + pass));
}

}  // namespace rb::streams
