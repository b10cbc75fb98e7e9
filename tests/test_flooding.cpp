// Flooding through openings and the rigid-lump floodwater (runtime/flooding.h): the hydraulic flow
// against its closed forms in every case of Kong's Figure 4.1, Torricelli's law for a compartment
// filling through a small bottom opening, a half-submerged side opening filling to the outside
// level, and the water's conservation.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "breach/core/error.h"
#include "breach/meshtool/generate.h"
#include "breach/runtime/flooding.h"
#include "breach/runtime/waves.h"

using namespace breach;
using core::Vec3;
using runtime::OpeningFlow;

namespace {

constexpr double kG = 9.80665;

// A vertical rectangle of width b in the plane y = 0 from z1 to z2, optionally leaning by `tilt`
// about the x axis (its heights kept: the strip at each height is b dz / cos(tilt) wide).
std::vector<Vec3> Rectangle(double b, double z1, double z2, double tilt = 0.0) {
  const double s = std::tan(tilt);
  return {Vec3(0, z1 * s, z1), Vec3(b, z1 * s, z1), Vec3(b, z2 * s, z2), Vec3(0, z2 * s, z2)};
}

// dQ/dz closed forms for a rectangle of width b between z1 < z2 (Kong 2009, Figure 4.1).
double RectangleFlow(double cd, double b, double z1, double z2, double hi, double lo) {
  const double r = std::sqrt(2.0 * kG);
  auto p = [&](double z) { return std::pow(std::max(0.0, hi - z), 1.5); };
  const double zl = std::clamp(lo, z1, z2), zh = std::clamp(hi, z1, z2);
  return cd * b * (r * std::sqrt(hi - lo) * (zl - z1) + r * (2.0 / 3.0) * (p(zl) - p(zh)));
}

}  // namespace

TEST_CASE("Flooding: the flow through a large opening in every case of Kong's Figure 4.1", "[verification][runtime]") {
  const double cd = 0.6, b = 3.0, z1 = -1.0, z2 = 1.5;
  const OpeningFlow upright("side", Rectangle(b, z1, z2), cd);
  CHECK(upright.area_m2() == Approx(b * (z2 - z1)).epsilon(1e-14));
  struct Levels {
    double out, in;
    const char* what;
  };
  const Levels cases[] = {
      {2.0, 1.8, "submerged on both sides"},
      {2.0, 0.3, "inside partly up the opening"},
      {2.0, -3.0, "inside below it, outside above it"},
      {0.4, -3.0, "outside partly up the opening, inside below"},
      {0.4, -0.2, "both levels inside the opening's height"},
      {-2.0, -3.0, "dry: both below"},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    const double expected = RectangleFlow(cd, b, z1, z2, std::max(c.out, c.in), std::min(c.out, c.in));
    CHECK(upright.Flow(c.out, c.in, kG) == Approx(expected).epsilon(1e-12).margin(1e-15));
    CHECK(upright.Flow(c.in, c.out, kG) == Approx(-expected).epsilon(1e-12).margin(1e-15));  // reversed: out of the compartment
    // The same opening leaning 30 deg (a heeled ship's side): each strip 1 / cos 30 deg wider.
    const OpeningFlow leaning("side", Rectangle(b, z1, z2, std::numbers::pi / 6.0), cd);
    CHECK(leaning.Flow(c.out, c.in, kG) == Approx(expected / std::cos(std::numbers::pi / 6.0)).epsilon(1e-12).margin(1e-15));
  }
  // A triangle (apex up): a(z) linear, the strip integral of the exact width against a fine
  // midpoint sum of b (z2 - z) / (z2 - z1) sqrt(2 g (hi - z)).
  const OpeningFlow triangle("tri", {Vec3(0, 0, z1), Vec3(b, 0, z1), Vec3(b / 2, 0, z2)}, cd);
  const double hi = 0.9;
  double sum = 0.0;
  const int n = 2'000'000;
  for (int i = 0; i < n; ++i) {
    const double z = z1 + (hi - z1) * (i + 0.5) / n;
    sum += b * (z2 - z) / (z2 - z1) * std::sqrt(2.0 * kG * (hi - z)) * (hi - z1) / n;
  }
  CHECK(triangle.Flow(hi, -5.0, kG) == Approx(cd * sum).epsilon(1e-7));
  // A small opening: the head at its centroid.
  const OpeningFlow small("hole", Rectangle(0.1, -2.05, -1.95), cd);
  CHECK(small.Flow(0.0, -1.0, kG, true) == Approx(cd * 0.01 * std::sqrt(2.0 * kG * 1.0)).epsilon(1e-12));
  CHECK(small.Flow(0.0, -3.0, kG, true) == Approx(cd * 0.01 * std::sqrt(2.0 * kG * 2.0)).epsilon(1e-12));
  // Bad input names the opening.
  CHECK_THROWS_WITH(OpeningFlow("rim", {Vec3(0, 0, 0), Vec3(1, 0, 0)}, cd), Catch::Contains("'rim'") && Catch::Contains("3 corners"));
  CHECK_THROWS_WITH(OpeningFlow("rim", Rectangle(1, 0, 1), 1.5), Catch::Contains("discharge coefficient"));
}

