#include "rb/bsdf/chi2.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace rb::test {

namespace {
double sq(double x) { return x * x; }
}  // namespace

double gammaQ(double a, double x) {
    if (x <= 0) return 1.0;
    double lnPrefix = -x + a * std::log(x) - std::lgamma(a);
    if (x < a + 1.0) {
        // Series for P(a, x); Q = 1 - P.
        double term = 1.0 / a, sum = term;
        for (int n = 1; n < 10000; ++n) {
            term *= x / (a + n);
            sum += term;
            if (std::fabs(term) < std::fabs(sum) * 1e-15) break;
        }
        return std::max(0.0, 1.0 - sum * std::exp(lnPrefix));
    }
    // Continued fraction for Q(a, x), modified Lentz.
    const double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::fabs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::fabs(c) < tiny) c = tiny;
        d = 1.0 / d;
        double delta = d * c;
        h *= delta;
        if (std::fabs(delta - 1.0) < 1e-15) break;
    }
    return std::exp(lnPrefix) * h;
}

Chi2Result chi2Test(const std::vector<double>& observed, const std::vector<double>& expected,
                    double minExpected) {
    std::vector<size_t> order(expected.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });

    Chi2Result r;
    double poolObs = 0, poolExp = 0;
    int cells = 0;
    for (size_t idx : order) {
        double e = expected[idx], o = observed[idx];
        if (e <= 0) {
            if (o > 0) {
                r.pValue = 0;
                r.statistic = std::numeric_limits<double>::infinity();
                return r;
            }
            continue;
        }
        if (e < minExpected) {
            poolObs += o;
            poolExp += e;
            ++r.pooledCells;
            if (poolExp >= minExpected) {
                r.statistic += sq(poolObs - poolExp) / poolExp;
                ++cells;
                poolObs = poolExp = 0;
            }
            continue;
        }
        r.statistic += sq(o - e) / e;
        ++cells;
    }
    if (poolExp > 0) {
        // Leftover pool below the threshold: keep it rather than drop samples.
        r.statistic += sq(poolObs - poolExp) / poolExp;
        ++cells;
    }
    r.dof = std::max(cells - 1, 1);
    r.pValue = chi2Survival(r.statistic, r.dof);
    return r;
}

double sidak(double alpha, int n) { return 1.0 - std::pow(1.0 - alpha, 1.0 / n); }

}  // namespace rb::test
