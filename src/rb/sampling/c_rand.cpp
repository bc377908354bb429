#include "rb/sampling/sequences.h"

#include <cstdlib>

namespace rb {

float toUnitFloat(double x) {
    // Largest float below 1: keeps the [0,1) contract after rounding.
    const float f = float(x);
    return f < 1.0f ? f : 0x1.fffffep-1f;
}

static unsigned foldSeed(uint64_t seed) { return unsigned(uint32_t(seed ^ (seed >> 32))); }

CRandSequence::CRandSequence(uint64_t seed) { std::srand(foldSeed(seed)); }

void CRandSequence::next(std::span<float> out) {
    // RAND_MAX + 1 in double so the quotient stays below 1 [SK98 §6.1: "rand"].
    constexpr double kScale = 1.0 / (double(RAND_MAX) + 1.0);
    for (float& x : out) x = toUnitFloat(double(std::rand()) * kScale);
}

}  // namespace rb
