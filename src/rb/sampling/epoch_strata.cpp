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

void EpochStrataSequence::saveFields(StateWriter& out) const {
    m_rng.saveState(out);
    out.value("streams", uint64_t(m_streams.size()));
    out.value("turn", uint64_t(m_turn));
    for (size_t i = 0; i < m_streams.size(); ++i) {
        auto section = out.section("stream" + std::to_string(i));
        out.values("order", m_streams[i].order);
        out.value("next", uint64_t(m_streams[i].next));
    }
}

void EpochStrataSequence::loadFields(StateReader& in) {
    m_rng.loadState(in);
    if (in.value<uint64_t>("streams") != m_streams.size()) in.fail("streams", "differs from this run's stream count");
    const uint64_t turn = in.value<uint64_t>("turn");
    if (turn >= m_streams.size()) in.fail("turn", "is not below the stream count");
    m_turn = size_t(turn);
    const uint32_t strata = uint32_t(m_side) * uint32_t(m_side);
    for (size_t i = 0; i < m_streams.size(); ++i) {
        auto section = in.section("stream" + std::to_string(i));
        Stream& s = m_streams[i];
        in.values("order", s.order);
        for (uint32_t k : s.order)
            if (k >= strata) in.fail("order", "holds stratum " + std::to_string(k) + " of " + std::to_string(strata));
        const uint64_t next = in.value<uint64_t>("next");
        if (next > s.order.size()) in.fail("next", "is past the end of the epoch");
        s.next = size_t(next);
    }
}

}  // namespace rb
