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
void sendAverage(const DirectAverage& average, size_t i, Rgb fOverCount, bool plusFront, Rgb& plus, Rgb& minus) {
    plus = fOverCount * (plusFront ? average.front[i] : average.back[i]);
    minus = fOverCount * (plusFront ? average.back[i] : average.front[i]);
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
        average->front.resize(n);
        average->back.resize(n);
        average->lastIn.resize(m_anyNonDiffuse ? n : 0);
        average->lastG.resize(m_anyNonDiffuse ? n : 0);
        if (average->count == 0) sampleAveraged = true;  // the average needs a first estimate
        if (sampleAveraged) ++average->count;
    }
    const float invCount = average ? 1.0f / float(average->count) : 0.0f;
    const size_t chunks = (n + kPatchChunk - 1) / kPatchChunk;
    // A sampled patch's light point, its BSDF toward ±d and what it receives
    // if the shadow ray gets through.
    struct Pending {
        size_t patch;
        Vec3 in;
        Rgb G, fp, fm;
        bool plusFront;  ///< +d leaves from the patch's front
    };
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<Pending> pending;
        std::vector<Ray> rays;
        std::vector<uint8_t> blocked;
        for (size_t c = r.begin(); c != r.end(); ++c) {
            Rng rng(m_seed, streams::patchDirect(uint64_t(iteration), c));
            const size_t lo = c * kPatchChunk, hi = std::min(n, lo + kPatchChunk);
            // The sample of patch i, whose ray was blocked or never cast when G is black.
            const auto finish = [&](size_t i, Vec3 in, Rgb G, Rgb fp, Rgb fm, bool through, bool plusFront) {
                const BundleMaterial& m = m_geometry.materials[m_geometry.material[i]];
                const bool averaged = average && m.diffuse;
                if (through && !averaged) {
                    out.plus[i] = fp * G;
                    out.minus[i] = fm * G;
                }
                if (average && !m.diffuse) {
                    average->lastIn[i] = in;
                    average->lastG[i] = G;
                }
                if (!averaged) return;
                if (!G.isBlack()) (in.z > 0 ? average->front[i] : average->back[i]) += G;
                sendAverage(*average, i, m.diffuseF * invCount, plusFront, out.plus[i], out.minus[i]);
            };
            pending.clear();
            rays.clear();
            for (size_t i = lo; i < hi; ++i) {
                out.plus[i] = out.minus[i] = Rgb();
                const Patch& patch = m_geometry.patches[i];
                const Frame f = m_geometry.frame(i);
                const BundleMaterial& m = m_geometry.materials[m_geometry.material[i]];
                const Vec3 out1 = f.toLocal(d);
                if (average && !sampleAveraged) {
                    if (m.diffuse) {
                        sendAverage(*average, i, m.diffuseF * invCount, out1.z > 0, out.plus[i], out.minus[i]);
                        continue;
                    }
                    const Rgb G = average->lastG[i];
                    if (G.isBlack()) continue;
                    const Vec3 in = average->lastIn[i];
                    out.plus[i] = evalBsdf(m, in, out1) * G;
                    out.minus[i] = evalBsdf(m, in, -out1) * G;
                    continue;
                }
                Vec3 x = patch.point(uniformTriangle(rng.next2D()));
                EmitterConnection e = connectToEmitter(m_sampler, x, rng);
                if (!e.valid()) {
                    finish(i, Vec3(), Rgb(), Rgb(), Rgb(), false, out1.z > 0);
                    continue;
                }
                const Vec3 in = f.toLocal(e.wi);
                const Rgb fp = evalBsdf(m, in, out1), fm = evalBsdf(m, in, -out1);
                // A kept or averaged sample counts even where f is 0 toward ±d: it serves later directions too.
                if (!average && fp.isBlack() && fm.isBlack()) {
                    finish(i, in, Rgb(), fp, fm, false, out1.z > 0);
                    continue;
                }
                // Le |cos θ_i| / pdfW = Le |cos θ_i| cos θ_l / (d² pdfA)
                pending.push_back({i, in, e.Le * (std::fabs(in.z) / e.pdfW), fp, fm, out1.z > 0});
                rays.push_back(spawnRayTo(x, patch.ng, e.sample.p, e.sample.n));
            }
            // The chunk's shadow rays together: about 1.2-1.5 times as fast as one at a time (bench_ray_caster).
            blocked.resize(rays.size());
            m_scene.rays().occluded(rays, blocked, RayCaster::Coherence::Incoherent);
            for (size_t j = 0; j < pending.size(); ++j) {
                const Pending& q = pending[j];
                finish(q.patch, q.in, blocked[j] ? Rgb() : q.G, q.fp, q.fm, !blocked[j], q.plusFront);
            }
        }
    }, tbb::simple_partitioner());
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
    // What a sample's rays add if they get through: the NEE term, and the BSDF
    // sample's weight and density with the point it leaves from.
    struct Pending {
        size_t sample;
        Rgb value;
        Vec3 p;
        float pdfW;
    };
    Ray shadowRays[kBatch], bsdfRays[kBatch];
    Pending nee[kBatch], bsdf[kBatch];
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
                if (sidesAgree(e.wi, patch.ng, wi.z)) {
                    Rgb f = evalBsdf(m, wi, wo);
                    if (!f.isBlack()) {
                        float weight = m.diffuse ? 1.0f : powerHeuristic(e.pdfW, m.bsdf->pdfW(wi, wo));
                        nee[shadows] = {i, e.Le * f * (std::fabs(wi.z) * weight / e.pdfW), p, 0.0f};
                        shadowRays[shadows++] = spawnRayTo(p, patch.ng, e.sample.p, e.sample.n);
                    }
                }
            }
            if (m.diffuse) continue;
            // BSDF sampling: finds the highlights that area sampling misses on glossy lobes.
            float uLobe = rng.next1D();
            Vec2 uDir = rng.next2D();
            std::optional<BsdfSample> bs = m.bsdf->sample(wo, uLobe, uDir);
            if (!bs || !(bs->pdfW > 0) || bs->weight.isBlack()) continue;
            Vec3 wi = frame.toWorld(bs->wi);
            if (!sidesAgree(wi, patch.ng, bs->wi.z)) continue;
            bsdf[bsdfs] = {i, bs->weight, p, bs->pdfW};
            bsdfRays[bsdfs++] = spawnRay(p, patch.ng, wi);
        }
        const RayCaster& rays = m_scene.rays();
        rays.occluded(std::span<const Ray>(shadowRays, shadows), std::span<uint8_t>(blocked, shadows),
                      RayCaster::Coherence::Incoherent);
        for (size_t j = 0; j < shadows; ++j)
            if (!blocked[j]) out[nee[j].sample] += nee[j].value;
        // A BSDF ray adds only where its closest hit is a shadow emitter (other
        // surfaces' light is in the bundle part): first the emitters alone,
        // then, for the rays that reach one, the scene before that point.
        m_emitterRays->intersect(std::span<const Ray>(bsdfRays, bsdfs), std::span<std::optional<Hit>>(hits, bsdfs),
                                 RayCaster::Coherence::Incoherent);
        Rgb Le[kBatch];
        size_t reaching = 0;
        for (size_t j = 0; j < bsdfs; ++j) {
            if (!hits[j]) continue;
            const uint32_t light = m_sampler.patchIndices()[hits[j]->patch];
            Le[reaching] = m_scene.emitted(light, -bsdfRays[j].d);
            if (Le[reaching].isBlack()) continue;  // its back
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
            out[bsdf[j].sample] += Le[j] * bsdf[j].value * powerHeuristic(bsdf[j].pdfW, pdfLight);
        }
    }
}

}  // namespace rb
