#include "breach/bem/sanity.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "breach/core/dof.h"

namespace breach::bem {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// Rotations times L, moments divided by L: every DOF in the units of a translation.
Vector6 UnitScale(double length_m) {
  Vector6 s;
  s << 1.0, 1.0, 1.0, 1.0 / length_m, 1.0 / length_m, 1.0 / length_m;
  return s;
}

// Per-DOF normalisers: |M_jj|, floored at 1e-3 of the largest (0 when all vanish).
Vector6 Diagonal(const core::Matrix66& m) {
  Vector6 d = m.diagonal().cwiseAbs();
  const double floor = 1e-3 * d.maxCoeff();
  return d.cwiseMax(floor);
}

double Asymmetry(const core::Matrix66& m, const Vector6& d) {
  double worst = 0.0;
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      if (d[i] > 0.0 && d[j] > 0.0) worst = std::max(worst, std::abs(m(i, j) - m(j, i)) / std::sqrt(d[i] * d[j]));
  return worst;
}

std::string Figure(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string DofName(int j) { return std::string(core::kDofNames[static_cast<std::size_t>(j)]); }

}  // namespace

SanityFigures JudgeResult(const FrequencyResult& r, double length_m, const SanityTolerances& tol) {
  SanityFigures f;
  const Vector6 s = UnitScale(length_m > 0.0 && std::isfinite(length_m) ? length_m : 1.0);
  const core::Matrix66 a = s.asDiagonal() * r.added_mass * s.asDiagonal();
  const core::Matrix66 b = s.asDiagonal() * r.damping * s.asDiagonal();
  const core::Matrix66 bff = s.asDiagonal() * r.damping_far_field * s.asDiagonal();
  const Vector6 da = Diagonal(a);
  // B's normaliser: its own diagonal or the far field's, whichever is larger (a B_jj that is
  // wrongly near zero must not make its own error small).
  Vector6 db = b.diagonal().cwiseAbs().cwiseMax(bff.diagonal().cwiseAbs());
  db = db.cwiseMax(1e-3 * db.maxCoeff());
  f.added_mass_asymmetry = Asymmetry(a, da);
  f.damping_asymmetry = Asymmetry(b, db);
  if (db.maxCoeff() > 0.0) {
    const Vector6 inv = db.cwiseSqrt().cwiseInverse();
    const core::Matrix66 bn = inv.asDiagonal() * (0.5 * (b + b.transpose())) * inv.asDiagonal();
    f.damping_min_eigenvalue = Eigen::SelfAdjointEigenSolver<core::Matrix66>(bn, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
    for (int j = 0; j < 6; ++j) {
      const double e = std::abs(b(j, j) - bff(j, j)) / db[j];
      if (e > f.energy_error) {
        f.energy_error = e;
        f.energy_dof = j;
      }
    }
  }
  Vector6 peak = r.haskind_peak.cwiseProduct(s);
  peak = peak.cwiseMax(1e-3 * peak.maxCoeff());
  for (int j = 0; j < 6; ++j) {
    if (!(peak[j] > 0.0)) continue;
    for (Eigen::Index h = 0; h < r.excitation.cols() && h < r.haskind.cols(); ++h) {
      const double e = std::abs(r.haskind(j, h) - r.excitation(j, h)) * s[j] / peak[j];
      if (e > f.haskind_error) {
        f.haskind_error = e;
        f.haskind_dof = j;
      }
    }
  }
  auto percent = [](double v) { return Figure(100.0 * v) + " %"; };
  if (f.added_mass_asymmetry > tol.symmetry)
    f.failures.push_back("A is not symmetric: off-diagonal pairs differ by " + percent(f.added_mass_asymmetry) +
                         " of their diagonals (tolerance " + percent(tol.symmetry) + ")");
  if (f.damping_asymmetry > tol.symmetry)
    f.failures.push_back("B is not symmetric: off-diagonal pairs differ by " + percent(f.damping_asymmetry) +
                         " of their diagonals (tolerance " + percent(tol.symmetry) + ")");
  if (f.damping_min_eigenvalue < -tol.definiteness) {
    std::string negative;
    for (int j = 0; j < 6; ++j)
      if (b(j, j) < -tol.definiteness * db[j]) negative += (negative.empty() ? "" : ", ") + ("B" + std::to_string(11 * (j + 1)));
    f.failures.push_back("B is not positive semi-definite (normalised eigenvalue " + Figure(f.damping_min_eigenvalue) +
                         (negative.empty() ? std::string(")") : "; negative " + negative + ")") +
                         ": the body would take energy from a calm sea");
  }
  if (f.energy_error > tol.energy)
    f.failures.push_back("the radiated-energy balance fails in " + DofName(f.energy_dof) + ": B from the pressure and from the waves radiated to infinity differ by " +
                         percent(f.energy_error) + " (tolerance " + percent(tol.energy) + ")");
  if (f.haskind_error > tol.haskind)
    f.failures.push_back("Haskind's and the direct excitation differ in " + DofName(f.haskind_dof) + " by " + percent(f.haskind_error) +
                         " of its peak (tolerance " + percent(tol.haskind) + ")");
  return f;
}

}  // namespace breach::bem
