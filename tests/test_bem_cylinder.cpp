// The heaving and surging truncated cylinder, a body with sharp edges, against its exact solution
// by matched eigenfunction expansions (analytic_cylinder.cpp, independent of bem/): the panel method converges
// to it at the observed order asserted here, in finite depth (WAMIT test03's body) and in deep
// water (test01's body). The same comparison measures the reference codes' own mesh error.
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "analytic_cylinder.h"
#include "breach/bem/solver.h"
#include "breach/core/units.h"
#include "breach/meshtool/generate.h"
#include "support/convergence.h"
#include "test_util.h"
#include "wamit_out.h"

using namespace breach;

namespace {

const std::string kData = BREACH_TEST_DATA_DIR;
constexpr double kG = 9.80665;

// The eigenfunction solution with 100, 200 and 400 modes, extrapolated in the mode count at its
// observed order where the differences shrink geometrically (3-4 fold per doubling in heave: the
// bottom edge's singularity); otherwise the 400-mode value, the spread then being its last change.
// x: the exciting force per metre of wave amplitude from the damping by the Haskind-Newman
// relation of an axisymmetric body, B = k / (8 pi rho g c_g) integral |X(beta)|^2 d beta (rho = 1):
// heave B33 = k |X3|^2 / (4 g c_g), surge (|X1| cos beta) B11 = k |X1|^2 / (8 g c_g).
struct Exact {
  double a = 0.0, b = 0.0, a_spread = 0.0, b_spread = 0.0;  // spread: |extrapolated - 400 modes|
  double x = 0.0;
};
enum class Mode { kHeave, kSurge };
Exact ExactSolution(Mode mode, double radius, double draft, double depth, double omega) {
  std::vector<test::CylinderMode> v;
  for (int n : {100, 200, 400})
    v.push_back(mode == Mode::kHeave ? test::TruncatedCylinderHeave(radius, draft, depth, omega, kG, 1.0, n)
                                     : test::TruncatedCylinderSurge(radius, draft, depth, omega, kG, 1.0, n));
  auto extrapolate = [](double x1, double x2, double x4, double& spread) {
    const double r = (x1 - x2) / (x2 - x4);  // > 1 when converging
    const double e = r > 1.5 ? x4 - (x2 - x4) / (r - 1.0) : x4;
    spread = r > 1.5 ? std::abs(e - x4) : std::abs(x2 - x4);
    return e;
  };
  Exact e;
  e.a = extrapolate(v[0].added_mass, v[1].added_mass, v[2].added_mass, e.a_spread);
  e.b = extrapolate(v[0].damping, v[1].damping, v[2].damping, e.b_spread);
  e.x = std::sqrt((mode == Mode::kHeave ? 4.0 : 8.0) * kG * v[2].group_velocity * e.b / v[2].wavenumber);
  return e;
}
Exact ExactHeave(double radius, double draft, double depth, double omega) { return ExactSolution(Mode::kHeave, radius, draft, depth, omega); }
Exact ExactSurge(double radius, double draft, double depth, double omega) { return ExactSolution(Mode::kSurge, radius, draft, depth, omega); }

// The wetted surface of a cylinder of radius 1 and draft T: n_theta around (a multiple of 4: both
// planes of symmetry), n_z rows on the side, n_r rings on the bottom.
core::Mesh Cylinder(double draft, int n_theta, int n_z, int n_r) {
  return meshtool::GenerateCylinder(1.0, -draft, 0.0, n_theta, n_z, n_r, true);
}

}  // namespace

