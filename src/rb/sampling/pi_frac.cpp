#include "rb/sampling/sequences.h"

#include <cmath>

namespace rb {

static constexpr double kPiD = 3.14159265358979323846;
static constexpr double kModulus = 100000.0;

PiFracSequence::PiFracSequence(uint64_t seed) : m_q(kPiD + double(seed % 100000u)) {}

double PiFracSequence::next1D() {
    // q_n = {(π-2)·q_{n-1} mod 100000} [SK98 §6.1]: the recurrence
    // keeps the unreduced value Q (the mod bounds it so a double keeps ~36
    // fractional bits); the point is its fractional part. fmod is exact.
    m_q = std::fmod((kPiD - 2.0) * m_q, kModulus);
    return m_q - std::floor(m_q);
}

void PiFracSequence::next(std::span<float> out) {
    // Successive values for successive coordinates.
    for (float& x : out) x = toUnitFloat(next1D());
}

void PiFracSequence::saveFields(StateWriter& out) const { out.value("q", m_q); }

void PiFracSequence::loadFields(StateReader& in) {
    const double q = in.value<double>("q");
    // Q_0 may exceed the modulus (π + seed mod 100000); any finite Q >= 0 is a state.
    if (!(std::isfinite(q) && q >= 0)) in.fail("q", "is not a finite number >= 0");
    m_q = q;
}

}  // namespace rb
