// The time-domain runtime's cost (docs/performance.md): the nonlinear Froude-Krylov and
// hydrostatic loads on the bundled ro-ro's hull per evaluation (calm water, a regular wave, an
// irregular sea), the flooding model's, and a simulated stretch of the bundled case in regular
// beam waves with its real-time factor and the time per step split by load. A 100-run irregular
// TTC sweep's scaling with threads is measured by `breach ttc --threads` (see performance.md).
//
//   bench_runtime [CASE] [--duration S]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench_util.h"
#include "breach/loading/simulation.h"

using namespace breach;

int main(int argc, char** argv) {
  std::string path = std::string(BREACH_SOURCE_DIR) + "/data/cases/roro-demo/case.toml";
  double duration = 300.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--duration") == 0 && i + 1 < argc) duration = std::atof(argv[++i]);
    else path = argv[i];
  }
  const auto cond = loading::LoadCondition(path);
  loading::SimulationOverrides ov;
  ov.duration_s = duration;
  auto sim = loading::PrepareSimulation(cond, ov);
  const auto& s = sim.setup;
  const auto pose = runtime::PoseOf(s.position0, s.reference_ship_m);
  std::printf("bench_runtime: %s, %zu triangles for the nonlinear loads\n", path.c_str(), s.hull->triangles());
  auto time_loads = [&](const runtime::Sea& sea, const char* what) {
    const int n = 400;
    const double t0 = bench::Seconds();
    double sink = 0.0;
    for (int i = 0; i < n; ++i) sink += s.hull->Evaluate(sea, 0.05 * i, pose, s.reference_ship_m).force_n.z();
    const double per = (bench::Seconds() - t0) / n;
    std::printf("  loads, %-44s %8.1f us per evaluation (%.1f ns per triangle)  [%g]\n", what, per * 1e6, per * 1e9 / static_cast<double>(s.hull->triangles()), sink * 0.0);
  };
  const runtime::Sea calm({}, std::nullopt, 1025.0, 9.80665);
  time_loads(calm, "calm water");
  time_loads(*sim.sea, sim.wave_text.c_str());
  runtime::Spectrum sp;
  sp.hs_m = 4.0;
  sp.tp_s = 11.0;
  for (std::size_t n : {10, 50, 200}) {
    const auto irr = runtime::Sea::Irregular(sp, 1.5708, 3600.0, 1, std::nullopt, 1025.0, 9.80665, n);
    time_loads(irr, ("JONSWAP sea, " + std::to_string(n) + " components").c_str());
  }
  if (s.flooding) {
    const int n = 400;
    std::vector<double> water(s.flooding->compartments().size(), 0.0);
    for (std::size_t k = 0; k < water.size(); ++k) water[k] = 0.5 * s.flooding->compartments()[k].capacity_m3();
    const double t0 = bench::Seconds();
    for (int i = 0; i < n; ++i) (void)s.flooding->Evaluate(*sim.sea, 0.05 * i, pose, water);
    std::size_t tri = 0;
    for (const auto& c : s.flooding->compartments()) tri += c.triangles();
    std::printf("  flooding model (%zu lumps of %zu triangles, %zu openings): %.1f us per evaluation (level searched from the linear estimate)\n", water.size(), tri,
                s.flooding->openings().size(), (bench::Seconds() - t0) / n * 1e6);
  }
  const auto r = runtime::Simulate(sim.setup);
  const double simulated = r.series.t_s.back();
  std::printf("  simulation: %.0f s simulated in %.2f s wall clock: %.1f x real time (one core); %zu steps, %zu load evaluations\n", simulated,
              r.time_total_s, simulated / r.time_total_s, r.steps, r.rhs_evaluations);
  std::printf("  per step: nonlinear loads %.0f us, flooding %.0f us, radiation and diffraction %.0f us, the rest %.0f us\n",
              r.time_pressure_s / r.steps * 1e6, r.time_flooding_s / r.steps * 1e6, r.time_radiation_s / r.steps * 1e6,
              (r.time_total_s - r.time_pressure_s - r.time_flooding_s - r.time_radiation_s) / r.steps * 1e6);
  std::printf("  one simulated hour: %.1f s wall clock (target: 3.6 s, 1000 x real time)\n", 3600.0 * r.time_total_s / simulated);
  // What the case's step and pressure mesh cost in accuracy: the same run at a fifth of the step
  // on the ship's own mesh (the reference), and at a fifth of the step on the case's mesh.
  if (cond.case_file && cond.case_file->simulation) {
    auto compare = [&](bool ship_mesh, const char* what) {
      auto c = cond;
      c.case_file->simulation->time_step_s = s.dt_s / 5.0;
      if (ship_mesh) c.case_file->simulation->pressure_mesh.clear();
      auto ref = loading::PrepareSimulation(c, ov);
      const auto rr = runtime::Simulate(ref.setup);
      // Roll and heave at the case's output times (every fifth reference step).
      double worst_roll = 0.0, peak_roll = 0.0, worst_heave = 0.0, peak_heave = 0.0;
      for (std::size_t k = 0; k < r.series.t_s.size() && 5 * k < rr.series.t_s.size(); ++k) {
        const auto& a = r.series.position[k];
        const auto& b = rr.series.position[5 * k];
        worst_roll = std::max(worst_roll, std::abs(a[3] - b[3]));
        peak_roll = std::max(peak_roll, std::abs(b[3]));
        worst_heave = std::max(worst_heave, std::abs(a[2] - b[2]));
        peak_heave = std::max(peak_heave, std::abs(b[2] - rr.series.position[0][2]));
      }
      std::printf("  against %s at %.3g s (%.1f s wall clock): roll differs by at most %.3f deg (%.2f %% of its largest, %.2f deg), heave by %.3f m (%.2f %% of its largest excursion)\n",
                  what, s.dt_s / 5.0, rr.time_total_s, worst_roll * 180.0 / 3.14159265358979, 100.0 * worst_roll / peak_roll, peak_roll * 180.0 / 3.14159265358979,
                  worst_heave, 100.0 * worst_heave / peak_heave);
    };
    compare(false, "the same loads mesh");
    if (!cond.case_file->simulation->pressure_mesh.empty()) compare(true, "the ship's own mesh");
  }
  return 0;
}
