#include "rb/scene/shapes.h"

#include "rb/core/check.h"
#include "rb/core/math.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace rb {

Transform::Transform(Vec3 translate, Vec3 rotationAxis, float rotationDegrees, Vec3 scale)
    : m_scale(scale), m_translate(translate) {
    const float axisLen = length(rotationAxis);
    if (rotationDegrees != 0 && axisLen > 0) {
        // Rodrigues: R = cos θ I + sin θ [a]x + (1 - cos θ) a aᵀ.
        const Vec3 a = rotationAxis / axisLen;
        const double th = double(rotationDegrees) * double(kPi) / 180.0;
        const float c = float(std::cos(th)), s = float(std::sin(th)), t = 1 - c;
        m_rot[0] = {c + t * a.x * a.x, t * a.x * a.y - s * a.z, t * a.x * a.z + s * a.y};
        m_rot[1] = {t * a.x * a.y + s * a.z, c + t * a.y * a.y, t * a.y * a.z - s * a.x};
        m_rot[2] = {t * a.x * a.z - s * a.y, t * a.y * a.z + s * a.x, c + t * a.z * a.z};
    }
    m_identity = translate == Vec3() && scale == Vec3(1, 1, 1) && (rotationDegrees == 0 || !(axisLen > 0));
}

Vec3 Transform::point(Vec3 p) const {
    const Vec3 s = p * m_scale;
    return Vec3(dot(m_rot[0], s), dot(m_rot[1], s), dot(m_rot[2], s)) + m_translate;
}

Vec3 Transform::normal(Vec3 n) const {
    const Vec3 s(n.x / m_scale.x, n.y / m_scale.y, n.z / m_scale.z);
    const Vec3 r(dot(m_rot[0], s), dot(m_rot[1], s), dot(m_rot[2], s));
    const float len = length(r);
    return len > 0 ? r / len : r;
}

void Transform::apply(MeshDesc& mesh) const {
    if (m_identity) return;
    for (Vec3& p : mesh.positions) p = point(p);
    for (Vec3& n : mesh.normals) n = normal(n);
}

void transformMesh(const Affine& m, MeshDesc& mesh) {
    for (Vec3& p : mesh.positions) p = m.point(p);
    for (Vec3& n : mesh.normals) n = m.normal(n);
    if (m.determinant() < 0)
        for (MeshDesc::Face& f : mesh.faces) {
            std::reverse(f.v.begin(), f.v.end());
            std::reverse(f.n.begin(), f.n.end());
        }
}

void computeSmoothNormals(MeshDesc& mesh) {
    std::vector<Vec3> acc(mesh.positions.size());
    bool any = false;
    for (const MeshDesc::Face& f : mesh.faces) {
        if (!f.n.empty()) continue;
        any = true;
        // Newell's method: |n| is twice the polygon's area, so the sum is area-weighted.
        Vec3 n;
        for (size_t i = 0; i < f.v.size(); ++i) n += cross(mesh.positions[f.v[i]], mesh.positions[f.v[(i + 1) % f.v.size()]]);
        for (uint32_t v : f.v) acc[v] += n;
    }
    if (!any) return;
    const uint32_t base = uint32_t(mesh.normals.size());
    for (const Vec3& n : acc) mesh.normals.push_back(n);   // zero ones fall back to flat in triangulate()
    for (MeshDesc::Face& f : mesh.faces) {
        if (!f.n.empty()) continue;
        for (uint32_t v : f.v) f.n.push_back(base + v);
    }
}

static void addFace(MeshDesc& m, std::vector<uint32_t> v, uint32_t material, bool withNormals, bool inward) {
    if (inward) std::reverse(v.begin(), v.end());
    MeshDesc::Face f;
    if (withNormals) f.n = v;
    f.v = std::move(v);
    f.material = material;
    m.faces.push_back(std::move(f));
}

MeshDesc makeQuad(uint32_t material) {
    MeshDesc m;
    m.name = "quad";
    m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    addFace(m, {0, 1, 2, 3}, material, false, false);
    return m;
}

