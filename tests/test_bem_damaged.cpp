// The damaged ship's panel method: the reshaped hull with its plating as thin walls (Hull Reshaped
// Method + dipole panels), on a box barge whose full-breadth compartment is open to the sea
// through a side opening below the waterline. The plating's and the body's geometry against the
// box's closed forms, the low-frequency heave against the lost-buoyancy condition (the
// compartment's water surface stays at sea level, so omega^2 A33 -> 0, where a closed tank's
// gives -rho g S), and the result's sanity figures (energy balance, Haskind, symmetry, definiteness).
// The wetted body and plating are remeshed to 0.7 m panels (hrm::RemeshForPanels).
#include <catch2/catch.hpp>
#include <cmath>
#include <algorithm>

#include "breach/bem/sanity.h"
#include "breach/bem/solver.h"
#include "breach/core/case_file.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/hrm/damage.h"
#include "breach/hrm/remesh.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/hydrostatics.h"

using namespace breach;
using core::Vec3;

namespace {

constexpr double kL = 20, kB = 10, kD = 4, kT = 2, kRho = 1025, kG = 9.80665;
// The compartment x 8..12 m, full breadth and depth; the opening 2 x 1 m in the starboard side.
constexpr double kX0 = 8, kX1 = 12, kOpenArea = 2.0;

core::Case BargeCase(double shell_thickness = 0.0) {
  const std::string text = "[ship]\nmesh = \"barge.gdf\"\nmass_kg = " + std::to_string(kRho * kL * kB * kT) +
                           "\ncog_m = [10.0, 0.0, 2.0]\nlength_m = 20.0\nbeam_m = 10.0\ndepth_m = 4.0\nshell_thickness_m = " + std::to_string(shell_thickness) + "\n"
                           "[[compartment]]\nname = \"hold\"\nbox = { x_m = [8.0, 12.0], y_m = [-5.0, 5.0], z_m = [0.0, 4.0] }\npermeability = 1.0\n"
                           "[[opening]]\nname = \"side\"\npolygon_m = [[9.0, -5.0, 0.5], [11.0, -5.0, 0.5], [11.0, -5.0, 1.5], [9.0, -5.0, 1.5]]\n";
  return core::ParseCase(text, "/cases/barge/case.toml");
}

struct Damaged {
  core::Mesh body, plating;  // wetted, earth-aligned, z = 0 the waterplane
  meshtool::HydrostaticsOptions options;
  meshtool::FloatingPosition position;
  hrm::DamageModel model;
  core::Mesh hull;
};

Damaged Build(double h = 0.7) {
  Damaged d;
  d.hull = meshtool::GenerateBox({0, -kB / 2, 0}, {kL, kB / 2, kD}, 20, 10, 4);
  d.model = hrm::BuildDamageModel(loading::DamageSpecOf(BargeCase()), d.hull);
  const hrm::ThinReshapedHull r = hrm::ReshapeHullThin(d.hull, d.model);
  d.options.rho_kg_m3 = kRho;
  d.options.reference_point_m = d.options.pivot_m = {kL / 2, 0, 0};
  d.position.z_m = kT;
  d.body = hrm::RemeshForPanels(meshtool::ExtractWettedSurface(r.body, d.position, d.options).mesh, h, "body");
  d.plating = hrm::RemeshForPanels(meshtool::ExtractWettedSurface(r.plating, d.position, d.options).mesh, h, "plating");
  return d;
}

double Area(const core::Mesh& m) {
  double a = 0.0;
  for (std::size_t i = 0; i < m.num_panels(); ++i) a += m.Geometry(i).area;
  return a;
}

}  // namespace

