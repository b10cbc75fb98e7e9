// The shallow-water solver (runtime/shallow_water.h) against closed forms: Ritter's dry-bed and
// Stoker's wet-bed dam breaks (../shared/reference/physics.md; Toro 2001), linear sloshing, mass
// conservation with an inflow, and the pressure loads of water at rest in a heeled tank against
// the rigid lump (weight at the centroid of the tilted water).
#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <vector>

#include "breach/core/error.h"
#include "breach/runtime/shallow_water.h"
#include "support/convergence.h"

using namespace breach;
using runtime::ShallowWater;

namespace {

constexpr double kG = 9.81;  // physics.md's dam-break figures use g = 9.81

runtime::FrameMotion Upright() {
  runtime::FrameMotion m;
  m.gravity_m_s2 = core::Vec3(0.0, 0.0, -kG);
  return m;
}

// A 100 m channel, dam at x = 0, h0 = 1 m upstream, h1 downstream, nx cells, run to t.
ShallowWater DamBreak(int nx, double h1, double t, runtime::WafLimiter limiter = runtime::WafLimiter::kVanLeer) {
  runtime::SwsGrid grid;
  grid.x0_m = -50.0;
  grid.length_x_m = 100.0;
  grid.nx = nx;
  runtime::SwsOptions o;
  o.limiter = limiter;
  ShallowWater sws(grid, o);
  sws.SetState([h1](double x, double) { return x < 0.0 ? 1.0 : h1; });
  sws.Advance(t, Upright());
  return sws;
}

// Ritter: h = (2 c0 - x/t)^2 / (9 g) on -c0 <= x/t <= 2 c0.
double Ritter(double x, double t) {
  const double c0 = std::sqrt(kG), s = x / t;
  if (s <= -c0) return 1.0;
  if (s >= 2.0 * c0) return 0.0;
  return (2.0 * c0 - s) * (2.0 * c0 - s) / (9.0 * kG);
}

// Stoker's solution for h1 > 0: the rarefaction, the plateau h_m, the shock at S.
struct Stoker {
  double h1, hm, um, s;
  double Depth(double x, double t) const {
    const double c0 = std::sqrt(kG), cm = std::sqrt(kG * hm), r = x / t;
    if (r <= -c0) return 1.0;
    if (r <= um - cm) return (2.0 * c0 - r) * (2.0 * c0 - r) / (9.0 * kG);
    if (r <= s) return hm;
    return h1;
  }
};
// physics.md's table.
const Stoker kStoker[] = {{0.5, 0.72692, 0.92336, 2.95792},
                          {0.1, 0.39617, 2.32135, 3.10513},
                          {0.05, 0.31009, 2.77595, 3.30962},
                          {0.01, 0.17118, 3.67245, 3.90030},
                          {0.001, 0.06683, 4.64480, 4.71536}};

double L1(const ShallowWater& s, const std::function<double(double)>& exact, double lo = -1e30, double hi = 1e30) {
  double e = 0.0;
  for (int i = 0; i < s.grid().nx; ++i)
    if (s.x(i) >= lo && s.x(i) <= hi) e += std::abs(s.depth(i, 0) - exact(s.x(i))) * s.grid().dx();
  return e;
}

}  // namespace

