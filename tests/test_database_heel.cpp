// The database's heeled conditions (issue 15): a vertical truncated cylinder (a 32-sided prism)
// heeled 15 deg at constant displacement. Closed forms: the waterplane is the base polygon stretched
// by 1 / cos(heel) across the heel axis, so its area is A_polygon / cos 15 deg, and the displaced
// volume stays m / rho. The panel method on the database's heeled body (the hull cut at the
// equilibrium by loading::EquilibriumAtHeel and meshtool::ExtractWettedSurface) equals a direct run
// on the mesh rotated by hand and cut at z = 0.
#include <catch2/catch.hpp>
#include <cmath>

#include "breach/bem/solver.h"
#include "breach/core/units.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/hydrostatics.h"

using namespace breach;
using core::Vec3;

TEST_CASE("Heeled truncated cylinder: waterplane and volume in closed form, panel method equal to the hand-heeled mesh", "[verification][database]") {
  const double r = 5.0, draft = 5.0, rho = 1025.0, heel = core::DegToRad(15.0);
  const int n = 32;
  loading::LoadingCondition st;
  st.hull = meshtool::GenerateCylinder(r, 0.0, 12.0, n, 12, 4);
  const double polygon = 0.5 * n * r * r * std::sin(2.0 * core::kPi / n);
  st.options.rho_kg_m3 = rho;
  st.options.reference_point_m = st.options.pivot_m = Vec3(0, 0, draft);
  st.options.mass_kg = rho * polygon * draft;
  st.options.cog_m = Vec3(0, 0, 2.0);
  st.draft_guess_m = draft;
  const meshtool::Equilibrium eq = loading::EquilibriumAtHeel(st, nullptr, heel);
  CHECK(eq.position.heel_rad == heel);
  CHECK(std::abs(eq.position.trim_rad) < 1e-9);
  CHECK(eq.hydrostatics.volume_m3 == Approx(polygon * draft).epsilon(1e-9));
  CHECK(eq.hydrostatics.waterplane_area_m2 == Approx(polygon / std::cos(heel)).epsilon(1e-9));

  // The database's body and the hand-heeled one.
  const meshtool::WettedSurface wet = meshtool::ExtractWettedSurface(st.hull, eq.position, st.options);
  core::Mesh heeled = st.hull;
  const core::Mat3 rot = meshtool::AttitudeRotation(eq.position);
  for (auto& v : heeled.vertices) {
    v = rot * (v - st.options.reference_point_m);
    v.z() -= wet.waterplane_z_earth_m;
  }
  const meshtool::WettedSurface direct = meshtool::ExtractWettedSurface(heeled, meshtool::FloatingPosition{}, meshtool::HydrostaticsOptions{});
  REQUIRE(wet.mesh.num_panels() == direct.mesh.num_panels());
  bem::BemOptions o;
  o.rho_kg_m3 = rho;
  o.headings_rad = {0.0, 0.5 * core::kPi};
  o.reference_point_m = Vec3(0, 0, 0);
  const auto a = bem::BemSolver(wet.mesh, o).Solve(0.9);
  const auto b = bem::BemSolver(direct.mesh, o).Solve(0.9);
  const double scale_a = a.added_mass.diagonal().cwiseAbs().maxCoeff(), scale_b = a.damping.diagonal().cwiseAbs().maxCoeff();
  CHECK((a.added_mass - b.added_mass).cwiseAbs().maxCoeff() < 1e-9 * scale_a);
  CHECK((a.damping - b.damping).cwiseAbs().maxCoeff() < 1e-9 * scale_b);
  CHECK((a.excitation - b.excitation).cwiseAbs().maxCoeff() < 1e-9 * a.excitation.cwiseAbs().maxCoeff());
  // Heeled, the roll-sway coupling appears and heave couples with roll (the body is no longer
  // symmetric about y = 0): the database's 15 deg entry is not the upright one.
  CHECK(std::abs(a.added_mass(2, 3)) > 1e-3 * std::sqrt(a.added_mass(2, 2) * a.added_mass(3, 3)));
}
