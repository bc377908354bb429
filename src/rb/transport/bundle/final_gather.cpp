#include "rb/transport/bundle/final_gather.h"

#include "rb/core/check.h"
#include "rb/core/frame.h"
#include "rb/geometry/ray_caster.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace rb {

namespace {
/// Vertices a gather ray may pass through non-diffuse surfaces (glass, metal)
/// before it gives up; Russian roulette ends most paths long before.
constexpr int kMaxVertices = 64;
/// Russian roulette starts after this many bounces from x.
constexpr int kRouletteDepth = 3;
}  // namespace

void IndirectAverage::add(const PatchGeometry& geometry, const PatchIncoming& incoming, Vec3 d, float weight,
                          bool twoWay, int walkLength) {
    const size_t n = geometry.size();
    const bool walks = walkLength > 1;
    RB_CHECK(front.size() == n && back.size() == n && (!walks || walkFront.size() == n));
    std::vector<Rgb>& toFrontSums = walks ? walkFront : front;
    std::vector<Rgb>& toBackSums = walks ? walkBack : back;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kPatchChunk), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            if (!geometry.materials[geometry.material[i]].diffuse) continue;
            // I(ωi = -d) is light travelling along +d: it arrives on the side
            // that faces -d, the front when n·d < 0 (reflect() pairs them so).
            const bool minusOnFront = dot(geometry.normals[i], d) < 0;
            Rgb toFront = minusOnFront ? incoming.minus[i] : Rgb();
            Rgb toBack = minusOnFront ? Rgb() : incoming.minus[i];
            if (twoWay) (minusOnFront ? toBack : toFront) += incoming.plus[i];
            toFrontSums[i] += weight * toFront;
            toBackSums[i] += weight * toBack;
        }
    }, tbb::simple_partitioner());
    if (!walks) {
        ++count;
        return;
    }
    if (++walkCount < walkLength) return;
    for (size_t i = 0; i < n; ++i) {
        front[i] += walkFront[i];
        back[i] += walkBack[i];
        walkFront[i] = walkBack[i] = Rgb();
    }
    count += walkCount;
    walkCount = 0;
}

void IndirectAverage::resize(size_t patches, int walkLength) {
    front.assign(patches, Rgb());
    back.assign(patches, Rgb());
    walkFront.assign(walkLength > 1 ? patches : 0, Rgb());
    walkBack.assign(walkLength > 1 ? patches : 0, Rgb());
}

Rgb IndirectAverage::mean(const PatchGeometry& geometry, uint32_t patch, Vec3 toward) const {
    if (count == 0) return {};
    const Rgb& sum = dot(toward, geometry.normals[patch]) > 0 ? front[patch] : back[patch];
    return sum / float(count);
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
