#pragma once
// Test helper: Gauss-Legendre nodes and weights on [-1, 1].

#include <vector>

namespace rb::test {

struct GaussLegendre {
    std::vector<double> nodes, weights;
};

/// n-point rule, exact for polynomials of degree 2n-1 (Newton on P_n).
GaussLegendre gaussLegendre(int n);

}  // namespace rb::test