TEST_CASE("Shallow water: Ritter's dry-bed dam break, L1 error converging and the front where it must be",
          "[verification][sws]") {
  // 100, 200, 1000 and 4000 cells on 100 m at t = 0.5, 1, 2 s. The front: the last cell deeper
  // than 1 mm, against the exact 1 mm contour x = (2 c0 - sqrt(9 g 0.001)) t. Both errors are
  // first order: the start from a discontinuity puts an O(dx) error into the centred fan that no
  // scheme removes later (the L1 error is the same at every t; compare the smooth test below),
  // and the front lags by a fixed number of cells (12-16 here) at every resolution.
  const double c0 = std::sqrt(kG);
  for (double t : {0.5, 1.0, 2.0}) {
    std::vector<double> errors, lags;
    for (int nx : {100, 200, 1000, 4000}) {
      const ShallowWater s = DamBreak(nx, 0.0, t);
      errors.push_back(L1(s, [t](double x) { return Ritter(x, t); }));
      double front = -50.0;
      for (int i = 0; i < nx; ++i)
        if (s.depth(i, 0) > 1e-3) front = s.x(i);
      lags.push_back((2.0 * c0 - std::sqrt(9.0 * kG * 1e-3)) * t - front);
      CHECK(s.Volume() == Approx(50.0).epsilon(1e-13));  // mass to round-off
      CHECK(lags.back() < 18.0 * s.grid().dx());
    }
    INFO("t = " << t << " s: L1 " << errors[0] << ", " << errors[1] << ", " << errors[2] << ", " << errors[3]
                << "; front lag " << lags[0] << ", " << lags[1] << ", " << lags[2] << ", " << lags[3] << " m");
    for (std::size_t k = 1; k < errors.size(); ++k) {
      CHECK(errors[k] < errors[k - 1]);
      CHECK(lags[k] < lags[k - 1]);
    }
    CHECK(std::log(errors[2] / errors[3]) / std::log(4.0) > 0.9);
    CHECK(errors[3] < 0.02);
    if (t == 2.0) CHECK(lags[3] < 0.04 * 2.0 * c0 * t);  // within 4 % of the distance run
  }
}

TEST_CASE("Shallow water: the first-order HLLC scheme meets the quoted dam-break errors", "[regression][sws]") {
  // physics.md quotes L1 about 5.8e-3, 1.9e-3, 6.4e-4 for a first-order HLLC scheme with 400,
  // 1600, 6400 cells on h1 = 0.1. The figures are those of a 2 m domain with the dam in the
  // middle (the L1 error of this self-similar problem is proportional to the domain's length and
  // does not depend on t); within 12 %.
  const double quoted[] = {5.8e-3, 1.9e-3, 6.4e-4};
  int k = 0;
  for (int nx : {400, 1600, 6400}) {
    runtime::SwsGrid grid;
    grid.x0_m = -1.0;
    grid.length_x_m = 2.0;
    grid.nx = nx;
    runtime::SwsOptions o;
    o.limiter = runtime::WafLimiter::kNone;
    ShallowWater s(grid, o);
    s.SetState([](double x, double) { return x < 0.0 ? 1.0 : 0.1; });
    const double t = 0.1;
    s.Advance(t, Upright());
    const double e = L1(s, [t](double x) { return kStoker[1].Depth(x, t); });
    INFO(nx << " cells: L1 " << e);
    CHECK(e == Approx(quoted[k++]).epsilon(0.12));
  }
}

