#include "rb/scene/contact_split.h"

#include "rb/core/frame.h"
#include "rb/core/math.h"
#include "rb/geometry/ray_caster.h"

#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <cstring>
#include <span>

namespace rb {

namespace {

/// Probe directions in the frame of the side's normal: the normal and a ring at
/// 55° from it. A point under a table sees out sideways; one under a closed box
/// meets its walls from inside in every direction.
constexpr int kProbes = 7;
const std::array<Vec3, kProbes>& probeDirections() {
    static const std::array<Vec3, kProbes> dirs = [] {
        std::array<Vec3, kProbes> d{};
        d[0] = Vec3(0, 0, 1);
        const float s = std::sin(55.0f * kPi / 180), c = std::cos(55.0f * kPi / 180);
        for (int k = 1; k < kProbes; ++k) {
            const float phi = kTwoPi * float(k - 1) / float(kProbes - 1);
            d[k] = Vec3(s * std::cos(phi), s * std::sin(phi), c);
        }
        return d;
    }();
    return dirs;
}

/// Corners are probed a little inside the patch, so that a corner that lies on
/// the boundary itself (a cut made one level up) takes the side of its part.
constexpr float kInset = 0.02f;
/// Bisection steps on an edge: 2^-24 of its length.
constexpr int kBisections = 24;
/// A crossing this close to a corner cuts off a sliver: leave the patch whole.
constexpr float kMinCut = 1e-3f;

class Splitter {
public:
    Splitter(const RayCaster& rays, const std::vector<Patch>& scene, int maxDepth)
        : m_rays(rays), m_scene(scene), m_maxDepth(maxDepth) {}

    void cut(const Patch& t, int depth, std::vector<Patch>& out) const {
        if (!(t.area > 0)) return;  // a part too thin for float: no line can see it
        const Vec3 c = t.centroid();
        Vec3 q[3];
        for (int k = 0; k < 3; ++k) q[k] = t.p[k] + (c - t.p[k]) * kInset;
        for (float side : {1.0f, -1.0f}) {
            const Vec3 n = t.ng * side;
            bool b[3];
            for (int k = 0; k < 3; ++k) b[k] = buried(q[k], t.ng, n, t.object);
            const bool bc = buried(c, t.ng, n, t.object);
            if (b[0] == bc && b[1] == bc && b[2] == bc) continue;
            if (depth >= m_maxDepth) break;
            // The corner alone on its side, if there is one.
            int lone = -1;
            for (int k = 0; k < 3; ++k)
                if (b[k] != b[(k + 1) % 3] && b[k] != b[(k + 2) % 3]) lone = k;
            if (lone < 0) {
                // The corners agree and the centre does not: something's corner
                // pokes into the patch. Quarter it and look again.
                const Vec3 m01 = (t.p[0] + t.p[1]) * 0.5f, m12 = (t.p[1] + t.p[2]) * 0.5f,
                           m20 = (t.p[2] + t.p[0]) * 0.5f;
                const Vec3 parts[4][3] = {{t.p[0], m01, m20}, {m01, t.p[1], m12}, {m20, m12, t.p[2]}, {m01, m12, m20}};
                for (const auto& p : parts) cut(part(t, p), depth + 1, out);
                return;
            }
            const int a = lone, bi = (lone + 1) % 3, ci = (lone + 2) % 3;
            // On the edges themselves: the inset corners only say which side each is on.
            const float tb = crossing(t.p[a], t.p[bi], t, n, b[a]), tc = crossing(t.p[a], t.p[ci], t, n, b[a]);
            if (tb < kMinCut || tb > 1 - kMinCut || tc < kMinCut || tc > 1 - kMinCut) break;
            const Vec3 pb = t.p[a] + (t.p[bi] - t.p[a]) * tb, pc = t.p[a] + (t.p[ci] - t.p[a]) * tc;
            // The lone corner's triangle, and the quadrilateral left, both in t's winding.
            const Vec3 parts[3][3] = {{t.p[a], pb, pc}, {pb, t.p[bi], t.p[ci]}, {pb, t.p[ci], pc}};
            for (const auto& p : parts) cut(part(t, p), depth + 1, out);
            return;
        }
        out.push_back(t);
    }

private:
    /// Only other objects bury a point: a mesh's own inside, seen through its
    /// own opening (a bust open at the bottom), is left whole.
    bool buried(Vec3 p, Vec3 ng, Vec3 side, uint32_t object) const {
        const Frame f(side);
        for (const Vec3& local : probeDirections()) {
            const Vec3 dir = f.toWorld(local);
            const std::optional<Hit> hit = m_rays.intersect(spawnRay(p, ng, dir));
            if (!hit) return false;
            const Patch& h = m_scene[hit->patch];
            if (h.object == object || dot(dir, h.ng) <= 0) return false;
        }
        return true;
    }

