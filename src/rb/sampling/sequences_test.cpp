#include "rb/core/error.h"
#include "rb/sampling/sequences.h"
#include "rb/testing/statistics.h"

#include <gtest/gtest.h>

#include <array>

#include <cmath>
#include <cstdlib>
#include <set>
#include <stdlib.h>  // srand48, drand48
#include <vector>

namespace rb {

// ---- each sequence against independently computed values -------------------

TEST(Sequences, HaltonMatchesHandComputedRadicalInverses) {
    // Base 2: 1/2, 1/4, 3/4, 1/8, 5/8; base 3: 1/3, 2/3, 1/9, 4/9, 7/9 (i = 1..5).
    const double x[] = {0.5, 0.25, 0.75, 0.125, 0.625};
    const double y[] = {1.0 / 3, 2.0 / 3, 1.0 / 9, 4.0 / 9, 7.0 / 9};
    HaltonSequence halton;
    for (int i = 0; i < 5; ++i) {
        Vec2 p = halton.next2D();
        EXPECT_EQ(double(p.x), x[i]) << i;
        EXPECT_FLOAT_EQ(p.y, float(y[i])) << i;
    }
    EXPECT_DOUBLE_EQ(radicalInverse(3, 5), 7.0 / 9);  // 5 = 12_3 -> 0.21_3
}

TEST(Sequences, HammersleyIsIOverMAndVanDerCorputCyclingModM) {
    HammersleySequence seq(10000);
    const double y[] = {0.0, 0.5, 0.25, 0.75};
    for (int i = 0; i < 4; ++i) {
        Vec2 p = seq.next2D();
        EXPECT_FLOAT_EQ(p.x, float(i / 1e4)) << i;
        EXPECT_EQ(double(p.y), y[i]) << i;
    }
    for (int i = 4; i < 9999; ++i) seq.next2D();
    // 9999 = bits {13,10,9,8,3,2,1,0} -> 2^-14+2^-11+2^-10+2^-9+2^-4+2^-3+2^-2+2^-1.
    Vec2 last = seq.next2D();
    EXPECT_FLOAT_EQ(last.x, 0.9999f);
    EXPECT_FLOAT_EQ(last.y, float(0.94097900390625));
    Vec2 again = seq.next2D();  // i = 10000 ≡ 0
    EXPECT_EQ(double(again.x), 0.0);
    EXPECT_EQ(double(again.y), 0.0);
}

TEST(Sequences, PiFracFirstValuesAreFracOfPiTimesPiMinusTwoPowers) {
    // Seed 0: Q_0 = π, so before the first wrap Q_n = π(π-2)^n:
    // π²-2π = 3.5864190939..., π³-4π²+4π = 4.0942296903... (by hand).
    PiFracSequence seq(0);
    EXPECT_NEAR(seq.next1D(), 0.5864190939097718, 1e-12);
    EXPECT_NEAR(seq.next1D(), 0.0942296903015576, 1e-12);
    Vec2 p = makeSequence("pin", 0)->next2D();
    EXPECT_FLOAT_EQ(p.x, 0.58641909f);
    EXPECT_FLOAT_EQ(p.y, 0.09422969f);
}

TEST(Sequences, PiFracMatchesLongDoubleRecurrenceWithinRoundingBound) {
    // The same recurrence in long double, straightforwardly. The double version
    // differs by rounding: each step adds ≤ 2^-53·Q (the product) plus
    // ≤ 2·10^-16·Q (π-2 rounded, relative), and earlier errors grow by π-2.
    // Bound e_n = (π-2)e_{n-1} + Q_n·4·10^-16, times 4 for safety. Seed 99990
    // makes the mod wrap on the first step; seed 0 wraps after ≈ 78.
    const long double piL = 3.14159265358979323846264338327950288L;
    for (uint64_t seed : {uint64_t(0), uint64_t(99990)}) {
        PiFracSequence seq(seed);
        long double q = piL + (long double)(seed);
        double bound = 4e-16 * double(q);
        int wraps = 0;
        for (int n = 1; n <= 200; ++n) {
            long double product = (piL - 2) * q;
            q = std::fmod(product, 100000.0L);
            wraps += (q != product);
            bound = 1.1416 * bound + 4e-16 * double(q);
            double expected = double(q - std::floor(q));
            double got = seq.next1D();
            // Compare on the circle: a value near 1 may round to near 0.
            double diff = std::abs(got - expected);
            ASSERT_LE(std::min(diff, 1 - diff), 4 * bound) << "seed " << seed << " n " << n;
        }
        EXPECT_GT(wraps, 0) << "the mod branch was exercised";
    }
}

TEST(Sequences, Drand48FollowsTheDocumentedLcg) {
    // erand48: X' = (0x5DEECE66D·X + 0xB) mod 2^48, value X'/2^48; the state
    // starts as srand48(seed): X_0 = seed·2^16 + 0x330E.
    const uint64_t seed = 12345;
    uint64_t x = (seed << 16) | 0x330E;
    Drand48Sequence seq(seed);
    for (int i = 0; i < 10; ++i) {
        x = (0x5DEECE66Dull * x + 0xB) & ((1ull << 48) - 1);
        EXPECT_EQ(seq.next1D(), double(x) * 0x1p-48) << i;
    }
    // And it equals the global drand48 after srand48(seed), without touching it.
    srand48(long(seed));
    Drand48Sequence seq2(seed);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(seq2.next1D(), drand48()) << i;
}

TEST(Sequences, CRandIsRandOverRandMaxPlusOne) {
    std::srand(7);
    std::vector<double> expected;
    for (int i = 0; i < 8; ++i) expected.push_back(double(std::rand()) / (double(RAND_MAX) + 1.0));
    auto seq = makeSequence("rand", 7);  // calls srand(7) again
    for (int i = 0; i < 8; i += 2) {
        Vec2 p = seq->next2D();
        EXPECT_FLOAT_EQ(p.x, float(expected[size_t(i)]));
        EXPECT_FLOAT_EQ(p.y, float(expected[size_t(i) + 1]));
    }
}

TEST(Sequences, SobolUnscrambledMatchesKnownValues) {
    // Direction numbers 0.5, 0.75, 0.625 for bits 0..2; index order, no Gray code.
    const double d0[] = {0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};
    const double d1[] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
    for (uint32_t i = 0; i < 8; ++i) {
        EXPECT_EQ(double(sobolDim0(i)) * 0x1p-32, d0[i]) << i;
        EXPECT_EQ(double(sobolDim1(i)) * 0x1p-32, d1[i]) << i;
    }
}

TEST(Sequences, HaltonCpIsHaltonPlusOffsetModOne) {
    HaltonCpSequence seq(3);
    auto off = seq.offset();
    EXPECT_GE(off[0], 0.0);
    EXPECT_LT(off[0], 1.0);
    EXPECT_NE(off, HaltonCpSequence(4).offset());
    HaltonSequence halton;
    for (int i = 0; i < 50; ++i) {
        Vec2 h = halton.next2D(), p = seq.next2D();
        double ex = std::fmod(double(h.x) + off[0], 1.0), ey = std::fmod(double(h.y) + off[1], 1.0);
        EXPECT_NEAR(double(p.x), ex, 1e-6) << i;
        EXPECT_NEAR(double(p.y), ey, 1e-6) << i;
    }
}

// ---- Owen scrambling --------------------------------------------------------

TEST(OwenScramble, IsNestedEachOutputBitDependsOnlyOnHigherInputBits) {
    // x and y agreeing in their top j bits must map to values agreeing in their
    // top j bits, and a difference at bit j must survive (a bijection per level).
    Rng rng(11);
    for (int t = 0; t < 2000; ++t) {
        uint32_t seed = rng.nextU32(), x = rng.nextU32();
        int j = int(rng.nextBelow(32));
        uint32_t y = x ^ (0x80000000u >> j) ^ (rng.nextU32() & ((0x80000000u >> j) - 1));
        uint32_t sx = owenScramble(x, seed), sy = owenScramble(y, seed);
        uint32_t diff = sx ^ sy;
        ASSERT_EQ(diff >> (31 - j), 1u) << "t " << t << " j " << j;
    }
}

TEST(OwenScramble, SobolKeepsOneHitPerElementaryIntervalForPowerOfTwoPrefixes) {
    // For the first 2^k points and every split a+b = k, each 2^-a × 2^-b box
    // holds exactly one point ((0,k,2)-net); b = 0 / a = 0 are the 1-D strata.
    for (uint64_t seed : {uint64_t(1), uint64_t(2), uint64_t(99)}) {
        for (int k = 0; k <= 10; ++k) {
            SobolOwenSequence seq(seed);
            const uint32_t n = 1u << k;
            std::vector<Vec2> pts(n);
            for (auto& p : pts) p = seq.next2D();
            for (int a = 0; a <= k; ++a) {
                const int b = k - a;
                std::vector<int> hits(n, 0);
                for (Vec2 p : pts) {
                    uint32_t cx = uint32_t(double(p.x) * double(1u << a));
                    uint32_t cy = uint32_t(double(p.y) * double(1u << b));
                    ++hits[(cy << a) | cx];
                }
                for (uint32_t c = 0; c < n; ++c)
                    ASSERT_EQ(hits[c], 1) << "seed " << seed << " k " << k << " a " << a << " cell " << c;
            }
        }
    }
}

TEST(OwenScramble, SobolOwenSequenceIsScrambledSobolWithItsSeeds) {
    SobolOwenSequence seq(5);
    auto s = seq.scrambleSeeds();
    EXPECT_NE(s, SobolOwenSequence(6).scrambleSeeds());
    for (uint32_t i = 0; i < 20; ++i) {
        Vec2 p = seq.next2D();
        EXPECT_EQ(double(p.x), double(owenScramble(sobolDim0(i), s[0]) >> 8) * 0x1p-24);
        EXPECT_EQ(double(p.y), double(owenScramble(sobolDim1(i), s[1]) >> 8) * 0x1p-24);
    }
}

// ---- points of more than two coordinates (operator A draws 6) -------------

TEST(Sequences, HaltonAndHammersleyHigherCoordinatesAreRadicalInversesInTheNextPrimes) {
    HaltonSequence halton;
    float p[6];
    halton.next(p);  // i = 1: Φ_b(1) = 1/b
    const double first[6] = {1 / 2.0, 1 / 3.0, 1 / 5.0, 1 / 7.0, 1 / 11.0, 1 / 13.0};
    for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(p[k], float(first[k])) << k;
    halton.next(p);  // i = 2: Φ_2(2) = 1/4, Φ_b(2) = 2/b otherwise
    const double second[6] = {1 / 4.0, 2 / 3.0, 2 / 5.0, 2 / 7.0, 2 / 11.0, 2 / 13.0};
    for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(p[k], float(second[k])) << k;

    HammersleySequence hammersley(10);
    float q[4];
    hammersley.next(q);  // i = 0
    for (float x : q) EXPECT_EQ(x, 0.0f);
    hammersley.next(q);  // i = 1: (1/m, Φ_2, Φ_3, Φ_5)
    EXPECT_FLOAT_EQ(q[0], 0.1f);
    EXPECT_FLOAT_EQ(q[1], 0.5f);
    EXPECT_FLOAT_EQ(q[2], float(1 / 3.0));
    EXPECT_FLOAT_EQ(q[3], 0.2f);
}

TEST(Sequences, HaltonCpRotatesEveryCoordinate) {
    HaltonCpSequence cp(11);
    HaltonSequence halton;
    // The offsets come from Rng(seed, 0xc9) in coordinate order.
    Rng rng(11, 0xc9);
    double offset[6];
    for (double& o : offset) o = rng.next1Dd();
    float a[6], h[6];
    for (int i = 0; i < 50; ++i) {
        cp.next(a);
        halton.next(h);
        for (int k = 0; k < 6; ++k) {
            double expect = double(h[k]) + offset[k];
            if (expect >= 1) expect -= 1;
            EXPECT_NEAR(a[k], expect, 1e-6) << i << " " << k;
        }
    }
}

TEST(OwenScramble, SobolOwenPaddedPairsAreNetsAndDifferFromTheFirstPair) {
    for (uint64_t seed : {uint64_t(3), uint64_t(8)}) {
        const int k = 8;
        const uint32_t n = 1u << k;
        SobolOwenSequence seq(seed);
        std::vector<std::array<float, 6>> pts(n);
        for (auto& p : pts) seq.next(p);
        for (int pair = 0; pair < 3; ++pair)
            for (int a = 0; a <= k; ++a) {
                std::vector<int> hits(n, 0);
                for (const auto& p : pts) {
                    uint32_t cx = uint32_t(double(p[size_t(2 * pair)]) * double(1u << a));
                    uint32_t cy = uint32_t(double(p[size_t(2 * pair + 1)]) * double(1u << (k - a)));
                    ++hits[(cy << a) | cx];
                }
                for (uint32_t c = 0; c < n; ++c) ASSERT_EQ(hits[c], 1) << "pair " << pair << " a " << a;
            }
        // The shuffle decorrelates the pairs: their coordinates are not the same order.
        int same = 0;
        for (const auto& p : pts) same += (p[0] < 0.5f) == (p[2] < 0.5f);
        EXPECT_GT(same, int(n) / 4);
        EXPECT_LT(same, 3 * int(n) / 4);
    }
}

// A checkpoint's copy: a fresh sequence of the same seed that loads the
// state goes on with the same points, bit for bit (render/checkpoint.h).
TEST(Sequences, EveryNameContinuesFromItsSavedState) {
    for (const std::string& name : sequenceNames()) {
        std::vector<std::array<float, 6>> expected(260);
        {
            auto straight = makeSequence(name, 13);
            for (auto& p : expected) straight->next(p);
        }
        auto first = makeSequence(name, 13);
        std::array<float, 6> p{};
        for (int i = 0; i < 200; ++i) first->next(p);  // past the first epoch of each strata stream (3 x 64 points)
        StateWriter out;
        first->saveState(out);
        first.reset();  // rand() is global
        auto resumed = makeSequence(name, 13);
        StateReader in(out.bytes(), "s.rbck");
        resumed->loadState(in);
        in.expectEnd();
        for (size_t i = 200; i < expected.size(); ++i) {
            resumed->next(p);
            ASSERT_EQ(p, expected[i]) << name << " point " << i;
        }
    }
    StateWriter out;
    makeSequence("halton", 1)->saveState(out);
    StateReader in(out.bytes(), "s.rbck");
    try {
        makeSequence("pcg", 1)->loadState(in);
        FAIL() << "no exception";
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "s.rbck: error: checkpoint field 'name': is sequence \"halton\", this run draws from \"pcg\"");
    }
}

