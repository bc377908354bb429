#include "rb/transport/bundle/final_gather.h"

#include "rb/core/check.h"
#include "rb/core/frame.h"
#include "rb/geometry/ray_caster.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <utility>

namespace rb {

namespace {
/// Vertices a gather ray may pass through non-diffuse surfaces (glass, metal)
/// before it gives up; Russian roulette ends most paths long before.
constexpr int kMaxVertices = 64;
/// Russian roulette starts after this many bounces from x.
constexpr int kRouletteDepth = 3;

// The patches of a chunk own whole words of the bit sets.
static_assert(kPatchChunk % 64 == 0);

/// The light a diffuse patch receives this iteration on its front and its back.
struct SidesIncoming {
    Rgb toFront, toBack;
};
SidesIncoming sidesIncoming(const PatchGeometry& geometry, const PatchIncoming& incoming, Vec3 d, bool twoWay,
                            size_t i) {
    // I(ωi = -d) is light travelling along +d: it arrives on the side
    // that faces -d, the front when n·d < 0 (reflect() pairs them so).
    const bool minusOnFront = dot(geometry.normals[i], d) < 0;
    SidesIncoming s{minusOnFront ? incoming.minus[i] : Rgb(), minusOnFront ? Rgb() : incoming.minus[i]};
    if (twoWay) (minusOnFront ? s.toBack : s.toFront) += incoming.plus[i];
    return s;
}
}  // namespace

void IndirectAverage::add(const PatchGeometry& geometry, const PatchIncoming& incoming, Vec3 d, float weight,
                          bool twoWay, int walkLength) {
    const size_t n = geometry.size();
    const bool walks = walkLength > 1;
    RB_CHECK(m_patches == n && (!walks || (walkFront.size() == n && walkBack.size() == n)));
    std::atomic<bool> reached{false};
    const size_t chunks = (n + kPatchChunk - 1) / kPatchChunk;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
        bool reachedHere = false;
        // The diffuse patches alone: the glossy ones (most of the flake's) are skipped 64 at a time.
        const size_t wordEnd = (std::min(n, r.end() * kPatchChunk) + 63) / 64;
        m_diffuse.each(r.begin() * kPatchChunk / 64, wordEnd, [&](size_t i, size_t f) {
            const SidesIncoming s = sidesIncoming(geometry, incoming, d, twoWay, i);
            if (walks) {
                walkFront[i] += weight * s.toFront;
                walkBack[i] += weight * s.toBack;
                return;
            }
            front[f] += weight * s.toFront;
            if (const int64_t b = m_hasBack.rank(i); b >= 0) {
                back[size_t(b)] += weight * s.toBack;
            } else if (!s.toBack.isBlack()) {
                m_newBacks[i / 64] |= uint64_t(1) << (i % 64);
                reachedHere = true;
            }
        });
        if (reachedHere) reached.store(true, std::memory_order_relaxed);
    }, tbb::simple_partitioner());
    // A new back's sum starts from 0, as the others did.
    if (reached.load())
        giveBacks([&](uint32_t i) { return Rgb() + weight * sidesIncoming(geometry, incoming, d, twoWay, i).toBack; });
    if (!walks) {
        ++count;
        return;
    }
    if (++walkCount < walkLength) return;
    bool reachedInWalk = false;
    // The diffuse patches alone: add() left the others' walk sums at 0.
    m_diffuse.each(0, m_diffuse.words.size(), [&](size_t i, size_t f) {
        front[f] += walkFront[i];
        walkFront[i] = Rgb();
        if (const int64_t b = m_hasBack.rank(i); b >= 0) {
            back[size_t(b)] += walkBack[i];
        } else if (!walkBack[i].isBlack()) {
            m_newBacks[i / 64] |= uint64_t(1) << (i % 64);
            reachedInWalk = true;
            return;  // giveBacks takes it
        }
        walkBack[i] = Rgb();
    });
    if (reachedInWalk) giveBacks([&](uint32_t i) { return Rgb() + std::exchange(walkBack[i], Rgb()); });
    count += walkCount;
    walkCount = 0;
}

void IndirectAverage::PatchBits::clear(size_t patches) {
    words.assign((patches + 63) / 64, 0);
    before.assign(words.size(), 0);
}

void IndirectAverage::PatchBits::count() {
    before.resize(words.size());
    uint32_t run = 0;
    for (size_t w = 0; w < words.size(); ++w) {
        before[w] = run;
        run += uint32_t(std::popcount(words[w]));
    }
}

void IndirectAverage::resize(const PatchGeometry& geometry, int walkLength) {
    const size_t patches = geometry.size();
    m_patches = patches;
    m_diffuse.clear(patches);
    size_t diffuse = 0;
    for (size_t i = 0; i < patches; ++i)
        if (geometry.materials[geometry.material[i]].diffuse) {
            m_diffuse.words[i / 64] |= uint64_t(1) << (i % 64);
            ++diffuse;
        }
    m_diffuse.count();
    front.assign(diffuse, Rgb());
    back.clear();
    m_hasBack.clear(patches);
    m_newBacks.assign(m_hasBack.words.size(), 0);
    walkFront.assign(walkLength > 1 ? patches : 0, Rgb());
    walkBack.assign(walkLength > 1 ? patches : 0, Rgb());
}

const Rgb* IndirectAverage::backOf(uint32_t patch) const {
    const int64_t b = m_hasBack.rank(patch);
    return b >= 0 ? &back[size_t(b)] : nullptr;
}

