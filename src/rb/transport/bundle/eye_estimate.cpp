#include "rb/transport/bundle/eye_estimate.h"

#include "rb/core/check.h"
#include "rb/core/state_archive.h"
#include "rb/transport/bundle/visibility_engine.h"
#include "rb/sampling/streams.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <tuple>

namespace rb {

namespace {
constexpr int kRowsPerTask = 4;
/// Adjacent patches are averaged at a shared vertex only when they belong to
/// the same object and material and their normals differ by less than ~45°, so
/// that smoothing does not blur across creases (box corners) or materials.
constexpr float kSmoothCos = 0.7f;

/// The reflected part of a Lambert surface's Phong estimate: f is constant on
/// the eye's side of the normal, so only which of ±d lies on that side
/// matters. cosDEye: dot(n, d) times the eye's side of n (its sign alone).
Rgb lambertReflected(const BundleMaterial& m, float cosDEye, Rgb Iminus, Rgb Iplus, float weight, bool twoWay) {
    if (cosDEye < 0) return (weight * m.diffuseF) * Iminus;  // ωi = -d
    if (twoWay && cosDEye > 0) return (weight * m.diffuseF) * Iplus;
    return {};
}

/// The eye's and ±d's directions in the shading frame at the sample's point.
struct LocalPair {
    Vec3 in, wo;  ///< ωi = +d is in, ωi = -d is -in; wo toward the eye
};
LocalPair localPair(const ItemSample& s, Vec3 d) {
    Frame f(s.normal);
    return {f.toLocal(d), f.toLocal(s.toEye)};
}

/// P + w f(-in, wo) I(-d) [+ w f(in, wo) I(+d) two-way]: the glossy part of
/// the Phong estimate, from f already evaluated.
Rgb glossyReflected(Rgb P, Rgb fMinusIn, Rgb fPlusIn, Rgb Iminus, Rgb Iplus, float weight, bool twoWay) {
    P += weight * (fMinusIn * Iminus);
    if (twoWay) P += weight * (fPlusIn * Iplus);
    return P;
}

void addPixel(std::vector<double>& sums, size_t p, Rgb v) {
    sums[3 * p] += double(v.r);
    sums[3 * p + 1] += double(v.g);
    sums[3 * p + 2] += double(v.b);
}
}  // namespace

EyeEstimator::EyeEstimator(const Scene& scene, const PatchGeometry& geometry, const EyeSampling& sampling,
                           uint64_t seed)
    : m_scene(scene), m_geometry(geometry), m_perPatch(sampling.estimate == BundleOptions::EyeEstimate::PerPatch),
      m_mayDefer(sampling.defer), m_items(ItemBuffer::build(scene, std::max(1, sampling.samplesPerPixel), seed)),
      m_retraceEvery(sampling.retraceEvery), m_seed(seed) {
    int S = m_items.samplesPerPixel;
    m_samplesPerIteration = sampling.samplesPerIteration <= 0 ? S : std::min(S, sampling.samplesPerIteration);
    RB_CHECK(m_retraceEvery >= 0);
    if (m_perPatch) buildCornerNeighbours();
    findDeferrable();
}

namespace {
// EyeEstimator::m_patchSide codes: a deferrable patch, the eye on the positive
// side of its normal, the eye in front of its geometric normal (emission).
constexpr int8_t kDeferrable = 1, kPositiveSide = 2, kFront = 4;
}  // namespace

// A flat diffuse patch's Phong estimate is the same at all its points: f is
// constant, the shading normal is, and so the side of ±d the eye reads (a
// pinhole sees a plane from one side). Per patch, that is one evaluation per
// estimate however many pixels see it.
void EyeEstimator::findDeferrable() {
    if (m_perPatch || !m_mayDefer) return;
    const size_t n = m_geometry.size();
    const Vec3 eye = m_scene.camera().position();
    std::vector<int8_t> side(n, 0);
    std::vector<uint32_t> deferrable;
    for (size_t i = 0; i < n; ++i) {
        const Patch& p = m_geometry.patches[i];
        if (!m_geometry.materials[m_geometry.material[i]].diffuse || !(p.n[0] == p.n[1] && p.n[1] == p.n[2]))
            continue;
        const float normalSide = dot(p.n[0], eye - p.centroid());
        if (normalSide == 0) continue;
        side[i] = int8_t(kDeferrable | (normalSide > 0 ? kPositiveSide : 0) |
                         (dot(p.ng, eye - p.centroid()) > 0 ? kFront : 0));
        deferrable.push_back(uint32_t(i));
    }
    // It pays where the patches are fewer than the samples an estimate reads per pixel.
    if (deferrable.empty() || deferrable.size() > m_items.pixels() * size_t(m_samplesPerIteration)) return;
    m_defer = true;
    m_patchSide = std::move(side);
    m_deferrable = std::move(deferrable);
    m_patchSlot.assign(n, kNotDeferred);
    for (size_t k = 0; k < m_deferrable.size(); ++k) m_patchSlot[m_deferrable[k]] = uint32_t(k) + 1;
    m_slot.assign(m_items.samples.size(), kNotDeferred);
    m_pending.assign(3 * (m_deferrable.size() + 1), 0.0);
    m_perPixel.assign(size_t(m_items.samplesPerPixel), {});
    for (int layer = 0; layer < m_items.samplesPerPixel; ++layer) classify(layer);
}

// A sample is deferred where its own sides agree with its patch's (at a
// grazing view, rounding may tell them apart): then its Phong estimate is the
// patch's, up to the sign of dot(n, d) within rounding of 0, where I ≈ 0.
void EyeEstimator::classify(int layer) {
    const size_t pixels = m_items.pixels(), first = size_t(layer) * pixels;
    std::vector<uint32_t>& perPixel = m_perPixel[size_t(layer)];
    perPixel.clear();
    for (size_t p = 0; p < pixels; ++p) {
        const ItemSample& s = m_items.samples[first + p];
        uint32_t slot = kNotDeferred;
        if (s.patch == kNoPatch) {
            slot = 0;
        } else if (const int8_t code = m_patchSide[s.patch]; code & kDeferrable) {
            const bool emits = !m_geometry.materials[m_geometry.material[s.patch]].emission.isBlack();
            const float cosEye = s.cosEye();
            const bool side = cosEye != 0 && (cosEye > 0) == ((code & kPositiveSide) != 0);
            const bool front = !emits || (dot(s.toEye, m_geometry.normals[s.patch]) > 0) == ((code & kFront) != 0);
            if (side && front) slot = m_patchSlot[s.patch];
        }
        m_slot[first + p] = slot;
        if (slot == kNotDeferred) perPixel.push_back(uint32_t(p));
    }
}

void EyeEstimator::accumulateDeferred(const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, m_deferrable.size(), kPatchChunk),
                      [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k != r.end(); ++k) {
            const uint32_t i = m_deferrable[k];
            const int8_t code = m_patchSide[i];
            const BundleMaterial& m = m_geometry.materials[m_geometry.material[i]];
            // As phong() with the patch's normal and side.
            Rgb P;
            if ((code & kFront) && !m.emission.isBlack()) P = m.emission;
            const float side = (code & kPositiveSide) ? 1.0f : -1.0f;
            P += lambertReflected(m, dot(m_geometry.patches[i].n[0], d) * side, incoming.minus[i], incoming.plus[i],
                                  weight, twoWay);
            double* q = &m_pending[3 * (k + 1)];
            q[0] += double(P.r);
            q[1] += double(P.g);
            q[2] += double(P.b);
        }
    }, tbb::simple_partitioner());
    const Rgb env = m_scene.environment();
    m_pending[0] += double(env.r);
    m_pending[1] += double(env.g);
    m_pending[2] += double(env.b);
}

