#include "rb/sampling/sequences.h"

#include "rb/core/check.h"
#include "rb/sampling/streams.h"

namespace rb {

EpochStrataSequence::EpochStrataSequence(uint64_t seed, int strataPerSide, int streams)
    : m_rng(seed, streams::kEpochStrata), m_side(strataPerSide) {
    RB_CHECK(strataPerSide >= 1 && streams >= 1);
    m_streams.resize(size_t(streams));
    for (Stream& s : m_streams) {
        s.order.resize(size_t(strataPerSide) * size_t(strataPerSide));
        s.next = s.order.size();  // its first point draws its first epoch
    }
}

void EpochStrataSequence::next(std::span<float> out) {
    RB_CHECK(!out.empty() && out.size() <= kMaxDimensions);
    Stream& s = m_streams[m_turn];
    m_turn = (m_turn + 1) % m_streams.size();
    if (s.next == s.order.size()) {
        // A fresh epoch: every stratum once, in a random order.
        randomPermutation(s.order, m_rng);
        s.next = 0;
    }
    const uint32_t stratum = s.order[s.next++];
    const double side = double(m_side);
    const double sx = (double(stratum % uint32_t(m_side)) + m_rng.next1Dd()) / side;
    const double sy = (double(stratum / uint32_t(m_side)) + m_rng.next1Dd()) / side;
    // The strata tile the hemisphere z = 1 - 2u > 0 of line axes; a fair coin
    // then sends d to either end of its axis (the mirror image z -> -z, which
    // tiles the lower hemisphere alike), so that d itself is uniform.
    const bool lower = (m_rng.nextU32() & 1u) != 0;
    out[0] = toUnitFloat(lower ? 0.5 + 0.5 * sx : 0.5 * sx);
    if (out.size() > 1) out[1] = toUnitFloat(sy);
    for (size_t k = 2; k < out.size(); ++k) out[k] = m_rng.next1D();
}

}  // namespace rb