TEST_CASE("Shallow water: Stoker's wet-bed dam breaks, plateau depth and shock speed within 1 % at 4000 cells",
          "[verification][sws]") {
  const double t = 4.0;
  for (const Stoker& st : kStoker) {
    const ShallowWater s = DamBreak(4000, st.h1, t, runtime::WafLimiter::kSuperbee);
    const double cm = std::sqrt(kG * st.hm);
    // The plateau's middle, and the shock where the depth crosses (h_m + h1) / 2.
    const double mid = 0.5 * ((st.um - cm) + st.s) * t;
    double plateau = 0.0, shock = 0.0;
    for (int i = 0; i + 1 < 4000; ++i) {
      if (s.x(i) <= mid && s.x(i + 1) > mid) plateau = s.depth(i, 0);
      const double half = 0.5 * (st.hm + st.h1), a = s.depth(i, 0), b = s.depth(i + 1, 0);
      if (s.x(i) > mid && a >= half && b < half) shock = s.x(i) + (a - half) / (a - b) * s.grid().dx();
    }
    INFO("h1 = " << st.h1 << ": plateau " << plateau << " m (exact " << st.hm << "), shock speed " << shock / t
                 << " m/s (exact " << st.s << ")");
    CHECK(plateau == Approx(st.hm).epsilon(0.01));
    CHECK(shock / t == Approx(st.s).epsilon(0.01));
  }
  // Second order where the flow is smooth. Started from the dam (a discontinuity) the error in
  // the fan is first order whatever the scheme (the O(dx) error of the first steps, when the fan
  // spans a few cells, is carried along: orders 1.0 measured here, asserted below 1.2); started
  // from the exact solution at t0 = 1 s, when the fan is resolved, the same scheme converges at
  // second order in the fan (away from its kinks at the head and the tail).
  const Stoker& st = kStoker[1];
  const double c0 = std::sqrt(kG), cm = std::sqrt(kG * st.hm);
  const double lo = (-c0 + 0.3) * t, hi = (st.um - cm - 0.3) * t;
  auto speed = [&](double x, double at) {
    const double r = x / at;
    if (r <= -c0) return 0.0;
    if (r <= st.um - cm) return 2.0 * (c0 + r) / 3.0;
    return r <= st.s ? st.um : 0.0;
  };
  std::vector<double> from_dam, from_resolved;
  for (int nx : {500, 1000, 2000, 4000}) {
    from_dam.push_back(L1(DamBreak(nx, st.h1, t), [&](double x) { return st.Depth(x, t); }, lo, hi));
    runtime::SwsGrid grid;
    grid.x0_m = -50.0;
    grid.length_x_m = 100.0;
    grid.nx = nx;
    ShallowWater s(grid);
    s.SetState([&](double x, double) { return st.Depth(x, 1.0); }, [&](double x, double) { return speed(x, 1.0); });
    s.Advance(t - 1.0, Upright());
    from_resolved.push_back(L1(s, [&](double x) { return st.Depth(x, t); }, lo, hi));
  }
  const auto p_dam = test::ObservedOrders(from_dam, 2.0), p_res = test::ObservedOrders(from_resolved, 2.0);
  INFO("fan L1 from the dam " << from_dam[0] << ", " << from_dam[1] << ", " << from_dam[2] << ", " << from_dam[3]
                              << " (orders " << p_dam[0] << ", " << p_dam[1] << ", " << p_dam[2] << "); from t0 = 1 s "
                              << from_resolved[0] << ", " << from_resolved[1] << ", " << from_resolved[2] << ", "
                              << from_resolved[3] << " (orders " << p_res[0] << ", " << p_res[1] << ", " << p_res[2] << ")");
  CHECK(p_dam.back() < 1.2);
  CHECK(p_res[1] > 1.8);
  CHECK(p_res[2] > 1.8);
}

TEST_CASE("Shallow water: a linear sloshing mode of a shallow tank oscillates at its natural frequency",
          "[verification][sws]") {
  // L = 1 m, h = 0.03 m (physics.md: w1 = 1.7018 rad/s with the full dispersion relation; the
  // shallow-water limit pi sqrt(g h) / L is 0.15 % above it). A 0.1 mm first mode, 200 cells; the
  // period from the zero crossings of the elevation at the wall over 5 periods.
  runtime::SwsGrid grid;
  grid.length_x_m = 1.0;
  grid.nx = 200;
  ShallowWater s(grid);
  const double h = 0.03, a = 1e-4, pi = std::acos(-1.0);
  s.SetState([&](double x, double) { return h + a * std::cos(pi * x); });
  const double dt = 0.002;
  std::vector<double> crossings;
  double prev = a, t = 0.0;
  while (crossings.size() < 11 && t < 30.0) {
    s.Advance(dt, Upright());
    t += dt;
    const double eta = s.depth(0, 0) - h;
    if ((eta < 0.0) != (prev < 0.0)) crossings.push_back(t - dt * eta / (eta - prev));
    prev = eta;
  }
  REQUIRE(crossings.size() == 11);
  const double omega = pi / ((crossings.back() - crossings.front()) / 10.0);
  INFO("omega " << omega << " rad/s");
  CHECK(omega == Approx(1.7018).epsilon(0.01));
  CHECK(s.Volume() == Approx(h).epsilon(1e-12));
}

