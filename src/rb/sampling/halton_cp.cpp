#include "rb/sampling/sequences.h"

#include "rb/sampling/rng.h"

namespace rb {

HaltonCpSequence::HaltonCpSequence(uint64_t seed) {
    // Own stream so the offset is independent of any other use of the seed.
    Rng rng(seed, 0xc9);
    const double ox = rng.next1Dd();
    m_offset = {ox, rng.next1Dd()};
}

static double rotate(double x, double offset) {
    // Cranley–Patterson rotation: x + offset mod 1, both in [0,1).
    const double y = x + offset;
    return y >= 1.0 ? y - 1.0 : y;
}

Vec2 HaltonCpSequence::next2D() {
    const uint64_t i = m_index++;
    return {toUnitFloat(rotate(radicalInverse(2, i), m_offset[0])),
            toUnitFloat(rotate(radicalInverse(3, i), m_offset[1]))};
}

}  // namespace rb