void EyeEstimator::addPending(std::vector<double>& sums) const {
    if (!m_defer) return;
    const size_t pixels = m_items.pixels(), S = size_t(m_items.samplesPerPixel);
    RB_CHECK(sums.size() == 3 * pixels);
    const double invS = 1.0 / double(S);
    // Layer by layer over a block of pixels, one stream of slots at a time
    // (not S at once); each pixel still adds its layers in order: the same bits.
    constexpr size_t kBlock = 4096;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels, kBlock), [&](const tbb::blocked_range<size_t>& r) {
        RB_CHECK(r.size() <= kBlock);  // simple_partitioner: no range above the grain
        double acc[3 * kBlock] = {};
        for (size_t layer = 0; layer < S; ++layer) {
            const uint32_t* slots = &m_slot[layer * pixels];
            for (size_t p = r.begin(); p != r.end(); ++p) {
                const uint32_t slot = slots[p];
                if (slot == kNotDeferred) continue;
                double* a = &acc[3 * (p - r.begin())];
                for (int c = 0; c < 3; ++c) a[c] += m_pending[3 * size_t(slot) + size_t(c)];
            }
        }
        for (size_t p = r.begin(); p != r.end(); ++p)
            for (int c = 0; c < 3; ++c) sums[3 * p + size_t(c)] += acc[3 * (p - r.begin()) + size_t(c)] * invS;
    }, tbb::simple_partitioner());
}

