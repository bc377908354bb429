#include "rb/sampling/sequences.h"

#include "rb/core/check.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/streams.h"

namespace rb {

static uint32_t reverseBits(uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
    x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
    return (x >> 16) | (x << 16);
}

uint32_t sobolDim0(uint32_t index) { return reverseBits(index); }

uint32_t sobolDim1(uint32_t index) {
    // x = XOR of direction numbers v_k over the set bits k of index.
    uint32_t x = 0;
    uint32_t v = 0x80000000u;
    for (; index != 0; index >>= 1) {
        if (index & 1u) x ^= v;
        v ^= v >> 1;
    }
    return x;
}

uint32_t owenScramble(uint32_t x, uint32_t seed) {
    // Burley 2020, Listing 2/3: in bit-reversed order, adding and multiplying
    // only carry from low bits to high bits, so each output bit depends only on
    // the more significant input bits: a nested uniform scramble.
    x = reverseBits(x);
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return reverseBits(x);
}

SobolOwenSequence::SobolOwenSequence(uint64_t seed) {
    // The first two seeds are those of the 2-D sequence; the others follow.
    Rng rng(seed, streams::kSobolOwen);
    for (uint32_t& s : m_seeds) s = rng.nextU32();
}

static float fixedToUnit(uint32_t x) {
    // Top 24 bits: exact in a float and never 1.0f.
    return float(x >> 8) * 0x1p-24f;
}

void SobolOwenSequence::next(std::span<float> out) {
    RB_CHECK(out.size() <= kMaxDimensions);
    const uint32_t i = m_index++;
    for (size_t k = 0; k < out.size(); ++k) {
        const size_t pair = k / 2;
        // Pair 0 in index order; the others through a nested uniform shuffle of
        // the index, which maps every aligned block of 2^m indices onto another
        // one (a net again) and decorrelates the pairs [Burley 2020, §4].
        const uint32_t j = pair == 0 ? i : owenScramble(i, m_seeds[2 * kPairs + pair]);
        const uint32_t x = k % 2 == 0 ? sobolDim0(j) : sobolDim1(j);
        out[k] = fixedToUnit(owenScramble(x, m_seeds[k]));
    }
}

void SobolOwenSequence::saveFields(StateWriter& out) const {
    out.values("seeds", std::span<const uint32_t>(m_seeds.data(), m_seeds.size()));
    out.value("index", m_index);
}

void SobolOwenSequence::loadFields(StateReader& in) {
    in.values("seeds", std::span<uint32_t>(m_seeds.data(), m_seeds.size()));
    m_index = in.value<uint32_t>("index");
}

}  // namespace rb
