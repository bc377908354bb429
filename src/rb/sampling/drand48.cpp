#include "rb/sampling/sequences.h"

#include <stdlib.h>  // erand48 (POSIX)

namespace rb {

Drand48Sequence::Drand48Sequence(uint64_t seed) {
    // srand48(s) sets X_0 = s·2^16 + 0x330E; xsubi[0] holds the low 16 bits.
    const uint32_t s = uint32_t(seed ^ (seed >> 32));
    m_state = {0x330E, static_cast<unsigned short>(s & 0xFFFFu), static_cast<unsigned short>(s >> 16)};
}

double Drand48Sequence::next1D() { return erand48(m_state.data()); }

void Drand48Sequence::next(std::span<float> out) {
    for (float& x : out) x = toUnitFloat(next1D());
}

void Drand48Sequence::saveFields(StateWriter& out) const {
    out.values("state", std::span<const uint16_t>(m_state.data(), m_state.size()));
}

void Drand48Sequence::loadFields(StateReader& in) { in.values("state", std::span<uint16_t>(m_state.data(), m_state.size())); }

}  // namespace rb
