#pragma once
// The two ways of finding, for every global line of the visibility map, the
// consecutive surface hits along d (SK98 §5), and the transfer along them:
//   light going along +d: I_{p_{k+1}}(ωi = -d) += δ²/A_{p_{k+1}} · L_{p_k}(+d)
//   light going along -d: I_{p_k}(ωi = +d)     += δ²/A_{p_k}     · L_{p_{k+1}}(-d)
// The first hit of a line receives the environment from -d, the last from +d.
// No facing tests: the side a patch shows to d is encoded in which of L(±d) is
// used, and emission is zero behind an emitter.
//
// Exact: per-pixel fragment lists sorted by the true depth of the line's hit.
// Painter (the paper's, SK98 §6): patches sorted by centroid depth and drawn in
// that order into one id buffer, read-then-write; the pixel's previous id is its
// predecessor. It is exact when the centroid order of any two patches that share
// a line agrees with their depth order along that line, and wrong otherwise
// (large patches that overlap in depth, e.g. two tilted patches where the one
// in front has the farther centroid).

#include "rb/core/rgb.h"
#include "rb/transport/bundle/patch_state.h"
#include "rb/transport/bundle/visibility_map.h"

#include <chrono>
#include <memory>
#include <span>
#include <string>

namespace rb {

class LineVisitor;

/// Everything one transfer reads.
struct TransferJob {
    const PatchGeometry& geometry;
    const MapFrame& map;
    const PatchRadiance& radiance;   ///< L(±d) before the transfer
    Rgb environment;                 ///< radiance arriving from outside the scene
    bool twoWay = true;              ///< false: only light going along +d (I.plus stays 0)
    LineVisitor* lineVisitor = nullptr;  ///< shown the ordered lines while they exist (exact engine)
};

struct LineFragment;

/// One hit of a global line, in the depth order the exact engine sorts them.
struct LineHit {
    float depth;
    uint32_t patch;
    LineFragment* fragment;  ///< the engine's own record of the hit
};

/// The ordered global lines of one stretch of the map: the lattice points
/// (x, y) whose index y·N + x lies in [begin, end).
class LineIndex {
public:
    virtual ~LineIndex() = default;
    /// Hits of the line through lattice point (x, y) of the stretch, by depth.
    virtual std::span<const LineHit> line(int x, int y) const = 0;
};

/// Reads the lines of a transfer while they exist, so that the eye can gather
/// at its own points along the same lines (eye_gather.h). The exact engine
/// keeps only a stretch of the map's lines at a time when they would not fit
/// its scratch memory together (the depth complexity): visit() sees
/// consecutive stretches [begin, end) of lattice-point indices y·N + x, in
/// increasing order, that together cover the map, each once.
class LineVisitor {
public:
    virtual ~LineVisitor() = default;
    virtual void visit(const LineIndex& lines, size_t begin, size_t end) = 0;
};

/// The exact engine's scratch budget by default: 3.5M fragments taken at once
/// (with their raster-order copy), 7M at a time in stretches. A 1024² map is
/// taken at once up to a depth complexity near 3 (the Cornell box: 3), in one
/// stretch up to 7: ordinary scenes need no second stretch.
inline constexpr size_t kDefaultMapBytes = size_t(256) << 20;

/// Seconds from t0 to now: the engines' phase timers (PhaseTimes).
inline double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class VisibilityEngine {
public:
    virtual ~VisibilityEngine() = default;
    /// Fills `incoming` (resized to the patch count) from the job. Deterministic
    /// for any thread count.
    virtual void transfer(const TransferJob& job, PatchIncoming& incoming, PhaseTimes& times) = 0;
    virtual std::string name() const = 0;
    /// Bytes of scratch memory held between iterations (fragment lists, buffers).
    virtual size_t scratchBytes() const = 0;
    /// Whether transfer() shows TransferJob::lineVisitor the ordered lines;
    /// false where the engine keeps no per-line order (the painter's id
    /// buffer forgets all but adjacent pairs).
    virtual bool ordersLines() const { return false; }
    /// How many stretches the last transfer processed the map in (1: at once).
    virtual int stretches() const { return 1; }
};

/// The exact engine's scratch: at most `mapBytes` of fragments and sorted
/// lines at once (BundleOptions::mapMemory), except that one line is never
/// split; the image is the same bits whatever the stretches.
std::unique_ptr<VisibilityEngine> makeExactEngine(size_t mapBytes = kDefaultMapBytes);
std::unique_ptr<VisibilityEngine> makePainterEngine();

/// Patches per parallel task; fixed, so that results do not depend on threads.
inline constexpr size_t kPatchChunk = 512;
/// The exact engine's chunks close at 1/kAreaChunks of the scene's area
/// (PatchGeometry::chunkStart), so that no task holds much more than that
/// share of a map's fragments: two per core at 16 cores. Finer chunks cost
/// their tasks' overhead on few cores (128 made the flake's transfer 25%
/// slower on two) and bring nothing there.
inline constexpr size_t kAreaChunks = 32;
/// Chunks of `patches` patches at most: those closed by count, by area, and the last.
inline constexpr size_t maxChunks(size_t patches) { return patches / kPatchChunk + kAreaChunks + 1; }
/// Raster rows per task of the exact engine's per-line ordering.
inline constexpr int kBandRows = 16;
/// Marks "no patch": the line leaves the scene on that side.
inline constexpr uint32_t kNoPatch = 0xffffffffu;

}  // namespace rb
