#include "rb/scene/scene_size.h"

#include "rb/sampling/warp.h"
#include "rb/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace rb {

double maxProjectedArea(std::span<const Vec3> areaNormals) {
    // f(d) = Σ |a_i · d| is a support function, Lipschitz with constant
    // Σ |a_i|. With 256 directions on the hemisphere every d lies within
    // about θ = 0.16 rad of one, where cos θ of the maximum is still reached:
    // f(d*) · cos θ <= f(d_k) for the nearest d_k, so dividing by cos θ bounds it.
    constexpr int kDirections = 256;
    constexpr double kCosSpacing = 0.985;
    std::vector<Vec3> directions(kDirections);
    for (int k = 0; k < kDirections; ++k) {
        const double golden = 0.6180339887498949 * k;
        directions[size_t(k)] = uniformHemisphere({(float(k) + 0.5f) / kDirections, float(golden - std::floor(golden))});
    }
    double best = 0;
    for (const Vec3& d : directions) {
        double sum = 0;
        for (const Vec3& a : areaNormals) sum += std::fabs(double(dot(a, d)));
        best = std::max(best, sum);
    }
    return best / kCosSpacing;
}

SceneSize sceneSize(const Scene& scene) {
    SceneSize size;
    size.patches = scene.patches().size();
    std::vector<Vec3> areaNormals;
    areaNormals.reserve(size.patches);
    for (const Patch& p : scene.patches()) areaNormals.push_back(p.ng * p.area);
    size.maxProjectedArea = maxProjectedArea(areaNormals);
    size.radius = double(scene.bounds().boundingRadius());
    size.width = scene.camera().width();
    size.height = scene.camera().height();
    return size;
}

}  // namespace rb
