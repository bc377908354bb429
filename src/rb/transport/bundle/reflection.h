#pragma once
// Step 3 of a ray-bundle iteration (SK98 §5): reflect the incoming radiance
// of direction pair ±d into the next pair ±d'.

#include "rb/core/math.h"
#include "rb/transport/bundle/patch_state.h"

namespace rb {

/// L_i(±d') = Le_i(±d') + D_i(±d') + w Σ_{ωi ∈ {+d,-d}} f_i(ωi, ±d') I_i(ωi),
/// for every patch, in its geometric frame, with Le the transported part of the
/// emission (BundleMaterial::transported) and D the shadow-ray direct light
/// toward ±d' (nullptr = none; it may be &radiance, each patch's D being read
/// before its L is written). One-way (twoWay = false) fills only L(+d').
/// Without `withSource` the source Le + D is left out: D-step iteration adds it
/// only where a walk starts.
void reflect(const PatchGeometry& geometry, const PatchIncoming& incoming, Vec3 d, Vec3 dNext, float weight,
             bool twoWay, PatchRadiance& radiance, const PatchRadiance* direct = nullptr, bool withSource = true);

/// The Monte Carlo weight w: 2π when both ±d are transferred (an undirected
/// line; its axis has density 1/2π over the hemisphere of axes), 4π for one
/// way (d has density 1/4π over the sphere).
inline float transferWeight(bool twoWay) { return twoWay ? kTwoPi : kFourPi; }

}  // namespace rb
