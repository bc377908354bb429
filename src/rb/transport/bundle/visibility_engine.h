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

#include <memory>
#include <span>
#include <string>

namespace rb {

/// Everything one transfer reads.
struct TransferJob {
    const PatchGeometry& geometry;
    const MapFrame& map;
    const PatchRadiance& radiance;   ///< L(±d) before the transfer
    Rgb environment;                 ///< radiance arriving from outside the scene
    bool twoWay = true;              ///< false: only light going along +d (I.plus stays 0)
};

struct LineFragment;

/// One hit of a global line, in the depth order the exact engine sorts them.
struct LineHit {
    float depth;
    uint32_t patch;
    LineFragment* fragment;  ///< the engine's own record of the hit
};

/// The global lines of the last transfer, kept until the next one, so that the
/// eye can gather at its own points along the same lines (eye_gather.h).
class LineIndex {
public:
    virtual ~LineIndex() = default;
    /// Hits of the line through lattice point (x, y), 0 <= x, y < N, by depth.
    virtual std::span<const LineHit> line(int x, int y) const = 0;
};

class VisibilityEngine {
public:
    virtual ~VisibilityEngine() = default;
    /// Fills `incoming` (resized to the patch count) from the job. Deterministic
    /// for any thread count.
    virtual void transfer(const TransferJob& job, PatchIncoming& incoming, PhaseTimes& times) = 0;
    virtual std::string name() const = 0;
    /// Bytes of scratch memory held between iterations (fragment lists, buffers).
    virtual size_t scratchBytes() const = 0;
    /// The lines of the last transfer, or nullptr where the engine keeps no
    /// per-line order (the painter's id buffer forgets all but adjacent pairs).
    virtual const LineIndex* lines() const { return nullptr; }
};

std::unique_ptr<VisibilityEngine> makeExactEngine();
std::unique_ptr<VisibilityEngine> makePainterEngine();

/// Patches per parallel task; fixed, so that results do not depend on threads.
inline constexpr size_t kPatchChunk = 512;
/// Raster rows per band of the exact engine's per-line ordering.
inline constexpr int kBandRows = 16;
/// Marks "no patch": the line leaves the scene on that side.
inline constexpr uint32_t kNoPatch = 0xffffffffu;

}  // namespace rb