TEST(Sequences, EveryNameStartsAPointOfManyCoordinatesWithItsTwoDimensionalPoint) {
    for (const std::string& name : sequenceNames()) {
        float many[PointSequence::kMaxDimensions];
        makeSequence(name, 7)->next(many);
        Vec2 two = makeSequence(name, 7)->next2D();
        EXPECT_EQ(many[0], two.x) << name;
        EXPECT_EQ(many[1], two.y) << name;
        for (float x : many) EXPECT_TRUE(x >= 0.0f && x < 1.0f) << name;
    }
}

// ---- properties of every sequence -------------------------------------------

TEST(Sequences, EveryNameIsDeterministicForASeedAndInUnitSquare) {
    for (const std::string& name : sequenceNames()) {
        auto a = makeSequence(name, 42);
        std::vector<Vec2> first;
        for (int i = 0; i < 20000; ++i) {
            Vec2 p = a->next2D();
            ASSERT_TRUE(p.x >= 0.0f && p.x < 1.0f && p.y >= 0.0f && p.y < 1.0f) << name << " " << i;
            if (i < 1000) first.push_back(p);
        }
        EXPECT_EQ(a->name(), name);
        auto b = makeSequence(name, 42);  // after a is done: rand() is global
        for (size_t i = 0; i < first.size(); ++i) {
            Vec2 p = b->next2D();
            ASSERT_EQ(p.x, first[i].x) << name << " " << i;
            ASSERT_EQ(p.y, first[i].y) << name << " " << i;
        }
    }
}

