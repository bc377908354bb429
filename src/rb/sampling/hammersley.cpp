#include "rb/sampling/sequences.h"

#include "rb/core/check.h"

namespace rb {

HammersleySequence::HammersleySequence(uint32_t m) : m_m(m) { RB_CHECK(m >= 1); }

void HammersleySequence::next(std::span<float> out) {
    // (i/m, Φ_2(i), Φ_3(i), ...), i cycling mod m: the first coordinate only
    // increases within a cycle, the paper's explanation of its wrong result [SK98 §6.1].
    RB_CHECK(!out.empty() && out.size() <= kMaxDimensions);
    const uint32_t i = m_index;
    m_index = (m_index + 1 == m_m) ? 0 : m_index + 1;
    out[0] = toUnitFloat(double(i) / double(m_m));
    for (size_t k = 1; k < out.size(); ++k) out[k] = toUnitFloat(radicalInverse(kHaltonBases[k - 1], i));
}

void HammersleySequence::saveFields(StateWriter& out) const {
    out.value("m", m_m);
    out.value("index", m_index);
}

void HammersleySequence::loadFields(StateReader& in) {
    if (in.value<uint32_t>("m") != m_m) in.fail("m", "differs from this run's point count");
    const uint32_t index = in.value<uint32_t>("index");
    if (index >= m_m) in.fail("index", std::to_string(index) + " is not below m = " + std::to_string(m_m));
    m_index = index;
}

}  // namespace rb
