// The runtime's view of a database (docs/database.md): A and B at any heel and omega inside the
// table of one condition, interpolated monotone cubic in heel (Fritsch and Butland's slopes: no
// overshoot between heel nodes) and cubic in omega (Hermite with the three-point slopes: third
// order on smooth data), nodes reproduced exactly. Outside the table: an error, or (Outside::kClamp)
// the nearest edge with a warning printed once.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "breach/core/dof.h"

namespace breach::database {

class HydroTable {
 public:
  enum class Outside { kError, kClamp };
  // From values on the grid: a[h][w] and b[h][w] the 6 x 6 matrices at heel_rad[h], omega[w]
  // (both increasing, at least two nodes each). InputError for grids that do not fit.
  HydroTable(std::vector<double> heel_rad, std::vector<double> omega_rad_s, const std::vector<std::vector<core::Matrix66>>& a,
             const std::vector<std::vector<core::Matrix66>>& b, Outside outside = Outside::kError);
  // One condition of a database file (its name as in the file's condition names). InputError
  // naming the file and what is missing (a variable, the condition).
  static HydroTable Read(const std::string& path, const std::string& condition, Outside outside = Outside::kError);

  // A and B at (heel, omega); InputError outside the table unless clamping.
  void AddedMassDamping(double heel_rad, double omega_rad_s, core::Matrix66& a, core::Matrix66& b) const;

  const std::vector<double>& heel_rad() const { return heel_; }
  // The three-point slope at an omega node: weights of nodes first .. first + 2.
  struct SlopeRule {
    std::size_t first = 0;
    std::array<double, 3> w{};
  };
  const std::vector<double>& omega_rad_s() const { return omega_; }

 private:
  std::vector<double> heel_, omega_;
  // Per (heel node, omega node): 72 values (A then B, column-major 6 x 6), and their heel slopes.
  std::vector<double> values_, heel_slopes_, cells_;
  std::vector<SlopeRule> omega_slopes_;
  Outside outside_;
  mutable bool warned_ = false;
};

}  // namespace breach::database