TEST(Sequences, SeededNamesDifferBetweenSeeds) {
    for (const char* name : {"pcg", "rand", "drand48", "pin", "sobol-owen", "halton-cp"}) {
        Vec2 p = makeSequence(name, 1)->next2D();
        Vec2 q = makeSequence(name, 2)->next2D();
        EXPECT_TRUE(p.x != q.x || p.y != q.y) << name;
    }
}

TEST(Sequences, MarginalMeansAreOneHalfWithinFiveSigma) {
    // A uniform coordinate has σ = 1/sqrt(12); the mean of N values has
    // σ/sqrt(N) for independent values and less for low-discrepancy ones.
    // 5σ at N = 100000 is 0.0046 (false alarm ≈ 6·10^-7 per check).
    const int n = 100000;
    const double tol = 5.0 / std::sqrt(12.0 * n);
    for (const std::string& name : sequenceNames()) {
        auto seq = makeSequence(name, 3);
        double sx = 0, sy = 0;
        for (int i = 0; i < n; ++i) {
            Vec2 p = seq->next2D();
            sx += double(p.x);
            sy += double(p.y);
        }
        EXPECT_NEAR(sx / n, 0.5, tol) << name;
        EXPECT_NEAR(sy / n, 0.5, tol) << name;
    }
    test::expectResolves({"marginal mean", 0.5, 1.0 / std::sqrt(12.0 * n)}, 5);
}

