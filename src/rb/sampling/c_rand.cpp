#include "rb/sampling/sequences.h"

#include <cstdlib>

namespace rb {

float toUnitFloat(double x) {
    // Largest float below 1: keeps the [0,1) contract after rounding.
    const float f = float(x);
    return f < 1.0f ? f : 0x1.fffffep-1f;
}

static unsigned foldSeed(uint64_t seed) { return unsigned(uint32_t(seed ^ (seed >> 32))); }

CRandSequence::CRandSequence(uint64_t seed) : m_seed(foldSeed(seed)) { std::srand(m_seed); }

void CRandSequence::next(std::span<float> out) {
    // RAND_MAX + 1 in double so the quotient stays below 1 [SK98 §6.1: "rand"].
    constexpr double kScale = 1.0 / (double(RAND_MAX) + 1.0);
    for (float& x : out) x = toUnitFloat(double(std::rand()) * kScale);
    m_draws += out.size();
}

void CRandSequence::saveFields(StateWriter& out) const {
    out.value("seed", uint32_t(m_seed));
    out.value("draws", m_draws);
}

void CRandSequence::loadFields(StateReader& in) {
    if (in.value<uint32_t>("seed") != m_seed) in.fail("seed", "differs from this run's seed");
    const uint64_t draws = in.value<uint64_t>("draws");
    // About a second per 10^8 draws: beyond 2^36 the replay would take longer than the render.
    if (draws > (uint64_t(1) << 36)) in.fail("draws", std::to_string(draws) + " draws of rand() are too many to replay");
    std::srand(m_seed);
    for (uint64_t i = 0; i < draws; ++i) (void)std::rand();
    m_draws = draws;
}

}  // namespace rb
