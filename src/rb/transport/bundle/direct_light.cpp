#include "rb/transport/bundle/direct_light.h"

#include "rb/core/check.h"
#include "rb/core/frame.h"
#include "rb/geometry/ray_caster.h"
#include "rb/sampling/warp.h"
#include "rb/transport/bundle/visibility_engine.h"
#include "rb/sampling/streams.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rb {

namespace {
uint64_t splitMix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
double toUnit(uint64_t x) { return double(x >> 11) * 0x1p-53; }

/// f·Ē of diffuse patch i on the side each of ±d leaves from (`plusFront`: +d
/// leaves from its front); fOverCount is its diffuse f over the estimates' count.
void sendAverage(const DirectAverage& average, size_t i, Rgb fOverCount, bool plusFront, PatchRadiance& out) {
    out.set(i, fOverCount * average.sum(i, plusFront), fOverCount * average.sum(i, !plusFront));
}

/// A diffuse patch's word in DirectAverage::Slot, before any second sum: its
/// first side (bit 0: the back), the side of its plane that `box` (the
/// shadow emitters' bounds) reaches beyond `tolerance`, the rounding of a
/// light direction's cosine near 0, and the front where it reaches both; or
/// kUnlit where the box lies in the patch's plane (an emitter's own
/// patches): every light point then meets it at a cosine of rounding, whose
/// estimates are noise about 0. A wrong guess of the side costs a second
/// sum, not light.
uint32_t firstWord(const Patch& p, const Bounds3& box, double tolerance) {
    double lo = double(INFINITY), hi = -double(INFINITY);
    for (int c = 0; c < 8; ++c) {
        const Vec3 corner((c & 1) ? box.hi.x : box.lo.x, (c & 2) ? box.hi.y : box.lo.y, (c & 4) ? box.hi.z : box.lo.z);
        double s = 0;
        for (int k = 0; k < 3; ++k) s += (double(corner[k]) - double(p.p[0][k])) * double(p.ng[k]);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
    }
    if (hi > tolerance) return 0u;
    return lo < -tolerance ? 1u : DirectAverage::kUnlit;
}

/// The sampler sees only the shadow emitters: the others' emission is zeroed
/// in its copy of the materials, so pdfA is 0 on them. None where every
/// emitting material is a shadow material: the copy would be the scene's own.
std::optional<EmitterSampler> shadowEmittersAlone(const Scene& scene, const std::vector<uint8_t>& shadowMaterial) {
    std::vector<Material> shadow = scene.materials();
    bool zeroed = false;
    for (size_t m = 0; m < shadow.size(); ++m)
        if (!shadowMaterial[m] && !shadow[m].emission.isBlack()) {
            shadow[m].emission = Rgb();
            zeroed = true;
        }
    if (!zeroed) return std::nullopt;
    return EmitterSampler(scene.patches(), shadow);
}
}  // namespace

Vec3 eyeLightPoint(uint64_t seed, uint64_t key, int64_t visit) {
    // R3: α = (1/g, 1/g², 1/g³), g the plastic number (root of x⁴ = x + 1).
    constexpr double g = 1.2207440846057594754;
    constexpr double a1 = 1 / g, a2 = 1 / (g * g), a3 = 1 / (g * g * g);
    uint64_t h = splitMix64(seed ^ splitMix64(key));
    double o1 = toUnit(h), o2 = toUnit(splitMix64(h + 1)), o3 = toUnit(splitMix64(h + 2));
    double k = double(visit);
    auto frac = [](double x) { return float(std::min(x - std::floor(x), 0x1.fffffep-1)); };
    return {frac(o1 + k * a1), frac(o2 + k * a2), frac(o3 + k * a3)};
}

std::vector<uint8_t> shadowMaterials(const Scene& scene, const BundleOptions& options) {
    const auto& materials = scene.materials();
    std::vector<uint8_t> out(materials.size(), 0);
    if (options.direct != BundleOptions::Direct::Shadow) return out;
    std::vector<double> area(materials.size(), 0.0);
    double total = 0;
    for (const Patch& p : scene.patches()) {
        area[p.material] += double(p.area);
        total += double(p.area);
    }
    for (size_t m = 0; m < materials.size(); ++m)
        out[m] = materials[m].isEmitter() && area[m] > 0 && area[m] <= double(options.shadowAreaFraction) * total;
    return out;
}

