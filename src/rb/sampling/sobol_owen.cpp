#include "rb/sampling/sequences.h"

#include "rb/sampling/rng.h"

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
    Rng rng(seed, 0x50b);
    const uint32_t s0 = rng.nextU32();
    m_seeds = {s0, rng.nextU32()};
}

static float fixedToUnit(uint32_t x) {
    // Top 24 bits: exact in a float and never 1.0f.
    return float(x >> 8) * 0x1p-24f;
}

Vec2 SobolOwenSequence::next2D() {
    const uint32_t i = m_index++;
    return {fixedToUnit(owenScramble(sobolDim0(i), m_seeds[0])),
            fixedToUnit(owenScramble(sobolDim1(i), m_seeds[1]))};
}

}  // namespace rb