namespace {
// Chester & Bones' shallow tank (physics.md: L = 0.6096 m, h = 0.0508 m, h/L = 0.0833) swayed
// x = a cos(w t) at the shallow-water resonance w = pi sqrt(g h) / L, 200 cells, from rest for 60
// periods. Returned: the range of the wall's elevation over the last 10 periods and the largest
// surface slope then, against the linear standing wave's k A.
struct Bore {
  double range = 0.0, slope = 0.0;
};
Bore ChesterBones(double a) {
  const double len = 0.6096, depth = 0.0508, pi = std::acos(-1.0);
  runtime::SwsGrid grid;
  grid.length_x_m = len;
  grid.nx = 200;
  ShallowWater s(grid);
  s.SetState([&](double, double) { return depth; });
  const double w = pi * std::sqrt(kG * depth) / len, period = 2.0 * pi / w, dt = period / 200.0;
  double lo = 1e9, hi = -1e9, slope = 0.0;
  for (int k = 0; k < 200 * 60; ++k) {
    runtime::FrameMotion m = Upright();
    m.acceleration_m_s2 = core::Vec3(-a * w * w * std::cos(w * s.time_s()), 0.0, 0.0);
    s.Advance(dt, m);
    if (k >= 200 * 50) {
      lo = std::min(lo, s.depth(0, 0)), hi = std::max(hi, s.depth(0, 0));
      for (int i = 0; i + 1 < grid.nx; ++i) slope = std::max(slope, std::abs(s.depth(i + 1, 0) - s.depth(i, 0)) / grid.dx());
    }
  }
  return {hi - lo, slope};
}
}  // namespace

TEST_CASE("Shallow water: Chester & Bones' tank swayed at resonance forms a travelling bore", "[verification][sws]") {
  // Qualitative (their measured heights are not in ../shared/reference): at resonance a
  // nondispersive shallow tank carries a bore running to and fro (Chester 1968; Verhagen & van
  // Wijngaarden 1965), its energy lost in the jump balancing the forcing. Asserted: (1) at their
  // forcing a / L = 0.001254 the steady surface is a bore: its steepest slope is at least 5 times
  // the slope k H / 2 of a sinusoidal standing wave of the same height; (2) the response is the
  // resonant bore's, not a damped linear oscillator's: forcing 4 times smaller leaves a wave
  // about half as high (the resonant bore's height grows as the square root of the forcing; a
  // linear response would fall 4 times), asserted a ratio within 1.6-2.6.
  const double len = 0.6096, pi = std::acos(-1.0);
  const Bore strong = ChesterBones(0.001254 * len), weak = ChesterBones(0.001254 * len / 4.0);
  const double sine_slope = pi / len * strong.range / 2.0;
  INFO("wall elevation range " << strong.range << " m (h = 0.0508 m), steepest slope " << strong.slope << " vs a sine's " << sine_slope
                               << "; forcing / 4: range " << weak.range << " m, ratio " << strong.range / weak.range);
  CHECK(strong.slope > 5.0 * sine_slope);
  CHECK(strong.range / weak.range > 1.6);
  CHECK(strong.range / weak.range < 2.6);
}

