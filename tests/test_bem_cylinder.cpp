// The heaving truncated cylinder, a body with sharp edges, against its exact solution by matched
// eigenfunction expansions (analytic_cylinder.cpp, independent of bem/): the panel method converges
// to it at the observed order asserted here, in finite depth (WAMIT test03's body) and in deep
// water (test01's body). The same comparison measures the reference codes' own mesh error.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "analytic_cylinder.h"
#include "breach/bem/solver.h"
#include "breach/core/units.h"
#include "breach/meshtool/generate.h"
#include "test_util.h"
#include "wamit_out.h"

using namespace breach;

namespace {

const std::string kData = BREACH_TEST_DATA_DIR;
constexpr double kG = 9.80665;

// The eigenfunction solution with 100, 200 and 400 modes, extrapolated in the mode count at its
// observed order (the differences shrink 3-4 fold per doubling: the bottom edge's singularity).
// x3: the heave exciting force per metre of wave amplitude from the damping by the Haskind-Newman
// relation of an axisymmetric body, B33 = k |X3|^2 / (4 rho g c_g) (rho = 1).
struct Exact {
  double a = 0.0, b = 0.0, a_spread = 0.0, b_spread = 0.0;  // spread: |extrapolated - 400 modes|
  double x3 = 0.0;
};
Exact ExactHeave(double radius, double draft, double depth, double omega) {
  std::vector<test::CylinderHeave> v;
  for (int n : {100, 200, 400}) v.push_back(test::TruncatedCylinderHeave(radius, draft, depth, omega, kG, 1.0, n));
  auto extrapolate = [](double x1, double x2, double x4) {
    const double r = (x1 - x2) / (x2 - x4);  // > 1 when converging
    return x4 - (x2 - x4) / (r - 1.0);
  };
  Exact e;
  e.a = extrapolate(v[0].added_mass, v[1].added_mass, v[2].added_mass);
  e.b = extrapolate(v[0].damping, v[1].damping, v[2].damping);
  e.a_spread = std::abs(e.a - v[2].added_mass);
  e.b_spread = std::abs(e.b - v[2].damping);
  e.x3 = std::sqrt(4.0 * kG * v[2].group_velocity * e.b / v[2].wavenumber);
  return e;
}

// The wetted surface of a cylinder of radius 1 and draft T: n_theta around (a multiple of 4: both
// planes of symmetry), n_z rows on the side, n_r rings on the bottom.
core::Mesh Cylinder(double draft, int n_theta, int n_z, int n_r) {
  return meshtool::GenerateCylinder(1.0, -draft, 0.0, n_theta, n_z, n_r, true);
}

}  // namespace

TEST_CASE("Truncated cylinder, exact heave: energy flux = bottom pressure, mode convergence", "[verification][bem]") {
  // Two outputs of the matching computed from different unknowns: the damping from the pressure on
  // the bottom (interior coefficients) and from the outgoing wave's energy flux (the propagating
  // exterior coefficient). They agree to round-off when the matching is right.
  for (double depth : {7.14, 3.0, 20.0})
    for (double omega : {0.8, 2.2, 3.8}) {
      INFO("depth " << depth << " omega " << omega);
      const auto r = test::TruncatedCylinderHeave(1.0, 1.0, depth, omega, kG, 1.0, 100);
      CHECK(r.damping > 0.0);
      CHECK(std::abs(r.damping_energy_flux / r.damping - 1.0) < 1e-9);
      // Extrapolated in the mode count to 2e-4 where the gap under the body is a few radii, 2e-3 at
      // 20 radii (the panel-method comparisons below are at the 1e-2 level).
      const Exact e = ExactHeave(1.0, 1.0, depth, omega);
      const double tol = depth > 10.0 ? 2e-3 : 2e-4;
      CHECK(e.a_spread < tol * e.a);
      CHECK(e.b_spread < tol * e.b);
    }
  // Deep water is reached at k h = 20 (test01's body at K = 1: h = 20 and 30 agree).
  const double w = std::sqrt(kG);
  const Exact d20 = ExactHeave(1.0, 0.5, 20.0, w), d30 = ExactHeave(1.0, 0.5, 30.0, w);
  CHECK(std::abs(d20.a / d30.a - 1.0) < 1e-3);
  CHECK(std::abs(d20.b / d30.b - 1.0) < 1e-3);
  CHECK_THROWS(test::TruncatedCylinderHeave(1.0, 2.0, 1.5, 1.0, kG, 1.0, 10));
}