TEST_CASE("Damaged box barge, thin plating: geometry, low-frequency heave against lost buoyancy, sanity", "[verification][bem]") {
  const Damaged d = Build();
  REQUIRE(d.model.compartments.front().flooded);
  // The plating below the waterline: the compartment's two sides and bottom less the opening.
  CHECK(Area(d.plating) == Approx(2 * (kX1 - kX0) * kT + (kX1 - kX0) * kB - kOpenArea).epsilon(1e-9));
  // The body displaces the hull less the compartment (divergence theorem, all three estimates).
  const auto in = core::Integrate(d.body);
  CHECK(in.volume.x() == Approx((kL - (kX1 - kX0)) * kB * kT).epsilon(1e-9));
  CHECK(in.volume.z() == Approx((kL - (kX1 - kX0)) * kB * kT).epsilon(1e-9));
  // Lost buoyancy: the heave stiffness leaves the compartment's waterplane out.
  auto lost = d.options;
  lost.lost_spaces = hrm::LostSpaces(d.model);
  const auto hs = meshtool::ComputeHydrostatics(d.hull, d.position, lost);
  CHECK(hs.stiffness(2, 2) == Approx(kRho * kG * (kL - (kX1 - kX0)) * kB).epsilon(1e-9));

  // The remeshed panels: bounded shape (CGAL's corefinement left bulkhead slivers of d^2 / A = 75,
  // which made A24 and A42 differ by 36 %), the surfaces kept.
  for (const core::Mesh* m : {&d.body, &d.plating})
    for (std::size_t i = 0; i < m->num_panels(); ++i) {
      const auto g = m->Geometry(i);
      INFO("panel " << i);
      CHECK(g.diameter * g.diameter / g.area < 12.0);
    }
  double top = -1.0;
  for (const auto& v : d.plating.vertices) top = std::max(top, v.z());
  CHECK(top == 0.0);  // the waterline stays on z = 0 exactly

  bem::BemOptions o;
  o.rho_kg_m3 = kRho;
  o.headings_rad = {0.0, 0.5 * core::kPi};
  const bem::BemSolver solver(d.body, o, core::Mesh{}, std::nullopt, d.plating);
  const double rho_g_s = kRho * kG * (kX1 - kX0) * kB;
  // Low frequency: the compartment's water surface stays at sea level, so the heave force has no
  // restoring from it: omega^2 A33 -> 0 (a closed thin-walled tank gives -rho g S, test_bem_thin).
  const double wa = 0.05, wb = 0.1;
  const double fa = wa * wa * solver.Solve(wa).added_mass(2, 2), fb = wb * wb * solver.Solve(wb).added_mass(2, 2);
  const double limit = (fa * wb * wb - fb * wa * wa) / (wb * wb - wa * wa);
  INFO("omega^2 A33 at 0: " << limit / rho_g_s << " of rho g S");
  CHECK(std::abs(limit) < 0.005 * rho_g_s);
  CHECK(fb / rho_g_s > 0.03);  // but the water oscillating through the opening is a large, finite A33
  // Away from the piston resonance of the compartment (0.4-0.6 rad/s), the tolerances;
  // measured at 0.1 and 1 rad/s: energy 0.16 %, 0.55 %, Haskind 1.1 %, 0.79 %, A asymmetric by
  // 0.52 %, 0.49 %, B by 0.87 %, 0.94 % (at 1 m panels 1.3 %, 0.95 %, 0.86 %, 2.1 %: converging).
  for (double w : {0.1, 1.0}) {
    const auto r = solver.Solve(w);
    const auto s = bem::JudgeResult(r, solver.length_scale_m());
    INFO("omega " << w);
    for (const auto& f : s.failures) INFO(f);
    CHECK(s.ok());
    for (int j = 0; j < 6; ++j) CHECK(r.damping(j, j) >= 0.0);
  }
  // All diagonal damping positive through the resonance too.
  for (double w : {0.4, 0.5, 0.6, 0.8}) {
    const auto r = solver.Solve(w);
    INFO("omega " << w);
    for (int j = 0; j < 6; ++j) CHECK(r.damping(j, j) >= -1e-6 * r.damping.diagonal().cwiseAbs().maxCoeff());
  }
}

