#include "rb/bsdf/chi2.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rb::test {
namespace {

// Q(1, x) = e^-x and Q(1/2, x) = erfc(√x) in closed form; both branches of
// gammaQ (series below a+1, continued fraction above) are exercised.
TEST(Chi2Helper, IncompleteGammaMatchesClosedForms) {
    for (double x : {0.01, 0.5, 1.5, 3.0, 10.0, 40.0}) {
        EXPECT_NEAR(gammaQ(1.0, x), std::exp(-x), 1e-12 + 1e-10 * std::exp(-x)) << x;
        EXPECT_NEAR(gammaQ(0.5, x), std::erfc(std::sqrt(x)), 1e-12 + 1e-10 * std::erfc(std::sqrt(x))) << x;
    }
}

// Textbook critical values: χ²(1) at 0.05 is 3.841; χ²(10) at 0.01 is 23.209.
TEST(Chi2Helper, SurvivalFunctionMatchesTables) {
    EXPECT_NEAR(chi2Survival(3.841459, 1), 0.05, 1e-6);
    EXPECT_NEAR(chi2Survival(23.209251, 10), 0.01, 1e-6);
    // Large dof: mean dof, variance 2 dof, so the mean sits close to the median.
    EXPECT_NEAR(chi2Survival(1600, 1600), 0.5, 0.01);
}

TEST(Chi2Helper, PoolsLowExpectedCellsAndRejectsImpossibleCounts) {
    std::vector<double> expected = {100, 100, 1, 1, 1, 1, 1}, observed = {100, 100, 1, 1, 1, 1, 1};
    Chi2Result r = chi2Test(observed, expected);
    EXPECT_EQ(r.pooledCells, 5);
    EXPECT_EQ(r.dof, 2);  // 2 cells + 1 pool, minus 1
    EXPECT_NEAR(r.statistic, 0.0, 1e-12);
    observed[0] = 150;
    observed[1] = 50;
    EXPECT_LT(chi2Test(observed, expected).pValue, 1e-6);
    EXPECT_EQ(chi2Test({1, 10}, {0, 11}).pValue, 0.0);
    EXPECT_NEAR(sidak(0.01, 1), 0.01, 1e-15);
    EXPECT_LT(sidak(0.01, 21), 0.01 / 20);
}

}  // namespace
}  // namespace rb::test