TEST_CASE("Truncated cylinder R = T = 1 in 7.14 m: BEM heave converges to the exact solution", "[verification][bem]") {
  bem::BemOptions o;
  o.rho_kg_m3 = 1.0;
  o.depth_m = 7.14;
  // test03's periods; its first irregular frequency (T = 1.29 s) lies below them: no lid.
  const std::vector<double> periods = {2.837491, 2.398118, 2.006409, 1.638226};
  std::vector<Exact> exact;
  for (double t : periods) exact.push_back(ExactHeave(1.0, 1.0, 7.14, 2.0 * core::kPi / t));
  // Panel sizes 0.2, 0.1, 0.05 m.
  const std::vector<std::array<int, 3>> meshes = {{32, 5, 5}, {64, 10, 10}, {128, 20, 20}};
  std::vector<std::vector<double>> ea(meshes.size()), eb(meshes.size()), ex(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const bem::BemSolver solver(Cylinder(1.0, meshes[m][0], meshes[m][1], meshes[m][2]), o);
    REQUIRE(solver.symmetry() == "x = 0, y = 0");
    for (std::size_t p = 0; p < periods.size(); ++p) {
      const double w = 2.0 * core::kPi / periods[p];
      const auto r = solver.Solve(w);
      ea[m].push_back(r.added_mass(2, 2) / exact[p].a - 1.0);
      eb[m].push_back(r.damping(2, 2) / exact[p].b - 1.0);
      ex[m].push_back(std::abs(r.excitation(2, 0)) / exact[p].x3 - 1.0);
      WARN("test03 body, " << solver.num_panels() << " panels, T = " << periods[p] << " s: A33 " << r.added_mass(2, 2) << " (exact " << exact[p].a
                           << ", " << 100.0 * ea[m].back() << " %), B33 " << r.damping(2, 2) << " (exact " << exact[p].b << ", " << 100.0 * eb[m].back()
                           << " %), |X3| " << 100.0 * ex[m].back() << " %");
    }
  }
  for (std::size_t p = 0; p < periods.size(); ++p) {
    INFO("T = " << periods[p] << " s");
    // The sharp bottom edge: added mass converges from above at order about 1, damping from below
    // at about 1.3 (errors halve or better per halving of the panel size).
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      CHECK(ea[m][p] > 0.0);
      CHECK(eb[m][p] < 0.0);
    }
    CHECK(std::log2(ea[1][p] / ea[2][p]) > 0.9);
    CHECK(std::log2(eb[1][p] / eb[2][p]) > 1.1);
    CHECK(ea[2][p] < 0.008);
    CHECK(eb[2][p] > -0.015);
    // The heave force (direct: Froude-Krylov + diffraction) against the exact one.
    CHECK(std::log2(ex[1][p] / ex[2][p]) > 1.0);
    CHECK(std::abs(ex[2][p]) < 0.01);
  }
}

TEST_CASE("Truncated cylinder R = T = 1 in 7.14 m: WAMIT test03's heave RAO against the exact one", "[verification][bem]") {
  // The free cylinder of test03 (mass rho pi R^2 T, C33 = rho g pi R^2; rho = 1): heave RAO
  // X3 / (C33 - omega^2 (m + A33) + i omega B33) from the exact coefficients, against WAMIT's.
  const auto ref = test::ReadWamitOut(kData + "/bem/wamit-test03.out");
  REQUIRE(ref.size() == 4);
  const double m = 3.13263, c33 = kG * 3.1326;
  for (const auto& w : ref) {
    const double omega = 2.0 * core::kPi / w.period_s;
    const Exact e = ExactHeave(1.0, 1.0, 7.14, omega);
    const double rao = e.x3 / std::abs(std::complex<double>(c33 - omega * omega * (m + e.a), omega * e.b));
    const double d = w.rao_mod[2] / rao - 1.0;
    WARN("test03 T = " << w.period_s << " s: exact heave RAO " << rao << ", WAMIT's " << w.rao_mod[2] << " (" << 100.0 * d << " %)");
    CHECK(std::abs(d) < 0.015);  // observed 0.02-1.1 %
  }
}

TEST_CASE("Truncated cylinder R = 1, T = 0.5, deep, K R = 1: exact heave, BEM and WAMIT", "[verification][bem]") {
  const double w = std::sqrt(kG);  // K R = 1
  const Exact e = ExactHeave(1.0, 0.5, 20.0, w);
  bem::BemOptions o;
  o.rho_kg_m3 = 1.0;
  std::vector<double> ea, eb;
  for (int n : {1, 2, 4}) {
    const bem::BemSolver solver(Cylinder(0.5, 32 * n, 3 * n, 5 * n), o);
    const auto r = solver.Solve(w);
    ea.push_back(r.added_mass(2, 2) / e.a - 1.0);
    eb.push_back(r.damping(2, 2) / e.b - 1.0);
    WARN("test01 body, " << solver.num_panels() << " panels: A33 " << 100.0 * ea.back() << " %, B33 " << 100.0 * eb.back() << " % from exact");
  }
  CHECK(std::log2(ea[1] / ea[2]) > 0.8);
  CHECK(std::log2(eb[1] / eb[2]) > 1.1);
  CHECK(std::abs(ea[2]) < 0.008);
  CHECK(std::abs(eb[2]) < 0.01);
  // WAMIT's own run (1024 panels, tests/data/bem/wamit-test01.out, A / rho and B / (rho omega)) carries
  // the same mesh error as our mesh of similar size: A33 1.8 % high and B33 2.2 % low. Our test01
  // comparison (test_bem_solver.cpp) is therefore on WAMIT's mesh.
  const auto ref = test::ReadWamitOut(kData + "/bem/wamit-test01.out");
  const auto it = std::find_if(ref.begin(), ref.end(), [](const test::WamitPeriod& p) { return std::abs(p.period_s - 2.006403) < 1e-4; });
  REQUIRE(it != ref.end());
  const double wa = it->a[2][2] / e.a - 1.0, wb = it->b[2][2] * w / e.b - 1.0;
  WARN("WAMIT test01 at K = 1: A33 " << 100.0 * wa << " %, B33 " << 100.0 * wb << " % from the exact solution");
  CHECK(wa > 0.01);
  CHECK(wb < -0.01);
}
