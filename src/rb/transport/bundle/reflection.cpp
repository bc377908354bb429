// Why this estimator is unbiased [SK98 eqs. 30–34, §5]:
//
// The projected transport operator for patch i is
//   (T_F L)_i(ωo) = ∫_S² f_i(ωi, ωo) Σ_j A(i,j,ωi)/A_i · L_j(-ωi) dωi,
// where ωi points from i toward the light and A(i,j,ωi) is the area of patch i
// that sees patch j along ωi, projected onto the plane ⟂ ωi. The projection
// carries the |cos θi| of the rendering equation (A_proj = ∫_{A_i} |cos θi| dx).
//
// The visibility map's pixel centres are a random lattice of density 1/δ²
// (random rotation and sub-pixel shift), so for fixed ωi
//   E[ #pixels where i's predecessor along ωi is j ] · δ² = A(i,j,ωi),
// hence I_i(ωi) := Σ_pixels δ²/A_i · L_pred(-ωi) has expectation
//   Σ_j A(i,j,ωi)/A_i · L_j(-ωi) — the integrand above without f.
//
// One-way: d uniform on the sphere, pdf 1/4π; only light travelling along +d is
// moved, i.e. ωi = -d. E[4π f_i(-d, ωo) I_i(-d)] = ∫ f_i I_i dωi = (T_F L)_i(ωo).
// Two-way: both ωi = -d and ωi = +d are used with the same d. For any g,
//   E[g(d) + g(-d)] = 2 ∫ g dω / 4π, so ∫ g dω = 2π E[g(d) + g(-d)]: w = 2π.
// (Equivalently: the unordered line {d, -d} has density 1/2π over the
// hemisphere of axes.) The furnace test fails by a factor of 2 with the wrong w.
//
// L_{n-1} is known only along ±d_n (it was made for that pair), which is all the
// transfer along d_n reads; T*_n L_{n-1} is then evaluated for the next pair ±d'
// (and for the eye), which is the paper's (T*(ω_m) L(ω_m))_i(ω_{m+1}).
//
// With Direct::Shadow (direct_light.h) the source term of the iterated equation
// is Le_B + D instead of Le, D being a fresh unbiased estimate of T Le_S for
// ±d' each iteration; the argument above holds unchanged for that source.

#include "rb/transport/bundle/reflection.h"

#include "rb/transport/bundle/visibility_engine.h"

#include <tbb/parallel_for.h>

namespace rb {

void reflect(const PatchGeometry& geometry, const PatchIncoming& incoming, Vec3 d, Vec3 dNext, float weight,
             bool twoWay, PatchRadiance& radiance, const PatchRadiance* direct, bool withSource) {
    const size_t n = geometry.size();
    if (!withSource) direct = nullptr;
    radiance.plus.resize(n);
    radiance.minus.resize(n);
    // A point-symmetric BSDF is nonzero in one of f(±in, out) at most (opaque),
    // and its other two values for -out repeat these. So each such patch
    // needs one evaluation, which a run of patches of one material makes in
    // a batch (Bsdf::evalMany).
    struct Pair {
        size_t patch;
        Vec3 in, out;
        OneSided side;
    };
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kPatchChunk), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<Pair> pairs;
        std::vector<Vec3> wi, wo;
        std::vector<Rgb> f;
        // Le on the front (geometric normal, local +z) side only, and D:
        // L(±d') before the reflection; outZ is ωo = +d' in the local frame.
        const auto source = [&](size_t i, float outZ, Rgb& Lp, Rgb& Lm) {
            const BundleMaterial& m = geometry.materials[geometry.material[i]];
            Lp = withSource && outZ > 0 ? m.transported : Rgb();
            if (direct) Lp += direct->plusOf(i);
            Lm = Rgb();
            if (!twoWay) return;
            Lm = withSource && outZ < 0 ? m.transported : Rgb();
            if (direct) Lm += direct->minusOf(i);
        };
        // L(±d') from f(-in, out) and f(in, out) (and for a BSDF that is not
        // point-symmetric, its values for -out).
        const auto finish = [&](size_t i, Vec3 in, Vec3 out, Rgb fMinusIn, Rgb fPlusIn) {
            const BundleMaterial& m = geometry.materials[geometry.material[i]];
            const Rgb& Ip = incoming.plus[i];
            const Rgb& Im = incoming.minus[i];
            Rgb Lp, Lm;
            source(i, out.z, Lp, Lm);
            Lp += weight * (fMinusIn * Im);
            if (twoWay) Lp += weight * (fPlusIn * Ip);
            if (twoWay) {
                if (m.pointSymmetric)
                    Lm += weight * (fPlusIn * Im + fMinusIn * Ip);  // f(-in, -out) = f(in, out)
                else
                    Lm += weight * (evalBsdf(m, -in, -out) * Im + evalBsdf(m, in, -out) * Ip);
            }
            radiance.set(i, Lp, Lm);
        };
        pairs.clear();
        for (size_t i = r.begin(); i != r.end(); ++i) {
            if (noLight(incoming.minus[i], incoming.plus[i], twoWay)) {
                // The reflection would add +0: the source alone, without a
                // frame or f. Without Le that is D itself, whose packed bits
                // need no unpacking and packing again (most patches of an
                // iteration: noLight's comment), nor a write where D was
                // computed into L.
                if (!withSource || geometry.materials[geometry.material[i]].transported.isBlack()) {
                    if (!direct) {
                        radiance.plus[i] = radiance.minus[i] = PackedRgb();
                    } else {
                        if (direct != &radiance) radiance.plus[i] = direct->plus[i];
                        if (!twoWay)
                            radiance.minus[i] = PackedRgb();
                        else if (direct != &radiance)
                            radiance.minus[i] = direct->minus[i];
                    }
                    continue;
                }
                // Frame(n).toLocal(d').z is dot(d', n) to the bit.
                Rgb Lp, Lm;  // not radiance's own: direct may be radiance (D computed into L)
                source(i, dot(dNext, geometry.normals[i]), Lp, Lm);
                radiance.set(i, Lp, Lm);
                continue;
            }
            const Frame fr = geometry.frame(i);
            const BundleMaterial& m = geometry.materials[geometry.material[i]];
            const Vec3 in = fr.toLocal(d);        // ωi = +d; ωi = -d is -in
            const Vec3 out = fr.toLocal(dNext);   // ωo = +d'; ωo = -d' is -out
            if (m.pointSymmetric && !m.diffuse) {
                pairs.push_back({i, in, out, oneSided(in, out)});
                continue;
            }
            finish(i, in, out, evalBsdf(m, -in, out), twoWay ? evalBsdf(m, in, out) : Rgb());
        }
        wi.resize(pairs.size());
        wo.resize(pairs.size());
        f.resize(pairs.size());
        for (size_t k = 0; k < pairs.size(); ++k) {
            wi[k] = pairs[k].side.wi;
            wo[k] = pairs[k].out;
        }
        evalInRuns(geometry.materials, [&](size_t k) { return geometry.material[pairs[k].patch]; },
                   std::span<const Vec3>(wi), std::span<const Vec3>(wo), std::span<Rgb>(f));
        for (size_t k = 0; k < pairs.size(); ++k) {
            const Pair& q = pairs[k];
            finish(q.patch, q.in, q.out, q.side.minusIn(f[k]), q.side.plusIn(f[k]));
        }
    }, tbb::simple_partitioner());
}

}  // namespace rb