TEST_CASE("Shallow water: down-flooding onto a dry deck spreads symmetrically and holds exactly what flowed in",
          "[verification][sws]") {
  // A 1 m x 1 m deck opening at the centre of a 20 m x 20 m deck, constant head H = 1 m:
  // Q = Cd A sqrt(2 g H), Cd = 0.6.
  runtime::SwsGrid grid;
  grid.x0_m = grid.y0_m = -10.0;
  grid.length_x_m = grid.length_y_m = 20.0;
  grid.nx = grid.ny = 80;
  ShallowWater s(grid);
  s.SetState([](double, double) { return 0.0; });
  const runtime::SwsInflow in{-0.5, 0.5, -0.5, 0.5, 0.6 * std::sqrt(2.0 * kG), 0.0, 0.0};
  for (int k = 0; k < 20; ++k) s.Advance(0.1, Upright(), {&in, 1});
  const double q = 0.6 * std::sqrt(2.0 * kG) * 2.0;
  CHECK(s.inflow_volume_m3() == Approx(q).epsilon(1e-12));
  CHECK(std::abs(s.Volume() - s.inflow_volume_m3()) < 1e-12 * q);
  double hmax = 0.0, mirror = 0.0, transpose = 0.0;
  const int n = grid.nx;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      hmax = std::max(hmax, s.depth(i, j));
      mirror = std::max({mirror, std::abs(s.depth(i, j) - s.depth(n - 1 - i, j)), std::abs(s.depth(i, j) - s.depth(i, n - 1 - j))});
      transpose = std::max(transpose, std::abs(s.depth(i, j) - s.depth(j, i)));
    }
  INFO("max depth " << hmax << " m; mirror asymmetry " << mirror << " m, x-y asymmetry " << transpose << " m");
  // Mirror images agree to 1e-4 of the depth (the TVD limiter amplifies round-off where it
  // switches near extrema; first-order and unlimited fluxes keep 1e-16); x and y to 2 % (the
  // dimensional splitting alternates X-Y and Y-X).
  CHECK(mirror < 1e-3 * hmax);
  CHECK(transpose < 2e-2 * hmax);
  // The water has spread but not yet reached the deck edge (front speed ~ 2 sqrt(g h)).
  CHECK(s.depth(0, n / 2) == 0.0);
  CHECK(s.depth(n / 2, n / 2) > 0.0);
}

TEST_CASE("Shallow water: water at rest in a heeled tank stays at rest and loads the ship as the rigid lump",
          "[verification][sws]") {
  // A 10 m x 8 m tank floor at z0 = 1 m, 1 m of water, the ship heeled 10 deg (gravity in ship
  // components (0, g sin phi, -g cos phi)... here phi positive to starboard puts gravity along +y
  // in the ship frame): free surface level in the earth frame, h = h0 + (y - yc) tan phi.
  runtime::SwsGrid grid;
  grid.x0_m = 20.0;
  grid.y0_m = -4.0;
  grid.z0_m = 1.0;
  grid.length_x_m = 10.0;
  grid.length_y_m = 8.0;
  grid.nx = 20;
  grid.ny = 40;
  ShallowWater s(grid);
  const double phi = 10.0 * std::acos(-1.0) / 180.0, h0 = 1.0;
  runtime::FrameMotion m;
  m.gravity_m_s2 = core::Vec3(0.0, kG * std::sin(phi), -kG * std::cos(phi));
  s.SetState([&](double, double y) { return h0 + y * std::tan(phi); });
  s.Advance(20.0, m);
  double speed = 0.0;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) speed = std::max(speed, std::hypot(s.u(i, j), s.v(i, j)));
  INFO("largest velocity after 20 s: " << speed << " m/s");
  CHECK(speed < 2e-3);  // against sqrt(g h0) = 2.2 m/s: the scheme is close to well balanced
  // The rigid lump: weight rho V g_s at the centroid of the wedge of water.
  const double rho = 1025.0, b = 8.0, l = 10.0, slope = std::tan(phi);
  const double v = h0 * b * l;
  const double yc = slope * b * b / (12.0 * h0);  // centroid of the trapezoid in y
  const double zc = 1.0 + (h0 * h0 + slope * slope * b * b / 12.0) / (2.0 * h0);
  const core::Vec3 centroid(25.0, yc, zc), weight = rho * v * m.gravity_m_s2;
  const runtime::SwsLoads loads = s.Loads(m);
  CHECK((loads.force_n - weight).norm() < 2e-3 * weight.norm());
  CHECK((loads.moment_nm - centroid.cross(weight)).norm() < 1e-2 * (centroid.cross(weight)).norm());
  CHECK(s.Volume() == Approx(v).epsilon(1e-12));
}

