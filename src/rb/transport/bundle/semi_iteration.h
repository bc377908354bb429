#pragma once
// Semi-iteration for the ray-bundle method [SK98 §2.1.1]:
//   L'_n = Le + T*_n L_{n-1},   L_n = α_n L'_n + (1-α_n) L_{n-1},   α_n = 1/n.
// Unlike normal iteration, the average is carried on into the next transfer,
// so it must be kept for every direction at once, not only along the current
// pair ±d. For a diffuse patch the reflected radiance does not depend on the
// direction, and its complete representation is one value per side; for a
// glossy one it is a function on the sphere that a single global direction
// per iteration never samples twice. That is why the scheme is offered for
// diffuse-only scenes alone.
//
// The image needs nothing new: M L_n = (1/n) Σ_k M L'_k, and M L'_k is the
// eye estimate every iteration already makes from I(±d_k).

#include "rb/scene/scene.h"
#include "rb/transport/bundle/patch_state.h"

#include <vector>

namespace rb {

/// The complete radiance of a diffuse-only scene: what leaves each side of
/// each patch (front: the geometric normal's side).
struct SideRadiance {
    std::vector<Rgb> front, back;
    void resize(size_t n) { front.assign(n, Rgb()); back.assign(n, Rgb()); }
};

/// One semi-iteration update after the transfer along ±d: L' per side from
/// I(±d) (and the shadow-ray direct light D toward ±d', both sides of which it
/// holds; it may be &radiance, as in reflect()), then S ← α L' + (1-α) S, then
/// L(±d') read from S for the next transfer. Every material of `geometry` must be diffuse.
void semiIterate(const PatchGeometry& geometry, const PatchIncoming& incoming, Vec3 d, Vec3 dNext, float weight,
                 bool twoWay, const PatchRadiance* direct, float alpha, SideRadiance& average,
                 PatchRadiance& radiance);

/// Whether every material of the scene is diffuse, so that semi-iteration applies.
bool allDiffuse(const PatchGeometry& geometry);
/// InputError naming the first material that is not diffuse, if any.
void requireDiffuseForSemi(const Scene& scene);

}  // namespace rb
