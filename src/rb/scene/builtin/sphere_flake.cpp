#include "rb/scene/builtin/sphere_flake.h"

#include "rb/core/check.h"
#include "rb/core/frame.h"
#include "rb/core/math.h"
#include "rb/scene/shapes.h"

#include <algorithm>
#include <cmath>

namespace rb {

namespace {

struct Sphere {
    Vec3 centre;
    float radius;
    int level;   // recursion level, 0 = root
};

// Child directions in the parent's frame (z = away from the grandparent):
// six on the equator 60° apart, three at 55° elevation between them (azimuths
// 30°, 150°, 270°), as in Haines' sphere-flake. None points back toward the
// parent, so children never overlap their grandparent.
std::vector<Vec3> childDirections() {
    std::vector<Vec3> d;
    const double deg = double(kPi) / 180.0;
    for (int i = 0; i < 6; ++i) {
        const double az = 60.0 * i * deg;
        d.emplace_back(float(std::cos(az)), float(std::sin(az)), 0.0f);
    }
    const double el = 55.0 * deg;
    for (int i = 0; i < 3; ++i) {
        const double az = (30.0 + 120.0 * i) * deg;
        d.emplace_back(float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)), float(std::sin(el)));
    }
    return d;
}

void collect(const SphereFlakeParams& p, Vec3 centre, float radius, Vec3 axis, int level, std::vector<Sphere>& out) {
    out.push_back({centre, radius, level});
    if (level == p.depth) return;
    static const std::vector<Vec3> dirs = childDirections();
    const Frame f(axis);
    const float r = radius * p.ratio;
    for (const Vec3& d : dirs) {
        const Vec3 w = normalize(f.toWorld(d));
        collect(p, centre + w * (radius + r), r, w, level + 1, out);
    }
}

int levelFor(const SphereFlakeParams& p, int level) {
    RB_CHECK(!p.levels.empty());
    return p.levels[size_t(std::min<int>(level, int(p.levels.size()) - 1))];
}

}  // namespace

size_t sphereFlakeSpheres(int depth) {
    size_t n = 0, pow9 = 1;
    for (int l = 0; l <= depth; ++l, pow9 *= 9) n += pow9;
    return n;
}

size_t sphereFlakeTriangles(const SphereFlakeParams& p) {
    size_t n = 0, pow9 = 1;
    for (int l = 0; l <= p.depth; ++l, pow9 *= 9) n += pow9 * (size_t(20) << (2 * levelFor(p, l)));
    return n;
}

MeshDesc makeSphereFlake(uint32_t material, const SphereFlakeParams& p) {
    RB_CHECK(p.depth >= 0 && p.radius > 0 && p.ratio > 0);
    std::vector<Sphere> spheres;
    collect(p, Vec3(0, 0, 0), p.radius, Vec3(0, 1, 0), 0, spheres);
    float lowest = 0;
    for (const Sphere& s : spheres) lowest = std::min(lowest, s.centre.y - s.radius);
    const Vec3 shift = p.base - Vec3(0, lowest, 0);

    // One unit icosphere per tessellation level, placed by scale + translate.
    MeshDesc out;
    out.name = "sphereflake";
    std::vector<MeshDesc> unit;
    for (const Sphere& s : spheres) {
        const int lv = levelFor(p, s.level);
        if (size_t(lv) >= unit.size()) unit.resize(size_t(lv) + 1);
        if (unit[size_t(lv)].positions.empty()) unit[size_t(lv)] = makeIcosphere(material, lv, false, true);
        MeshDesc m = unit[size_t(lv)];
        Transform(s.centre + shift, Vec3(0, 0, 1), 0, Vec3(s.radius, s.radius, s.radius)).apply(m);
        const uint32_t pBase = uint32_t(out.positions.size()), nBase = uint32_t(out.normals.size());
        out.positions.insert(out.positions.end(), m.positions.begin(), m.positions.end());
        out.normals.insert(out.normals.end(), m.normals.begin(), m.normals.end());
        for (MeshDesc::Face f : m.faces) {
            for (uint32_t& v : f.v) v += pBase;
            for (uint32_t& n : f.n) n += nBase;
            out.faces.push_back(std::move(f));
        }
    }
    return out;
}

}  // namespace rb
