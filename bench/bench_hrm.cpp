// Reshaping a 50,000-panel hull with one compartment and one opening (issue 4: target under 10 s).
#include <cmath>
#include <cstdio>

#include "bench_util.h"
#include "breach/core/case_file.h"
#include "breach/hrm/damage.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/generate.h"

using namespace breach;

int main() {
  const auto hull = meshtool::GenerateRoro({}, 3.0 * std::sqrt(1972.0 / (1.25 * 50000.0)));
  const auto c = core::ParseCase(
      "[ship]\nmesh = \"hull.gdf\"\nmass_kg = 2.1487e7\ncog_m = [77.79, 0.0, 10.9]\ndepth_m = 9.5\n"
      "[[compartment]]\nname = \"wing\"\nbox = { x_m = [77.0, 93.0], y_m = [-13.5, -8.1], z_m = [0.0, 9.5] }\n"
      "[[opening]]\nname = \"damage\"\nsolas_position_x_m = 85.0\n",
      "bench.toml");
  const double t0 = bench::Seconds();
  const auto model = hrm::BuildDamageModel(loading::DamageSpecOf(c), hull);
  const double t1 = bench::Seconds();
  const auto reshaped = hrm::ReshapeHull(hull, model);
  const double t2 = bench::Seconds();
  const bool ok = meshtool::CheckMesh(reshaped).passed();
  std::printf("hull panels          %zu\n", hull.num_panels());
  std::printf("damage model         %.3f s (compartment = box within the hull, CGAL)\n", t1 - t0);
  std::printf("reshape (Booleans)   %.3f s\n", t2 - t1);
  std::printf("total                %.3f s (target < 10 s); reshaped panels %zu, mesh check %s\n", t2 - t0, reshaped.num_panels(),
              ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
