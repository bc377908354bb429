#pragma once
// Statistics that the statistical tests share: every tolerance in them is a
// number of standard errors of an estimate made from the test's own samples,
// and every test states its power the one way below (docs/reliability.md,
// "Test power").

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace rb::test {

/// Mean and standard error of the mean of independent values.
struct MeanAndError {
    double mean = 0, stdError = 0;
};

/// Sample mean and s/√n, with the (n-1) sample variance; needs n ≥ 2.
inline MeanAndError meanAndError(const std::vector<double>& v) {
    double n = double(v.size()), sum = 0, sum2 = 0;
    for (double x : v) sum += x;
    double mean = sum / n;
    for (double x : v) sum2 += (x - mean) * (x - mean);
    return {mean, std::sqrt(sum2 / (n - 1) / n)};
}

/// The widest relative bias a statistical test may let through on a quantity
/// it is named after (issue 17): a test whose criterion cannot see a 5% error
/// passes for wrong code.
inline constexpr double kPowerLimit = 0.05;

/// One comparison of a test: what it compares (a wall, a block, a channel),
/// the value it is compared against (the analytic answer, or the other
/// method's mean) and the standard error of the comparison (of the difference,
/// when both sides are estimates).
struct Comparison {
    std::string name;
    double reference = 0, stdError = 0;
};

/// The smallest relative bias a comparison resolves: a bias of this fraction
/// of the reference moves the estimate by `sigmas` standard errors, where the
/// test's criterion fails it.
inline double resolvedBias(const Comparison& c, double sigmas) { return sigmas * c.stdError / std::fabs(c.reference); }

/// The comparison of `all` that resolves the least (the test's weakest wall,
/// block or channel), leaving out those whose |reference| is below `floor`:
/// parts too dark to be meant, by a stated physical rule (say, walls under 1%
/// of the image mean), never by name. Its name says how many it was chosen from.
inline Comparison weakest(const std::vector<Comparison>& all, double floor = 0) {
    Comparison worst;
    double widest = -1;
    int counted = 0;
    for (const Comparison& c : all) {
        if (!(std::fabs(c.reference) >= floor) || c.reference == 0) continue;
        ++counted;
        const double r = resolvedBias(c, 1);
        if (!(r <= widest)) widest = r, worst = c;
    }
    worst.name += " (the weakest of " + std::to_string(counted) + ")";
    return worst;
}

/// The power statement of a test, once per quantity it is named after: prints
/// "NAME: resolves ±X% at kσ (reference R, standard error S)", expects X to be
/// at most kPowerLimit, without exception, and returns X (as a fraction). `sigmas` is the multiple of
/// the standard error at which the test's own criterion fails.
inline double expectResolves(const Comparison& c, double sigmas) {
    const double x = resolvedBias(c, sigmas);
    std::printf("  %s: resolves ±%.2f%% at %gσ (reference %.6g, standard error %.3g)\n", c.name.c_str(), 100 * x,
                sigmas, c.reference, c.stdError);
    EXPECT_LE(x, kPowerLimit) << c.name << ": the test cannot see a bias of " << 100 * kPowerLimit << "%";
    return x;
}

}  // namespace rb::test
