#pragma once
// The sources of randomization points compared in the sequence experiment
// [SK98 §6.1, Figure 7]: classic pseudo-random generators (C rand(),
// drand48), 1-uniform low-discrepancy sequences (Halton, Hammersley), the
// paper's frac(π^n) variant, and randomly scrambled low-discrepancy points
// (Owen-scrambled Sobol, Cranley–Patterson rotated Halton). PCG (sequence.h)
// is the default. All produce points in [0,1)^n, n ≤ 8, through PointSequence:
// pseudo-random ones as n successive values, low-discrepancy ones as the
// n-dimensional point of the same index.

#include "rb/sampling/sequence.h"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace rb {

// ---- building blocks (exposed for tests) ----------------------------------

/// The first kMaxDimensions primes, the Halton bases of coordinates 0, 1, ...
inline constexpr std::array<uint32_t, PointSequence::kMaxDimensions> kHaltonBases = {2, 3, 5, 7, 11, 13, 17, 19};

/// Radical inverse Φ_b(index): the base-b digits of index mirrored about the
/// radix point, in [0,1). Exact for base 2.
double radicalInverse(uint32_t base, uint64_t index);
/// Unscrambled Sobol point `index`, dimension 0 (van der Corput), as 32-bit fixed point.
uint32_t sobolDim0(uint32_t index);
/// Unscrambled Sobol point `index`, dimension 1 (primitive polynomial x+1:
/// v_0 = 2^31, v_k = v_{k-1} ^ (v_{k-1} >> 1)), as 32-bit fixed point.
uint32_t sobolDim1(uint32_t index);
/// Hash-based nested uniform (Owen) scramble of a 32-bit fixed-point value:
/// bit i of the result depends only on bits 0..i counted from the most
/// significant, so elementary intervals map onto elementary intervals
/// [Burley 2020, "Practical Hash-based Owen Scrambling", Laine–Karras hash].
uint32_t owenScramble(uint32_t x, uint32_t seed);
/// A double in [0,1) as a float in [0,1): plain float(x) rounds values within
/// 2^-25 of 1 up to 1.0f, which the [0,1) contract forbids.
float toUnitFloat(double x);

// ---- the sequences ---------------------------------------------------------

/// C library rand(), seeded with srand(seed folded to 32 bits); each
/// coordinate is rand() / (RAND_MAX + 1), successive calls for successive coordinates. rand() is GLOBAL state: two live
/// CRandSequence objects, or any other rand() caller, interleave. So a run
/// with it is not thread-safe: draw only from the one driver thread, and
/// only one such sequence at a time.
class CRandSequence final : public PointSequence {
public:
    explicit CRandSequence(uint64_t seed);
    void next(std::span<float> out) override;
    std::string name() const override { return "rand"; }

protected:
    void saveFields(StateWriter& out) const override;
    void loadFields(StateReader& in) override;

private:
    /// rand() keeps its state to itself: a checkpoint holds the seed and the
    /// number of draws, and loading replays them (the one replayed state).
    unsigned m_seed;
    uint64_t m_draws = 0;
};

/// drand48's 48-bit LCG (X' = 0x5DEECE66D·X + 0xB mod 2^48, value X'/2^48)
/// through erand48 on a private state, so it is not global. The state starts
/// as srand48(s) would set it, X_0 = s·2^16 + 0x330E, with s = the seed
/// folded to 32 bits (s = seed for seeds below 2^32).
class Drand48Sequence final : public PointSequence {
public:
    explicit Drand48Sequence(uint64_t seed);
    void next(std::span<float> out) override;
    std::string name() const override { return "drand48"; }
    /// The next value alone, for tests.
    double next1D();

protected:
    void saveFields(StateWriter& out) const override;
    void loadFields(StateReader& in) override;

private:
    std::array<unsigned short, 3> m_state{};
};

/// Halton points (Φ_2(i), Φ_3(i), Φ_5(i), ...: the first n primes) for
/// i = 1, 2, 3, ... Deterministic: the seed is not used (the paper's "QMC
/// iteration (Halton)").
class HaltonSequence final : public PointSequence {
public:
    HaltonSequence() = default;
    void next(std::span<float> out) override;
    std::string name() const override { return "halton"; }

protected:
    void saveFields(StateWriter& out) const override;
    void loadFields(StateReader& in) override;

private:
    uint64_t m_index = 1;
};

/// Hammersley points (i/m, Φ_2(i), Φ_3(i), ...) for i = 0, 1, ..., m-1, then
/// again from 0 (the paper's m = 10000). Deterministic: no seed.
class HammersleySequence final : public PointSequence {
public:
    explicit HammersleySequence(uint32_t m = 10000);
    void next(std::span<float> out) override;
    std::string name() const override { return "hammersley"; }

protected:
    void saveFields(StateWriter& out) const override;
    void loadFields(StateReader& in) override;

private:
    uint32_t m_m;
    uint32_t m_index = 0;
};

