// The sanity figures every result carries (bem/sanity.h): the far-field damping of Newman's
// relation against the pressure-integrated one (a conservation law: the energy the body radiates
// leaves through a circle at infinity), reciprocity, and the figures failing where they must.
#include <catch2/catch.hpp>
#include <cmath>

#include "breach/bem/sanity.h"
#include "breach/bem/solver.h"
#include "breach/meshtool/generate.h"

using namespace breach;

namespace {

// max_ij |B_ij - B_far,ij| / sqrt(d_i d_j) with rotations scaled by the body length, d the
// larger diagonal (floored at 1e-3 of the largest): every entry, couplings included.
double FarFieldMismatch(const bem::FrequencyResult& r, double length) {
  Eigen::Matrix<double, 6, 1> s;
  s << 1, 1, 1, 1 / length, 1 / length, 1 / length;
  const core::Matrix66 b = s.asDiagonal() * r.damping * s.asDiagonal();
  const core::Matrix66 f = s.asDiagonal() * r.damping_far_field * s.asDiagonal();
  Eigen::Matrix<double, 6, 1> d = b.diagonal().cwiseAbs().cwiseMax(f.diagonal().cwiseAbs());
  d = d.cwiseMax(1e-3 * d.maxCoeff());
  double worst = 0.0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) worst = std::max(worst, std::abs(b(i, j) - f(i, j)) / std::sqrt(d[i] * d[j]));
  return worst;
}

bem::BemOptions Options(double depth = std::numeric_limits<double>::infinity()) {
  bem::BemOptions o;
  o.headings_rad = {0.0, 0.7, 2.0};
  o.reference_point_m = core::Vec3(0.3, -0.2, 0.1);  // off the axis: surge-pitch, sway-roll, yaw couplings
  o.depth_m = depth;
  return o;
}

}  // namespace

TEST_CASE("Newman's far-field damping equals the pressure-integrated damping, couplings included, deep and finite depth",
          "[verification][bem]") {
  // Hemisphere R = 1 below its first irregular frequency (kR < 2). The two damping matrices come
  // from different integrals (the pressure of the radiation potentials on the hull; the Haskind
  // excitation of every heading at infinity), so they agree only as far as the mesh resolves the
  // flow: 1 % at 12 x 48 panels (measured 0.3 % here), and the mismatch falls with refinement.
  const auto fine = meshtool::GenerateHemisphere(1.0, 12, 48, false);
  for (double depth : {std::numeric_limits<double>::infinity(), 1.5}) {
    const bem::BemSolver solver(fine, Options(depth));
    for (double omega : {1.0, 2.0, 3.0, 4.0}) {
      const bem::FrequencyResult r = solver.Solve(omega);
      INFO("depth " << depth << " m, omega " << omega << " rad/s");
      CHECK(FarFieldMismatch(r, solver.length_scale_m()) < 0.01);
      const bem::SanityFigures s = bem::JudgeResult(r, solver.length_scale_m());
      CHECK(s.ok());
      CHECK(s.damping_min_eigenvalue > -1e-6);
      CHECK(s.added_mass_asymmetry < 1e-3);
      CHECK(s.haskind_error < 0.01);
    }
  }
  // Refinement: at kR = 1.63 the mismatch falls at least threefold per halving of the panel size
  // (a second-order scheme: fourfold).
  const double coarse = [] {
    const bem::BemSolver s(meshtool::GenerateHemisphere(1.0, 6, 24, false), Options());
    return FarFieldMismatch(s.Solve(4.0), s.length_scale_m());
  }();
  const bem::BemSolver s(fine, Options());
  const double refined = FarFieldMismatch(s.Solve(4.0), s.length_scale_m());
  INFO("mismatch 6 x 24: " << coarse << ", 12 x 48: " << refined);
  CHECK(refined < coarse / 3.0);
}

TEST_CASE("The sanity figures flag a result that breaks reciprocity, definiteness, the energy balance or Haskind",
          "[unit][bem]") {
  const bem::BemSolver solver(meshtool::GenerateHemisphere(1.0, 8, 32, false), Options());
  const bem::FrequencyResult good = solver.Solve(2.0);
  const double l = solver.length_scale_m();
  REQUIRE(bem::JudgeResult(good, l).ok());
  auto mentions = [](const bem::SanityFigures& s, const std::string& text) {
    for (const auto& f : s.failures)
      if (f.find(text) != std::string::npos) return true;
    return false;
  };
  {  // negative roll damping, as the reshaped hull gave (issue 22): definiteness and the energy balance
    bem::FrequencyResult r = good;
    r.damping(3, 3) = -r.damping(3, 3);
    const auto s = bem::JudgeResult(r, l);
    CHECK_FALSE(s.ok());
    CHECK(s.damping_min_eigenvalue < -0.5);
    CHECK(mentions(s, "negative B44"));
    CHECK(mentions(s, "energy balance fails in roll"));
  }
  {  // A_15 != A_51 by 5 % of the diagonals
    bem::FrequencyResult r = good;
    r.added_mass(0, 4) += 0.05 * std::sqrt(std::abs(r.added_mass(0, 0) * r.added_mass(4, 4)));
    const auto s = bem::JudgeResult(r, l);
    CHECK(s.added_mass_asymmetry == Approx(0.05).epsilon(0.05));
    CHECK(mentions(s, "A is not symmetric"));
  }
  {  // a direct excitation 5 % off in heave at one heading
    bem::FrequencyResult r = good;
    r.excitation(2, 1) *= 1.05;
    const auto s = bem::JudgeResult(r, l);
    CHECK(s.haskind_dof == 2);
    CHECK(mentions(s, "Haskind's and the direct excitation differ in heave"));
  }
  // A mesh that does not resolve the flow: 3 x 12 panels at kR = 1.8, below the first irregular
  // frequency, fails the energy balance.
  const bem::BemSolver coarse(meshtool::GenerateHemisphere(1.0, 3, 12, false), Options());
  const auto s = bem::JudgeResult(coarse.Solve(std::sqrt(1.8 * 9.80665)), coarse.length_scale_m());
  INFO("energy error " << s.energy_error << ", Haskind error " << s.haskind_error);
  CHECK(mentions(s, "energy balance fails"));
}
