// Gauss-Legendre rules on [0, 1], computed once per size (Newton iteration on P_N from
// Chebyshev-like starting points; nodes and weights to round-off).
#pragma once

#include <array>
#include <cmath>
#include <numbers>

namespace breach::bem {

template <int N>
struct GaussRule {
  std::array<double, N> x{}, w{};
  GaussRule() {
    for (int i = 0; i < N; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (N + 0.5)), pp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p1 = 1.0, p2 = 0.0;
        for (int j = 1; j <= N; ++j) {
          const double p3 = p2;
          p2 = p1;
          p1 = ((2.0 * j - 1.0) * z * p2 - (j - 1.0) * p3) / j;
        }
        pp = N * (z * p1 - p2) / (z * z - 1.0);
        const double dz = p1 / pp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[static_cast<std::size_t>(i)] = 0.5 * (1.0 - z);
      w[static_cast<std::size_t>(i)] = 1.0 / ((1.0 - z * z) * pp * pp);
    }
  }
};

template <int N>
const GaussRule<N>& GaussLegendre01() {
  static const GaussRule<N> rule;
  return rule;
}

}  // namespace breach::bem