/// The paper's numerically tamed frac(π^n) sequence [SK98 §6.1]:
/// Q_n = ((π-2)·Q_{n-1}) mod 100000 in double, value u_n = frac(Q_n);
/// a point of n coordinates is n successive values (2-D point k is
/// (u_{2k+1}, u_{2k+2})). Q_0 = π + (seed mod
/// 100000). Because π-2 ≈ 1.14, Q grows from Q_0 for ≈ 78 steps before the mod
/// first wraps, and successive values are strongly correlated in that
/// start-up; rounding errors grow by 1.14 per step, so after a few hundred
/// values the numbers are those of IEEE double arithmetic, not of the real
/// recurrence (deterministic all the same).
class PiFracSequence final : public PointSequence {
public:
    explicit PiFracSequence(uint64_t seed);
    void next(std::span<float> out) override;
    std::string name() const override { return "pin"; }
    /// The next value alone, for tests.
    double next1D();

protected:
    void saveFields(StateWriter& out) const override;
    void loadFields(StateReader& in) override;

private:
    double m_q;
};

/// 2-D Sobol points (dimension 0 and 1) in index order 0, 1, 2, ..., each
/// dimension Owen-scrambled with its own seed drawn from `seed`. Owen
/// scrambling keeps the (0,m,2)-net property of every first 2^m points. The
/// index of the first pair is not shuffled: one run uses one sequence, so
/// nothing needs decorrelating. Coordinates 2k, 2k+1 (k ≥ 1) come from another
/// such 2-D set whose index is Owen-scrambled too, with seeds of its own
/// (Burley 2020's padding): each pair is a (0,m,2)-net on every power-of-two
/// prefix, and the pairs are independent of each other.
class SobolOwenSequence final : public PointSequence {
public:
    explicit SobolOwenSequence(uint64_t seed);
    void next(std::span<float> out) override;
    std::string name() const override { return "sobol-owen"; }
    /// The two per-dimension scramble seeds, for tests.
    std::array<uint32_t, 2> scrambleSeeds() const { return {m_seeds[0], m_seeds[1]}; }

protected:
    void saveFields(StateWriter& out) const override;
    void loadFields(StateReader& in) override;

private:
    /// Per pair k: the x and y scramble seeds (2k, 2k+1); for k ≥ 1 also the index shuffle (at kPairs·2 + k).
    static constexpr size_t kPairs = kMaxDimensions / 2;
    std::array<uint32_t, 3 * kPairs> m_seeds{};
    uint32_t m_index = 0;
};

/// Halton (as HaltonSequence) plus a random offset from the seed, mod 1
/// (Cranley–Patterson rotation), one offset per coordinate.
class HaltonCpSequence final : public PointSequence {
public:
    explicit HaltonCpSequence(uint64_t seed);
    void next(std::span<float> out) override;
    std::string name() const override { return "halton-cp"; }
    /// The offset added to every point, for tests.
    std::array<double, 2> offset() const { return {m_offset[0], m_offset[1]}; }

protected:
    void saveFields(StateWriter& out) const override;
    void loadFields(StateReader& in) override;

private:
    std::array<double, kMaxDimensions> m_offset{};
    uint64_t m_index = 1;
};

// ---- registry --------------------------------------------------------------

/// The sequence called `name` (one of sequenceNames()), seeded with `seed`.
/// Throws InputError listing the valid names for any other name.
std::unique_ptr<PointSequence> makeSequence(const std::string& name, uint64_t seed);
/// Every name makeSequence accepts; "pcg" (the default) first.
std::vector<std::string> sequenceNames();

/// m and r of the registry's "strata": 8×8 = 64 strata per epoch, 3 streams,
/// so that a short render still sees whole epochs (docs/experiments.md).
inline constexpr int kEpochStrataPerSide = 8;
inline constexpr int kEpochStrataStreams = 3;

/// Stratified global directions for operator B (docs/algorithms.md,
/// "Stratified directions"). A stream visits the m×m strata of the hemisphere
/// of line axes (equal areas under uniformSphere) once per epoch, in a fresh
/// random order, jittered inside each, and sends d to a random end of its
/// axis, so every point is uniform on its own. r such streams, independent of
/// each other, take turns: point n comes from stream n mod r. Two successive
/// points therefore come from different streams and are independent, so the
/// pairs (d_n, d_n+1) are exactly uniform, as normal iteration needs [SK98
/// §2, §6.1]; only points r or more apart can be correlated (never the same
/// stratum within an epoch). The image's first bounce, which reads one d per
/// iteration, then integrates over stratified directions. Coordinates past
/// the second are plain random.
class EpochStrataSequence final : public PointSequence {
public:
    EpochStrataSequence(uint64_t seed, int strataPerSide, int streams);
    void next(std::span<float> out) override;
    std::string name() const override { return "strata"; }

protected:
    void saveFields(StateWriter& out) const override;
    void loadFields(StateReader& in) override;

private:
    struct Stream {
        std::vector<uint32_t> order;
        size_t next = 0;
    };
    Rng m_rng;
    int m_side;
    std::vector<Stream> m_streams;
    size_t m_turn = 0;
};

}  // namespace rb
