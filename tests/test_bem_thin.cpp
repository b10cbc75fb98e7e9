// Thin-wall (dipole) panels of the panel method: the vortex-ring velocity of a dipole panel
// against finite differences of its solid angle and against the closed form at a square's centre,
// and the zero-thickness disc's heave added mass against Lamb's (8/3) rho a^3 (Lamb, Hydrodynamics,
// art. 108; ../shared/reference/physics.md), in infinite fluid with its observed order of
// convergence and deeply submerged under the free surface, where the zero- and infinite-frequency
// limits bracket it and close on it as the depth grows.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <array>
#include <limits>
#include <vector>

#include "breach/bem/limits.h"
#include "breach/bem/rankine.h"
#include "breach/bem/sanity.h"
#include "breach/bem/solver.h"
#include "breach/bem/symmetry.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/meshtool/generate.h"
#include "support/convergence.h"

using namespace breach;
using core::Vec3;

namespace {

bem::FlatPanel Square(double half) {
  const Vec3 c[4] = {{-half, -half, 0.0}, {half, -half, 0.0}, {half, half, 0.0}, {-half, half, 0.0}};
  return bem::MakePanel(c, 4);
}

constexpr double kLamb = 8.0 / 3.0;  // A33 / (rho a^3) of a disc in unbounded fluid

double DiscHeave(int n_r, bem::FrequencyLimit limit, double depth_below_surface, int n_theta = 0, bool keep_area = true) {
  bem::BemOptions o;
  o.rho_kg_m3 = 1.0;
  if (n_theta == 0) n_theta = 4 * n_r;
  // Corners on the circle of the radius whose polygon has the disc's area pi a^2.
  const double t = 2.0 * core::kPi / n_theta;
  const double r = keep_area ? std::sqrt(t / std::sin(t)) : 1.0;
  const core::Mesh disc = meshtool::GenerateDisc(r, -depth_below_surface, n_theta, n_r);
  return bem::AddedMassLimit(core::Mesh{}, limit, o, std::nullopt, disc)(2, 2);
}

// A rectangular tank of thin walls, l x b, open at the top, walls from its bottom at z = -t up
// through the free surface; panels of about h.
core::Mesh ThinTank(double l, double b, double t, double h) {
  const int nx = static_cast<int>(std::ceil(l / h)), ny = static_cast<int>(std::ceil(b / h)), nz = static_cast<int>(std::ceil(t / h));
  const core::Mesh box = meshtool::GenerateBox(Vec3(-0.5 * l, -0.5 * b, -t), Vec3(0.5 * l, 0.5 * b, 0.0), nx, ny, nz);
  core::Mesh out;
  out.vertices = box.vertices;
  for (std::size_t i = 0; i < box.num_panels(); ++i)
    if (box.Geometry(i).centroid.z() < -1e-9) out.panels.push_back(box.panels[i]);
  return out;
}

}  // namespace

TEST_CASE("Dipole panel velocity: finite differences of the solid angle and the square's centre", "[verification][bem]") {
  const bem::FlatPanel p = Square(0.5);
  // The normal velocity at the centre of a square of half-side c: four vortex segments, each
  // sqrt(2) / c, towards -n (the solid angle falls from 2 pi just above the panel).
  for (double c : {0.5, 2.0}) {
    const bem::FlatPanel q = Square(c);
    CHECK(bem::DipoleGradient(q, Vec3::Zero()).z() == Approx(-4.0 * std::sqrt(2.0) / c).epsilon(1e-12));
    CHECK(std::abs(bem::DipoleGradient(q, Vec3::Zero()).x()) < 1e-12);
  }
  const double h = 1e-5;
  for (const Vec3& x : {Vec3(0.1, 0.2, 0.3), Vec3(0.7, -0.4, 0.05), Vec3(-1.2, 0.3, -0.6), Vec3(0.2, 0.1, -0.02), Vec3(3.0, 1.0, 1.5)}) {
    const Vec3 g = bem::DipoleGradient(p, x, 1e9);
    for (int k = 0; k < 3; ++k) {
      Vec3 e = Vec3::Zero();
      e[k] = h;
      const double fd = (bem::SourceIntegral(p, x + e, 1e9).omega - bem::SourceIntegral(p, x - e, 1e9).omega) / (2 * h);
      INFO("x = (" << x.transpose() << "), component " << k);
      CHECK(g[k] == Approx(fd).margin(1e-6 * g.norm()));
    }
  }
  // The far-field point dipole beyond 4 diameters.
  const Vec3 far(3.0, 2.0, 4.0);
  CHECK((bem::DipoleGradient(p, far) - bem::DipoleGradient(p, far, 1e9)).norm() < 2e-3 * bem::DipoleGradient(p, far, 1e9).norm());
}