    /// Fraction of the way from a to b where burial changes (a's state: fromA).
    float crossing(Vec3 a, Vec3 b, const Patch& t, Vec3 side, bool fromA) const {
        float lo = 0, hi = 1;
        for (int i = 0; i < kBisections; ++i) {
            const float mid = 0.5f * (lo + hi);
            (buried(a + (b - a) * mid, t.ng, side, t.object) == fromA ? lo : hi) = mid;
        }
        return 0.5f * (lo + hi);
    }

    /// The part of t with corners p (in t's plane and winding); shading
    /// normals interpolated from t's.
    static Patch part(const Patch& t, const Vec3 (&p)[3]) {
        Patch out = makeFlatPatch(p[0], p[1], p[2], t.material, t.object);
        out.ng = t.ng;  // the same plane: keep its normal bit for bit
        const Vec3 e1 = t.p[1] - t.p[0], e2 = t.p[2] - t.p[0];
        const float d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2), det = d11 * d22 - d12 * d12;
        for (int k = 0; k < 3; ++k) {
            const Vec3 r = p[k] - t.p[0];
            const float r1 = dot(r, e1), r2 = dot(r, e2);
            out.n[k] = t.shadingNormal(Vec2((d22 * r1 - d12 * r2) / det, (d11 * r2 - d12 * r1) / det));
        }
        return out;
    }

    const RayCaster& m_rays;
    const std::vector<Patch>& m_scene;
    int m_maxDepth;
};

}  // namespace

std::vector<Patch> splitAtContacts(std::vector<Patch> patches, int maxDepth) {
    if (patches.empty()) return patches;
    // Few patches straddle a contact, so each chunk keeps only the parts of
    // the ones it cuts. A copy of every patch per chunk, made in the worker
    // threads, would also stay resident after the render's set-up as free
    // space in their malloc arenas (42 MB of the 914k-patch flake's 367 MB,
    // docs/performance.md).
    struct Change {
        size_t patch;
        std::vector<Patch> parts;  ///< in place of the patch (empty: dropped)
    };
    constexpr size_t kChunk = 256;
    std::vector<std::vector<Change>> changes((patches.size() + kChunk - 1) / kChunk);
    {
        const RayCaster rays{std::span<const Patch>(patches)};
        const Splitter splitter(rays, patches, maxDepth);
        tbb::parallel_for(size_t(0), changes.size(), [&](size_t c) {
            const size_t end = std::min(patches.size(), (c + 1) * kChunk);
            std::vector<Patch> parts;
            for (size_t i = c * kChunk; i < end; ++i) {
                parts.clear();
                splitter.cut(patches[i], 0, parts);
                const bool whole = parts.size() == 1 && std::memcmp(&parts[0], &patches[i], sizeof(Patch)) == 0;
                if (!whole) changes[c].push_back({i, parts});
            }
        });
    }  // the probes' BVH goes before the copy below
    size_t total = patches.size(), changed = 0;
    for (const auto& chunk : changes)
        for (const Change& change : chunk) {
            total = total - 1 + change.parts.size();
            ++changed;
        }
    if (changed == 0) return patches;
    std::vector<Patch> out;
    out.reserve(total);
    size_t next = 0;  // the first patch not yet in out
    for (const auto& chunk : changes)
        for (const Change& change : chunk) {
            out.insert(out.end(), patches.begin() + std::ptrdiff_t(next), patches.begin() + std::ptrdiff_t(change.patch));
            out.insert(out.end(), change.parts.begin(), change.parts.end());
            next = change.patch + 1;
        }
    out.insert(out.end(), patches.begin() + std::ptrdiff_t(next), patches.end());
    return out;
}

}  // namespace rb
