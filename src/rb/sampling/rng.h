#pragma once
// The project's pseudo-random generator: PCG32 (pcg-cpp). Streams are chosen
// per (seed, task index), never per thread, so scheduling cannot change results.

#include "rb/core/state_archive.h"
#include "rb/core/vec.h"

#include <pcg_random.hpp>

#include <cstdint>
#include <span>
#include <sstream>
#include <utility>

namespace rb {

class Rng {
public:
    explicit Rng(uint64_t seed = 0, uint64_t stream = 0) : m_pcg(seed, stream) {}
    /// Uniform in [0, 1).
    float next1D() {
        // 24 high bits give every float in [0,1) with spacing 2^-24, never 1.0f.
        return float(m_pcg() >> 8) * 0x1p-24f;
    }
    double next1Dd() {
        uint64_t hi = m_pcg(), lo = m_pcg();
        return double(((hi << 32) | lo) >> 11) * 0x1p-53;
    }
    Vec2 next2D() { float a = next1D(); return {a, next1D()}; }
    uint32_t nextU32() { return m_pcg(); }
    /// Uniform integer in [0, n).
    uint32_t nextBelow(uint32_t n) { return m_pcg(n); }

    /// The generator's position, as pcg-cpp writes it ("multiplier increment
    /// state"), so that a checkpoint's copy draws the same numbers next.
    void saveState(StateWriter& out) const {
        std::ostringstream os;
        os << m_pcg;
        out.text("pcg32", os.str());
    }
    void loadState(StateReader& in) {
        std::istringstream is(in.text("pcg32"));
        pcg32 loaded;
        is >> loaded;  // fails on another multiplier (another engine)
        if (is.fail() || !(is >> std::ws).eof()) in.fail("pcg32", "is not the state of a pcg32 generator");
        m_pcg = loaded;
    }

private:
    pcg32 m_pcg;
};

/// 0, 1, ..., n-1 in a uniformly random order (Fisher–Yates).
inline void randomPermutation(std::span<uint32_t> out, Rng& rng) {
    for (size_t i = 0; i < out.size(); ++i) out[i] = uint32_t(i);
    for (size_t i = out.size(); i > 1; --i) std::swap(out[i - 1], out[rng.nextBelow(uint32_t(i))]);
}

}  // namespace rb
