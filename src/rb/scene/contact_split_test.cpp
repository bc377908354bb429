// Contact split: patches that run under a closed object are cut along its outline.
#include "rb/core/math.h"
#include "rb/scene/contact_split.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace rb {
namespace {

constexpr uint32_t kFloor = 0, kBox = 1;

/// The unit square y = 0 (normal +y) as an n×n grid of triangle pairs.
void addFloor(std::vector<Patch>& out, int n) {
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const float x0 = float(i) / float(n), x1 = float(i + 1) / float(n);
            const float z0 = float(j) / float(n), z1 = float(j + 1) / float(n);
            out.push_back(makeFlatPatch({x0, 0, z0}, {x0, 0, z1}, {x1, 0, z1}, 0, kFloor));
            out.push_back(makeFlatPatch({x0, 0, z0}, {x1, 0, z1}, {x1, 0, z0}, 0, kFloor));
        }
}

/// A box standing on the floor, turned by 30° about y, open at the bottom like
/// the Cornell box's blocks; its faces point outward.
struct Box {
    Vec3 centre{0.5f, 0, 0.5f};
    float half = 0.2f, height = 0.3f, angle = 30.0f * kPi / 180;
    Vec3 corner(int k, float y) const {
        const float sx = (k == 1 || k == 2) ? 1.0f : -1.0f, sz = k >= 2 ? 1.0f : -1.0f;
        const float c = std::cos(angle), s = std::sin(angle);
        return {centre.x + half * (c * sx - s * sz), y, centre.z + half * (s * sx + c * sz)};
    }
    /// Signed distance of floor point p to the outline, negative inside.
    float outline(Vec3 p) const {
        const float c = std::cos(angle), s = std::sin(angle), dx = p.x - centre.x, dz = p.z - centre.z;
        return std::max(std::fabs(c * dx + s * dz), std::fabs(-s * dx + c * dz)) - half;
    }
    void add(std::vector<Patch>& out) const {
        const Vec3 inside = centre + Vec3(0, 0.5f * height, 0);
        auto quad = [&](Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
            for (Patch t : {makeFlatPatch(a, b, c, 0, kBox), makeFlatPatch(a, c, d, 0, kBox)}) {
                if (dot(t.ng, t.centroid() - inside) < 0) t = makeFlatPatch(t.p[0], t.p[2], t.p[1], 0, kBox);
                out.push_back(t);
            }
        };
        for (int k = 0; k < 4; ++k)
            quad(corner(k, 0), corner((k + 1) % 4, 0), corner((k + 1) % 4, height), corner(k, height));
        quad(corner(0, height), corner(1, height), corner(2, height), corner(3, height));
    }
};

/// Area of the floor patches that have corners on both sides of the outline.
double straddlingArea(const std::vector<Patch>& patches, const Box& box) {
    constexpr float kTolerance = 1e-4f;
    double area = 0;
    for (const Patch& p : patches) {
        if (p.object != kFloor) continue;
        float lo = 1e30f, hi = -1e30f;
        for (const Vec3& v : p.p) {
            lo = std::min(lo, box.outline(v));
            hi = std::max(hi, box.outline(v));
        }
        if (lo < -kTolerance && hi > kTolerance) area += double(p.area);
    }
    return area;
}

double objectArea(const std::vector<Patch>& patches, uint32_t object) {
    double a = 0;
    for (const Patch& p : patches) a += p.object == object ? double(p.area) : 0.0;
    return a;
}

TEST(ContactSplit, FloorIsCutAlongTheOutlineOfTheBoxOnIt) {
    std::vector<Patch> scene;
    addFloor(scene, 16);
    const Box box;
    box.add(scene);
    const std::vector<Patch> cut = splitAtContacts(scene);
    // Power: before, a band of patches around the outline mixes both sides.
    const double before = straddlingArea(scene, box);
    ASSERT_GT(before, 0.05);
    // After, only the parts at the box's four corners may still do (where the
    // outline bends inside a part), each at most 4 cuts deep.
    EXPECT_LT(straddlingArea(cut, box), 0.02 * before) << scene.size() << " -> " << cut.size();
    EXPECT_NEAR(objectArea(cut, kFloor), 1.0, 1e-5);
    EXPECT_NEAR(objectArea(cut, kBox), objectArea(scene, kBox), 1e-6);
    // A straight cut makes three parts of a patch: the band's patches, at most
    // three parts each, plus the corners' deeper cuts.
    EXPECT_LT(cut.size(), scene.size() + 4 * size_t(before * 2 * 16 * 16) + 400);
    // Every part keeps its patch's plane, side and material.
    for (const Patch& p : cut) {
        ASSERT_GT(p.area, 0.0f);
        if (p.object == kFloor) {
            EXPECT_EQ(p.ng.y, 1.0f);
        }
    }
    // In order: each patch is either itself, bit for bit, or its parts, which
    // follow one another where it was and add up to its area.
    size_t j = 0, whole = 0;
    for (const Patch& t : scene) {
        ASSERT_LT(j, cut.size());
        if (std::memcmp(&cut[j], &t, sizeof(Patch)) == 0) {
            ++j;
            ++whole;
            continue;
        }
        double area = 0;
        while (j < cut.size() && area < 0.9999 * double(t.area) && cut[j].object == t.object) area += double(cut[j++].area);
        EXPECT_NEAR(area, double(t.area), 1e-4 * double(t.area));
    }
    EXPECT_EQ(j, cut.size());
    EXPECT_GT(whole, scene.size() / 2);
}

TEST(ContactSplit, NothingIsCutWhereEveryPointSeesOut) {
    // A table top above the floor: the floor under it sees out sideways.
    std::vector<Patch> scene;
    addFloor(scene, 8);
    for (const Patch& t : {makeFlatPatch({0.3f, 0.2f, 0.3f}, {0.3f, 0.2f, 0.7f}, {0.7f, 0.2f, 0.7f}, 0, kBox),
                           makeFlatPatch({0.3f, 0.2f, 0.3f}, {0.7f, 0.2f, 0.7f}, {0.7f, 0.2f, 0.3f}, 0, kBox)})
        scene.push_back(t);
    const std::vector<Patch> cut = splitAtContacts(scene);
    ASSERT_EQ(cut.size(), scene.size());
    for (size_t i = 0; i < cut.size(); ++i)
        for (int k = 0; k < 3; ++k) EXPECT_EQ(cut[i].p[k], scene[i].p[k]);
}

}  // namespace
}  // namespace rb
