#include "rb/sampling/sequences.h"

#include "rb/core/check.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/streams.h"

namespace rb {

HaltonCpSequence::HaltonCpSequence(uint64_t seed) {
    // Own stream so the offset is independent of any other use of the seed.
    Rng rng(seed, streams::kHaltonCp);
    for (double& o : m_offset) o = rng.next1Dd();
}

static double rotate(double x, double offset) {
    // Cranley–Patterson rotation: x + offset mod 1, both in [0,1).
    const double y = x + offset;
    return y >= 1.0 ? y - 1.0 : y;
}

void HaltonCpSequence::next(std::span<float> out) {
    RB_CHECK(out.size() <= kMaxDimensions);
    const uint64_t i = m_index++;
    for (size_t k = 0; k < out.size(); ++k)
        out[k] = toUnitFloat(rotate(radicalInverse(kHaltonBases[k], i), m_offset[k]));
}

void HaltonCpSequence::saveFields(StateWriter& out) const {
    out.values("offset", std::span<const double>(m_offset.data(), m_offset.size()));
    out.value("index", m_index);
}

void HaltonCpSequence::loadFields(StateReader& in) {
    std::array<double, kMaxDimensions> offset{};
    in.values("offset", std::span<double>(offset.data(), offset.size()));
    for (double o : offset)
        if (!(o >= 0 && o < 1)) in.fail("offset", "holds a value outside [0, 1)");
    m_offset = offset;
    m_index = in.value<uint64_t>("index");
}

}  // namespace rb