TEST_CASE("Shallow water: bad input and lost state get clear messages", "[unit][sws]") {
  runtime::SwsGrid grid;
  grid.nx = 3;
  CHECK_THROWS_WITH(ShallowWater(grid), Catch::Contains("nx = 3 cells is too coarse"));
  grid.nx = 10;
  runtime::SwsOptions o;
  o.courant = 1.2;
  CHECK_THROWS_WITH(ShallowWater(grid, o), Catch::Contains("Courant number must lie in (0, 1]"));
  ShallowWater s(grid);
  CHECK_THROWS_WITH(s.SetState([](double x, double) { return x > 0.5 ? -0.1 : 0.2; }),
                    Catch::Contains("needs a finite depth >= 0") && Catch::Contains("found depth -0.1"));
  s.SetState([](double, double) { return 0.1; });
  const runtime::SwsInflow away{5.0, 6.0, 5.0, 6.0, 1.0, 0.0, 0.0};
  CHECK_THROWS_WITH(s.Advance(0.1, Upright(), {&away, 1}), Catch::Contains("covers no cell centre"));
}

TEST_CASE("Shallow water: two threads give the same water as one, bit for bit, fronts and all", "[unit][sws]") {
  // The threads own blocks of rows and sweep across them with halos of the neighbours' rows
  // (runtime/shallow_water.cpp): the halo must hold everything a cell's update reads, the
  // positivity limit included. Two flows in a rolling, yawing frame (every source term): a dam
  // breaking across y onto a dry floor, and a thin layer torn apart at y = 0, exactly the
  // boundary between the two blocks, which drains the cells there (the positivity limit acts on
  // the faces at the boundary). On grids whose blocks are wide and narrow (6 rows: blocks of 3).
  for (int ny : {6, 48})
    for (int flow : {0, 1}) {
      CAPTURE(ny, flow);
      runtime::SwsGrid grid;
      grid.x0_m = -20.0, grid.length_x_m = 40.0;
      grid.y0_m = flow == 0 ? -10.0 : -3.0, grid.length_y_m = flow == 0 ? 20.0 : 6.0;
      grid.nx = 400, grid.ny = ny;  // over the solver's threshold for sharing out (2048 cells)
      auto run = [&](int threads) {
        const int before = omp_get_max_threads();
        omp_set_num_threads(threads);
        ShallowWater s(grid);
        if (flow == 0)
          s.SetState([](double x, double y) { return y < 0.5 * std::sin(0.3 * x) ? 1.0 : 0.0; });
        else
          s.SetState([](double, double) { return 0.05; }, {}, [](double, double y) { return y > 0.0 ? 3.0 : -3.0; });
        for (int k = 0; k < 12; ++k) {  // 0.6 s: the dam's front has run 3-4 m of the 10
          const double t = 0.05 * k, roll = 0.1 * std::sin(1.3 * t);
          runtime::FrameMotion m;
          m.gravity_m_s2 = core::Vec3(0.0, kG * std::sin(roll), -kG * std::cos(roll));
          m.angular_velocity_rad_s = core::Vec3(0.13 * std::cos(1.3 * t), 0.0, 0.02);
          m.angular_acceleration_rad_s2 = core::Vec3(-0.17 * std::sin(1.3 * t), 0.0, 0.0);
          s.Advance(0.05, m);
        }
        omp_set_num_threads(before);
        return s;
      };
      const ShallowWater one = run(1), two = run(2);
      REQUIRE(one.substeps() == two.substeps());
      int differ = 0, dry = 0, wet = 0;
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
          differ += one.depth(i, j) != two.depth(i, j) || one.u(i, j) != two.u(i, j) || one.v(i, j) != two.v(i, j);
          (one.depth(i, j) > 1e-3 ? wet : dry) += 1;  // below 1 mm: a front's thin edge, drained, or dry
        }
      CHECK(differ == 0);
      CHECK(dry >= grid.nx / 4);  // the flow has fronts or drained cells in it
      CHECK(wet > 0);
    }
}
