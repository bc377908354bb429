#include "rb/scene/tessellate.h"

#include "rb/core/check.h"

#include <algorithm>
#include <cmath>

namespace rb {

float InputTriangle::longestEdge() const {
    return std::max({length(p[1] - p[0]), length(p[2] - p[1]), length(p[0] - p[2])});
}

// A triangle whose area is below this fraction of its longest edge squared is a
// sliver no patch-based estimator can use (its pixel counts are ~0): drop it.
static constexpr float kSliverRatio = 1e-7f;

static bool isDegenerate(Vec3 a, Vec3 b, Vec3 c) {
    if (!isFinite(a) || !isFinite(b) || !isFinite(c)) return true;
    const float area2 = length(cross(b - a, c - a));
    const float e = std::max({lengthSquared(b - a), lengthSquared(c - b), lengthSquared(a - c)});
    return !(area2 > 0) || area2 < 2 * kSliverRatio * e;
}

std::vector<InputTriangle> triangulate(const SceneDesc& desc) {
    std::vector<InputTriangle> out;
    for (uint32_t obj = 0; obj < desc.meshes.size(); ++obj) {
        const MeshDesc& mesh = desc.meshes[obj];
        for (const MeshDesc::Face& f : mesh.faces) {
            RB_CHECK(f.v.size() >= 3);
            RB_CHECK(f.n.empty() || f.n.size() == f.v.size());
            for (size_t i = 1; i + 1 < f.v.size(); ++i) {
                // Fan around the first vertex keeps the face's winding.
                const size_t idx[3] = {0, i, i + 1};
                InputTriangle t;
                for (int k = 0; k < 3; ++k) t.p[k] = mesh.positions[f.v[idx[k]]];
                if (isDegenerate(t.p[0], t.p[1], t.p[2])) continue;
                const Vec3 ng = normalize(cross(t.p[1] - t.p[0], t.p[2] - t.p[0]));
                t.smooth = !f.n.empty();
                for (int k = 0; k < 3; ++k) {
                    Vec3 n = t.smooth ? mesh.normals[f.n[idx[k]]] : ng;
                    const float len = length(n);
                    // A zero or broken normal in the file falls back to the flat one.
                    t.n[k] = (len > 0 && std::isfinite(len)) ? n / len : ng;
                }
                t.material = f.material;
                t.object = obj;
                out.push_back(t);
            }
        }
    }
    return out;
}

int subdivisionFactor(const InputTriangle& t, float maxEdge) {
    if (!(maxEdge > 0)) return 1;
    const double k = std::ceil(double(t.longestEdge()) / double(maxEdge));
    return std::max(1, int(std::min(k, 1e4)));
}

size_t countPatches(const std::vector<InputTriangle>& tris, float maxEdge) {
    size_t n = 0;
    for (const InputTriangle& t : tris) {
        const size_t k = size_t(subdivisionFactor(t, maxEdge));
        n += k * k;
    }
    return n;
}

float maxEdgeForTarget(const std::vector<InputTriangle>& tris, size_t target) {
    if (tris.empty() || target <= tris.size()) return 0;
    float hi = 0;
    for (const InputTriangle& t : tris) hi = std::max(hi, t.longestEdge());
    // At hi every triangle has k = 1; shrink lo until it overshoots the target.
    float lo = hi;
    while (countPatches(tris, lo) < target && lo > hi * 1e-6f) lo *= 0.5f;
    float best = lo;
    auto error = [&](float e) {
        const double c = double(countPatches(tris, e));
        return std::fabs(c - double(target));
    };
    double bestErr = error(lo);
    // Invariant: count(lo) >= target > count(hi). The count is a step function,
    // so keep the closest edge seen rather than the last one.
    for (int it = 0; it < 60 && hi - lo > 1e-7f * hi; ++it) {
        const float mid = 0.5f * (lo + hi);
        const size_t c = countPatches(tris, mid);
        const double err = std::fabs(double(c) - double(target));
        if (err < bestErr) {
            bestErr = err;
            best = mid;
        }
        if (c >= target) lo = mid; else hi = mid;
    }
    if (error(hi) < bestErr) best = hi;
    return best;
}

static bool lexLess(Vec3 a, Vec3 b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
}

// Point m/k of the way from a to b, evaluated from the lexicographically
// smaller endpoint; exact at both ends.
static Vec3 edgePoint(Vec3 a, Vec3 b, int m, int k) {
    if (m == 0) return a;
    if (m == k) return b;
    if (lexLess(b, a)) {
        std::swap(a, b);
        m = k - m;
    }
    return a + (b - a) * (float(m) / float(k));
}

static Vec3 lerpNormal(const InputTriangle& t, float b1, float b2) {
    const Vec3 n = t.n[0] * (1 - b1 - b2) + t.n[1] * b1 + t.n[2] * b2;
    const float len = length(n);
    return len > 0 ? n / len : t.n[0];
}

static void emitPatch(const InputTriangle& t, const Vec3 (&p)[3], const Vec2 (&b)[3], std::vector<Patch>& out) {
    Patch patch = makeFlatPatch(p[0], p[1], p[2], t.material, t.object);
    if (!(patch.area > 0)) return;
    if (t.smooth)
        for (int k = 0; k < 3; ++k) patch.n[k] = lerpNormal(t, b[k].x, b[k].y);
    out.push_back(patch);
}

std::vector<Patch> subdivide(const std::vector<InputTriangle>& tris, float maxEdge) {
    std::vector<Patch> out;
    out.reserve(countPatches(tris, maxEdge));
    for (const InputTriangle& t : tris) {
        const int k = subdivisionFactor(t, maxEdge);
        const float inv = 1.0f / float(k);
        // Grid point (i, j) has barycentrics (b1, b2) = (i/k, j/k).
        auto bary = [&](int i, int j) { return Vec2(float(i) * inv, float(j) * inv); };
        auto at = [&](int i, int j) {
            // Points on the triangle's edges are computed from the edge alone, in
            // a canonical direction, so a neighbour with the same k gets the
            // bit-identical point and no crack opens between them.
            if (j == 0) return edgePoint(t.p[0], t.p[1], i, k);
            if (i == 0) return edgePoint(t.p[0], t.p[2], j, k);
            if (i + j == k) return edgePoint(t.p[1], t.p[2], j, k);
            const Vec2 b = bary(i, j);
            return t.p[0] * (1 - b.x - b.y) + t.p[1] * b.x + t.p[2] * b.y;
        };
        for (int j = 0; j < k; ++j) {
            for (int i = 0; i + j < k; ++i) {
                // "Up" triangle, same orientation as the parent.
                {
                    const Vec2 b[3] = {bary(i, j), bary(i + 1, j), bary(i, j + 1)};
                    const Vec3 p[3] = {at(i, j), at(i + 1, j), at(i, j + 1)};
                    emitPatch(t, p, b, out);
                }
                if (i + j + 1 < k) {
                    // "Down" triangle filling the gap, also counter-clockwise.
                    const Vec2 b[3] = {bary(i + 1, j), bary(i + 1, j + 1), bary(i, j + 1)};
                    const Vec3 p[3] = {at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
                    emitPatch(t, p, b, out);
                }
            }
        }
    }
    return out;
}

}  // namespace rb