TEST_CASE("Flooding: the rigid lump's level holds its volume at any attitude", "[verification][runtime]") {
  const runtime::LumpCompartment box("hold", meshtool::GenerateBox(Vec3(0, 0, 0), Vec3(10, 6, 4), 2, 2, 2), 0.9);
  CHECK(box.capacity_m3() == Approx(0.9 * 240.0).epsilon(1e-12));
  core::RigidTransform upright;
  upright.translation = Vec3(0, 0, -3.0);
  const auto s = box.State(upright, 54.0);  // 54 / (0.9 * 60) = 1 m deep
  CHECK(s.level_z_earth_m == Approx(-2.0).epsilon(1e-12));
  CHECK(s.centroid_ship_m.z() == Approx(0.5).epsilon(1e-12));
  CHECK(s.free_surface_area_m2 == Approx(54.0).epsilon(1e-12));
  CHECK(s.i_xx_m4 == Approx(0.9 * 10.0 * 216.0 / 12.0).epsilon(1e-12));  // mu L B^3 / 12
  core::RigidTransform heeled = upright;
  heeled.rotation = core::RotationFromAttitude(0.4, 0.1, 0.3);
  for (double v : {1.0, 30.0, 100.0, 200.0, 215.0}) {
    const auto h = box.State(heeled, v);
    CHECK(box.WaterBelow(heeled, h.level_z_earth_m) == Approx(v).margin(1e-11 * box.capacity_m3()));
  }
  CHECK(box.State(heeled, 0.0).empty);
  CHECK(box.State(heeled, box.capacity_m3() * (1 + 1e-9)).full);
  CHECK_THROWS_AS(box.State(heeled, std::nan("")), core::NumericalError);
  CHECK_THROWS_WITH(runtime::LumpCompartment("x", meshtool::GenerateBox(Vec3(0, 0, 0), Vec3(1, 1, 1), 1, 1, 1), 0.0),
                    Catch::Contains("'x'") && Catch::Contains("permeability"));
}

namespace {

// Classical RK4 on the flooding model's volumes (the ship held still), with the sea's inflow
// integrated beside them.
struct Run {
  std::vector<double> t, water, from_sea;
};
Run Integrate(const runtime::FloodingModel& model, const runtime::Sea& sea, const core::RigidTransform& pose, double dt, double t_end) {
  Run run;
  std::vector<double> v(model.compartments().size(), 0.0);
  double sea_in = 0.0;
  auto rate = [&](double t, const std::vector<double>& x, std::vector<double>& dx, double& ds) {
    const auto r = model.Evaluate(sea, t, pose, x);
    dx = r.dvdt_m3_s;
    ds = r.from_sea_m3_s;
  };
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int n = 0; n <= steps; ++n) {
    const double t = n * dt;
    run.t.push_back(t);
    run.water.push_back(v[0]);
    run.from_sea.push_back(sea_in);
    if (n == steps) break;
    std::vector<double> k1, k2, k3, k4, tmp(v.size());
    double s1, s2, s3, s4;
    rate(t, v, k1, s1);
    for (std::size_t i = 0; i < v.size(); ++i) tmp[i] = v[i] + 0.5 * dt * k1[i];
    rate(t + 0.5 * dt, tmp, k2, s2);
    for (std::size_t i = 0; i < v.size(); ++i) tmp[i] = v[i] + 0.5 * dt * k2[i];
    rate(t + 0.5 * dt, tmp, k3, s3);
    for (std::size_t i = 0; i < v.size(); ++i) tmp[i] = v[i] + dt * k3[i];
    rate(t + dt, tmp, k4, s4);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    sea_in += dt / 6.0 * (s1 + 2 * s2 + 2 * s3 + s4);
  }
  return run;
}

}  // namespace