TEST_CASE("Thin disc in unbounded fluid: heave added mass converges to Lamb's (8/3) rho a^3 at first order", "[verification][bem]") {
  // Constant jumps on a plate whose jump falls like sqrt(a - r) at the rim: first order in the
  // panel size (measured 0.97, 0.99, 1.00 from n_r = 4 to 32), so Richardson's extrapolation with
  // p = 1 removes the leading error (measured -0.007 % of Lamb's at n_r = 16, 32).
  std::vector<double> err;
  std::vector<double> a;
  for (int n : {8, 16, 32}) {
    a.push_back(DiscHeave(n, bem::FrequencyLimit::kInfiniteFluid, 0.0));
    err.push_back(a.back() / kLamb - 1.0);
  }
  INFO("errors " << 100 * err[0] << " %, " << 100 * err[1] << " %, " << 100 * err[2] << " %");
  const auto p = test::ObservedOrders(err);
  for (double order : p) {
    CHECK(order > 0.9);
    CHECK(order < 1.15);
  }
  CHECK(err[2] < 0.025);
  CHECK(std::abs((2.0 * a[2] - a[1]) / kLamb - 1.0) < 1e-3);
  // The orientation of thin panels is free (mu changes sign with the normal), and a disc turned
  // on edge has the same added mass in its own normal direction.
  bem::BemOptions o;
  o.rho_kg_m3 = 1.0;
  core::Mesh disc = meshtool::GenerateDisc(1.0, 0.0, 32, 8);
  const double up = bem::AddedMassLimit(core::Mesh{}, bem::FrequencyLimit::kInfiniteFluid, o, std::nullopt, disc)(2, 2);
  core::Mesh down = disc;
  down.FlipAll();
  CHECK(bem::AddedMassLimit(core::Mesh{}, bem::FrequencyLimit::kInfiniteFluid, o, std::nullopt, down)(2, 2) == Approx(up).epsilon(1e-10));
  core::Mesh edge = disc;
  for (auto& v : edge.vertices) v = Vec3(v.x(), v.z(), -v.y());  // normal +z -> +y
  const auto side = bem::AddedMassLimit(core::Mesh{}, bem::FrequencyLimit::kInfiniteFluid, o, std::nullopt, edge);
  CHECK(side(1, 1) == Approx(up).epsilon(1e-9));
  CHECK(std::abs(side(2, 2)) < 1e-9 * up);
}

