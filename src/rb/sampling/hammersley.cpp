#include "rb/sampling/sequences.h"

#include "rb/core/check.h"

namespace rb {

HammersleySequence::HammersleySequence(uint32_t m) : m_m(m) { RB_CHECK(m >= 1); }

Vec2 HammersleySequence::next2D() {
    // (i/m, Φ_2(i)), i cycling mod m: the first coordinate only increases
    // within a cycle, the paper's explanation of its wrong result [SK98 §6.1].
    const uint32_t i = m_index;
    m_index = (m_index + 1 == m_m) ? 0 : m_index + 1;
    return {toUnitFloat(double(i) / double(m_m)), toUnitFloat(radicalInverse(2, i))};
}

}  // namespace rb
