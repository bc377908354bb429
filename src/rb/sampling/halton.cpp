#include "rb/sampling/sequences.h"

#include "rb/core/check.h"

#include <algorithm>

namespace rb {

double radicalInverse(uint32_t base, uint64_t index) {
    RB_CHECK(base >= 2);
    // Mirror the digits as an integer, then scale once: exact for base 2, and
    // one rounding for other bases (pbrt's RadicalInverse does the same).
    const double invBase = 1.0 / double(base);
    uint64_t reversed = 0;
    double invBaseN = 1.0;
    while (index > 0) {
        const uint64_t next = index / base;
        reversed = reversed * base + (index - next * base);
        invBaseN *= invBase;
        index = next;
    }
    return std::min(double(reversed) * invBaseN, 0x1.fffffffffffffp-1);
}

void HaltonSequence::next(std::span<float> out) {
    // Bases 2, 3, 5, ..., index from 1 [SK98 §6.1: "QMC iteration (Halton)"].
    RB_CHECK(out.size() <= kMaxDimensions);
    const uint64_t i = m_index++;
    for (size_t k = 0; k < out.size(); ++k) out[k] = toUnitFloat(radicalInverse(kHaltonBases[k], i));
}

void HaltonSequence::saveFields(StateWriter& out) const { out.value("index", m_index); }
void HaltonSequence::loadFields(StateReader& in) { m_index = in.value<uint64_t>("index"); }

}  // namespace rb
