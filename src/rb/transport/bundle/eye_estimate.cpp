#include "rb/transport/bundle/eye_estimate.h"

#include "rb/core/check.h"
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

void addPixel(std::vector<double>& sums, size_t p, Rgb v) {
    sums[3 * p] += double(v.r);
    sums[3 * p + 1] += double(v.g);
    sums[3 * p + 2] += double(v.b);
}
}  // namespace

EyeEstimator::EyeEstimator(const Scene& scene, const PatchGeometry& geometry, const EyeSampling& sampling,
                           uint64_t seed)
    : m_scene(scene), m_geometry(geometry), m_perPatch(sampling.estimate == BundleOptions::EyeEstimate::PerPatch),
      m_items(ItemBuffer::build(scene, std::max(1, sampling.samplesPerPixel), seed)),
      m_retraceEvery(sampling.retraceEvery), m_seed(seed) {
    int S = m_items.samplesPerPixel;
    m_samplesPerIteration = sampling.samplesPerIteration <= 0 ? S : std::min(S, sampling.samplesPerIteration);
    RB_CHECK(m_retraceEvery >= 0);
    if (m_perPatch) buildCornerNeighbours();
}

// Retrace r (r = 0, 1, ...) runs before estimate (r + 1)·retraceEvery and
// traces layer r mod S; so a layer's points depend on its last retrace alone.
void EyeEstimator::beginEstimate(int64_t round) {
    if (m_retraceEvery == 0 || round == 0 || round % m_retraceEvery != 0) return;
    const int64_t r = round / m_retraceEvery - 1;
    m_items.retrace(m_scene, int(r % m_items.samplesPerPixel), uint64_t(r), m_seed);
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
    m_retraces = done;
}

size_t EyeEstimator::bytes() const {
    return m_items.samples.capacity() * sizeof(ItemSample) + m_items.strata.capacity() +
           (m_patchEye.capacity() + m_cornerEye.capacity()) * sizeof(Rgb) +
           (m_cornerStart.capacity() + m_cornerList.capacity()) * sizeof(uint32_t) + m_lineGathers.bytes();
}

Rgb EyeEstimator::phong(const ItemSample& s, Rgb Iminus, Rgb Iplus, Vec3 d, float weight, bool twoWay) const {
    const BundleMaterial& m = m_geometry.materials[m_geometry.material[s.patch]];
    // Emission is one-sided about the geometric normal.
    Rgb P;
    if (!m.emission.isBlack() && dot(s.toEye, m_geometry.frames[s.patch].n) > 0) P = m.emission;
    if (m.diffuse) {
        // Lambert: f is constant on the eye's side of the shading frame, so only
        // the side of ±d matters — one dot product instead of a frame.
        float cosD = dot(s.normal, d);
        if (cosD * s.cosEye < 0) P += (weight * m.diffuseF) * Iminus;   // ωi = -d
        if (twoWay && cosD * s.cosEye > 0) P += (weight * m.diffuseF) * Iplus;
        return P;
    }
    // BSDF in the shading frame at the exact point (Phong interpolation).
    Frame f(s.normal);
    Vec3 wo = f.toLocal(s.toEye);
    Vec3 in = f.toLocal(d);
    P += weight * (evalBsdf(m, -in, wo) * Iminus);
    if (twoWay) P += weight * (evalBsdf(m, in, wo) * Iplus);
    return P;
}

void EyeEstimator::computePatchEye(const PatchIncoming& incoming, Vec3 d, float weight, bool twoWay) {
    const size_t n = m_geometry.size();
    m_patchEye.resize(n);
    m_cornerEye.resize(3 * n);
    const Vec3 eye = m_scene.camera().position();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kPatchChunk), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            const Frame& f = m_geometry.frames[i];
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
                                                              m_geometry.frames[s.patch].n};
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
    tbb::parallel_for(tbb::blocked_range<int>(0, (H + kRowsPerTask - 1) / kRowsPerTask, 1),
                      [&](const tbb::blocked_range<int>& r) {
        for (int task = r.begin(); task != r.end(); ++task) {
            int y0 = task * kRowsPerTask, y1 = std::min(H, y0 + kRowsPerTask);
            Rng rng(light ? light->seed() : 0, streams::eyeDirect(uint64_t(direct.round), uint64_t(task)));
            Rng finalRng(final.seed, streams::finalGather(uint64_t(final.round), uint64_t(task)));
            for (size_t p = size_t(y0) * size_t(W), end = size_t(y1) * size_t(W); p < end; ++p) {
                if (light) {
                    Rgb Pd;
                    for (int j = 0; j < k; ++j) {
                        const SampleVisit v = visit(directFirst, direct.round, j, p);
                        Pd += light->eyeDirect(m_items.at(v.sample, p), eyeLightPoint(light->seed(), v.key, v.count),
                                               rng);
                    }
                    Pd *= invK;
                    addPixel(directSums, p, Pd);
                }
                Rgb P, C;
                for (int j = 0; j < k; ++j) {
                    const ItemSample& s = m_items.at((first + j) % S, p);
                    if (s.patch == kNoPatch) {
                        P += m_scene.environment();
                    } else if (!perPatch) {
                        P += phong(s, incoming.minus[s.patch], incoming.plus[s.patch], d, weight, twoWay);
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