void EyeEstimator::flush(std::vector<double>& sums) {
    addPending(sums);
    std::fill(m_pending.begin(), m_pending.end(), 0.0);
}

void EyeEstimator::saveState(StateWriter& out) const { out.values("pending", m_pending); }

void EyeEstimator::loadState(StateReader& in) { in.values("pending", m_pending); }

// Retrace r (r = 0, 1, ...) runs before estimate (r + 1)·retraceEvery and
// traces layer r mod S; so a layer's points depend on its last retrace alone.
void EyeEstimator::beginEstimate(int64_t round, std::vector<double>& sums) {
    if (m_retraceEvery == 0 || round == 0 || round % m_retraceEvery != 0) return;
    const int64_t r = round / m_retraceEvery - 1;
    const int layer = int(r % m_items.samplesPerPixel);
    if (m_defer) flush(sums);  // the samples it replaces have their share
    m_items.retrace(m_scene, layer, uint64_t(r), m_seed);
    if (m_defer) classify(layer);
    m_retraces = r + 1;
}

void EyeEstimator::restore(int64_t rounds) {
    const int64_t done = m_retraceEvery == 0 || rounds <= 1 ? 0 : (rounds - 1) / m_retraceEvery;
    if (done == m_retraces) return;
    const int S = m_items.samplesPerPixel;
    if (m_retraces > 0) m_items = ItemBuffer::build(m_scene, S, m_seed);
    for (int64_t layer = 0; layer < std::min(int64_t(S), done); ++layer) {
        const int64_t last = layer + S * ((done - 1 - layer) / S);
        m_items.retrace(m_scene, int(layer), uint64_t(last), m_seed);
    }
    if (m_defer)
        for (int layer = 0; layer < S; ++layer) classify(layer);
    m_retraces = done;
}

size_t EyeEstimator::bytes() const {
    size_t perPixel = 0;
    for (const auto& l : m_perPixel) perPixel += l.capacity();
    return m_items.samples.capacity() * sizeof(ItemSample) + m_items.strata.capacity() + m_patchSide.capacity() +
           (m_deferrable.capacity() + m_patchSlot.capacity() + m_slot.capacity() + perPixel) * sizeof(uint32_t) +
           m_pending.capacity() * sizeof(double) +
           (m_patchEye.capacity() + m_cornerEye.capacity()) * sizeof(Rgb) +
           (m_cornerStart.capacity() + m_cornerList.capacity()) * sizeof(uint32_t) + m_lineGathers.bytes();
}

Rgb EyeEstimator::phong(const ItemSample& s, Rgb Iminus, Rgb Iplus, Vec3 d, float weight, bool twoWay) const {
    const BundleMaterial& m = m_geometry.materials[m_geometry.material[s.patch]];
    Rgb P = emittedAt(s, m);
    // Lambert: one dot product instead of a frame.
    if (m.diffuse) return P + lambertReflected(m, dot(s.normal, d) * s.cosEye(), Iminus, Iplus, weight, twoWay);
    if (noLight(Iminus, Iplus, twoWay)) return P;
    // BSDF in the shading frame at the exact point (Phong interpolation).
    const LocalPair w = localPair(s, d);
    return glossyReflected(P, evalBsdf(m, -w.in, w.wo), twoWay ? evalBsdf(m, w.in, w.wo) : Rgb(), Iminus, Iplus,
                           weight, twoWay);
}