MeshDesc makeBox(uint32_t material, bool inward) {
    MeshDesc m;
    m.name = "box";
    // Vertex i has coordinates (bit0 ? 1 : -1, bit1 ? 1 : -1, bit2 ? 1 : -1).
    for (int i = 0; i < 8; ++i)
        m.positions.push_back({(i & 1) ? 1.0f : -1.0f, (i & 2) ? 1.0f : -1.0f, (i & 4) ? 1.0f : -1.0f});
    // Counter-clockwise seen from outside.
    const std::vector<std::vector<uint32_t>> faces = {
        {0, 2, 3, 1},  // z = -1
        {4, 5, 7, 6},  // z = +1
        {0, 1, 5, 4},  // y = -1
        {2, 6, 7, 3},  // y = +1
        {0, 4, 6, 2},  // x = -1
        {1, 3, 7, 5},  // x = +1
    };
    for (const auto& f : faces) addFace(m, f, material, false, inward);
    return m;
}

MeshDesc makeIcosphere(uint32_t material, int level, bool inward, bool smooth) {
    RB_CHECK(level >= 0 && level <= 8);
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<Vec3> pos = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                             {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (Vec3& p : pos) p = normalize(p);
    std::vector<std::array<uint32_t, 3>> tris = {
        {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
        {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (int l = 0; l < level; ++l) {
        // Split every edge at its midpoint (pushed onto the sphere), shared
        // between the two triangles of the edge so the mesh stays closed.
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            pos.push_back(normalize((pos[a] + pos[b]) * 0.5f));
            const uint32_t id = uint32_t(pos.size() - 1);
            mid.emplace(key, id);
            return id;
        };
        std::vector<std::array<uint32_t, 3>> next;
        next.reserve(tris.size() * 4);
        for (const auto& tr : tris) {
            const uint32_t a = midpoint(tr[0], tr[1]), b = midpoint(tr[1], tr[2]), c = midpoint(tr[2], tr[0]);
            next.push_back({tr[0], a, c});
            next.push_back({tr[1], b, a});
            next.push_back({tr[2], c, b});
            next.push_back({a, b, c});
        }
        tris = std::move(next);
    }
    MeshDesc m;
    m.name = "sphere";
    m.positions = pos;
    if (smooth) {
        m.normals = pos;
        if (inward)
            for (Vec3& n : m.normals) n = -n;
    }
    for (const auto& tr : tris) addFace(m, {tr[0], tr[1], tr[2]}, material, smooth, inward);
    return m;
}

MeshDesc makeUvSphere(uint32_t material, int segments, int rings, bool inward, bool smooth) {
    RB_CHECK(segments >= 3 && rings >= 2);
    MeshDesc m;
    m.name = "sphere";
    // Vertex 0: north pole (z = 1); then (rings-1) latitude circles; last: south pole.
    m.positions.push_back({0, 0, 1});
    for (int r = 1; r < rings; ++r) {
        const double th = double(kPi) * r / rings;
        for (int s = 0; s < segments; ++s) {
            const double ph = 2.0 * double(kPi) * s / segments;
            m.positions.push_back({float(std::sin(th) * std::cos(ph)), float(std::sin(th) * std::sin(ph)),
                                   float(std::cos(th))});
        }
    }
    m.positions.push_back({0, 0, -1});
    const uint32_t south = uint32_t(m.positions.size() - 1);
    auto ring = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
    if (smooth) {
        m.normals = m.positions;
        if (inward)
            for (Vec3& n : m.normals) n = -n;
    }
    // Counter-clockwise seen from outside (φ grows counter-clockwise about +z).
    for (int s = 0; s < segments; ++s) {
        addFace(m, {0, ring(1, s), ring(1, s + 1)}, material, smooth, inward);
        for (int r = 1; r + 1 < rings; ++r)
            addFace(m, {ring(r, s), ring(r + 1, s), ring(r + 1, s + 1), ring(r, s + 1)}, material, smooth, inward);
        addFace(m, {ring(rings - 1, s), south, ring(rings - 1, s + 1)}, material, smooth, inward);
    }
    return m;
}

}  // namespace rb
