#include "rb/geometry/ray_caster.h"

#include "rb/core/frame.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/warp.h"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cstring>
#include <vector>

namespace rb {
namespace {

/// Unit quad [-1,1]^2 at height z, facing -z (towards a viewer at the origin):
/// patch 0 = (a,b,c) covers y <= x, patch 1 = (a,c,d) covers y >= x.
std::vector<Patch> quadAt(float z) {
    Vec3 a(-1, -1, z), b(1, -1, z), c(1, 1, z), d(-1, 1, z);
    return {makeFlatPatch(a, b, c, 0, 0), makeFlatPatch(a, c, d, 0, 0)};
}

/// A closed cube of half-size h centred at `centre`, rotated by `frame`, each
/// face an n x n grid of quads split into triangles; outward normals. Patch
/// i belongs to face i / (2 n^2). Vertices come from one lattice function, so
/// faces share bit-identical edge vertices and the mesh is watertight.
std::vector<Patch> tiltedBox(Vec3 centre, float h, const Frame& frame, int n) {
    auto lattice = [&](int i, int j, int k) {
        auto coord = [&](int m) { return h * (2.0f * float(m) / float(n) - 1.0f); };
        return centre + frame.s * coord(i) + frame.t * coord(j) + frame.n * coord(k);
    };
    std::vector<Patch> patches;
    for (int axis = 0; axis < 3; ++axis) {
        for (int side : {0, n}) {
            auto vertex = [&](int u, int v) {
                int ijk[3];
                ijk[axis] = side;
                ijk[(axis + 1) % 3] = u;
                ijk[(axis + 2) % 3] = v;
                return lattice(ijk[0], ijk[1], ijk[2]);
            };
            for (int u = 0; u < n; ++u) {
                for (int v = 0; v < n; ++v) {
                    Vec3 p00 = vertex(u, v), p10 = vertex(u + 1, v), p11 = vertex(u + 1, v + 1), p01 = vertex(u, v + 1);
                    Patch t0 = makeFlatPatch(p00, p10, p11, 0, 0), t1 = makeFlatPatch(p00, p11, p01, 0, 0);
                    if (dot(t0.ng, t0.centroid() - centre) < 0) {
                        t0 = makeFlatPatch(p00, p11, p10, 0, 0);
                        t1 = makeFlatPatch(p00, p01, p11, 0, 0);
                    }
                    patches.push_back(t0);
                    patches.push_back(t1);
                }
            }
        }
    }
    return patches;
}

// ~500 mm coordinates and a rotation that makes no face axis-aligned: the hard
// case for self-intersection, where hit points carry ~6e-5 mm of rounding.
constexpr int kGrid = 4;
constexpr int kPatchesPerFace = 2 * kGrid * kGrid;
const Vec3 kBoxCentre(480.0f, 520.0f, 450.0f);
constexpr float kBoxHalf = 250.0f;

std::vector<Patch> makeHardBox() { return tiltedBox(kBoxCentre, kBoxHalf, Frame(normalize(Vec3(0.3f, 0.8f, -0.5f))), kGrid); }

/// Direction on the hemisphere around n; every 4th is near-grazing
/// (cosθ down to 1e-6), where offsets along d instead of n fail.
Vec3 hemisphereDirection(Vec3 n, Rng& rng, int index) {
    Frame f(n);
    Vec2 u = rng.next2D();
    if (index % 4 == 0) {
        float cosTheta = std::pow(10.0f, -1.0f - 5.0f * u.x);
        float sinTheta = std::sqrt(1 - cosTheta * cosTheta);
        float phi = kTwoPi * u.y;
        return f.toWorld(Vec3(std::cos(phi) * sinTheta, std::sin(phi) * sinTheta, cosTheta));
    }
    return f.toWorld(uniformHemisphere(u));
}

TEST(RayCaster, HitsQuadWithPatchDistanceAndBarycentrics) {
    auto quad = quadAt(5.0f);
    RayCaster caster(quad);
    auto hit = caster.intersect(Ray{Vec3(0.2f, -0.3f, 0.0f), Vec3(0, 0, 1)});
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->patch, 0u);
    EXPECT_NEAR(hit->t, 5.0f, 1e-5f);
    // (1-u-v) a + u b + v c = (0.2, -0.3): v = 0.35, u = 0.25, by hand.
    EXPECT_NEAR(hit->bary.x, 0.25f, 1e-5f);
    EXPECT_NEAR(hit->bary.y, 0.35f, 1e-5f);

