#pragma once
// Test helper: the BSDF configurations every property test runs on.

#include "rb/bsdf/materials.h"

#include <memory>
#include <string>
#include <vector>

namespace rb::test {

struct BsdfCase {
    std::string name;
    std::unique_ptr<Bsdf> bsdf;
};

/// Lambert; Phong kd=0.3 ks=0.6 n=20 and a low exponent (n=2); gold with
/// alpha 0.1 and 0.4; dielectric ior 1.5 with alpha 0.1 and 0.3. Every test
/// uses outgoing directions on both sides of the surface.
std::vector<BsdfCase> allBsdfCases();

/// Unit vector from cos θ and φ.
Vec3 sphericalDirection(float cosTheta, float phi);

}  // namespace rb::test
