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
    uint32_t pred = kNoPatch, succ = kNoPatch;
};

/// frags[c] holds the fragments of the patches of chunk c (kPatchChunk patches
/// each), in a fixed order. Per chunk (in parallel, writing only its own patches):
///   I_i(-d) = δ²/A_i Σ_{fragments of i} L_pred(+d)   (environment if no pred)
///   I_i(+d) = δ²/A_i Σ_{fragments of i} L_succ(-d)   (two-way only)
void gatherIncoming(const TransferJob& job, std::span<const std::span<LineFragment>> frags, PatchIncoming& incoming);

/// Multiplies I_i by δ²/A_i: pixel counts → projected area / A_i [SK98 eq. 31–33].
void normalizeIncoming(const TransferJob& job, PatchIncoming& incoming);

}  // namespace rb