    auto hit1 = caster.intersect(Ray{Vec3(-0.5f, 0.5f, 0.0f), Vec3(0, 0, 1)});
    ASSERT_TRUE(hit1.has_value());
    EXPECT_EQ(hit1->patch, 1u);
    // Patch 1 = (a, c, d): x = -1 + 2u, y = -1 + 2u + 2v, so u = 0.25, v = 0.5.
    EXPECT_NEAR(hit1->bary.x, 0.25f, 1e-5f);
    EXPECT_NEAR(hit1->bary.y, 0.5f, 1e-5f);
}

TEST(RayCaster, BarycentricsReproduceHitPointThroughPatchPoint) {
    // A scalene triangle, so swapping the roles of p1 and p2 would show.
    std::vector<Patch> patches{makeFlatPatch(Vec3(1, 2, 3), Vec3(4, 2.5f, 3.5f), Vec3(1.5f, 6, 2), 0, 0)};
    RayCaster caster(patches);
    Rng rng(7);
    Vec3 origin(0, 0, 20);
    for (int i = 0; i < 200; ++i) {
        Vec3 target = patches[0].point(uniformTriangle(rng.next2D()));
        Vec3 d = normalize(target - origin);
        auto hit = caster.intersect(Ray{origin, d});
        ASSERT_TRUE(hit.has_value());
        Vec3 fromT = origin + d * hit->t, fromBary = patches[0].point(hit->bary);
        EXPECT_LT(length(fromBary - target), 1e-4f);
        EXPECT_LT(length(fromT - target), 1e-4f);
    }
}

TEST(RayCaster, MissesBesideBehindAndBeyondTMax) {
    auto quad = quadAt(5.0f);
    RayCaster caster(quad);
    EXPECT_FALSE(caster.intersect(Ray{Vec3(1.5f, 0, 0), Vec3(0, 0, 1)}).has_value());
    EXPECT_FALSE(caster.intersect(Ray{Vec3(0, 0, 0), Vec3(0, 0, -1)}).has_value());
    EXPECT_FALSE(caster.intersect(Ray{Vec3(0, 0, 0), Vec3(0, 0, 1), 0.0f, 4.9f}).has_value());
    EXPECT_FALSE(caster.occluded(Ray{Vec3(0, 0, 0), Vec3(0, 0, 1), 0.0f, 4.9f}));
    RayCaster empty(std::span<const Patch>{});
    EXPECT_FALSE(empty.intersect(Ray{Vec3(0, 0, 0), Vec3(0, 0, 1)}).has_value());
    EXPECT_FALSE(empty.occluded(Ray{Vec3(0, 0, 0), Vec3(0, 0, 1)}));
}

TEST(RayCaster, OcclusionBetweenTwoPointsWithAndWithoutBlocker) {
    // Floor z=0 facing +z; the points are on it, 1.8 apart.
    std::vector<Patch> floor{makeFlatPatch(Vec3(-2, -2, 0), Vec3(2, -2, 0), Vec3(2, 2, 0), 0, 0),
                             makeFlatPatch(Vec3(-2, -2, 0), Vec3(2, 2, 0), Vec3(-2, 2, 0), 0, 0)};
    Vec3 p(-0.9f, 0.1f, 0), q(0.9f, 0.1f, 0.5f), n(0, 0, 1);
    RayCaster open(floor);
    EXPECT_FALSE(open.occluded(spawnRayTo(p, n, q, Vec3())));
    // A wall x=0 between them (facing -x), height 0..1.
    auto blocked = floor;
    blocked.push_back(makeFlatPatch(Vec3(0, -1, 0), Vec3(0, 1, 1), Vec3(0, 1, 0), 0, 0));
    blocked.push_back(makeFlatPatch(Vec3(0, -1, 0), Vec3(0, -1, 1), Vec3(0, 1, 1), 0, 0));
    RayCaster wall(blocked);
    EXPECT_TRUE(wall.occluded(spawnRayTo(p, n, q, Vec3())));
    // Occluded agrees with intersect, and the hit is the wall at x = 0.
    Ray r = spawnRayTo(p, n, q, Vec3());
    auto hit = wall.intersect(r);
    ASSERT_TRUE(hit.has_value());
    EXPECT_GE(hit->patch, 2u);
    EXPECT_NEAR((r.o + r.d * hit->t).x, 0.0f, 1e-5f);
}

TEST(SpawnRay, NeverHitsItsOwnFaceOnTiltedMillimetreBox) {
    auto box = makeHardBox();
    RayCaster caster(box);
    Rng rng(2024, 1);
    int selfHits = 0, inwardMisses = 0, outwardHits = 0;
    constexpr int kRays = 20000;
    for (int i = 0; i < kRays; ++i) {
        uint32_t patchIndex = rng.nextBelow(uint32_t(box.size()));
        const Patch& patch = box[patchIndex];
        Vec3 p = patch.point(uniformTriangle(rng.next2D()));
        // Into the box (against the outward normal): must hit another face.
        Vec3 dIn = hemisphereDirection(-patch.ng, rng, i);
        Ray in = spawnRay(p, patch.ng, dIn);
        EXPECT_LE(length(in.o - p), 2e-4f * maxAbsComponent(p));
        auto hit = caster.intersect(in);
        if (!hit) {
            ++inwardMisses;
        } else if (hit->patch / kPatchesPerFace == patchIndex / kPatchesPerFace) {
            ++selfHits;
        }
        // Out of the box: the box is convex, so nothing can be hit.
        Vec3 dOut = hemisphereDirection(patch.ng, rng, i);
        if (caster.intersect(spawnRay(p, patch.ng, dOut))) ++outwardHits;
    }
    EXPECT_EQ(selfHits, 0);
    EXPECT_EQ(inwardMisses, 0);
    EXPECT_EQ(outwardHits, 0);
}

TEST(SpawnRay, UnoffsetOriginDoesSelfIntersect) {
    // Control for the test above: with the origin left on the surface, rounding
    // puts about half of the points behind their plane, so the box test can fail.
    auto box = makeHardBox();
    RayCaster caster(box);
    Rng rng(2024, 2);
    int selfHits = 0;
    for (int i = 0; i < 2000; ++i) {
        uint32_t patchIndex = rng.nextBelow(uint32_t(box.size()));
        const Patch& patch = box[patchIndex];
        Vec3 p = patch.point(uniformTriangle(rng.next2D()));
        auto hit = caster.intersect(Ray{p, hemisphereDirection(-patch.ng, rng, i)});
        if (hit && hit->patch / kPatchesPerFace == patchIndex / kPatchesPerFace) ++selfHits;
    }
    EXPECT_GT(selfHits, 0);
}

TEST(SpawnRayTo, ShadowRaysInsideClosedEmptyBoxAreNeverOccluded) {
    auto box = makeHardBox();
    RayCaster caster(box);
    Rng rng(2024, 3);
    int occludedCount = 0;
    constexpr int kRays = 20000;
    for (int i = 0; i < kRays; ++i) {
        const Patch& a = box[rng.nextBelow(uint32_t(box.size()))];
        const Patch& b = box[rng.nextBelow(uint32_t(box.size()))];
        Vec3 p = a.point(uniformTriangle(rng.next2D())), q = b.point(uniformTriangle(rng.next2D()));
        Ray r = spawnRayTo(p, a.ng, q, b.ng);
        if (caster.occluded(r)) ++occludedCount;
        // The segment really reaches q, up to the offsets.
        EXPECT_LE(length(r.o + r.d * r.tMax - q), 1e-3f * maxAbsComponent(q));
    }
    EXPECT_EQ(occludedCount, 0);
}

/// 3000 random triangles of about unit size in a 10^3 cube.
std::vector<Patch> randomTriangles(Rng& rng) {
    std::vector<Patch> patches;
    for (int i = 0; i < 3000; ++i) {
        Vec3 c(10 * rng.next1D(), 10 * rng.next1D(), 10 * rng.next1D());
        auto jitter = [&] { return c + Vec3(rng.next1D() - 0.5f, rng.next1D() - 0.5f, rng.next1D() - 0.5f); };
        patches.push_back(makeFlatPatch(jitter(), jitter(), jitter(), 0, 0));
    }
    return patches;
}

TEST(RayCaster, ConcurrentQueriesMatchSerial) {
    // 3000 random triangles in a 10^3 cube, 40000 random rays through it.
    Rng rng(99);
    std::vector<Patch> patches = randomTriangles(rng);
    RayCaster caster(patches);
    constexpr int kRays = 40000;
    std::vector<Ray> rays(kRays);
    for (Ray& r : rays) {
        r.o = Vec3(10 * rng.next1D(), 10 * rng.next1D(), 10 * rng.next1D());
        r.d = uniformSphere(rng.next2D());
        r.tMax = 5.0f * rng.next1D();
    }
    struct Answer {
        std::optional<Hit> hit;
        bool occluded = false;
    };
    auto same = [](const Answer& x, const Answer& y) {
        if (x.occluded != y.occluded || x.hit.has_value() != y.hit.has_value()) return false;
        if (!x.hit) return true;
        return x.hit->patch == y.hit->patch && std::memcmp(&x.hit->t, &y.hit->t, sizeof(float)) == 0 &&
               std::memcmp(&x.hit->bary, &y.hit->bary, sizeof(Vec2)) == 0;
    };
    std::vector<Answer> serial(kRays), parallel(kRays);
    int hits = 0;
    for (int i = 0; i < kRays; ++i) {
        serial[size_t(i)] = {caster.intersect(rays[size_t(i)]), caster.occluded(rays[size_t(i)])};
        hits += serial[size_t(i)].hit.has_value();
        EXPECT_EQ(serial[size_t(i)].hit.has_value(), serial[size_t(i)].occluded);
    }
    EXPECT_GT(hits, kRays / 10);
    EXPECT_LT(hits, kRays - kRays / 10);
    tbb::parallel_for(
        tbb::blocked_range<int>(0, kRays, 256),
        [&](const tbb::blocked_range<int>& range) {
            for (int i = range.begin(); i < range.end(); ++i)
                parallel[size_t(i)] = {caster.intersect(rays[size_t(i)]), caster.occluded(rays[size_t(i)])};
        },
        tbb::simple_partitioner());
    int mismatches = 0;
    for (int i = 0; i < kRays; ++i) mismatches += !same(serial[size_t(i)], parallel[size_t(i)]);
    EXPECT_EQ(mismatches, 0);
}

TEST(RayCaster, BatchesGiveTheSingleRaysHitsBitForBit) {
    // 3000 random triangles in a 10^3 cube. Coherent: a pinhole's rays through
    // a 100×100 grid, as the item buffer casts them; incoherent: random rays,
    // some of them shorter than their first hit. A count that is no multiple
    // of the stream size leaves a partial stream at the end.
    Rng rng(7);
    std::vector<Patch> patches = randomTriangles(rng);
    RayCaster caster(patches);
    std::vector<Ray> coherent, incoherent;
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 100; ++x)
            coherent.push_back(Ray{Vec3(5, 5, -5), normalize(Vec3(0.01f * float(x) - 0.5f, 0.01f * float(y) - 0.5f, 1))});
    coherent.pop_back();
    for (int i = 0; i < 9999; ++i)
        incoherent.push_back(Ray{Vec3(10 * rng.next1D(), 10 * rng.next1D(), 10 * rng.next1D()),
                                 uniformSphere(rng.next2D()), 0.0f, 5.0f * rng.next1D()});
    for (auto [rays, coherence] : {std::pair{&coherent, RayCaster::Coherence::Coherent},
                                   std::pair{&incoherent, RayCaster::Coherence::Incoherent},
                                   std::pair{&incoherent, RayCaster::Coherence::Coherent}}) {
        std::vector<std::optional<Hit>> hits(rays->size());
        std::vector<uint8_t> blocked(rays->size());
        caster.intersect(*rays, hits, coherence);
        caster.occluded(*rays, blocked, coherence);
        int mismatches = 0, found = 0;
        for (size_t i = 0; i < rays->size(); ++i) {
            const std::optional<Hit> one = caster.intersect((*rays)[i]);
            found += one.has_value();
            mismatches += blocked[i] != uint8_t(caster.occluded((*rays)[i]));
            if (one.has_value() != hits[i].has_value()) {
                ++mismatches;
            } else if (one) {
                mismatches += one->patch != hits[i]->patch || std::memcmp(&one->t, &hits[i]->t, sizeof(float)) != 0 ||
                              std::memcmp(&one->bary, &hits[i]->bary, sizeof(Vec2)) != 0;
            }
        }
        EXPECT_EQ(mismatches, 0);
        EXPECT_GT(found, int(rays->size()) / 10);
        EXPECT_LT(found, int(rays->size()) - int(rays->size()) / 10);
    }
}

