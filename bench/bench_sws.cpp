// Shallow-water solver throughput (docs/performance.md): cell updates per second of the 2-D
// WAF-HLLC scheme (one update = one cell through both directional sweeps and the sources), on one
// thread and on all, for a sloshing tank of 200 x 80 and 1000 x 1000 cells; the memory the scheme
// streams per update against this machine's copy bandwidth; and the ro-ro vehicle deck
// (about 100 x 40 cells) against real time.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "bench_util.h"
#include "breach/runtime/multimodal.h"
#include "breach/runtime/shallow_water.h"

using namespace breach;

namespace {

// A tank with a 1 % first-mode disturbance in a ship rolling 5 deg at 0.5 rad/s.
struct Run {
  double seconds = 0.0, updates = 0.0, simulated = 0.0;
};

Run Slosh(int nx, int ny, double lx, double ly, double depth, double simulated_s) {
  runtime::SwsGrid grid;
  grid.x0_m = -0.5 * lx;
  grid.y0_m = -0.5 * ly;
  grid.length_x_m = lx;
  grid.length_y_m = ly;
  grid.nx = nx;
  grid.ny = ny;
  runtime::ShallowWater s(grid);
  const double pi = std::acos(-1.0);
  s.SetState([&](double, double y) { return depth * (1.0 + 0.01 * std::sin(pi * y / ly)); });
  const double dt = 0.02;  // the ship's time step
  const double t0 = bench::Seconds();
  for (double t = 0.0; t < simulated_s - 1e-12; t += dt) {
    const double roll = 5.0 * pi / 180.0 * std::sin(0.5 * t), rate = 5.0 * pi / 180.0 * 0.5 * std::cos(0.5 * t);
    runtime::FrameMotion m;
    m.gravity_m_s2 = core::Vec3(0.0, 9.80665 * std::sin(roll), -9.80665 * std::cos(roll));
    m.angular_velocity_rad_s = core::Vec3(rate, 0.0, 0.0);
    m.angular_acceleration_rad_s2 = core::Vec3(-0.5 * 0.5 * 5.0 * pi / 180.0 * std::sin(0.5 * t), 0.0, 0.0);
    s.Advance(dt, m);
  }
  Run r;
  r.seconds = bench::Seconds() - t0;
  r.updates = static_cast<double>(s.substeps()) * nx * ny;
  r.simulated = simulated_s;
  return r;
}

// Copy bandwidth (read + write bytes per second) of a 256 MiB buffer.
double CopyBandwidth() {
  const std::size_t n = (256u << 20) / sizeof(double);
  std::vector<double> a(n, 1.0), b(n, 0.0);
  double best = 0.0;
  for (int k = 0; k < 5; ++k) {
    const double t0 = bench::Seconds();
    std::memcpy(b.data(), a.data(), n * sizeof(double));
    const double s = bench::Seconds() - t0;
    best = std::max(best, 2.0 * n * sizeof(double) / s);
    a[k] = b[n - 1 - k];
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  // An argument picks the cases whose name contains it ("deck", "tank", "1000", "multimodal").
  const std::string only = argc > 1 ? argv[1] : "";
  const int threads = omp_get_max_threads();
  const double bandwidth = CopyBandwidth();
  std::printf("memory copy bandwidth: %.1f GB/s (read + write)\n", bandwidth / 1e9);
  // Per cell update the scheme streams: the preparing pass reads h, hu, hv and writes G, f_x,
  // f_y and the saved state (72 bytes); each directional sweep reads h, hu, hv, G, f and writes
  // h, hu, hv into the other buffer (64 bytes, twice); the check reads h, hu, hv (24): 224 bytes.
  // The halos' few rows and the strips' scratch (in L1) are left out.
  const double bytes = 224.0;
  std::printf("%-34s %8s %10s %12s %10s %9s\n", "case", "threads", "seconds", "Mupdates/s", "GB/s", "x realtime");
  for (const auto& c : {std::tuple{"ro-ro vehicle deck 100 x 40", 100, 40, 160.0, 27.0, 0.5, 60.0},
                        std::tuple{"tank 200 x 80", 200, 80, 20.0, 8.0, 1.0, 10.0},
                        std::tuple{"grid 1000 x 1000", 1000, 1000, 100.0, 100.0, 1.0, 0.2}}) {
    double single = 0.0;
    if (!only.empty() && std::string(std::get<0>(c)).find(only) == std::string::npos) continue;
    for (int t : {1, threads}) {
      omp_set_num_threads(t);
      const auto [name, nx, ny, lx, ly, h, sim] = c;
      const Run r = Slosh(nx, ny, lx, ly, h, sim);
      const double rate = r.updates / r.seconds;
      if (t == 1) single = rate;
      std::printf("%-34s %8d %10.3f %12.2f %10.2f %9.0f%s\n", name, t, r.seconds, rate / 1e6, rate * bytes / 1e9,
                  r.simulated / r.seconds, t > 1 ? "" : "");
      if (t > 1) std::printf("%-34s %8s speed-up %.2f on %d threads\n", "", "", rate / single, t);
      if (threads == 1) break;
    }
  }
  // The multimodal method on a compartment of the ro-ro's size (16 x 21.6 m, 6 m deep, first mode
  // 1.0 rad/s, 2 % damping), rolled as above, ship steps of 0.25 s (the bundled run's): wall time
  // per simulated hour.
  omp_set_num_threads(1);
  if (!only.empty() && only != "multimodal") return 0;
  for (int modes : {4, 8, 16}) {
    runtime::ModalTank tank;
    tank.length_x_m = 16.0, tank.breadth_m = 21.6, tank.depth_m = 6.0, tank.y_min_m = -10.8;
    runtime::ModalOptions o;
    o.modes = modes;
    o.damping_ratio = 0.02;
    runtime::Multimodal mm(tank, o);
    const double pi = std::acos(-1.0), dt = 0.25, hour = 3600.0;
    const double t0 = bench::Seconds();
    double loads = 0.0;
    for (double t = 0.0; t < hour - 1e-9; t += dt) {
      const double roll = 5.0 * pi / 180.0 * std::sin(0.5 * t), rate = 5.0 * pi / 180.0 * 0.5 * std::cos(0.5 * t);
      runtime::FrameMotion m;
      m.gravity_m_s2 = core::Vec3(0.0, 9.80665 * std::sin(roll), -9.80665 * std::cos(roll));
      m.angular_velocity_rad_s = core::Vec3(rate, 0.0, 0.0);
      m.angular_acceleration_rad_s2 = core::Vec3(-0.25 * 5.0 * pi / 180.0 * std::sin(0.5 * t), 0.0, 0.0);
      loads += mm.Loads(m).moment_nm.x();
      mm.Advance(dt, m);
    }
    const double s = bench::Seconds() - t0;
    std::printf("multimodal, %2d modes, 16 x 21.6 x 6 m: one simulated hour in %.3f s (%.0f x real time, %.1f us per ship step with loads; %llu sub-steps)%s\n",
                modes, s, hour / s, 1e6 * s / (hour / dt), static_cast<unsigned long long>(mm.substeps()), loads == 0.0 ? " (no loads?)" : "");
  }
}