TEST_CASE("Flooding: a box compartment filling through a small bottom opening follows Torricelli's law", "[verification][runtime]") {
  // A 10 x 10 x 10 m compartment (permeability 0.95) whose floor lies 8 m under the calm sea, a
  // 0.1 x 0.1 m hole in it (Cd 0.6): mu A_c dd/dt = Cd A_o sqrt(2 g (H - d)), so
  // sqrt(H - d) = sqrt(H) - Cd A_o sqrt(2 g) t / (2 mu A_c), H = 8 m.
  const double mu = 0.95, ac = 100.0, ao = 0.01, cd = 0.6, depth = 8.0;
  std::vector<runtime::LumpCompartment> comps{runtime::LumpCompartment("hold", meshtool::GenerateBox(Vec3(0, 0, 0), Vec3(10, 10, 10), 1, 1, 1), mu)};
  runtime::FloodOpening hole;
  hole.name = "bottom-hole";
  hole.polygon_ship_m = {Vec3(5, 5, 0), Vec3(5.1, 5, 0), Vec3(5.1, 5.1, 0), Vec3(5, 5.1, 0)};
  hole.discharge_coefficient = cd;
  hole.small = true;
  const runtime::FloodingModel model(std::move(comps), {hole});
  core::RigidTransform pose;
  pose.translation = Vec3(0, 0, -depth);
  const auto calm = runtime::Sea::Regular(0.0, 10.0, 0.0, std::nullopt, 1025.0, kG);
  auto exact = [&](double t) {
    const double r = std::sqrt(depth) - cd * ao * std::sqrt(2.0 * kG) * t / (2.0 * mu * ac);
    return mu * ac * (depth - r * r);
  };
  // To 3/4 of the filling time (2.02e4 s), steps of 1000 s and 500 s: RK4's fourth order.
  double err[2];
  int i = 0;
  for (double dt : {1000.0, 500.0}) {
    const Run run = Integrate(model, calm, pose, dt, 15000.0);
    double worst = 0.0;
    for (std::size_t n = 0; n < run.t.size(); ++n) {
      worst = std::max(worst, std::abs(run.water[n] - exact(run.t[n])) / (mu * ac * depth));
      // Conservation: what came in from the sea is what the compartment holds.
      REQUIRE(std::abs(run.from_sea[n] - run.water[n]) <= 1e-12 * mu * ac * depth);
    }
    err[i++] = worst;
  }
  INFO("errors " << err[0] << ", " << err[1]);
  CHECK(err[1] < 1e-6);
  CHECK(std::log2(err[0] / err[1]) > 3.7);
}

TEST_CASE("Flooding: a half-submerged side opening fills the compartment to the outside level", "[verification][runtime]") {
  // A 12 x 6 x 8 m compartment at the ship's side, its floor 4 m down, and a 2 x 2 m opening in
  // its side wall from 1 m below to 1 m above the calm sea: it fills to the sea level, and through
  // the opening's upper half, never beyond it.
  std::vector<runtime::LumpCompartment> comps{runtime::LumpCompartment("wing", meshtool::GenerateBox(Vec3(0, -6, 0), Vec3(12, 0, 8), 2, 2, 2), 0.95)};
  runtime::FloodOpening side;
  side.name = "damage";
  side.polygon_ship_m = {Vec3(5, -6, 3), Vec3(7, -6, 3), Vec3(7, -6, 5), Vec3(5, -6, 5)};
  side.discharge_coefficient = 0.6;
  const runtime::FloodingModel model(std::move(comps), {side});
  core::RigidTransform pose;
  pose.translation = Vec3(0, 0, -4.0);
  const auto calm = runtime::Sea::Regular(0.0, 10.0, 0.0, std::nullopt, 1025.0, kG);
  const Run run = Integrate(model, calm, pose, 0.5, 600.0);
  const double level = model.compartments()[0].State(pose, run.water.back()).level_z_earth_m;
  CHECK(std::abs(level) < 1e-3);
  for (std::size_t n = 0; n < run.t.size(); ++n) {
    REQUIRE(std::abs(run.from_sea[n] - run.water[n]) <= 1e-12 * 576.0);
    REQUIRE(run.water[n] <= 0.95 * 72.0 * (4.0 + 1e-3));  // never above the sea level (1 mm)
  }
  // Bad input: an opening to a compartment that does not exist.
  runtime::FloodOpening stray = side;
  stray.side_b = 3;
  CHECK_THROWS_WITH(runtime::FloodingModel({}, {stray}), Catch::Contains("'damage'") && Catch::Contains("compartments"));
}