TEST(RayCaster, BuildIsIndependentOfThreadCount) {
    // Rays aimed exactly at shared vertices and edge midpoints of the box grid,
    // where several patches tie at the same t: which one wins depends on the
    // BVH, so the BVH must not depend on how many threads built it (same seed,
    // same image for any thread count). 19,200 patches: large enough that
    // Embree builds in parallel.
    auto box = tiltedBox(kBoxCentre, kBoxHalf, Frame(normalize(Vec3(0.3f, 0.8f, -0.5f))), 40);
    std::vector<Ray> rays;
    std::vector<bool> atVertex;
    Rng rng(5, 5);
    for (int i = 0; i < 5000; ++i) {
        const Patch& patch = box[rng.nextBelow(uint32_t(box.size()))];
        for (Vec2 b : {Vec2(0, 0), Vec2(0.5f, 0), Vec2(0.5f, 0.5f), Vec2(0, 0.5f), Vec2(1, 0), Vec2(0.3f, 0.3f)}) {
            Vec3 target = patch.point(b);
            Vec3 origin = kBoxCentre + uniformSphere(rng.next2D()) * (0.5f * kBoxHalf);
            rays.push_back(Ray{origin, normalize(target - origin)});
            atVertex.push_back((b.x == 0 || b.x == 1) && b.y == 0);
        }
    }
    auto trace = [&](size_t threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        RayCaster caster(box);
        std::vector<uint32_t> ids;
        for (const Ray& r : rays) {
            auto hit = caster.intersect(r);
            ids.push_back(hit ? hit->patch : ~0u);
        }
        return ids;
    };
    std::vector<uint32_t> one = trace(1), many = trace(4);
    EXPECT_EQ(one, many);
    // ROBUST mode is watertight across shared edges: no ray through an edge
    // midpoint escapes the closed box. (Rays through a vertex exactly can: about
    // 0.5% of them here, a measure-zero set for randomly placed rays.)
    int edgeMisses = 0;
    for (size_t i = 0; i < rays.size(); ++i) edgeMisses += !atVertex[i] && one[i] == ~0u;
    EXPECT_EQ(edgeMisses, 0);
}

}  // namespace
}  // namespace rb