DirectLight::DirectLight(const Scene& scene, const PatchGeometry& geometry, std::vector<uint8_t> shadowMaterial,
                         uint64_t seed)
    : m_scene(scene),
      m_geometry(geometry),
      m_shadowMaterial(std::move(shadowMaterial)),
      m_ownSampler(shadowEmittersAlone(scene, m_shadowMaterial)),
      m_sampler(m_ownSampler ? *m_ownSampler : scene.emitters()),
      m_seed(seed) {
    for (uint32_t i : m_sampler.patchIndices()) m_emitterPatches.push_back(scene.patch(i));
    m_emitterRays = std::make_unique<RayCaster>(m_emitterPatches);
    for (uint32_t material : geometry.material) m_anyNonDiffuse |= !geometry.materials[material].diffuse;
    m_emissionOf.assign(scene.materials().size(), 0);
    for (uint32_t m = 0; m < m_emissionOf.size(); ++m) {
        if (!m_shadowMaterial[m]) continue;
        const Rgb Le = scene.materials()[m].emission;
        auto same = [&](Rgb e) { return std::memcmp(&e, &Le, sizeof(Rgb)) == 0; };
        auto at = std::find_if(m_emissions.begin(), m_emissions.end(), same);
        m_emissionOf[m] = uint32_t(at - m_emissions.begin());
        if (at == m_emissions.end()) m_emissions.push_back(Le);
    }
}

bool DirectAverage::add(size_t i, bool front, Rgb E) {
    Slot& s = slots[i];
    if (s.word == kUnlit) return true;
    if (front == !(s.word & 1u)) {
        s.v[0] += E.r;
        s.v[1] += E.g;
        s.v[2] += E.b;
        return true;
    }
    if (s.word < 4) return false;
    second[(s.word >> 2) - 1] += E;
    return true;
}

void DirectAverage::addSecond(size_t i, Rgb E) {
    RB_CHECK(slots[i].word < 2 && second.size() < (UINT32_MAX >> 2));
    second.push_back(E);
    slots[i].word |= uint32_t(second.size()) << 2;
}

DirectAverage DirectLight::emptyAverage() const {
    DirectAverage a;
    const size_t n = m_geometry.size();
    a.slots.resize(n);
    if (m_sampler.empty()) return a;
    Bounds3 box;
    for (const Patch& e : m_emitterPatches)
        for (const Vec3& v : e.p) box.extend(v);
    const Bounds3& scene = m_scene.bounds();
    const double scale = double(std::max({1.0f, maxAbsComponent(scene.lo), maxAbsComponent(scene.hi)}));
    // A float light direction's cosine with the plane is off by a few ulp of
    // the coordinates; 1e-5 of them is over a hundred.
    const double tolerance = 1e-5 * scale;
    for (size_t i = 0; i < n; ++i)
        if (m_geometry.materials[m_geometry.material[i]].diffuse)
            a.slots[i].word = firstWord(m_geometry.patches[i], box, tolerance);
    if (m_anyNonDiffuse && m_emissions.size() > 1) a.lastEmission.assign(n, 0);
    return a;
}

bool DirectLight::fits(const DirectAverage& average) const {
    const DirectAverage empty = emptyAverage();
    if (average.slots.size() != empty.slots.size() || average.lastEmission.size() != empty.lastEmission.size() ||
        average.count < 0)
        return false;
    std::vector<uint8_t> given(average.second.size(), 0);  // each second Σ belongs to one patch
    for (size_t i = 0; i < average.slots.size(); ++i) {
        const uint32_t word = average.slots[i].word;
        if (m_geometry.materials[m_geometry.material[i]].diffuse) {
            if ((word & 3u) != empty.slots[i].word) return false;
            const size_t at = word >> 2;
            if (at > given.size() || (at > 0 && given[at - 1]++)) return false;
        } else if (!(average.lastS(i) >= 0) || !std::isfinite(average.lastS(i)) ||
                   (!average.lastEmission.empty() && average.lastEmission[i] >= m_emissions.size())) {
            return false;
        }
    }
    return std::find(given.begin(), given.end(), 0) == given.end();
}