TEST(Sequences, UnknownNameThrowsInputErrorListingValidNames) {
    try {
        makeSequence("sobbol", 1);
        FAIL() << "no exception";
    } catch (const InputError& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("sobbol"), std::string::npos) << msg;
        for (const std::string& name : sequenceNames()) EXPECT_NE(msg.find(name), std::string::npos) << msg;
    }
    const std::vector<std::string> all = sequenceNames();
    std::set<std::string> names(all.begin(), all.end());
    EXPECT_EQ(names.size(), 9u);
    EXPECT_EQ(sequenceNames().front(), "pcg");
}

TEST(Sequences, ToUnitFloatNeverReturnsOne) {
    EXPECT_LT(toUnitFloat(1.0 - 1e-12), 1.0f);
    EXPECT_LT(toUnitFloat(0x1.fffffffffffffp-1), 1.0f);
    EXPECT_EQ(toUnitFloat(0.5), 0.5f);
}


namespace {
/// The axis stratum of a strata point: fold the lower hemisphere onto the upper.
uint32_t axisStratum(Vec2 p, int side) {
    const double u = p.x < 0.5f ? 2.0 * double(p.x) : 2.0 * (double(p.x) - 0.5);
    return uint32_t(u * side) + uint32_t(side) * uint32_t(double(p.y) * side);
}
}  // namespace

