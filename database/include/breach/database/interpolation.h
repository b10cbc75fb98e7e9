// The runtime's view of a database (docs/database.md): A and B (HydroTable), X and the RAOs
// (ExcitationTable) at any heel and omega inside the table of one condition, interpolated
// monotone cubic in heel (Fritsch and Butland's slopes: no overshoot between heel nodes) and cubic
// in omega (Hermite with the three-point slopes: third order on smooth data), nodes reproduced
// exactly. Outside the table: an error, or (Outside::kClamp) the nearest edge with a warning
// printed once.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "breach/core/dof.h"

namespace breach::database {

enum class Outside { kError, kClamp };

// n values per (heel, omega) node, interpolated as above; the engine of both tables.
class HeelOmegaGrid {
 public:
  // values[(h * omega.size() + w) * n + k]; both axes increasing, at least two frequencies.
  HeelOmegaGrid(std::vector<double> heel_rad, std::vector<double> omega_rad_s, std::size_t n, const std::vector<double>& values, Outside outside);
  // out[0 .. n): the values at (heel, omega); InputError outside the table unless clamping.
  void Evaluate(double heel_rad, double omega_rad_s, double* out) const;
  const std::vector<double>& heel_rad() const { return heel_; }
  const std::vector<double>& omega_rad_s() const { return omega_; }
  std::size_t size() const { return n_; }
  // What the second axis is, for the messages ("omega", "rad/s" unless told).
  void NameSecondAxis(std::string what, std::string unit) {
    second_what_ = std::move(what);
    second_unit_ = std::move(unit);
  }
  // The three-point slope at an omega node: weights of nodes first .. first + 2.
  struct SlopeRule {
    std::size_t first = 0;
    std::array<double, 3> w{};
  };

 private:
  std::vector<double> heel_, omega_;
  std::size_t n_ = 0;
  // Per (heel node, omega node): n values and their heel slopes; per heel cell and omega node the
  // values and slopes of both ends side by side (a query reads four contiguous blocks).
  std::vector<double> values_, heel_slopes_, cells_;
  std::vector<SlopeRule> omega_slopes_;
  Outside outside_;
  std::string second_what_ = "omega", second_unit_ = "rad/s";
  mutable bool warned_ = false;
};

class HydroTable {
 public:
  using Outside = database::Outside;
  // From values on the grid: a[h][w] and b[h][w] the 6 x 6 matrices at heel_rad[h], omega[w]
  // (both increasing, at least two nodes each). InputError for grids that do not fit.
  HydroTable(std::vector<double> heel_rad, std::vector<double> omega_rad_s, const std::vector<std::vector<core::Matrix66>>& a,
             const std::vector<std::vector<core::Matrix66>>& b, Outside outside = Outside::kError);
  // One condition of a database file (its name as in the file's condition names). InputError
  // naming the file and what is missing (a variable, the condition).
  static HydroTable Read(const std::string& path, const std::string& condition, Outside outside = Outside::kError);

  // A and B at (heel, omega); InputError outside the table unless clamping.
  void AddedMassDamping(double heel_rad, double omega_rad_s, core::Matrix66& a, core::Matrix66& b) const;

  const std::vector<double>& heel_rad() const { return grid_.heel_rad(); }
  const std::vector<double>& omega_rad_s() const { return grid_.omega_rad_s(); }

 private:
  HeelOmegaGrid grid_;  // 72 values per node: A then B, column-major 6 x 6
};

// The excitation force and (when the file has them) the motion RAOs at the database's headings.
class ExcitationTable {
 public:
  // x[h][w], rao[h][w] (rao empty: none): 6 x headings, complex, at heel_rad[h], omega[w].
  ExcitationTable(std::vector<double> heel_rad, std::vector<double> omega_rad_s, std::vector<double> headings_rad,
                  const std::vector<std::vector<core::Matrix6Xcd>>& x, const std::vector<std::vector<core::Matrix6Xcd>>& rao,
                  Outside outside = Outside::kError);
  static ExcitationTable Read(const std::string& path, const std::string& condition, Outside outside = Outside::kError);
  // X (N/m, N m/m) and, when held and `rao` is given, the RAOs (m/m, rad/m) at (heel, omega) for
  // every stored heading. InputError outside the table unless clamping.
  void At(double heel_rad, double omega_rad_s, core::Matrix6Xcd& x, core::Matrix6Xcd* rao = nullptr) const;
  bool has_rao() const { return has_rao_; }
  const std::vector<double>& headings_rad() const { return headings_; }
  const std::vector<double>& heel_rad() const { return grid_.heel_rad(); }
  const std::vector<double>& omega_rad_s() const { return grid_.omega_rad_s(); }

 private:
  std::vector<double> headings_;
  bool has_rao_ = false;
  HeelOmegaGrid grid_;  // per node: re, im of X (6 x headings, column-major), then of the RAOs
};

// The radiation impulse response K(t) of one condition at any heel inside the table: monotone cubic
// in heel at each stored time, cubic between the times (the same engine, time as its second
// axis). The state-space realisations are not interpolated (two realisations of nearby K share no
// basis): the runtime refits one from the interpolated K, or takes a heel node's.
class IrfTable {
 public:
  IrfTable(std::vector<double> heel_rad, std::vector<double> t_s, const std::vector<std::vector<core::Matrix66>>& k, Outside outside = Outside::kError);
  // InputError naming the file for a database without K(t), or a condition not in it.
  static IrfTable Read(const std::string& path, const std::string& condition, Outside outside = Outside::kError);
  core::Matrix66 At(double heel_rad, double t_s) const;
  // K at every stored time for this heel (what CumminsModel::irf takes, step t_s()[1]).
  std::vector<core::Matrix66> Samples(double heel_rad) const;
  const std::vector<double>& t_s() const { return grid_.omega_rad_s(); }
  const std::vector<double>& heel_rad() const { return grid_.heel_rad(); }

 private:
  HeelOmegaGrid grid_;  // 36 values per node, column-major K
};

}  // namespace breach::database