void DirectLight::patchDirect(Vec3 d, int64_t iteration, PatchRadiance& out, DirectAverage* average,
                              bool sampleAveraged) const {
    const size_t n = m_geometry.size();
    if (m_sampler.empty()) {
        out.resize(n);
        return;
    }
    // Sized only: every patch's pair is set below (out is L itself in
    // BundleIteration, where clearing it first was one more pass per iteration).
    out.plus.resize(n);
    out.minus.resize(n);
    if (average) {
        if (average->slots.size() != n) *average = emptyAverage();
        if (average->count == 0) sampleAveraged = true;  // the average needs a first estimate
        if (sampleAveraged) ++average->count;
    }
    const float invCount = average ? 1.0f / float(average->count) : 0.0f;
    const size_t chunks = (n + kPatchChunk - 1) / kPatchChunk;
    // A sampled patch's light point, what it receives if the shadow ray gets
    // through (G = Le s, Le that of emitter patch `lamp`) and its BSDF toward
    // ±d: evaluated first where no average is kept (a black f casts no ray),
    // else only for a ray that gets through (a diffuse patch's average needs
    // no f at all).
    struct Pending {
        size_t patch;
        Vec3 in, out1;  ///< the light's and +d's directions, local
        float s;
        uint32_t lamp;
        Rgb G, fp, fm;
        bool plusFront;  ///< +d leaves from the patch's front
    };
    // A diffuse patch's first light on its other side: given its Σ after the
    // chunks, in patch order, so that the layout is the same in every run.
    struct FirstOnSecond {
        size_t patch;
        Rgb E;
        bool plusFront;
    };
    std::vector<std::vector<FirstOnSecond>> firsts(average && sampleAveraged ? chunks : 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<Pending> pending;
        std::vector<Ray> rays;
        std::vector<uint8_t> blocked;
        for (size_t c = r.begin(); c != r.end(); ++c) {
            Rng rng(m_seed, streams::patchDirect(uint64_t(iteration), c));
            const size_t lo = c * kPatchChunk, hi = std::min(n, lo + kPatchChunk);
            // Patch q.patch's sample, whose ray got `through` (or was never cast: G black).
            const auto finish = [&](const Pending& q, bool through) {
                const size_t i = q.patch;
                const BundleMaterial& m = m_geometry.materials[m_geometry.material[i]];
                const bool averaged = average && m.diffuse;
                if (through && !averaged) {
                    const Rgb fp = average ? evalBsdf(m, q.in, q.out1) : q.fp;
                    const Rgb fm = average ? evalBsdf(m, q.in, -q.out1) : q.fm;
                    out.set(i, fp * q.G, fm * q.G);
                }
                if (average && !m.diffuse) {
                    average->keep(i, q.in, through ? q.s : 0.0f);
                    // Which Le, only where they differ (and s ≠ 0 reads it).
                    if (through && !average->lastEmission.empty())
                        average->lastEmission[i] = m_emissionOf[m_scene.patch(q.lamp).material];
                }
                if (!averaged) return;
                if (through && !q.G.isBlack() && !average->add(i, q.in.z > 0, q.G))
                    firsts[i / kPatchChunk].push_back({i, q.G, q.plusFront});
                sendAverage(*average, i, m.diffuseF * invCount, q.plusFront, out);
            };
            pending.clear();
            rays.clear();
            for (size_t i = lo; i < hi; ++i) {
                out.plus[i] = out.minus[i] = PackedRgb();
                const Patch& patch = m_geometry.patches[i];
                const Frame f = m_geometry.frame(i);
                const BundleMaterial& m = m_geometry.materials[m_geometry.material[i]];
                const Vec3 out1 = f.toLocal(d);
                if (average && !sampleAveraged) {
                    if (m.diffuse) {
                        sendAverage(*average, i, m.diffuseF * invCount, out1.z > 0, out);
                        continue;
                    }
                    const uint32_t e = average->lastEmission.empty() ? 0 : average->lastEmission[i];
                    const float s = average->lastS(i);
                    if (s == 0) continue;
                    const Rgb G = m_emissions[e] * s;
                    const Vec3 in = average->lastIn(i);
                    out.set(i, evalBsdf(m, in, out1) * G, evalBsdf(m, in, -out1) * G);
                    continue;
                }
                Vec3 x = patch.point(uniformTriangle(rng.next2D()));
                EmitterConnection e = connectToEmitter(m_sampler, x, rng);
                if (!e.valid()) {
                    finish({i, Vec3(), out1, 0.0f, 0, Rgb(), Rgb(), Rgb(), out1.z > 0}, false);
                    continue;
                }
                const Vec3 in = f.toLocal(e.wi);
                const Rgb fp = average ? Rgb() : evalBsdf(m, in, out1), fm = average ? Rgb() : evalBsdf(m, in, -out1);
                // Le |cos θ_i| / pdfW = Le |cos θ_i| cos θ_l / (d² pdfA)
                const float s = std::fabs(in.z) / e.pdfW;
                const Pending q{i, in, out1, s, e.sample.patch, e.Le * s, fp, fm, out1.z > 0};
                // A kept or averaged sample counts even where f is 0 toward ±d
                // (it serves later directions too), except where it is noise
                // about 0 (DirectAverage::kUnlit).
                const bool unlit = average && m.diffuse && average->slots[i].word == DirectAverage::kUnlit;
                if (unlit || (!average && fp.isBlack() && fm.isBlack())) {
                    finish(q, false);
                    continue;
                }
                pending.push_back(q);
                rays.push_back(spawnRayTo(x, patch.ng, e.sample.p, e.sample.n));
            }
            // The chunk's shadow rays together: about 1.2-1.5 times as fast as one at a time (bench_ray_caster).
            blocked.resize(rays.size());
            m_scene.rays().occluded(rays, blocked, RayCaster::Coherence::Incoherent);
            for (size_t j = 0; j < pending.size(); ++j) finish(pending[j], !blocked[j]);
        }
    }, tbb::simple_partitioner());
    // Room for exactly the new sums: the few of a later iteration must not
    // double the vector as push_back's growth would.
    size_t given = 0;
    for (const auto& chunk : firsts) given += chunk.size();
    if (given > 0) average->second.reserve(average->second.size() + given);
    for (const auto& chunk : firsts)
        for (const FirstOnSecond& f : chunk) {
            average->addSecond(f.patch, f.E);
            const BundleMaterial& m = m_geometry.materials[m_geometry.material[f.patch]];
            sendAverage(*average, f.patch, m.diffuseF * invCount, f.plusFront, out);
        }
}

