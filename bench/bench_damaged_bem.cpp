// The damaged ship's panel method (issue 22): remeshing a 50,000-panel reshaped hull (target under
// 10 s), and one frequency of the bundled ro-ro's damaged hull (body + thin plating + lid) against
// the intact hull remeshed to the same number of unknowns, both without symmetry (target: the
// damaged at most 1.5 times the intact).
#include <cmath>
#include <cstdio>
#include <string>

#include "bench_util.h"
#include "breach/bem/solver.h"
#include "breach/core/case_file.h"
#include "breach/hrm/auto_lid.h"
#include "breach/hrm/damage.h"
#include "breach/hrm/remesh.h"
#include "breach/loading/condition.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/hydrostatics.h"

using namespace breach;

int main(int argc, char** argv) {
  const std::string case_path = argc > 1 ? argv[1] : "data/cases/roro-demo/case.toml";
  // 1. Remeshing: the reshaped ro-ro hull of about 50,000 panels.
  {
    const auto hull = meshtool::GenerateRoro({}, 3.0 * std::sqrt(1972.0 / (1.25 * 50000.0)));
    const auto c = core::ParseCase(
        "[ship]\nmesh = \"hull.gdf\"\nmass_kg = 2.1487e7\ncog_m = [77.79, 0.0, 10.9]\ndepth_m = 9.5\n"
        "[[compartment]]\nname = \"wing\"\nbox = { x_m = [77.0, 93.0], y_m = [-13.5, -8.1], z_m = [0.0, 9.5] }\n"
        "[[opening]]\nname = \"damage\"\nsolas_position_x_m = 85.0\n",
        "bench.toml");
    const auto model = hrm::BuildDamageModel(loading::DamageSpecOf(c), hull);
    const double t0 = bench::Seconds();
    const auto thin = hrm::ReshapeHullThin(hull, model);
    const double t1 = bench::Seconds();
    double area = 0.0;
    for (std::size_t i = 0; i < thin.body.num_panels(); ++i) area += thin.body.Geometry(i).area;
    const double size = std::sqrt(area / static_cast<double>(hull.num_panels()) / 0.433);
    const auto remeshed = hrm::RemeshForPanels(thin.body, size, "bench");
    const double t2 = bench::Seconds();
    std::printf("hull panels %zu; reshaped (thin) body %zu panels + plating %zu in %.2f s (CGAL Booleans)\n", hull.num_panels(), thin.body.num_panels(),
                thin.plating.num_panels(), t1 - t0);
    std::printf("remeshing the body to %.3f m: %zu panels in %.2f s (target < 10 s)\n", size, remeshed.num_panels(), t2 - t1);
  }
  // 2. One frequency, damaged against intact at the same number of unknowns.
  const loading::LoadingCondition st = loading::LoadCondition(case_path);
  const loading::DamagedCondition dmg = loading::AnalyseDamage(st);
  const double tb0 = bench::Seconds();
  const loading::DamagedBody body = loading::DamagedBodyOf(st, dmg);
  const double tb1 = bench::Seconds();
  const std::size_t n_dmg = body.body.wet.mesh.num_panels() + body.plating.num_panels();
  bem::BemOptions o;
  o.headings_rad = {1.5707963267948966};
  o.reference_point_m = body.body.reference_point_m;
  const double omega = 0.6;
  const bem::BemSolver damaged(body.body.wet.mesh, o, body.lid, bem::SymmetryPlanes{}, body.plating);
  const auto rd = damaged.Solve(omega);
  // The intact hull at its equilibrium, remeshed until it has the damaged ship's unknowns.
  meshtool::FloatingPosition start;
  start.z_m = st.draft_guess_m;
  const loading::FloatingBody intact = loading::BodyAtEquilibrium(st, meshtool::SolveEquilibrium(st.hull, st.options, start));
  double area = 0.0;
  for (std::size_t i = 0; i < intact.wet.mesh.num_panels(); ++i) area += intact.wet.mesh.Geometry(i).area;
  double size = std::sqrt(area / static_cast<double>(n_dmg) / 0.433);
  core::Mesh wet;
  for (int it = 0; it < 4; ++it) {
    wet = hrm::RemeshForPanels(intact.wet.mesh, size, "bench");
    size *= std::sqrt(static_cast<double>(wet.num_panels()) / static_cast<double>(n_dmg));
  }
  meshtool::WettedSurface ws = intact.wet;
  ws.mesh = wet;
  const core::Mesh lid = hrm::AutoLid(ws, false, false);
  bem::BemOptions oi = o;
  oi.reference_point_m = intact.reference_point_m;
  const bem::BemSolver whole(wet, oi, lid, bem::SymmetryPlanes{});
  const auto ri = whole.Solve(omega);
  const double td = rd.assembly_s + rd.factor_s + rd.solve_s, ti = ri.assembly_s + ri.factor_s + ri.solve_s;
  std::printf("damaged body for the panel method (reshape, cut, remesh, lid): %.2f s\n", tb1 - tb0);
  std::printf("damaged: %zu body + %zu thin + %zu lid unknowns: %.2f s (assembly %.2f, LU %.2f, solve %.2f)\n", body.body.wet.mesh.num_panels(),
              body.plating.num_panels(), body.lid.num_panels(), td, rd.assembly_s, rd.factor_s, rd.solve_s);
  std::printf("intact:  %zu body + %zu lid unknowns:           %.2f s (assembly %.2f, LU %.2f, solve %.2f)\n", wet.num_panels(), lid.num_panels(), ti,
              ri.assembly_s, ri.factor_s, ri.solve_s);
  const double per_d = td / std::pow(static_cast<double>(n_dmg + body.lid.num_panels()), 2.0);
  const double per_i = ti / std::pow(static_cast<double>(wet.num_panels() + lid.num_panels()), 2.0);
  std::printf("ratio damaged / intact: %.2f (per unknown squared %.2f; target <= 1.5)\n", td / ti, per_d / per_i);
  return 0;
}