TEST_CASE("Damaged box barge: a wall thinner than the panels is named, not solved silently", "[unit][bem]") {
  // The compartment stops 5 cm short of the port side: a 5 cm wall of hull between it and the
  // sea, at 0.7 m panels.
  const std::string text = "[ship]\nmesh = \"barge.gdf\"\nmass_kg = " + std::to_string(kRho * kL * kB * kT) +
                           "\ncog_m = [10.0, 0.0, 2.0]\nlength_m = 20.0\nbeam_m = 10.0\ndepth_m = 4.0\nshell_thickness_m = 0.0\n"
                           "[[compartment]]\nname = \"hold\"\nbox = { x_m = [8.0, 12.0], y_m = [-5.0, 4.95], z_m = [0.0, 4.0] }\npermeability = 1.0\n"
                           "[[opening]]\nname = \"side\"\npolygon_m = [[9.0, -5.0, 0.5], [11.0, -5.0, 0.5], [11.0, -5.0, 1.5], [9.0, -5.0, 1.5]]\n";
  const core::Case c = core::ParseCase(text, "/cases/barge/case.toml");
  const core::Mesh hull = meshtool::GenerateBox({0, -kB / 2, 0}, {kL, kB / 2, kD}, 20, 10, 4);
  const hrm::DamageModel model = hrm::BuildDamageModel(loading::DamageSpecOf(c), hull);
  const hrm::ThinReshapedHull r = hrm::ReshapeHullThin(hull, model);
  meshtool::HydrostaticsOptions options;
  options.reference_point_m = options.pivot_m = {kL / 2, 0, 0};
  meshtool::FloatingPosition position;
  position.z_m = kT;
  const core::Mesh wet = meshtool::ExtractWettedSurface(r.body, position, options).mesh;
  try {
    const core::Mesh m = hrm::RemeshForPanels(wet, 0.7, "body");
    FAIL("remeshed without a word: " << m.num_panels() << " panels");
  } catch (const core::InputError& e) {
    INFO(e.what());
    CHECK_THAT(e.what(), Catch::Contains("thinner than"));
  }
}

TEST_CASE("Damaged box barge: the H-matrix solver with thin walls gives the dense solver's coefficients", "[verification][bem]") {
  // The thin plating's hypersingular rows, the body's and the plating's columns in one compressed
  // system (about 1,300 unknowns at 0.7 m panels), below and through the piston resonance: A, B
  // and X within 1e-4 of each coefficient's peak over the frequencies at the default tolerance (1e-6).
  const Damaged d = Build();
  bem::BemOptions o;
  o.rho_kg_m3 = kRho;
  o.headings_rad = {0.5 * core::kPi};
  o.reference_point_m = {kL / 2, 0, 0};
  o.solver = bem::LinearSolver::kDense;
  const bem::BemSolver dense(d.body, o, core::Mesh{}, std::nullopt, d.plating);
  o.solver = bem::LinearSolver::kHMatrix;
  const bem::BemSolver compressed(d.body, o, core::Mesh{}, std::nullopt, d.plating);
  REQUIRE(compressed.compressed());
  std::vector<bem::FrequencyResult> rd, rh;
  for (double w : {0.3, 0.5, 1.0}) {
    rd.push_back(dense.Solve(w));
    rh.push_back(compressed.Solve(w));
  }
  double peak_a[6] = {}, peak_b[6] = {}, peak_x[6] = {};
  for (const auto& r : rd)
    for (int i = 0; i < 6; ++i) {
      peak_a[i] = std::max(peak_a[i], std::abs(r.added_mass(i, i)));
      peak_b[i] = std::max(peak_b[i], std::abs(r.damping(i, i)));
      peak_x[i] = std::max(peak_x[i], std::abs(r.excitation(i, 0)));
    }
  double ea = 0.0, eb = 0.0, ex = 0.0;
  for (std::size_t f = 0; f < rd.size(); ++f)
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) {
        ea = std::max(ea, std::abs(rh[f].added_mass(i, j) - rd[f].added_mass(i, j)) / std::sqrt(peak_a[i] * peak_a[j]));
        if (peak_b[i] > 1e-6 * peak_b[2] && peak_b[j] > 1e-6 * peak_b[2])
          eb = std::max(eb, std::abs(rh[f].damping(i, j) - rd[f].damping(i, j)) / std::sqrt(peak_b[i] * peak_b[j]));
      }
      if (peak_x[i] > 1e-6 * peak_x[1]) ex = std::max(ex, std::abs(rh[f].excitation(i, 0) - rd[f].excitation(i, 0)) / peak_x[i]);
    }
  INFO("A " << ea << ", B " << eb << ", X " << ex << "; residual " << rh[0].residual << ", rank " << rh[0].max_rank);
  CHECK(std::max({ea, eb, ex}) < 1e-4);
}