TEST(EpochStrata, EveryEpochOfEveryStreamVisitsEachStratumOnce) {
    const int side = 4, streams = 3, K = side * side, epochs = 5;
    EpochStrataSequence seq(7, side, streams);
    std::vector<std::vector<int>> count(size_t(streams), std::vector<int>(size_t(K), 0));
    for (int e = 0; e < epochs; ++e) {
        for (int i = 0; i < K * streams; ++i) {
            Vec2 p = seq.next2D();
            ASSERT_TRUE(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1);
            ++count[size_t(i % streams)][axisStratum(p, side)];
        }
        for (const auto& c : count)
            for (int k = 0; k < K; ++k) EXPECT_EQ(c[size_t(k)], e + 1) << "stratum " << k << " after epoch " << e;
    }
}

TEST(EpochStrata, SuccessivePointsAreIndependentAndBothEndsOfAnAxisEqual) {
    // Exact pair uniformity means that two successive points share an axis
    // stratum with probability 1/K; a single stream would never (probability 0).
    // n = 800k: the shared stratum's count (n/K = 12500) is then known to ±4.5% at 5σ.
    const int side = 8, K = side * side, n = 800000;
    EpochStrataSequence seq(11, side, 3);
    Vec2 prev = seq.next2D();
    int same = 0, lower = 0;
    for (int i = 0; i < n; ++i) {
        Vec2 p = seq.next2D();
        same += axisStratum(p, side) == axisStratum(prev, side);
        lower += p.x >= 0.5f;
        prev = p;
    }
    const double q = 1.0 / K, sdSame = std::sqrt(n * q * (1 - q)), sdHalf = std::sqrt(n * 0.25);
    EXPECT_NEAR(double(same), n * q, 5 * sdSame);
    EXPECT_GT(double(same), n * q - 5 * sdSame);  // 0 (one stream) is 113 sd away
    EXPECT_NEAR(double(lower), n * 0.5, 5 * sdHalf);
    test::expectResolves({"successive points in one stratum", n * q, sdSame}, 5);
    test::expectResolves({"lower hemisphere", n * 0.5, sdHalf}, 5);
    EpochStrataSequence single(11, side, 1);
    prev = single.next2D();
    int sameSingle = 0;
    for (int i = 0; i < K * 10; ++i) {
        Vec2 p = single.next2D();
        // Within an epoch a stream never repeats a stratum; only across an epoch boundary it may.
        if ((i + 1) % K != 0) sameSingle += axisStratum(p, side) == axisStratum(prev, side);
        prev = p;
    }
    EXPECT_EQ(sameSingle, 0);
}

}  // namespace rb