void EyeEstimator::phongMany(std::span<const ItemSample* const> samples, const PatchIncoming& incoming, Vec3 d,
                             float weight, bool twoWay, std::span<Rgb> out) const {
    RB_CHECK(samples.size() == out.size());
    constexpr size_t kBatch = 64;
    size_t batched[kBatch];
    Vec3 wi[kBatch], wo[kBatch];
    OneSided side[kBatch];
    Rgb f[kBatch];
    for (size_t first = 0; first < samples.size(); first += kBatch) {
        const size_t n = std::min(kBatch, samples.size() - first);
        size_t count = 0;
        for (size_t i = first; i < first + n; ++i) {
            const ItemSample& s = *samples[i];
            const BundleMaterial& m = m_geometry.materials[m_geometry.material[s.patch]];
            const Rgb& Iminus = incoming.minus[s.patch];
            const Rgb& Iplus = incoming.plus[s.patch];
            if (m.diffuse || !m.pointSymmetric) {
                out[i] = phong(s, Iminus, Iplus, d, weight, twoWay);
                continue;
            }
            // No light that f would weigh: glossyReflected() would add +0 (noLight).
            if (noLight(Iminus, Iplus, twoWay)) {
                out[i] = emittedAt(s, m);
                continue;
            }
            const LocalPair w = localPair(s, d);
            side[count] = oneSided(w.in, w.wo);
            if (side[count].dark(Iminus, Iplus, twoWay)) {
                out[i] = emittedAt(s, m);
                continue;
            }
            wi[count] = side[count].wi;
            wo[count] = w.wo;
            batched[count++] = i;
        }
        evalInRuns(m_geometry.materials, [&](size_t k) { return m_geometry.material[samples[batched[k]]->patch]; },
                   std::span<const Vec3>(wi, count), std::span<const Vec3>(wo, count), std::span<Rgb>(f, count));
        for (size_t k = 0; k < count; ++k) {
            const ItemSample& s = *samples[batched[k]];
            const BundleMaterial& m = m_geometry.materials[m_geometry.material[s.patch]];
            out[batched[k]] = glossyReflected(emittedAt(s, m), side[k].minusIn(f[k]), side[k].plusIn(f[k]),
                                              incoming.minus[s.patch], incoming.plus[s.patch], weight, twoWay);
        }
    }
}

void EyeEstimator::computePatchEye(const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay) {
    const size_t n = m_geometry.size();
    m_patchEye.resize(n);
    m_cornerEye.resize(3 * n);
    const Vec3 eye = m_scene.camera().position();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kPatchChunk), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            const Frame f = m_geometry.frame(i);
            const BundleMaterial& m = m_geometry.materials[m_geometry.material[i]];
            Vec3 toEye = normalize(eye - m_geometry.patches[i].centroid());
            Vec3 wo = f.toLocal(toEye), in = f.toLocal(d);
            Rgb L = wo.z > 0 ? m.emission : Rgb();
            L += weight * (evalBsdf(m, -in, wo) * incoming.minus[i]);
            if (twoWay) L += weight * (evalBsdf(m, in, wo) * incoming.plus[i]);
            m_patchEye[i] = L;
        }
    }, tbb::simple_partitioner());
    // Vertex smoothing: each corner takes the average of the compatible patches around it.
    tbb::parallel_for(tbb::blocked_range<size_t>(0, 3 * n, kPatchChunk), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t c = r.begin(); c != r.end(); ++c) {
            Rgb sum;
            uint32_t b = m_cornerStart[c], e = m_cornerStart[c + 1];
            for (uint32_t k = b; k < e; ++k) sum += m_patchEye[m_cornerList[k]];
            m_cornerEye[c] = sum / float(e - b);
        }
    }, tbb::simple_partitioner());
}

void EyeEstimator::buildCornerNeighbours() {
    const auto& patches = m_geometry.patches;
    const size_t corners = 3 * patches.size();
    // Group corners by exact vertex position (sort by the coordinates' bits).
    using Key = std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>;
    std::vector<Key> keys(corners);
    for (size_t c = 0; c < corners; ++c) {
        Vec3 p = patches[c / 3].p[c % 3];
        uint32_t bits[3];
        std::memcpy(bits, &p, sizeof bits);
        keys[c] = {bits[0], bits[1], bits[2], uint32_t(c)};
    }
    std::sort(keys.begin(), keys.end());
    m_cornerStart.assign(corners + 1, 0);
    std::vector<std::vector<uint32_t>> lists(corners);
    for (size_t g = 0; g < corners;) {
        size_t h = g;
        auto same = [&](size_t a, size_t b) {
            return std::get<0>(keys[a]) == std::get<0>(keys[b]) && std::get<1>(keys[a]) == std::get<1>(keys[b]) &&
                   std::get<2>(keys[a]) == std::get<2>(keys[b]);
        };
        while (h < corners && same(g, h)) ++h;
        for (size_t a = g; a < h; ++a) {
            uint32_t ca = std::get<3>(keys[a]);
            const Patch& pa = patches[ca / 3];
            for (size_t b = g; b < h; ++b) {
                const Patch& pb = patches[std::get<3>(keys[b]) / 3];
                if (pa.object == pb.object && pa.material == pb.material && dot(pa.ng, pb.ng) > kSmoothCos)
                    lists[ca].push_back(std::get<3>(keys[b]) / 3);
            }
        }
        g = h;
    }
    for (size_t c = 0; c < corners; ++c) {
        RB_CHECK(!lists[c].empty());  // a patch is always compatible with itself
        m_cornerStart[c + 1] = m_cornerStart[c] + uint32_t(lists[c].size());
    }
    m_cornerList.reserve(m_cornerStart[corners]);
    for (const auto& l : lists) m_cornerList.insert(m_cornerList.end(), l.begin(), l.end());
}