TEST_CASE("Thin disc under the free surface: the frequency limits bracket Lamb's and close on it with depth", "[verification][bem]") {
  // A rigid free surface (zero frequency) adds to the disc's added mass, phi = 0 (infinite
  // frequency) takes from it; the image's influence falls like (a/d)^3, so the gap between the two
  // limits shrinks by about 8 each time the depth doubles (measured 5.8 from d = a to 2a, 7.1 from
  // 2a to 4a). On one mesh (n_r = 16) the two bracket its unbounded value; extrapolated to zero
  // panel size (first order, from n_r = 8 and 16) they bracket Lamb's.
  const double unbounded = DiscHeave(16, bem::FrequencyLimit::kInfiniteFluid, 0.0);
  std::vector<double> gap;
  for (double d : {1.0, 2.0, 4.0}) {
    const double a0 = DiscHeave(16, bem::FrequencyLimit::kZero, d), ai = DiscHeave(16, bem::FrequencyLimit::kInfinite, d);
    INFO("d = " << d << " a: A(0) " << a0 << ", A(inf) " << ai << ", unbounded " << unbounded);
    CHECK(a0 > unbounded);
    CHECK(ai < unbounded);
    gap.push_back(a0 - ai);
  }
  CHECK(gap[1] / gap[2] > 6.5);
  CHECK(gap[1] / gap[2] < 9.0);
  CHECK(gap[0] / gap[1] > 4.5);
  const double a0 = 2.0 * DiscHeave(16, bem::FrequencyLimit::kZero, 2.0) - DiscHeave(8, bem::FrequencyLimit::kZero, 2.0);
  const double ai = 2.0 * DiscHeave(16, bem::FrequencyLimit::kInfinite, 2.0) - DiscHeave(8, bem::FrequencyLimit::kInfinite, 2.0);
  INFO("extrapolated at d = 2a: A(0) " << a0 / kLamb << ", A(inf) " << ai / kLamb << " of Lamb's");
  CHECK(a0 / kLamb > 1.003);
  CHECK(ai / kLamb < 0.997);
}

TEST_CASE("Thin-wall panels: bad input named", "[unit][bem]") {
  bem::BemOptions o;
  const core::Mesh above = meshtool::GenerateDisc(1.0, 0.5, 16, 4);
  CHECK_THROWS_WITH(bem::AddedMassLimit(core::Mesh{}, bem::FrequencyLimit::kZero, o, std::nullopt, above),
                    Catch::Contains("thin-wall panel") && Catch::Contains("above the free surface"));
  const core::Mesh disc = meshtool::GenerateDisc(1.0, -2.0, 16, 4);
  CHECK_THROWS_WITH(bem::AddedMassLimit(core::Mesh{}, bem::FrequencyLimit::kZero, o, bem::SymmetryPlanes{true, true}, disc),
                    Catch::Contains("symmetry"));
  CHECK_THROWS_AS(meshtool::GenerateDisc(1.0, 0.0, 2, 4), core::InputError);
}


TEST_CASE("Thin disc at finite frequency: the limits at both ends, deep and finite depth alike, energy and Haskind balanced", "[verification][bem]") {
  // A horizontal disc a = 1 m at 1 m below the free surface (n_r = 8), heave and surge through
  // the wave term's second derivatives (closed form in deep water, differences in finite depth).
  bem::BemOptions o;
  o.rho_kg_m3 = 1.0;
  o.headings_rad = {0.0, 0.5 * core::kPi};
  const core::Mesh disc = meshtool::GenerateDisc(1.0, -1.0, 32, 8);
  const core::Matrix66 a0 = bem::AddedMassLimit(core::Mesh{}, bem::FrequencyLimit::kZero, o, std::nullopt, disc);
  const core::Matrix66 ai = bem::AddedMassLimit(core::Mesh{}, bem::FrequencyLimit::kInfinite, o, std::nullopt, disc);
  const bem::BemSolver deep(core::Mesh{}, o, core::Mesh{}, std::nullopt, disc);
  // omega -> 0: the rigid free surface (measured 2e-5); omega -> infinity: phi = 0 on z = 0 (the
  // wave term then decays like e^{2 K z}; at omega = 40 rad/s, K z = -163).
  CHECK(deep.Solve(0.02).added_mass(2, 2) == Approx(a0(2, 2)).epsilon(1e-4));
  CHECK(deep.Solve(40.0).added_mass(2, 2) == Approx(ai(2, 2)).epsilon(2e-3));
  o.depth_m = 60.0;
  const bem::BemSolver finite(core::Mesh{}, o, core::Mesh{}, std::nullopt, disc);
  double peak = 0.0;
  for (double w : {1.0, 2.0, 3.0, 4.0}) {
    const auto d = deep.Solve(w), f = finite.Solve(w);
    peak = std::max(peak, d.damping(2, 2));
    INFO("omega " << w << ": A33 " << d.added_mass(2, 2) << " / " << f.added_mass(2, 2) << ", B33 " << d.damping(2, 2) << " / " << f.damping(2, 2));
    // In 60 m (k h > 6) the two Green functions agree to their accuracy: the closed form and the
    // differenced second derivatives meet (measured 1e-5).
    CHECK(f.added_mass(2, 2) == Approx(d.added_mass(2, 2)).epsilon(1e-4));
    CHECK(f.damping(2, 2) == Approx(d.damping(2, 2)).epsilon(1e-3).margin(1e-4 * peak));
    const auto s = bem::JudgeResult(d, deep.length_scale_m());
    INFO("energy " << s.energy_error << ", Haskind " << s.haskind_error);
    CHECK(s.energy_error < 0.01);
    CHECK(s.haskind_error < 0.01);
    CHECK(d.damping(2, 2) == Approx(d.damping_far_field(2, 2)).epsilon(0.01).margin(1e-3 * peak));
  }
}