Rgb DirectLight::eyeDirect(const ItemSample& s, Vec3 uLight, Rng& rng) const {
    const ItemSample* one = &s;
    Rgb L;
    eyeDirectInBatches<1>(std::span<const ItemSample* const>(&one, 1), std::span<const Vec3>(&uLight, 1), rng,
                          std::span<Rgb>(&L, 1));
    return L;
}

void DirectLight::eyeDirect(std::span<const ItemSample* const> samples, std::span<const Vec3> uLight, Rng& rng,
                            std::span<Rgb> out) const {
    eyeDirectInBatches<64>(samples, uLight, rng, out);
}

template <size_t kBatch>
void DirectLight::eyeDirectInBatches(std::span<const ItemSample* const> samples, std::span<const Vec3> uLight,
                                     Rng& rng, std::span<Rgb> out) const {
    RB_CHECK(samples.size() == uLight.size() && samples.size() == out.size());
    // What a sample's rays need if they get through: the light sample and
    // the local directions, whose f (and MIS density) is evaluated only for
    // the shadow rays that are not blocked; and the BSDF sample's local
    // directions, whose weight and density are found only for the rays that
    // reach an emitter.
    struct Pending {
        size_t sample;
        Rgb Le;
        float pdfW;
        Vec3 wi, wo;
        const BundleMaterial* m;
    };
    struct PendingBsdf {
        size_t sample;
        Vec3 p, wi, wo;
        const Bsdf* f;
    };
    Ray shadowRays[kBatch], bsdfRays[kBatch];
    Pending nee[kBatch];
    PendingBsdf bsdf[kBatch];
    uint8_t blocked[kBatch];
    std::optional<Hit> hits[kBatch];
    for (size_t first = 0; first < samples.size(); first += kBatch) {
        const size_t n = std::min(kBatch, samples.size() - first);
        size_t shadows = 0, bsdfs = 0;
        for (size_t i = first; i < first + n; ++i) {
            out[i] = Rgb();
            const ItemSample& s = *samples[i];
            if (s.patch == kNoPatch || m_sampler.empty()) continue;
            const Patch& patch = m_scene.patch(s.patch);
            const BundleMaterial& m = m_geometry.materials[m_geometry.material[s.patch]];
            const Vec3 p = patch.point(s.bary);
            const Frame frame(s.normal);
            const Vec3 wo = frame.toLocal(s.toEye);
            if (!sidesAgree(s.toEye, patch.ng, wo.z)) continue;
            // Next-event estimation. Diffuse BSDFs take it alone (weight 1): their
            // cosine lobe would find the light less often than area sampling does.
            EmitterConnection e = connectToEmitter(m_sampler, p, uLight[i].x, {uLight[i].y, uLight[i].z});
            if (e.valid()) {
                Vec3 wi = frame.toLocal(e.wi);
                // An opaque f is 0 across the tangent plane (bsdf.h): no ray there.
                if (sidesAgree(e.wi, patch.ng, wi.z) && (wi.z * wo.z > 0 || m.bsdf->transmits())) {
                    nee[shadows] = {i, e.Le, e.pdfW, wi, wo, &m};
                    shadowRays[shadows++] = spawnRayTo(p, patch.ng, e.sample.p, e.sample.n);
                }
            }
            if (m.diffuse) continue;
            // BSDF sampling: finds the highlights that area sampling misses on glossy lobes.
            float uLobe = rng.next1D();
            Vec2 uDir = rng.next2D();
            const std::optional<Vec3> local = m.bsdf->sampleDirection(wo, uLobe, uDir);
            if (!local) continue;
            Vec3 wi = frame.toWorld(*local);
            if (!sidesAgree(wi, patch.ng, local->z)) continue;
            bsdf[bsdfs] = {i, p, *local, wo, m.bsdf};
            bsdfRays[bsdfs++] = spawnRay(p, patch.ng, wi);
        }
        const RayCaster& rays = m_scene.rays();
        rays.occluded(std::span<const Ray>(shadowRays, shadows), std::span<uint8_t>(blocked, shadows),
                      RayCaster::Coherence::Incoherent);
        for (size_t j = 0; j < shadows; ++j) {
            if (blocked[j]) continue;
            const Pending& q = nee[j];
            const Rgb f = evalBsdf(*q.m, q.wi, q.wo);
            if (f.isBlack()) continue;
            const float weight = q.m->diffuse ? 1.0f : powerHeuristic(q.pdfW, q.m->bsdf->pdfW(q.wi, q.wo));
            out[q.sample] += q.Le * f * (std::fabs(q.wi.z) * weight / q.pdfW);
        }
        // A BSDF ray adds only where its closest hit is a shadow emitter (other
        // surfaces' light is in the bundle part): first the emitters alone,
        // then, for the rays that reach one, the scene before that point.
        m_emitterRays->intersect(std::span<const Ray>(bsdfRays, bsdfs), std::span<std::optional<Hit>>(hits, bsdfs),
                                 RayCaster::Coherence::Incoherent);
        Rgb Le[kBatch];
        BsdfSample weighed[kBatch];
        size_t reaching = 0;
        for (size_t j = 0; j < bsdfs; ++j) {
            if (!hits[j]) continue;
            const uint32_t light = m_sampler.patchIndices()[hits[j]->patch];
            Le[reaching] = m_scene.emitted(light, -bsdfRays[j].d);
            if (Le[reaching].isBlack()) continue;  // its back
            // sample()'s weight, so that the bits are as if it had been drawn whole.
            const std::optional<BsdfSample> bs = bsdf[j].f->weigh(bsdf[j].wi, bsdf[j].wo);
            if (!bs || bs->weight.isBlack()) continue;
            weighed[reaching] = *bs;
            bsdf[reaching] = bsdf[j];
            hits[reaching] = Hit{light, hits[j]->t, hits[j]->bary};
            shadowRays[reaching++] = stopShortOf(bsdfRays[j], hits[j]->t);
        }
        rays.occluded(std::span<const Ray>(shadowRays, reaching), std::span<uint8_t>(blocked, reaching),
                      RayCaster::Coherence::Incoherent);
        for (size_t j = 0; j < reaching; ++j) {
            if (blocked[j]) continue;
            const std::optional<Hit>& hit = hits[j];
            // The density NEE has for this point, measured from the unoffset p as in
            // connectToEmitter, so the two weights of one light path sum to 1.
            const Patch& light = m_scene.patch(hit->patch);
            Vec3 q = light.point(hit->bary);
            Vec3 toP = bsdf[j].p - q;
            float dist2 = lengthSquared(toP);
            float cosLight = dot(toP, light.ng) / std::sqrt(dist2);
            float pdfLight = cosLight > 0 ? m_sampler.pdfA(hit->patch) * dist2 / cosLight : 0.0f;
            out[bsdf[j].sample] += Le[j] * weighed[j].weight * powerHeuristic(weighed[j].pdfW, pdfLight);
        }
    }
}

}  // namespace rb