LineVisitor* EyeEstimator::beginLineGather(const EyeGatherPass& gather) {
    if (m_perPatch || !gather.lines) return nullptr;
    const int S = m_items.samplesPerPixel, k = m_samplesPerIteration;
    const int first = int((gather.round * int64_t(k)) % S);
    const size_t pixels = m_items.pixels();
    std::vector<PointGathers::Point>& points = m_lineGathers.points(pixels * size_t(k));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels, 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t p = r.begin(); p != r.end(); ++p)
            for (int j = 0; j < k; ++j) {
                const ItemSample& s = m_items.at((first + j) % S, p);
                points[p * size_t(k) + size_t(j)] =
                    s.patch == kNoPatch ? PointGathers::Point()
                                        : PointGathers::Point{m_geometry.patches[s.patch].point(s.bary),
                                                              m_geometry.normals[s.patch]};
            }
    });
    m_lineGathers.begin(*gather.lines);
    return &m_lineGathers;
}

void EyeEstimator::accumulate(const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay, int64_t round,
                              std::vector<double>& sums, const EyeDirectPass& direct, const EyeGatherPass& gather,
                              const EyeFinalGatherPass& final) {
    const bool perPatch = m_perPatch;
    if (perPatch) computePatchEye(incoming, d, weight, twoWay);
    if (m_defer) accumulateDeferred(incoming, d, weight, twoWay);
    const int W = m_items.width, H = m_items.height, S = m_items.samplesPerPixel;
    const int k = m_samplesPerIteration;
    const int first = int((round * int64_t(k)) % S);
    const int directFirst = int((direct.round * int64_t(k)) % S);
    const int gatherFirst = int((gather.round * int64_t(k)) % S);
    const int finalFirst = int((final.round * int64_t(k)) % S);
    const float invK = 1.0f / float(k);
    std::vector<double>& directSums = direct.sums ? *direct.sums : sums;
    RB_CHECK(sums.size() == 3 * m_items.pixels() && directSums.size() == sums.size());
    const DirectLight* light = direct.light;
    const GatherLines* lines = gather.lines;
    RB_CHECK(!lines || (gather.sums && gather.sums->size() == sums.size()));
    const FinalGather* finalGather = final.gather;
    RB_CHECK(!finalGather || (final.cache && final.sums && final.sums->size() == sums.size()));
    // Pass `round`'s j-th sample of pixel p: which item-buffer sample, its key,
    // and how many times that sample was visited before.
    struct SampleVisit {
        int sample;
        uint64_t key;
        int64_t count;
    };
    const auto visit = [&](int firstSample, int64_t pass, int j, size_t pixel) {
        const int i = (firstSample + j) % S;
        return SampleVisit{i, uint64_t(i) * m_items.pixels() + pixel, (pass * int64_t(k) + j) / S};
    };
    if (m_defer && !light && !lines && !finalGather) {
        // Only the samples that are not deferred, from their lists.
        for (int j = 0; j < k; ++j) {
            const int layer = (first + j) % S;
            const std::vector<uint32_t>& perPixel = m_perPixel[size_t(layer)];
            tbb::parallel_for(tbb::blocked_range<size_t>(0, perPixel.size(), 1024),
                              [&](const tbb::blocked_range<size_t>& r) {
                std::vector<const ItemSample*> samples;
                samples.reserve(r.size());
                for (size_t q = r.begin(); q != r.end(); ++q) samples.push_back(&m_items.at(layer, perPixel[q]));
                std::vector<Rgb> P(samples.size());
                phongMany(samples, incoming, d, weight, twoWay, P);
                for (size_t q = r.begin(); q != r.end(); ++q) addPixel(sums, perPixel[q], invK * P[q - r.begin()]);
            }, tbb::simple_partitioner());
        }
        return;
    }
    tbb::parallel_for(tbb::blocked_range<int>(0, (H + kRowsPerTask - 1) / kRowsPerTask, 1),
                      [&](const tbb::blocked_range<int>& r) {
        for (int task = r.begin(); task != r.end(); ++task) {
            int y0 = task * kRowsPerTask, y1 = std::min(H, y0 + kRowsPerTask);
            Rng rng(light ? light->seed() : 0, streams::eyeDirect(uint64_t(direct.round), uint64_t(task)));
            Rng finalRng(final.seed, streams::finalGather(uint64_t(final.round), uint64_t(task)));
            const size_t begin = size_t(y0) * size_t(W), end = size_t(y1) * size_t(W);
            if (light) {
                // The task's samples at once, so that their rays are traced in batches.
                std::vector<const ItemSample*> samples;
                std::vector<Vec3> uLight;
                for (size_t p = begin; p < end; ++p)
                    for (int j = 0; j < k; ++j) {
                        const SampleVisit v = visit(directFirst, direct.round, j, p);
                        samples.push_back(&m_items.at(v.sample, p));
                        uLight.push_back(eyeLightPoint(light->seed(), v.key, v.count));
                    }
                std::vector<Rgb> L(samples.size());
                light->eyeDirect(samples, uLight, rng, L);
                for (size_t p = begin; p < end; ++p) {
                    Rgb Pd;
                    for (int j = 0; j < k; ++j) Pd += L[(p - begin) * size_t(k) + size_t(j)];
                    Pd *= invK;
                    addPixel(directSums, p, Pd);
                }
            }
            // The task's Phong estimates at once, in the order the loop below adds them.
            std::vector<const ItemSample*> phongSamples;
            for (size_t p = begin; p < end && !perPatch; ++p)
                for (int j = 0; j < k; ++j) {
                    const int layer = (first + j) % S;
                    if (m_defer && m_slot[size_t(layer) * m_items.pixels() + p] != kNotDeferred) continue;
                    const ItemSample& s = m_items.at(layer, p);
                    if (s.patch != kNoPatch) phongSamples.push_back(&s);
                }
            std::vector<Rgb> phongValues(phongSamples.size());
            phongMany(phongSamples, incoming, d, weight, twoWay, phongValues);
            size_t nextPhong = 0;
            for (size_t p = begin; p < end; ++p) {
                Rgb P, C;
                for (int j = 0; j < k; ++j) {
                    const int layer = (first + j) % S;
                    if (m_defer && m_slot[size_t(layer) * m_items.pixels() + p] != kNotDeferred) continue;
                    const ItemSample& s = m_items.at(layer, p);
                    if (s.patch == kNoPatch) {
                        P += m_scene.environment();
                    } else if (!perPatch) {
                        P += phongValues[nextPhong++];
                    } else {
                        const Rgb* c = &m_cornerEye[3 * size_t(s.patch)];
                        P += c[0] * (1 - s.bary.x - s.bary.y) + c[1] * s.bary.x + c[2] * s.bary.y;
                    }
                }
                P *= invK;
                // The gather's samples rotate by its own count, as the direct
                // light's do: by the estimate count, every 8th estimate would
                // visit only 2 of 16 samples, a per-pixel error that never averages out.
                for (int j = 0; lines && !perPatch && j < k; ++j) {
                    const ItemSample& s = m_items.at((gatherFirst + j) % S, p);
                    if (s.patch == kNoPatch) continue;
                    const PointIncoming at = m_lineGathers.result(p * size_t(k) + size_t(j));
                    if (at.lines > 0)
                        C += phong(s, at.minus, at.plus, d, weight, twoWay) -
                             phong(s, incoming.minus[s.patch], incoming.plus[s.patch], d, weight, twoWay);
                }
                if (finalGather) {
                    // The ray from x takes point `visit` of the sample's own
                    // rotated R3 sequence, as the eye's light points do: over
                    // its visits the sample's rays cover the hemisphere evenly,
                    // and the per-pixel noise falls faster than with random rays.
                    Rgb F;
                    for (int j = 0; j < k; ++j) {
                        const SampleVisit v = visit(finalFirst, final.round, j, p);
                        const Vec3 u = eyeLightPoint(final.seed ^ streams::kFinalGather, v.key, v.count);
                        F += finalGather->estimate(m_items.at(v.sample, p), *final.cache, u, finalRng);
                    }
                    F *= invK;
                    addPixel(*final.sums, p, F);
                }
                if (lines) {
                    C *= invK;
                    addPixel(*gather.sums, p, C);
                }
                addPixel(sums, p, P);
            }
        }
    }, tbb::simple_partitioner());
}

}  // namespace rb
