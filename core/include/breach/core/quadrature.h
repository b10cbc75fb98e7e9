// Gauss-Legendre rules on [0, 1] of any size (Newton iteration on P_N from Chebyshev-like
// starting points; nodes and weights to round-off).
#pragma once

#include <vector>

namespace breach::core {

struct GaussLegendreRule {
  std::vector<double> x, w;  // nodes in (0, 1), ascending from 1 down; weights summing to 1
};

// n >= 1 points, exact for polynomials of degree 2 n - 1.
GaussLegendreRule GaussLegendre01(int n);

}  // namespace breach::core
