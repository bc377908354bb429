#pragma once
// Transfer along the global lines once each hit knows its neighbours on the
// line (SK98 §5). Shared by the engines.

#include "rb/transport/bundle/visibility_engine.h"

#include <span>
#include <vector>

namespace rb {

/// One surface hit of a global line: the patch hit at a pixel centre, and the
/// patches before (pred, smaller depth) and after (succ) it along +d.
struct LineFragment {
    uint32_t pixel;
    float depth;
    uint32_t patch;
    uint32_t pred, succ;  ///< set when the line is ordered; no initializer, so the engine's buffers need no fill
};

/// What the exact engine keeps per fragment of the stretch it works on: the
/// fragment and its entry in the sorted line.
inline constexpr size_t kExactBytesPerFragment = sizeof(LineFragment) + sizeof(LineHit);
/// ... and of a map it takes at once, with the raster-order lists it copies
/// them from (up to twice their size as they grow).
inline constexpr size_t kExactBytesPerFragmentAtOnce = kExactBytesPerFragment + 2 * sizeof(LineFragment);

/// The transfer along the lines of one stretch of the map:
/// frags[chunkBegin[c], chunkBegin[c + 1]) are the stretch's fragments of the
/// patches of chunk c (PatchGeometry::chunkStart), each patch's in raster
/// order (row by row, x increasing). Per chunk (in parallel, writing only its
/// own patches):
///   I_i(-d) += Σ_{fragments of i} L_pred(+d)   (environment if no pred)
///   I_i(+d) += Σ_{fragments of i} L_succ(-d)   (two-way only)
/// from I = 0 at the map's first stretch, times δ²/A_i after its last (pixel
/// counts → projected area / A_i [SK98 eq. 31–33]). Stretch by stretch in map
/// order, every I_i is the same sum in the same order as from the whole map
/// at once.
void gatherIncoming(const TransferJob& job, std::span<const LineFragment> frags, std::span<const size_t> chunkBegin,
                    bool firstStretch, bool lastStretch, PatchIncoming& incoming);

/// Multiplies I_i by δ²/A_i: pixel counts → projected area / A_i [SK98 eq. 31–33].
void normalizeIncoming(const TransferJob& job, PatchIncoming& incoming);

}  // namespace rb
