#pragma once
// Multiple importance sampling weights, shared by every method that combines
// light sampling with BSDF sampling.

#include <cmath>

namespace rb {

/// Power heuristic with β = 2 [Veach 1997, eq. 9.13], for one sample from each of
/// two strategies. An infinite pdf (a delta strategy) takes the whole weight.
inline float powerHeuristic(float pdfThis, float pdfOther) {
    if (std::isinf(pdfThis)) return 1.0f;
    float a = pdfThis * pdfThis, b = pdfOther * pdfOther;
    return a + b > 0 ? a / (a + b) : 0.0f;
}

}  // namespace rb
