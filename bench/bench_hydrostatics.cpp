// One hydrostatic evaluation (clip + integrals) versus panel count, and a full free-trim GZ curve.
// Targets (issue 3): one evaluation of a 200,000-panel hull under 20 ms; a 91-angle free-trim GZ
// curve on a 50,000-panel hull under 1 s; linear scaling with the panel count.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench_util.h"
#include "breach/core/units.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/hydrostatics.h"

using namespace breach;

int main() {
  meshtool::RoroParticulars particulars;
  meshtool::HydrostaticsOptions o;
  o.reference_point_m = o.pivot_m = {77.79, 0, 6.3};
  o.cog_m = {77.79, 0, 10.9};
  o.mass_kg = 2.1487e7;
  std::printf("%10s %12s %14s\n", "panels", "eval (ms)", "ns per panel");
  for (double target : {12500.0, 25000.0, 50000.0, 100000.0, 200000.0}) {
    const double h = 3.0 * std::sqrt(1972.0 / (1.25 * target));  // stations and girth points scale as 1/h
    const auto hull = meshtool::GenerateRoro(particulars, h);
    meshtool::FloatingPosition p;
    p.z_m = 6.3;
    p.heel_rad = core::DegToRad(20);
    std::vector<double> t;
    for (int rep = 0; rep < 15; ++rep) {
      const double t0 = bench::Seconds();
      const auto hs = meshtool::ComputeHydrostatics(hull, p, o);
      t.push_back(bench::Seconds() - t0);
      if (hs.volume_m3 <= 0) return 1;
    }
    std::sort(t.begin(), t.end());
    std::printf("%10zu %12.3f %14.1f\n", hull.num_panels(), 1e3 * t[t.size() / 2], 1e9 * t[t.size() / 2] / hull.num_panels());
  }
  const auto hull = meshtool::GenerateRoro(particulars, 3.0 * std::sqrt(1972.0 / (1.25 * 50000.0)));
  meshtool::GzOptions g;
  for (int d = -10; d <= 80; ++d) g.heel_rad.push_back(core::DegToRad(d));
  const double t0 = bench::Seconds();
  const auto curve = meshtool::ComputeGzCurve(hull, o, g);
  const double t1 = bench::Seconds();
  std::size_t ok = 0;
  for (const auto& p : curve.points) ok += p.converged;
  std::printf("GZ curve, free trim, %zu angles (%zu converged) on %zu panels: %.3f s (target < 1 s)\n", g.heel_rad.size(), ok,
              hull.num_panels(), t1 - t0);
  return 0;
}