TEST_CASE("Truncated cylinder, exact heave, surge: energy flux = pressure, mode convergence", "[verification][bem]") {
  // Two outputs of the matching computed from different unknowns: the damping from the pressure on
  // the body (heave: the bottom, from the interior coefficients; surge: the wall) and from the
  // outgoing wave's energy flux (the propagating exterior coefficient). They agree to round-off
  // when the matching is right.
  for (double depth : {7.14, 3.0, 20.0})
    for (double omega : {0.8, 2.2, 3.8}) {
      INFO("depth " << depth << " omega " << omega);
      const auto r = test::TruncatedCylinderHeave(1.0, 1.0, depth, omega, kG, 1.0, 100);
      CHECK(r.damping > 0.0);
      CHECK(std::abs(r.damping_energy_flux / r.damping - 1.0) < 1e-9);
      const auto s = test::TruncatedCylinderSurge(1.0, 1.0, depth, omega, kG, 1.0, 100);
      CHECK(s.damping > 0.0);
      CHECK(std::abs(s.damping_energy_flux / s.damping - 1.0) < 1e-9);
      // Extrapolated in the mode count to 2e-4 where the gap under the body is a few radii, 2e-3 at
      // 20 radii (the panel-method comparisons below are at the 1e-2 level).
      const Exact e = ExactHeave(1.0, 1.0, depth, omega);
      const double tol = depth > 10.0 ? 2e-3 : 2e-4;
      CHECK(e.a_spread < tol * e.a);
      CHECK(e.b_spread < tol * e.b);
      const Exact f = ExactSurge(1.0, 1.0, depth, omega);
      CHECK(f.a_spread < tol * f.a);
      CHECK(f.b_spread < tol * f.b);
    }
  // Deep water is reached at k h = 20 (test01's body at K = 1: h = 20 and 30 agree).
  const double w = std::sqrt(kG);
  const Exact d20 = ExactHeave(1.0, 0.5, 20.0, w), d30 = ExactHeave(1.0, 0.5, 30.0, w);
  CHECK(std::abs(d20.a / d30.a - 1.0) < 1e-3);
  CHECK(std::abs(d20.b / d30.b - 1.0) < 1e-3);
  CHECK_THROWS(test::TruncatedCylinderHeave(1.0, 2.0, 1.5, 1.0, kG, 1.0, 10));
}