template <class SumOf>
void IndirectAverage::giveBacks(SumOf&& sumOf) {
    size_t given = 0;
    for (uint64_t w : m_newBacks) given += size_t(std::popcount(w));
    // Merged from the end, in place: the list grows by exactly what it takes.
    // Walking the patches down, a patch that had a back takes the last sum
    // not yet moved, and a new one its first.
    const size_t old = back.size(), total = old + given;
    back.reserve(total);
    back.resize(total);
    size_t i = old, out = total;
    for (size_t w = m_newBacks.size(); w-- > 0 && out != i;) {
        const uint64_t fresh = m_newBacks[w];
        for (uint64_t bits = m_hasBack.words[w] | fresh; bits != 0;) {
            const int top = 63 - std::countl_zero(bits);
            const uint64_t bit = uint64_t(1) << top;
            bits &= ~bit;
            back[--out] = (fresh & bit) ? sumOf(uint32_t(w * 64 + size_t(top))) : back[--i];
        }
    }
    RB_CHECK(out == i);
    for (size_t w = 0; w < m_newBacks.size(); ++w) {
        m_hasBack.words[w] |= m_newBacks[w];
        m_newBacks[w] = 0;
    }
    m_hasBack.count();
}

std::vector<uint32_t> IndirectAverage::backPatches() const {
    std::vector<uint32_t> out;
    out.reserve(back.size());
    m_hasBack.each(0, m_hasBack.words.size(), [&](size_t patch, size_t) { out.push_back(uint32_t(patch)); });
    return out;
}

bool IndirectAverage::setBacks(std::span<const uint32_t> patches) {
    if (back.size() != patches.size()) return false;
    m_hasBack.clear(m_patches);
    for (size_t k = 0; k < patches.size(); ++k) {
        const uint32_t p = patches[k];
        if (p >= m_patches || (k > 0 && p <= patches[k - 1])) return false;
        m_hasBack.words[p / 64] |= uint64_t(1) << (p % 64);
    }
    m_hasBack.count();
    return true;
}

size_t IndirectAverage::bytes() const {
    return (front.capacity() + back.capacity() + walkFront.capacity() + walkBack.capacity()) * sizeof(Rgb) +
           m_diffuse.bytes() + m_hasBack.bytes() +
           m_newBacks.capacity() * sizeof(uint64_t);
}

Rgb IndirectAverage::mean(const PatchGeometry& geometry, uint32_t patch, Vec3 toward) const {
    if (count == 0) return {};
    if (dot(toward, geometry.normals[patch]) > 0) {
        const int64_t f = m_diffuse.rank(patch);
        return f >= 0 ? front[size_t(f)] / float(count) : Rgb();
    }
    const Rgb* sum = backOf(patch);
    return sum ? *sum / float(count) : Rgb();
}

FinalGather::FinalGather(const Scene& scene, const PatchGeometry& geometry, const DirectLight* direct)
    : m_scene(scene), m_geometry(geometry), m_direct(direct) {}

Rgb FinalGather::estimate(const ItemSample& s, const IndirectAverage& cache, Vec3 uFirst, Rng& rng) const {
    if (s.patch == kNoPatch) return m_scene.environment();
    const BundleMaterial* m = &m_geometry.materials[m_geometry.material[s.patch]];
    Rgb L = m_scene.emitted(s.patch, s.toEye);
    const Patch* patch = &m_scene.patch(s.patch);
    Vec3 p = patch->point(s.bary), ns = s.normal, toPrev = s.toEye;
    Rgb beta(1.0f);
    for (int depth = 0; depth < kMaxVertices; ++depth) {
        const Frame frame(ns);
        const Vec3 wo = frame.toLocal(toPrev);
        if (!sidesAgree(toPrev, patch->ng, wo.z)) break;
        const float uLobe = depth == 0 ? uFirst.x : rng.next1D();
        const Vec2 u = depth == 0 ? Vec2{uFirst.y, uFirst.z} : rng.next2D();
        std::optional<BsdfSample> bs = m->bsdf->sample(wo, uLobe, u);
        if (!bs || !(bs->pdfW > 0) || bs->weight.isBlack()) break;
        const Vec3 wi = frame.toWorld(bs->wi);
        if (!sidesAgree(wi, patch->ng, bs->wi.z)) break;
        beta *= bs->weight;
        if (depth >= kRouletteDepth) {
            const float q = std::min(1.0f, beta.maxComponent());
            if (rng.next1D() >= q) break;
            beta = beta / q;
        }
        std::optional<Hit> hit = m_scene.rays().intersect(spawnRay(p, patch->ng, wi));
        if (!hit) {
            L += beta * m_scene.environment();
            break;
        }
        const Vec3 toX = -wi;
        patch = &m_scene.patch(hit->patch);
        m = &m_geometry.materials[m_geometry.material[hit->patch]];
        // The shadow emitters' light reaching the previous vertex is that
        // vertex's shadow ray (the eye's pass at x, eyeDirect below after).
        if (!m_direct || !m_direct->shadowMaterial(patch->material)) L += beta * m_scene.emitted(hit->patch, toX);
        const ItemSample at{hit->patch, patch->shadingNormal(hit->bary), toX, hit->bary};
        if (m_direct) {
            const Vec3 uLight{rng.next1D(), rng.next1D(), rng.next1D()};
            L += beta * m_direct->eyeDirect(at, uLight, rng);
        }
        if (m->diffuse) {
            L += beta * (m->diffuseF * cache.mean(m_geometry, hit->patch, toX));
            break;
        }
        p = patch->point(hit->bary);
        ns = at.normal;
        toPrev = toX;
    }
    return L;
}

}  // namespace rb
