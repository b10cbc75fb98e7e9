// Observed orders of convergence, computed one way in every test (MFEM's ConvergenceStudy rate):
// with errors e_h and e_{h/r} at successive refinements by the ratio r,
//   p = log(|e_h| / |e_{h/r}|) / log(r).
#pragma once

#include <cmath>
#include <vector>

namespace breach::test {

inline double ObservedOrder(double error_coarse, double error_fine, double ratio = 2.0) {
  return std::log(std::abs(error_coarse) / std::abs(error_fine)) / std::log(ratio);
}

// One order per successive pair of errors (h, h/r, h/r^2, ...).
inline std::vector<double> ObservedOrders(const std::vector<double>& errors, double ratio = 2.0) {
  std::vector<double> p;
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) p.push_back(ObservedOrder(errors[i], errors[i + 1], ratio));
  return p;
}

// Without the exact answer, from three solutions at h, h/r, h/r^2:
//   p = log(|f_h - f_{h/r}| / |f_{h/r} - f_{h/r^2}|) / log(r).
inline double ObservedOrderOfSolutions(double f_coarse, double f_medium, double f_fine, double ratio = 2.0) {
  return ObservedOrder(f_coarse - f_medium, f_medium - f_fine, ratio);
}

}  // namespace breach::test