TEST_CASE("Truncated cylinder R = T = 1 in 7.14 m: BEM heave, surge converge to the exact", "[verification][bem]") {
  bem::BemOptions o;
  o.rho_kg_m3 = 1.0;
  o.depth_m = 7.14;
  // test03's periods; its first irregular frequency (T = 1.29 s) lies below them: no lid.
  const std::vector<double> periods = {2.837491, 2.398118, 2.006409, 1.638226};
  std::vector<Exact> heave, surge;
  for (double t : periods) {
    heave.push_back(ExactHeave(1.0, 1.0, 7.14, 2.0 * core::kPi / t));
    surge.push_back(ExactSurge(1.0, 1.0, 7.14, 2.0 * core::kPi / t));
  }
  // Panel sizes 0.2, 0.1, 0.05 m. Errors [mesh][period] of A, B and |X| (direct: Froude-Krylov +
  // diffraction, heading 0) for heave (dof 2) and surge (dof 0).
  const std::vector<std::array<int, 3>> meshes = {{32, 5, 5}, {64, 10, 10}, {128, 20, 20}};
  using Errors = std::vector<std::vector<double>>;
  Errors ea3(meshes.size()), eb3(meshes.size()), ex3(meshes.size()), ea1(meshes.size()), eb1(meshes.size()), ex1(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const bem::BemSolver solver(Cylinder(1.0, meshes[m][0], meshes[m][1], meshes[m][2]), o);
    REQUIRE(solver.symmetry().Name() == "x = 0, y = 0");
    for (std::size_t p = 0; p < periods.size(); ++p) {
      const auto r = solver.Solve(2.0 * core::kPi / periods[p]);
      ea3[m].push_back(r.added_mass(2, 2) / heave[p].a - 1.0);
      eb3[m].push_back(r.damping(2, 2) / heave[p].b - 1.0);
      ex3[m].push_back(std::abs(r.excitation(2, 0)) / heave[p].x - 1.0);
      ea1[m].push_back(r.added_mass(0, 0) / surge[p].a - 1.0);
      eb1[m].push_back(r.damping(0, 0) / surge[p].b - 1.0);
      ex1[m].push_back(std::abs(r.excitation(0, 0)) / surge[p].x - 1.0);
      WARN("test03 body, " << solver.num_panels() << " panels, T = " << periods[p] << " s, from exact: A33 " << 100.0 * ea3[m].back() << " %, B33 "
                           << 100.0 * eb3[m].back() << " %, |X3| " << 100.0 * ex3[m].back() << " %; A11 " << 100.0 * ea1[m].back() << " %, B11 "
                           << 100.0 * eb1[m].back() << " %, |X1| " << 100.0 * ex1[m].back() << " %");
    }
  }
  for (std::size_t p = 0; p < periods.size(); ++p) {
    INFO("T = " << periods[p] << " s");
    // The sharp bottom edge: heave added mass converges from above at order about 1, damping from
    // below at about 1.3 (errors halve or better per halving of the panel size).
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      CHECK(ea3[m][p] > 0.0);
      CHECK(eb3[m][p] < 0.0);
    }
    CHECK(test::ObservedOrder(ea3[1][p], ea3[2][p]) > 0.9);
    CHECK(test::ObservedOrder(eb3[1][p], eb3[2][p]) > 1.1);
    CHECK(test::ObservedOrder(ex3[1][p], ex3[2][p]) > 1.0);
    CHECK(ea3[2][p] < 0.008);
    CHECK(eb3[2][p] > -0.015);
    CHECK(std::abs(ex3[2][p]) < 0.01);
    // Surge: A11 and B11 from above at order 1.0-1.2 (1.4 %, 0.6 %, 0.3 %); the surge force is within
    // 0.3 % on every mesh.
    CHECK(test::ObservedOrder(ea1[1][p], ea1[2][p]) > 0.9);
    CHECK(test::ObservedOrder(eb1[1][p], eb1[2][p]) > 0.8);
    CHECK(std::abs(ea1[2][p]) < 0.005);
    CHECK(std::abs(eb1[2][p]) < 0.005);
    for (std::size_t m = 0; m < meshes.size(); ++m) CHECK(std::abs(ex1[m][p]) < 0.004);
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
    const double rao = e.x / std::abs(std::complex<double>(c33 - omega * omega * (m + e.a), omega * e.b));
    const double d = w.rao_mod[2] / rao - 1.0;
    WARN("test03 T = " << w.period_s << " s: exact heave RAO " << rao << ", WAMIT's " << w.rao_mod[2] << " (" << 100.0 * d << " %)");
    CHECK(std::abs(d) < 0.015);  // observed 0.02-1.1 %
  }
}

TEST_CASE("Truncated cylinder R = 1, T = 0.5, deep, K R = 1: exact heave, surge, BEM and WAMIT", "[verification][bem]") {
  const double w = std::sqrt(kG);  // K R = 1
  const Exact e3 = ExactHeave(1.0, 0.5, 20.0, w), e1 = ExactSurge(1.0, 0.5, 20.0, w);
  bem::BemOptions o;
  o.rho_kg_m3 = 1.0;
  std::vector<double> ea3, eb3, ea1, eb1;
  for (int n : {1, 2, 4}) {
    const bem::BemSolver solver(Cylinder(0.5, 32 * n, 3 * n, 5 * n), o);
    const auto r = solver.Solve(w);
    ea3.push_back(r.added_mass(2, 2) / e3.a - 1.0);
    eb3.push_back(r.damping(2, 2) / e3.b - 1.0);
    ea1.push_back(r.added_mass(0, 0) / e1.a - 1.0);
    eb1.push_back(r.damping(0, 0) / e1.b - 1.0);
    WARN("test01 body, " << solver.num_panels() << " panels, from exact: A33 " << 100.0 * ea3.back() << " %, B33 " << 100.0 * eb3.back() << " %, A11 "
                         << 100.0 * ea1.back() << " %, B11 " << 100.0 * eb1.back() << " %");
  }
  CHECK(test::ObservedOrder(ea3[1], ea3[2]) > 0.8);
  CHECK(test::ObservedOrder(eb3[1], eb3[2]) > 1.1);
  CHECK(std::abs(ea3[2]) < 0.008);
  CHECK(std::abs(eb3[2]) < 0.01);
  CHECK(test::ObservedOrder(ea1[1], ea1[2]) > 0.8);
  CHECK(std::abs(ea1[2]) < 0.008);
  CHECK(std::abs(eb1[2]) < 0.01);
  // WAMIT's own run (1024 panels, tests/data/bem/wamit-test01.out, A / rho and B / (rho omega)) carries
  // the error of our mesh of similar size: A33 1.8 % high, B33 2.2 % low, A11 1.1 % and B11 1.5 % high.
  // Our test01 comparison (test_bem_solver.cpp) is therefore on WAMIT's mesh.
  const auto ref = test::ReadWamitOut(kData + "/bem/wamit-test01.out");
  const auto it = std::find_if(ref.begin(), ref.end(), [](const test::WamitPeriod& p) { return std::abs(p.period_s - 2.006403) < 1e-4; });
  REQUIRE(it != ref.end());
  const double wa3 = it->a[2][2] / e3.a - 1.0, wb3 = it->b[2][2] * w / e3.b - 1.0;
  const double wa1 = it->a[0][0] / e1.a - 1.0, wb1 = it->b[0][0] * w / e1.b - 1.0;
  WARN("WAMIT test01 at K = 1, from the exact solution: A33 " << 100.0 * wa3 << " %, B33 " << 100.0 * wb3 << " %, A11 " << 100.0 * wa1 << " %, B11 "
                                                              << 100.0 * wb1 << " %");
  CHECK(wa3 > 0.01);
  CHECK(wb3 < -0.01);
  CHECK(wa1 > 0.005);
  CHECK(wb1 > 0.005);
}

