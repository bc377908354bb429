#include "rb/bsdf/test_cases.h"

#include "rb/core/math.h"

#include <cmath>

namespace rb::test {

std::vector<BsdfCase> allBsdfCases() {
    auto gold = conductorPreset("gold").value();
    std::vector<BsdfCase> cases;
    cases.push_back({"lambert", makeLambert(Rgb(0.8f, 0.5f, 0.2f))});
    cases.push_back({"phong_n20", makePhong(Rgb(0.3f), Rgb(0.6f), 20.0f)});
    cases.push_back({"phong_n2", makePhong(Rgb(0.2f, 0.3f, 0.1f), Rgb(0.7f, 0.6f, 0.5f), 2.0f)});
    cases.push_back({"gold_a0.1", makeRoughConductor(gold.eta, gold.k, 0.1f)});
    cases.push_back({"gold_a0.4", makeRoughConductor(gold.eta, gold.k, 0.4f)});
    cases.push_back({"glass_a0.1", makeRoughDielectric(1.5f, 0.1f)});
    cases.push_back({"glass_a0.3", makeRoughDielectric(1.5f, 0.3f)});
    return cases;
}

Vec3 sphericalDirection(float cosTheta, float phi) {
    float s = safeSqrt(1.0f - cosTheta * cosTheta);
    return {s * std::cos(phi), s * std::sin(phi), cosTheta};
}

}  // namespace rb::test
