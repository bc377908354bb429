#pragma once
// Statistics that the statistical tests share: every tolerance in them is a
// number of standard errors of an estimate made from the test's own samples.

#include <cmath>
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

}  // namespace rb::test