TEST_CASE("Thin-walled tank afloat: its water sloshes at the closed tank's frequency and its free surface enters the heave added mass", "[verification][bem]") {
  // A 4 x 4 m tank of zero-thickness walls, 2 m deep, open at the top (walls through z = 0): the
  // water inside is a closed rectangular tank, whose first sloshing mode, excited by surge, is
  // w1^2 = g k tanh(k d), k = pi / l (../shared/reference/physics.md), a pole of A11 (nothing
  // radiates from inside). Its free surface moves with the tank at low frequency, so the heave
  // force carries its hydrostatics: omega^2 A33 -> -rho g l b (the lost-buoyancy restoring).
  const double l = 4.0, b = 4.0, d = 2.0, g = 9.80665, rho = 1025.0;
  const double k = core::kPi / l, w1 = std::sqrt(g * k * std::tanh(k * d));
  bem::BemOptions o;
  o.headings_rad = {0.0};
  std::vector<double> err, low;
  for (double h : {0.5, 0.25}) {
    const bem::BemSolver solver(core::Mesh{}, o, core::Mesh{}, std::nullopt, ThinTank(l, b, d, h));
    // The pole: A11 changes sign through infinity there; bisection from a bracket of -3 %, +10 %.
    double lo = 0.97 * w1, hi = 1.10 * w1;
    const double a_lo = solver.Solve(lo).added_mass(0, 0), a_hi = solver.Solve(hi).added_mass(0, 0);
    REQUIRE(a_lo > 0.0);
    REQUIRE(a_hi < 0.0);
    for (int it = 0; it < 14; ++it) {
      const double mid = 0.5 * (lo + hi);
      (solver.Solve(mid).added_mass(0, 0) > 0.0 ? lo : hi) = mid;
    }
    err.push_back(0.5 * (lo + hi) / w1 - 1.0);
    // Low frequency: omega^2 A33 = -rho g S + omega^2 (interior water and exterior added mass).
    const double wa = 0.1, wb = 0.2;
    const double fa = wa * wa * solver.Solve(wa).added_mass(2, 2), fb = wb * wb * solver.Solve(wb).added_mass(2, 2);
    const double limit = (fa * wb * wb - fb * wa * wa) / (wb * wb - wa * wa);  // linear in omega^2 to omega = 0
    low.push_back(limit / (-rho * g * l * b) - 1.0);
    // Energy and reciprocity away from the pole.
    for (double w : {1.5, 2.0}) {
      const auto r = solver.Solve(w);
      const auto s = bem::JudgeResult(r, solver.length_scale_m());
      INFO("omega " << w << ": energy " << s.energy_error << ", Haskind " << s.haskind_error << ", B asymmetry " << s.damping_asymmetry);
      CHECK(s.energy_error < 0.01);
      CHECK(s.haskind_error < 0.01);
      CHECK(s.damping_min_eigenvalue > -0.01);
    }
  }
  // First order like the disc (measured +5.0 %, +2.6 %, +1.35 % at h = 0.5, 0.25, 0.125 m: orders
  // 0.93, 0.96); Richardson's extrapolation with p = 1 from the two meshes here within 0.5 %
  // (measured +0.24 %; +0.13 % from the two finer).
  // The low-frequency heave: first order too (measured +6.9 %, +3.6 %), extrapolated +0.3 %.
  INFO("omega^2 A33 at 0: errors " << 100 * low[0] << " %, " << 100 * low[1] << " % of -rho g S");
  CHECK(test::ObservedOrder(low[0], low[1]) > 0.8);
  CHECK(std::abs(2.0 * low[1] - low[0]) < 0.005);
  INFO("pole errors " << 100 * err[0] << " %, " << 100 * err[1] << " %");
  CHECK(err[1] > 0.0);
  CHECK(test::ObservedOrder(err[0], err[1]) > 0.8);
  CHECK(std::abs(2.0 * err[1] - err[0]) < 0.005);
}

