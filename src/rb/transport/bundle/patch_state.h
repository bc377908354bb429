#pragma once
// Per-patch data of the ray-bundle method (SK98 §5): static geometry in
// structure-of-arrays form, and the O(n) iteration state — radiance L and
// incoming radiance I, each only for the current direction pair ±d.

#include "rb/bsdf/bsdf.h"
#include "rb/core/frame.h"
#include "rb/core/packed_rgb.h"
#include "rb/core/rgb.h"
#include "rb/geometry/patch.h"
#include "rb/sampling/streams.h"

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

namespace rb {

/// A material as the bundle method evaluates it; Lambertian BSDFs take a
/// constant-f shortcut (no virtual call in the hot loops).
struct BundleMaterial {
    const Bsdf* bsdf = nullptr;
    Rgb emission;       ///< one-sided Le on the geometric-normal side (what the eye sees)
    bool diffuse = false;
    Rgb diffuseF;       ///< f = ρ/π when diffuse
    /// The part of Le the bundles transport: 0 for emitters served by shadow
    /// rays (their once-reflected light is added explicitly, direct_light.h).
    Rgb transported;
    bool pointSymmetric = false;  ///< Bsdf::pointSymmetric(): f(-wi, -wo) = f(wi, wo)
};

/// f(wi, wo) in a local frame. Opaque BSDFs are two-sided and zero across the
/// tangent plane (bsdf.h), which the diffuse shortcut reproduces.
inline Rgb evalBsdf(const BundleMaterial& m, Vec3 wi, Vec3 wo) {
    if (m.diffuse) return wi.z * wo.z > 0 ? m.diffuseF : Rgb();
    return m.bsdf->eval(wi, wo, TransportMode::Radiance);
}

/// Whether incoming radiance is +0 in every channel, read from its bits: one
/// integer test where Rgb::isBlack() makes three NaN-aware float compares,
/// in the dark skips below, which every patch and pixel sample runs. The two
/// differ only on -0, which radiance never is (the skips rely on that too).
inline bool zeroBits(const Rgb& I) {
    return (std::bit_cast<uint32_t>(I.r) | std::bit_cast<uint32_t>(I.g) | std::bit_cast<uint32_t>(I.b)) == 0;
}

/// An opaque point-symmetric BSDF (Bsdf::pointSymmetric) is nonzero in at
/// most one of f(-in, wo) and f(in, wo): the one whose wi lies on wo's side.
struct OneSided {
    Vec3 wi;    ///< in or -in
    bool plus;  ///< wi = in
    /// f(-in, wo) and f(in, wo) from f = f(wi, wo), the other one 0 as eval() gives it.
    Rgb minusIn(Rgb f) const { return plus ? Rgb(0.0f) : f; }
    Rgb plusIn(Rgb f) const { return plus ? f : Rgb(0.0f); }
    /// Whether the light f would weigh, I(wi) (I(+d) only two-way), is black.
    bool dark(Rgb Iminus, Rgb Iplus, bool twoWay) const { return plus ? !twoWay || zeroBits(Iplus) : zeroBits(Iminus); }
};
/// Whether no light arrives along ±d (I(-d), and I(+d) two-way, black). Then
/// a reflection adds w f I = +0 whatever f is, so f need not be evaluated:
/// the sum keeps its bits without the term (radiance is never -0). Most small
/// patches are crossed by no line of an iteration's map: on the sphere-flake
/// (57,668 patches, 256² transfer map) 96% of the patches and 45% of the
/// glossy pixels' samples take no light along ±d.
inline bool noLight(Rgb Iminus, Rgb Iplus, bool twoWay) { return zeroBits(Iminus) && (!twoWay || zeroBits(Iplus)); }
inline OneSided oneSided(Vec3 in, Vec3 wo) {
    const bool plus = in.z * wo.z > 0;
    return {plus ? in : -in, plus};
}

/// out[k] = f of materials[materialOf(k)] at (wi[k], wo[k]) for every k, each
/// run of consecutive pairs of one material as one Bsdf::evalMany call (the
/// same bits as one eval() per pair).
template <class MaterialOf>
void evalInRuns(const std::vector<BundleMaterial>& materials, MaterialOf materialOf, std::span<const Vec3> wi,
                std::span<const Vec3> wo, std::span<Rgb> out) {
    for (size_t k = 0; k < out.size();) {
        const uint32_t material = materialOf(k);
        size_t end = k + 1;
        while (end < out.size() && materialOf(end) == material) ++end;
        materials[material].bsdf->evalMany(wi.subspan(k, end - k), wo.subspan(k, end - k), out.subspan(k, end - k));
        k = end;
    }
}

/// Static per-patch data, built once.
struct PatchGeometry {
    std::span<const Patch> patches;
    std::vector<Vec3> normals;        ///< ng of each patch, contiguous for the per-patch loops
    std::vector<float> invArea;       ///< 1 / A_i
    std::vector<uint32_t> material;   ///< index into materials
    std::vector<BundleMaterial> materials;
    Vec3 center;                      ///< bounding sphere of all patches
    float radius = 0;
    /// The exact engine's tasks: chunk c is patches [chunkStart[c],
    /// chunkStart[c + 1]), consecutive, at most kPatchChunk of them and
    /// closed once they hold 1/kAreaChunks of the scene's area
    /// (visibility_engine.h). A task's fragments grow with its area, so
    /// that one large object (the flake's floor, the first 524 patches)
    /// would otherwise give one task most of the map's work.
    std::vector<uint32_t> chunkStart;
    size_t chunks() const { return chunkStart.empty() ? 0 : chunkStart.size() - 1; }

