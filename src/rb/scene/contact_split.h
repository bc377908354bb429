#pragma once
// Patches split where they go under another object (docs/algorithms.md,
// "Buried area").
//
// A mesh often runs on under what stands on it: the Cornell box's floor is one
// quad under both blocks. A point-sampling method never sees the buried part,
// but a patch method averages over the whole patch (SK98 §5). A floor patch
// half under a block then sends, and shows, the mean of its lit half and of the
// dark cavity inside the block: the contact shadows come out too dark and the
// faces that see them too bright, by a few per cent in 32×32-pixel blocks,
// whatever the iteration count.
//
// A side of a point is buried when every probe ray from it on that side meets
// a surface from behind, that is, from the inside of a closed object. Patches
// whose corners and centre disagree are cut along the boundary, which is found
// by bisection on the edges it crosses: a straight contact line (a block on a
// floor) costs two extra patches per patch it crosses. The cut repeats on the
// parts that still disagree (an object's corner inside a patch). The buried
// parts stay: nothing outside sees them, and they no longer mix with the rest.

#include "rb/geometry/patch.h"

#include <vector>

namespace rb {

/// Maximum number of times a part is cut again.
inline constexpr int kContactSplitDepth = 4;

/// Returns the patches with every one that straddles a buried boundary cut
/// along it, the parts in place of the patch, in order. Areas, materials,
/// objects and shading normals (interpolated) are kept.
std::vector<Patch> splitAtContacts(std::vector<Patch> patches, int maxDepth = kContactSplitDepth);

}  // namespace rb
