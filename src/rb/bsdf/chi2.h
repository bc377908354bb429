#pragma once
// Test helper: Pearson χ² goodness of fit with low-count pooling, as in pbrt-v4's
// BSDF tests and Mitsuba 3's chi2 module. No external dependencies.

#include <vector>

namespace rb::test {

/// Regularized upper incomplete gamma Q(a, x) = Γ(a, x)/Γ(a) [Numerical Recipes
/// §6.2: series for x < a+1, Lentz continued fraction otherwise].
double gammaQ(double a, double x);

/// Survival function of the χ² distribution: P(X ≥ x) for `dof` degrees of freedom.
inline double chi2Survival(double x, double dof) { return gammaQ(0.5 * dof, 0.5 * x); }

struct Chi2Result {
    double statistic = 0;
    int dof = 0;
    double pValue = 1;
    int pooledCells = 0;  ///< cells merged into pools because expected < minExpected
};

/// χ² test of observed counts against expected counts (same total up to the
/// quadrature error). Cells with expected < minExpected are pooled, smallest
/// first, until each pool reaches minExpected. An observed count in a cell
/// whose expectation is zero gives p = 0.
Chi2Result chi2Test(const std::vector<double>& observed, const std::vector<double>& expected,
                    double minExpected = 5.0);

/// Šidák-corrected per-test significance for an overall level alpha over n tests.
double sidak(double alpha, int n);

}  // namespace rb::test