    size_t size() const { return patches.size(); }
    /// Patch i's geometric frame (z = ng), rebuilt from its normal where it is
    /// needed: 36 bytes per patch fewer to keep, a few flops per use
    /// (docs/performance.md, memory).
    Frame frame(size_t i) const { return Frame(normals[i]); }
    /// Normals, areas and the bounding sphere; materials stay empty (tests of the
    /// visibility layer need none).
    static PatchGeometry build(std::span<const Patch> patches);
};

/// L_i(+d) and L_i(-d): radiance leaving patch i along ±d, packed
/// (PackedRgb): 8 bytes per patch where two Rgb take 24. L lives one
/// iteration and is only read as what a sender sends, so the packing's
/// unbiased rounding leaves every iteration's estimate unbiased
/// (docs/algorithms.md, packed radiance). A pass that writes L rounds with
/// the dither of `rounding`, which its caller sets for that pass, and of the
/// patch's index alone: the bits depend neither on the threads nor on the
/// order of the writes.
struct PatchRadiance {
    std::vector<PackedRgb> plus, minus;
    uint64_t rounding = 0;
    void resize(size_t n) { plus.assign(n, {}); minus.assign(n, {}); }
    Rgb plusOf(size_t i) const { return unpack(plus[i]); }
    Rgb minusOf(size_t i) const { return unpack(minus[i]); }
    void set(size_t i, Rgb p, Rgb m) {
        const uint64_t dither = streams::mix64(rounding + i * streams::kGolden);
        plus[i] = pack(p, uint32_t(dither));
        minus[i] = pack(m, uint32_t(dither >> 32));
    }
};

/// I_i(ωi = +d) and I_i(ωi = -d): radiance arriving at patch i from ±d (ωi
/// points away from the surface, toward where the light comes from), already
/// weighted by the visible projected area: I_i(ω) = Σ_j A(i,j,ω)/A_i · L_j(-ω),
/// estimated as Σ_lines δ²/A_i · L. The reflection then needs no cosine.
struct PatchIncoming {
    std::vector<Rgb> plus, minus;
    void resize(size_t n) { plus.assign(n, Rgb()); minus.assign(n, Rgb()); }
};

/// Seconds spent in each phase of an iteration, summed over iterations.
struct PhaseTimes {
    double raster = 0;      ///< projection, rasterization, per-line ordering
    double transfer = 0;    ///< gathering L along the lines into I
    double reflection = 0;  ///< L(±d') from I(±d)
    double image = 0;       ///< the image estimate (eye NEE included)
    double direct = 0;      ///< the patches' shadow rays (Direct::Shadow)
    double total() const { return raster + transfer + reflection + image + direct; }
};

}  // namespace rb