TEST_CASE("Truncated cylinder R = T = 1 in 7.14 m: the source formulation converges to the exact", "[verification][bem]") {
  // bem::Formulation::kSource (the source codes' scheme, for comparisons with them on their
  // meshes) in finite depth, on the meshes above (no symmetry: it solves the whole body), at
  // T = 2.006 s. First order: the errors of A33, B33, A11, B11 about halve per halving of the panel
  // size (1.1, 0.5, 0.18 % for A33; -5.1, -2.7, -1.4 % for B33; asserted order > 0.8), the finest
  // mesh within 2 %.
  bem::BemOptions o;
  o.rho_kg_m3 = 1.0;
  o.depth_m = 7.14;
  o.formulation = bem::Formulation::kSource;
  const double omega = 2.0 * core::kPi / 2.006409;
  const Exact heave = ExactHeave(1.0, 1.0, 7.14, omega), surge = ExactSurge(1.0, 1.0, 7.14, omega);
  std::array<std::vector<double>, 4> err;  // A33, B33, A11, B11
  for (const auto& m : std::vector<std::array<int, 3>>{{32, 5, 5}, {64, 10, 10}, {128, 20, 20}}) {
    const bem::BemSolver solver(Cylinder(1.0, m[0], m[1], m[2]), o);
    REQUIRE(solver.symmetry().Name() == "none");
    const auto r = solver.Solve(omega);
    err[0].push_back(r.added_mass(2, 2) / heave.a - 1.0);
    err[1].push_back(r.damping(2, 2) / heave.b - 1.0);
    err[2].push_back(r.added_mass(0, 0) / surge.a - 1.0);
    err[3].push_back(r.damping(0, 0) / surge.b - 1.0);
    WARN("source formulation, test03 body, " << solver.num_panels() << " panels, from exact: A33 " << 100.0 * err[0].back() << " %, B33 "
                                             << 100.0 * err[1].back() << " %, A11 " << 100.0 * err[2].back() << " %, B11 " << 100.0 * err[3].back()
                                             << " %");
  }
  const char* names[] = {"A33", "B33", "A11", "B11"};
  for (std::size_t q = 0; q < 4; ++q) {
    INFO(names[q] << " errors " << err[q][0] << ", " << err[q][1] << ", " << err[q][2]);
    CHECK(test::ObservedOrder(err[q][0], err[q][1]) > 0.8);
    CHECK(test::ObservedOrder(err[q][1], err[q][2]) > 0.8);
    CHECK(std::abs(err[q][2]) < 0.02);
  }
}