namespace {
// The thin tank's walls given a thickness t about the same mid-surfaces: an outer open box and an
// inner one facing the water inside, panels of about h.
core::Mesh ThickTank(double l, double b, double d, double t, double h) {
  core::Mesh outer = ThinTank(l + t, b + t, d + 0.5 * t, h);
  core::Mesh inner = ThinTank(l - t, b - t, d - 0.5 * t, h);
  inner.FlipAll();
  outer.Append(inner);
  return outer;
}
}  // namespace

TEST_CASE("Thin-walled tank against a thick-walled one as the wall thins: the two agree", "[verification][bem]") {
  // The thick tank (the potential formulation on both faces of walls t thick about the thin
  // tank's mid-surfaces, panels of t, planes of symmetry) at t = 0.5, 0.25, 0.125 m moves towards
  // the thin (dipole) tank at first order in t; extrapolated to t = 0 and to zero panel size
  // (Richardson, p = 1, from the two finest of each), the two agree within 4 % at 2 rad/s
  // (measured: A11 76430 / 75414, A33 10664 / 10355, B11 35344 / 35030, B33 5907 / 6114: 1.3, 2.9,
  // 0.9, 3.4 %), and the thick one's distance to the thin's limit halves with t for A11, A33, B11.
  bem::BemOptions o;
  o.headings_rad = {0.0};
  const double w = 2.0;
  auto pick = [](const bem::FrequencyResult& r) {
    return std::array<double, 4>{r.added_mass(0, 0), r.added_mass(2, 2), r.damping(0, 0), r.damping(2, 2)};
  };
  const auto thin_coarse = pick(bem::BemSolver(core::Mesh{}, o, core::Mesh{}, std::nullopt, ThinTank(4, 4, 2, 0.5)).Solve(w));
  const auto thin = pick(bem::BemSolver(core::Mesh{}, o, core::Mesh{}, std::nullopt, ThinTank(4, 4, 2, 0.25)).Solve(w));
  std::vector<std::array<double, 4>> thick;
  for (double t : {0.5, 0.25, 0.125}) thick.push_back(pick(bem::BemSolver(ThickTank(4, 4, 2, t, t), o).Solve(w)));
  const char* names[4] = {"A11", "A33", "B11", "B33"};
  for (int q = 0; q < 4; ++q) {
    const double thin_limit = 2.0 * thin[q] - thin_coarse[q], thick_limit = 2.0 * thick[2][q] - thick[1][q];
    INFO(names[q] << ": thin " << thin_coarse[q] << ", " << thin[q] << " -> " << thin_limit << "; thick " << thick[0][q] << ", " << thick[1][q] << ", "
                  << thick[2][q] << " -> " << thick_limit);
    CHECK(std::abs(thick_limit / thin_limit - 1.0) < 0.04);
    if (q < 3) {  // measured ratios 0.42-0.57 (B33 0.62, 0.69: slower)
      CHECK(std::abs(thick[1][q] - thin_limit) < 0.6 * std::abs(thick[0][q] - thin_limit));
      CHECK(std::abs(thick[2][q] - thin_limit) < 0.6 * std::abs(thick[1][q] - thin_limit));
    }
  }
}
