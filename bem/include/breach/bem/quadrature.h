// Gauss-Legendre rules on [0, 1] of a size fixed at compile time, computed once per size
// (core::GaussLegendre01).
#pragma once

#include <array>
#include <cstddef>

#include "breach/core/quadrature.h"

namespace breach::bem {

template <int N>
struct GaussRule {
  std::array<double, N> x{}, w{};
  GaussRule() {
    const core::GaussLegendreRule r = core::GaussLegendre01(N);
    for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) x[i] = r.x[i], w[i] = r.w[i];
  }
};

template <int N>
const GaussRule<N>& GaussLegendre01() {
  static const GaussRule<N> rule;
  return rule;
}

}  // namespace breach::bem
