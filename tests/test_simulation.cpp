// The six-DOF simulation (runtime/simulation.h) against what is known exactly: a box at rest at its
// hydrostatic equilibrium stays there; its small free roll has the period of I_O and rho g V GM;
// undamped, unforced motion in all six DOFs keeps its energy (kinetic plus the gravity and
// buoyancy potentials) over 100 roll periods; a damaged box barge flooding through a side opening
// settles at the lost-buoyancy equilibrium of meshtool; the capsize criteria and bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "breach/bem/sweep.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/database/bemio.h"
#include "breach/dynamics/rigid_body.h"
#include "breach/loading/simulation.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/hydrostatics.h"
#include "breach/runtime/radiation.h"
#include "breach/runtime/simulation.h"

using namespace breach;
using core::Vec3;
using runtime::Vector6;

namespace {

constexpr double kRho = 1025.0, kG = 9.80665, kPi = std::numbers::pi;

// Box barge 20 x 10 x 8 m (keel at z = 0, centred on x = y = 0) at draft 4 m: KB 2, BM 2.083,
// KG 3, GM 1.083 m. O on the waterplane above the keel's centre.
struct Barge {
  core::Mesh hull = meshtool::GenerateBox(Vec3(-10, -5, 0), Vec3(10, 5, 8), 10, 5, 4);
  runtime::HullPressure loads{hull};
  runtime::Sea calm = runtime::Sea::Regular(0.0, 10.0, 0.0, std::nullopt, kRho, kG);
  runtime::SimulationSetup Setup() const {
    runtime::SimulationSetup s;
    s.mass_kg = kRho * 20.0 * 10.0 * 4.0;
    s.cog_ship_m = Vec3(0, 0, 3.0);
    s.radii_of_gyration_m = Vec3(4.0, 6.0, 6.0);
    s.reference_ship_m = Vec3(0, 0, 4.0);
    s.hull = &loads;
    s.sea = &calm;
    s.dt_s = 0.05;
    s.t_end_s = 60.0;
    return s;
  }
};

// The 40 x 12 x 6 m barge of the flooding tests at 3 m draft (KG 4 m) and its starboard
// compartment x in [-4, 4], y in [-6, 0] (keel to deck), the setup for its loads, sea and flooding.
struct FloodingBarge {
  core::Mesh hull = meshtool::GenerateBox(Vec3(-20, -6, 0), Vec3(20, 6, 6), 20, 6, 3);
  core::Mesh room = meshtool::GenerateBox(Vec3(-4, -6, 0), Vec3(4, 0, 6), 2, 2, 2);
  runtime::HullPressure loads{hull};
  runtime::SimulationSetup Setup(const runtime::Sea& sea, const runtime::FloodingModel& flooding) const {
    runtime::SimulationSetup s;
    s.mass_kg = kRho * 40.0 * 12.0 * 3.0;
    s.cog_ship_m = Vec3(0, 0, 4.0);
    s.radii_of_gyration_m = Vec3(4.5, 11.0, 11.0);
    s.reference_ship_m = Vec3(0, 0, 3.0);
    s.hull = &loads;
    s.sea = &sea;
    s.flooding = &flooding;
    s.water0_m3 = {0.0};
    return s;
  }
  // No added mass, and linear damping of about 30 % of critical in heave, roll and pitch (from
  // the box's stiffness and mass) so that it settles.
  static runtime::HydroInput SettlingDamping(double mass_kg) {
    runtime::HydroInput h;
    h.heel_rad = {0.0};
    h.added_mass_infinite = {core::Matrix66::Zero()};
    core::Matrix66 damping = core::Matrix66::Zero();
    damping(2, 2) = 0.6 * std::sqrt(kRho * kG * 480.0 * mass_kg);
    damping(3, 3) = 0.6 * std::sqrt(kRho * kG * 1440.0 * 1.0 * mass_kg * 21.25);
    damping(4, 4) = 0.6 * std::sqrt(kRho * kG * 12.0 * 64000.0 / 12.0 * mass_kg * 121.0);
    h.constant_damping = {damping};
    return h;
  }
};

// Kinetic energy about O plus m g z_G - rho g V_sub z_B (both heights in the earth frame), from
// meshtool's exact hydrostatics at the pose.
double Energy(const runtime::SimulationSetup& s, const core::Mesh& hull, const Vector6& pos, const Vector6& vel) {
  const auto pose = runtime::PoseOf(pos, s.reference_ship_m);
  meshtool::FloatingPosition p;
  const auto& r = pose.rotation;
  p.trim_rad = std::asin(-r(2, 0));
  p.heel_rad = std::atan2(r(2, 1), r(2, 2));
  p.z_m = -pose.translation.z();
  meshtool::HydrostaticsOptions o;
  o.rho_kg_m3 = kRho;
  o.g_m_s2 = kG;
  const auto h = meshtool::ComputeHydrostatics(hull, p, o);
  const double zb = pose.Apply(h.centre_of_buoyancy_m).z(), zg = pose.Apply(s.cog_ship_m).z();
  // Kinetic: (1/2) nu^T M_O nu with M_O the rigid body's mass matrix about O (ship frame).
  const Vec3 c = s.cog_ship_m - s.reference_ship_m;
  const Vec3 v = vel.head<3>(), w = vel.tail<3>();
  const Vec3 vg = v + w.cross(c);
  const Vec3& k = s.radii_of_gyration_m;
  const double rot = 0.5 * s.mass_kg * (k.x() * k.x() * w.x() * w.x() + k.y() * k.y() * w.y() * w.y() + k.z() * k.z() * w.z() * w.z());
  return 0.5 * s.mass_kg * vg.squaredNorm() + rot + s.mass_kg * kG * zg - kRho * kG * h.volume_m3 * zb;
}

}  // namespace

TEST_CASE("Simulation: a box at its hydrostatic equilibrium stays at rest; its small free roll has the period of I_O and rho g V GM",
          "[verification][runtime]") {
  const Barge b;
  auto s = b.Setup();
  const auto rest = runtime::Simulate(s);
  REQUIRE(rest.outcome == "survived");
  for (const auto& p : rest.series.position) REQUIRE(p.cwiseAbs().maxCoeff() < 1e-9);

  // Roll alone about O: I_O = m (k_x^2 + (z_G - z_O)^2), C44 = rho g V GM; 1 deg from rest.
  s.active = {false, false, false, true, false, false};
  s.position0[3] = 1.0 * kPi / 180.0;
  s.t_end_s = 80.0;
  s.dt_s = 0.02;
  const auto roll = runtime::Simulate(s);
  REQUIRE(roll.outcome == "survived");
  const double gm = 2.0 + 100.0 / 48.0 - 3.0;
  const double io = s.mass_kg * (16.0 + 1.0), c44 = kRho * kG * 800.0 * gm;
  const double period = 2.0 * kPi * std::sqrt(io / c44);
  // Upward zero crossings located by linear interpolation, the mean spacing.
  std::vector<double> ups;
  const auto& t = roll.series.t_s;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double a = roll.series.position[i - 1][3], c = roll.series.position[i][3];
    if (a < 0.0 && c >= 0.0) ups.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-a) / (c - a));
  }
  REQUIRE(ups.size() >= 5);
  const double measured = (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
  INFO("period " << measured << " s, linear theory " << period << " s");
  // The wall-sided box stiffens as GM + (BM/2) tan^2 phi: 2e-4 at 1 deg; 0.1 % is the check.
  CHECK(measured == Approx(period).epsilon(1e-3));
}

TEST_CASE("Simulation: undamped, unforced motion in six DOFs keeps its energy over 100 roll periods", "[verification][runtime]") {
  const Barge b;
  auto s = b.Setup();
  s.position0[2] = 0.2;              // O 0.2 m up
  s.position0[3] = 3.0 * kPi / 180;  // heel
  s.position0[4] = 0.5 * kPi / 180;  // trim
  s.velocity0[1] = 0.1;              // drifting to port
  s.dt_s = 0.02;
  const double t_roll = 2.0 * kPi * std::sqrt(17.0 / (kG * (2.0 + 100.0 / 48.0 - 3.0)));
  s.t_end_s = 100.0 * t_roll;
  const auto r = runtime::Simulate(s);
  REQUIRE(r.outcome == "survived");
  // Energy above the equilibrium's (at rest upright at the draft).
  const double e_eq = Energy(s, b.hull, Vector6::Zero(), Vector6::Zero());
  const double e0 = Energy(s, b.hull, r.series.position.front(), r.series.velocity.front()) - e_eq;
  double worst = 0.0;
  for (std::size_t i = 0; i < r.series.t_s.size(); i += 50)
    worst = std::max(worst, std::abs(Energy(s, b.hull, r.series.position[i], r.series.velocity[i]) - e_eq - e0) / e0);
  INFO("largest energy change " << worst << " of the initial " << e0 << " J over " << s.t_end_s << " s");
  CHECK(worst < 1e-6);
}

TEST_CASE("Simulation: a damaged box barge flooding through a side opening settles at the lost-buoyancy equilibrium",
          "[verification][runtime]") {
  // Barge 40 x 12 x 6 m at 3 m draft (KG 4 m), a compartment x in [-4, 4], y in [-6, 0] (the
  // starboard half), its side opened from 0.5 to 2.5 m above the keel over 2 m. Calm water,
  // linear damping on heave, roll and pitch so that it settles; surge, sway and yaw frozen.
  const FloodingBarge barge;
  const core::Mesh& hull = barge.hull;
  const core::Mesh& room = barge.room;
  const auto calm = runtime::Sea::Regular(0.0, 10.0, 0.0, std::nullopt, kRho, kG);
  std::vector<runtime::LumpCompartment> comps{runtime::LumpCompartment("room", room, 1.0)};
  runtime::FloodOpening side;
  side.name = "damage";
  side.polygon_ship_m = {Vec3(-1, -6, 0.5), Vec3(1, -6, 0.5), Vec3(1, -6, 2.5), Vec3(-1, -6, 2.5)};
  const runtime::FloodingModel flooding(std::move(comps), {side});

  runtime::SimulationSetup s = barge.Setup(calm, flooding);
  s.active = {false, false, true, true, true, false};
  s.hydro = FloodingBarge::SettlingDamping(s.mass_kg);
  s.dt_s = 0.05;
  s.t_end_s = 400.0;
  const auto r = runtime::Simulate(s);
  REQUIRE(r.outcome == "survived");
  CHECK(r.worst_conservation < 1e-12);

  // meshtool's lost-buoyancy equilibrium of the same barge and compartment.
  meshtool::HydrostaticsOptions o;
  o.rho_kg_m3 = kRho;
  o.g_m_s2 = kG;
  o.mass_kg = s.mass_kg;
  o.cog_m = s.cog_ship_m;
  o.lost_spaces = {{&room, 1.0}};
  meshtool::FloatingPosition start;
  start.z_m = 3.0;
  const auto eq = meshtool::SolveEquilibrium(hull, o, start);
  const Vector6& end = r.series.position.back();
  const auto pose = runtime::PoseOf(end, s.reference_ship_m);
  INFO("simulation: z_m " << -pose.translation.z() << " m, heel " << end[3] * 180 / kPi << " deg, trim " << end[4] * 180 / kPi
                          << " deg; lost buoyancy: " << eq.position.z_m << " m, " << eq.position.heel_rad * 180 / kPi << " deg, "
                          << eq.position.trim_rad * 180 / kPi << " deg");
  CHECK(-pose.translation.z() == Approx(eq.position.z_m).margin(1e-3));
  CHECK(end[3] == Approx(eq.position.heel_rad).margin(1e-4));
  CHECK(end[4] == Approx(eq.position.trim_rad).margin(1e-4));
  // The water inside stands at the sea level.
  const auto state = flooding.compartments()[0].State(pose, r.series.water_m3.back()[0]);
  CHECK(std::abs(state.level_z_earth_m) < 1e-3);
  REQUIRE(r.opening_immersed_s.size() == 1);
  CHECK(r.opening_immersed_s[0] == 0.0);
}

TEST_CASE("Simulation: floodwater moved by the shallow-water solver (and the multimodal method as it deepens) settles at the lost-buoyancy equilibrium",
          "[verification][runtime]") {
  // The flooding barge of the test above, the room's water now on the room's floor (8 x 6 m, 0.5 m
  // cells) by the shallow-water solver, or automatically by the filling: the solver while the
  // depth is under 0.24 of the 6 m breadth, the multimodal method above (once the surface is
  // calm). Water enters through the side opening onto the cells behind it with the jet's velocity,
  // runs across the floor, and the ship settles where the
  // rigid lump does: meshtool's lost-buoyancy equilibrium. The solver's water equals the volume
  // that came in through the opening to round-off.
  const FloodingBarge barge;
  const auto calm = runtime::Sea::Regular(0.0, 10.0, 0.0, std::nullopt, kRho, kG);
  std::vector<runtime::LumpCompartment> comps{runtime::LumpCompartment("room", barge.room, 1.0)};
  runtime::FloodOpening side;
  side.name = "damage";
  side.polygon_ship_m = {Vec3(-1, -6, 0.5), Vec3(1, -6, 0.5), Vec3(1, -6, 2.5), Vec3(-1, -6, 2.5)};
  const runtime::FloodingModel flooding(std::move(comps), {side});
  meshtool::HydrostaticsOptions o;
  o.rho_kg_m3 = kRho;
  o.g_m_s2 = kG;
  o.mass_kg = kRho * 40.0 * 12.0 * 3.0;
  o.cog_m = Vec3(0, 0, 4.0);
  o.lost_spaces = {{&barge.room, 1.0}};
  meshtool::FloatingPosition start;
  start.z_m = 3.0;
  const auto eq = meshtool::SolveEquilibrium(barge.hull, o, start);
  for (bool automatic : {false, true}) {
    runtime::SimulationSetup s = barge.Setup(calm, flooding);
    s.active = {false, false, true, true, true, false};
    s.hydro = FloodingBarge::SettlingDamping(s.mass_kg);
    s.dt_s = 0.05;
    s.t_end_s = 400.0;
    runtime::FloodwaterSolver f;
    f.compartment = 0;
    f.automatic = automatic;
    f.grid.x0_m = -4.0, f.grid.y0_m = -6.0, f.grid.z0_m = 0.0;
    f.grid.length_x_m = 8.0, f.grid.length_y_m = 6.0;
    f.grid.nx = 16, f.grid.ny = 12;
    f.modal.damping_ratio = 0.05;
    s.floodwater = {f};
    const auto r = runtime::Simulate(s);
    INFO("automatic " << automatic << ": " << r.outcome << " " << r.reason);
    REQUIRE(r.outcome == "survived");
    CHECK(r.worst_conservation < 1e-12);
    REQUIRE(r.series.floodwater_volume_m3.size() == r.series.t_s.size());
    const double water = r.series.water_m3.back()[0];
    CHECK(r.series.floodwater_volume_m3.back()[0] == Approx(water).epsilon(1e-12));
    const Vector6& end = r.series.position.back();
    const auto pose = runtime::PoseOf(end, s.reference_ship_m);
    std::string events;
    for (const auto& e : r.floodwater_events) events += e + "; ";
    INFO("simulation: z_m " << -pose.translation.z() << " m, heel " << end[3] * 180 / kPi << " deg, trim " << end[4] * 180 / kPi << " deg, water "
                            << water << " m^3; lost buoyancy: " << eq.position.z_m << " m, " << eq.position.heel_rad * 180 / kPi
                            << " deg; events: " << events);
    // Found: 3.31553 m, 13.9316 deg (shallow-water solver), 3.31549 m, 13.9373 deg (automatic),
    // against 3.31548 m, 13.9375 deg.
    CHECK(-pose.translation.z() == Approx(eq.position.z_m).margin(3e-4));
    CHECK(end[3] == Approx(eq.position.heel_rad).margin(3e-4));
    CHECK(end[4] == Approx(eq.position.trim_rad).margin(2e-4));
    if (automatic) {
      // The room fills past 0.24 x 6 m = 1.44 m: one switch, to the multimodal method.
      REQUIRE(r.floodwater_events.size() == 1);
      CHECK(r.floodwater_events[0].find("shallow-water solver -> multimodal") != std::string::npos);
    } else {
      CHECK(r.floodwater_events.empty());
    }
  }
}

TEST_CASE("Simulation: capsize criteria, the time-step check and bad input", "[unit][runtime]") {
  const Barge b;
  auto s = b.Setup();
  // KG 6 m: GM = 2 + 2.08 - 6 < 0, the barge capsizes from a small heel: TTC when roll passes 30 deg.
  s.cog_ship_m = Vec3(0, 0, 6.0);
  s.position0[3] = 0.01;
  s.active = {false, true, true, true, false, false};
  s.t_end_s = 200.0;
  s.roll_b1_nms = 1e6;
  const auto r = runtime::Simulate(s);
  CHECK(r.outcome == "capsized");
  CHECK(r.ttc_s > 0.0);
  CHECK(std::abs(r.series.position.back()[3]) >= s.capsize_roll_rad * 0.999);
  CHECK_THAT(r.reason, Catch::Contains("roll beyond 30 deg"));
  // A step too large for the heave frequency, named with the largest admissible step.
  auto big = b.Setup();
  big.dt_s = 2.0;
  CHECK_THROWS_WITH(runtime::Simulate(big), Catch::Contains("too large for the heave") && Catch::Contains("take dt <="));
  auto none = b.Setup();
  none.active = {false, false, false, false, false, false};
  CHECK_THROWS_WITH(runtime::Simulate(none), Catch::Contains("every DOF is frozen"));
  auto massless = b.Setup();
  massless.mass_kg = 0.0;
  CHECK_THROWS_WITH(runtime::Simulate(massless), Catch::Contains("ship mass"));
}

TEST_CASE("Simulation: the BEMIO sphere's heave decay through the 6-DOF equations is Cummins' linear solution and meets HydroChrono's",
          "[verification][runtime]") {
  // The R = 5 m sphere of ../shared/reference/formats/bemio-sphere.h5 (rho 1000, g 9.81), heave
  // only, released 0.1 m above its equilibrium: the nonlinear loads on a fine sphere mesh, A(inf)
  // and K(t) from the file's B(w), the memory by the direct convolution and by the state-space
  // fit. Against runtime::SimulateCummins (Newmark, linear C33 of the same mesh): the same
  // equation to the nonlinearity (a 0.1 m release on R = 5 m: (0.1/5)^2) and the integrators'
  // error. Against HydroChrono's extremes scaled to the release (2 % of it, times 1 %).
  const database::BemioBody body = database::ReadBemio(std::string(BREACH_TEST_DATA_DIR) + "/runtime/bemio-sphere.h5");
  const core::Mesh sphere = meshtool::GenerateSphere(5.0, Vec3::Zero(), 48, 96);
  const runtime::HullPressure loads(sphere);
  const runtime::Sea calm({}, std::nullopt, 1000.0, 9.81);
  const double volume = core::Integrate(sphere).volume.x();
  runtime::SimulationSetup s;
  s.mass_kg = 1000.0 * volume / 2.0;  // floats with its centre in the waterplane
  s.cog_ship_m = Vec3(0, 0, -2.0);
  s.radii_of_gyration_m = Vec3(2.0, 2.0, 2.0);
  s.hull = &loads;
  s.sea = &calm;
  s.active = {false, false, true, false, false, false};
  s.dt_s = 0.015;
  s.t_end_s = 20.0;
  s.position0[2] = 0.1;
  runtime::HydroInput h;
  h.heel_rad = {0.0};
  h.added_mass_infinite = {body.added_mass_infinite};
  std::vector<double> t;
  for (int n = 0; n * s.dt_s <= 20.0 + 1e-9; ++n) t.push_back(n * s.dt_s);
  auto k = runtime::ImpulseResponse(body.omega_rad_s, body.damping, t);
  for (auto& kk : k) {  // heave alone moves: its pair is the only one the memory needs
    const double k33 = kk(2, 2);
    kk.setZero();
    kk(2, 2) = k33;
  }
  h.irf = {k};
  h.irf_dt_s = s.dt_s;
  h.state_space = false;
  s.hydro = h;
  const auto conv = runtime::Simulate(s);
  s.hydro->state_space = true;
  const auto ss = runtime::Simulate(s);
  REQUIRE(conv.outcome == "survived");
  REQUIRE(ss.outcome == "survived");
  // The linear reference with the mesh's own waterplane: C33 = rho g A_wp of the mesh.
  meshtool::HydrostaticsOptions o;
  o.rho_kg_m3 = 1000.0;
  o.g_m_s2 = 9.81;
  const auto hs = meshtool::ComputeHydrostatics(sphere, meshtool::FloatingPosition{}, o);
  runtime::CumminsModel m;
  m.dt_s = s.dt_s;
  m.active = s.active;
  m.mass = body.added_mass_infinite;
  m.mass(2, 2) += s.mass_kg;
  m.stiffness(2, 2) = 1000.0 * 9.81 * hs.waterplane_area_m2;
  m.irf = h.irf[0];
  Vector6 x0 = Vector6::Zero();
  x0[2] = 0.1;
  const auto lin = runtime::SimulateCummins(m, x0, Vector6::Zero(), 20.0);
  REQUIRE(lin.t_s.size() == conv.series.t_s.size());
  double worst = 0.0, worst_ss = 0.0;
  for (std::size_t i = 0; i < lin.t_s.size(); ++i) {
    worst = std::max(worst, std::abs(conv.series.position[i][2] - lin.x[i][2]));
    worst_ss = std::max(worst_ss, std::abs(ss.series.position[i][2] - conv.series.position[i][2]));
  }
  INFO("6-DOF (convolution) against Newmark's linear Cummins: " << worst / 0.1 << " of the release; state-space against convolution: "
                                                                 << worst_ss / 0.1);
  CHECK(worst < 0.005 * 0.1);
  CHECK(worst_ss < 0.01 * 0.1);
  // HydroChrono's extremes (a 1 m release), scaled.
  const double ref_t[] = {2.205, 4.410, 6.600, 8.790, 10.980, 13.170, 15.345, 17.535};
  const double ref_z[] = {-0.8698, 0.6425, -0.4773, 0.3520, -0.2627, 0.1931, -0.1449, 0.1058};
  const auto& ts = conv.series.t_s;
  std::vector<std::pair<double, double>> ex;
  for (std::size_t i = 1; i + 1 < ts.size(); ++i) {
    const double a = conv.series.position[i - 1][2], b = conv.series.position[i][2], c = conv.series.position[i + 1][2];
    if ((b >= a && b > c) || (b <= a && b < c)) {
      const double cc = a - 2.0 * b + c, d = cc != 0.0 ? 0.5 * (a - c) / cc : 0.0;
      ex.emplace_back(ts[i] + d * s.dt_s, b - 0.25 * (a - c) * d);
    }
  }
  REQUIRE(ex.size() >= 8);
  for (int k = 0; k < 8; ++k) {
    INFO("extreme " << k + 1 << ": ours " << ex[static_cast<std::size_t>(k)].second / 0.1 << " at " << ex[static_cast<std::size_t>(k)].first
                    << " s, HydroChrono's " << ref_z[k] << " at " << ref_t[k] << " s");
    CHECK(std::abs(ex[static_cast<std::size_t>(k)].second / 0.1 - ref_z[k]) < 0.02);
    CHECK(std::abs(ex[static_cast<std::size_t>(k)].first - ref_t[k]) < 0.01 * ref_t[k]);
  }
}

TEST_CASE("Simulation: small beam waves on a box reproduce the frequency domain's motion RAOs, roll resonance included",
          "[verification][runtime]") {
  // Box 20 x 10 x 8 m at 4 m draft (GM 1.083 m), sway, heave and roll free, 0.05 m beam waves
  // (a k < 0.01), radiation as constant A(w), B(w) from our panel method, its diffraction force,
  // viscous roll damping 5 % of critical. The steady amplitude (least squares over the last 60 s
  // of 260 s, with an offset and a drift) against |xi| = |[-w^2 (M + A) + i w (B + B_v) + C]^-1 X|
  // with C the meshtool stiffness: the nonlinear Froude-Krylov and restoring in the linear limit.
  const Barge b;
  auto s = b.Setup();
  meshtool::HydrostaticsOptions o;
  o.rho_kg_m3 = kRho;
  o.g_m_s2 = kG;
  o.mass_kg = s.mass_kg;
  o.cog_m = s.cog_ship_m;
  o.reference_point_m = s.reference_ship_m;
  meshtool::FloatingPosition p;
  p.z_m = 4.0;
  const auto hs = meshtool::ComputeHydrostatics(b.hull, p, o);
  const auto wet = meshtool::ExtractWettedSurface(b.hull, p, o);
  bem::SweepSpec spec;
  spec.options.headings_rad = {kPi / 2.0};
  spec.options.rho_kg_m3 = kRho;
  spec.options.gravity_m_s2 = kG;
  spec.frequency_limits = false;
  const core::Matrix66 mass = dynamics::RigidBodyMass(s.mass_kg, s.cog_ship_m - s.reference_ship_m, s.radii_of_gyration_m);
  // Roll resonance: where |xi_roll| of the frequency-domain equation peaks on a fine grid.
  for (double w = 0.5; w <= 1.2001; w += 0.025) spec.omega_rad_s.push_back(w);
  const bem::Sweep sweep(wet.mesh, core::Mesh{}, spec);
  const bem::SweepResult res = sweep.Run({});
  const double c44 = hs.stiffness(3, 3), i44 = mass(3, 3);
  const double b_visc = 0.05 * 2.0 * std::sqrt(c44 * (i44 + res.frequencies[8].result.added_mass(3, 3)));
  // The excitation: the Froude-Krylov part in closed form (the panel method's converges to it at
  // second order but on these 2 m panels misses the roll moment, a small difference of the sides'
  // and the bottom's, by 5x), plus the panel
  // method's diffraction, which both sides share.
  auto excitation = [&](const bem::FrequencyRecord& f) {
    const double w = f.result.omega_rad_s, k = w * w / kG, l = 20.0, bb = 10.0, t = 4.0;
    const double sn = std::sin(k * bb / 2.0), cs = std::cos(k * bb / 2.0), e = std::exp(-k * t);
    const double iz = -1.0 / (k * k) + e * (t / k + 1.0 / (k * k));
    const double fy = 2.0 * kRho * kG * l * (1.0 - e) / k * sn;                                 // F_y = -fy sin(wt)
    const double fz = kRho * kG * l * e * (2.0 / k) * sn;                                        // F_z = fz cos(wt)
    const double mx = kRho * kG * l * (iz * 2.0 * sn + e * 2.0 * (sn / (k * k) - (bb / 2.0) * cs / k));  // M_x = mx sin(wt)
    core::Matrix6Xcd x = f.result.diffraction;
    const std::complex<double> i(0.0, 1.0);
    x(1, 0) += i * fy;  // -fy sin = Re{i fy e^{iwt}}
    x(2, 0) += fz;
    x(3, 0) += -i * mx;  // mx sin = Re{-i mx e^{iwt}}
    return x;
  };
  auto rao = [&](const bem::FrequencyRecord& f) {
    core::Matrix66 bv = f.result.damping;
    bv(3, 3) += b_visc;
    return dynamics::MotionRao(f.result.omega_rad_s, mass, f.result.added_mass, bv, hs.stiffness, excitation(f));
  };
  std::size_t peak = 0;
  for (std::size_t i = 0; i < res.frequencies.size(); ++i)
    if (std::abs(rao(res.frequencies[i])(3, 0)) > std::abs(rao(res.frequencies[peak])(3, 0))) peak = i;
  REQUIRE(peak > 0);
  REQUIRE(peak + 1 < res.frequencies.size());
  const double a = 0.05;
  // The simulation's loads on the panels split once (1 m): their quadrature of the wave pressure
  // is second order, and the roll moment, a small difference, errs 3.6 % at 1.2 rad/s on 2 m.
  const runtime::HullPressure finer(b.hull, 1);
  for (std::size_t i : {std::size_t{0}, peak, res.frequencies.size() - 1}) {
    const auto& f = res.frequencies[i];
    const double w = f.result.omega_rad_s;
    const auto sea = runtime::Sea::Regular(a, 2.0 * kPi / w, kPi / 2.0, std::nullopt, kRho, kG);
    auto run = s;
    run.sea = &sea;
    run.hull = &finer;
    run.active = {false, true, true, true, false, false};
    run.roll_b1_nms = b_visc;
    run.dt_s = 0.05;
    run.t_end_s = 260.0;
    runtime::HydroInput h;
    h.heel_rad = {0.0};
    h.added_mass_infinite = {f.result.added_mass};
    h.constant_damping = {f.result.damping};
    runtime::Vector6cd xd = f.result.diffraction.col(0);
    h.diffraction = {{xd}};
    run.hydro = h;
    const auto r = runtime::Simulate(run);
    REQUIRE(r.outcome == "survived");
    const auto xi = rao(f);
    for (int dof : {1, 2, 3}) {
      // Least squares of c0 + c1 t + c cos(w t) + d sin(w t) over the last 60 s.
      Eigen::MatrixXd m;
      Eigen::VectorXd y;
      std::vector<std::size_t> rows;
      for (std::size_t k = 0; k < r.series.t_s.size(); ++k)
        if (r.series.t_s[k] >= 200.0) rows.push_back(k);
      m.resize(static_cast<Eigen::Index>(rows.size()), 4);
      y.resize(static_cast<Eigen::Index>(rows.size()));
      for (std::size_t q = 0; q < rows.size(); ++q) {
        const double t = r.series.t_s[rows[q]];
        m.row(static_cast<Eigen::Index>(q)) << 1.0, t, std::cos(w * t), std::sin(w * t);
        y[static_cast<Eigen::Index>(q)] = r.series.position[rows[q]][dof];
      }
      const Eigen::Vector4d c = m.colPivHouseholderQr().solve(y);
      const double ours = std::hypot(c[2], c[3]) / a, theirs = std::abs(xi(dof, 0));
      INFO("omega " << w << " rad/s, DOF " << dof + 1 << ": simulated " << ours << ", frequency domain " << theirs);
      CHECK(ours == Approx(theirs).epsilon(0.02));
    }
  }
}

TEST_CASE("Simulation: a partly filled tank (shallow-water solver) damps the roll most when tuned to it", "[verification][runtime]") {
  // The 20 x 10 x 8 m box at 4 m draft, roll alone from 4 deg, no other damping, with a 4 x 9 m
  // tank on a floor 6 m above the keel (a channel of 36 cells across). Its first sloshing mode,
  // w_t^2 = g k tanh(k h) with k = pi / 9 m, passes the roll frequency as the depth grows: the
  // roll decays fastest near tuning (Frahm's tank; Kong's tuned-tank check) and hardly at all
  // far from it; the tank's water is conserved to round-off.
  const Barge b;
  const double rho = kRho, lt = 4.0, bt = 9.0;
  auto decay = [&](double depth, double* w_tank, double* conservation) {
    auto s = b.Setup();
    const double water = rho * lt * bt * depth;
    s.mass_kg = kRho * 800.0 - water;  // the tank's water is carried by its pressures
    // Keep the ship's own centre of gravity such that the whole (ship + water at rest) has KG 3 m.
    s.cog_ship_m = Vec3(0, 0, (3.0 * kRho * 800.0 - water * (6.0 + depth / 2.0)) / s.mass_kg);
    s.active = {false, false, false, true, false, false};
    s.position0[3] = 4.0 * kPi / 180.0;
    s.dt_s = 0.05;
    s.t_end_s = 120.0;
    runtime::SwsTank tank;
    tank.name = "tank";
    tank.grid.x0_m = -lt / 2.0;
    tank.grid.y0_m = -bt / 2.0;
    tank.grid.z0_m = 6.0;
    tank.grid.length_x_m = lt;
    tank.grid.length_y_m = bt;
    tank.grid.nx = 1;
    tank.grid.ny = 36;
    tank.options.rho_kg_m3 = rho;
    tank.depth_m = depth;
    s.tanks = {tank};
    const auto r = runtime::Simulate(s);
    REQUIRE(r.outcome == "survived");
    const double k = kPi / bt;
    *w_tank = std::sqrt(kG * k * std::tanh(k * depth));
    double worst = 0.0;
    for (const auto& v : r.series.tank_volume_m3) worst = std::max(worst, std::abs(v[0] - lt * bt * depth) / (lt * bt * depth));
    *conservation = worst;
    // The largest roll over the last 30 s against the start.
    double late = 0.0;
    for (std::size_t i = 0; i < r.series.t_s.size(); ++i)
      if (r.series.t_s[i] >= 90.0) late = std::max(late, std::abs(r.series.position[i][3]));
    return late / s.position0[3];
  };
  std::vector<double> depths{0.1, 0.25, 0.4, 0.55, 0.8, 1.5}, left, wt;
  double worst_conservation = 0.0;
  for (double d : depths) {
    double w = 0.0, c = 0.0;
    left.push_back(decay(d, &w, &c));
    wt.push_back(w);
    worst_conservation = std::max(worst_conservation, c);
  }
  std::size_t best = 0;
  for (std::size_t i = 0; i < left.size(); ++i) {
    INFO("depth " << depths[i] << " m, tank frequency " << wt[i] << " rad/s: roll left after 90-120 s " << left[i]);
    CHECK(left[i] > 0.0);
    if (left[i] < left[best]) best = i;
  }
  INFO("most damped at depth " << depths[best] << " m (tank " << wt[best] << " rad/s); tank water conserved to " << worst_conservation);
  CHECK(best > 0);
  CHECK(best + 1 < depths.size());
  CHECK(left[best] < 0.5 * std::min(left.front(), left.back()));
  CHECK(worst_conservation < 1e-12);
}

TEST_CASE("Simulation: a deep tank (multimodal solver and its linear limit) damps the roll most when tuned to it", "[verification][runtime]") {
  // The box with KG 1 m, roll alone about G from 4 deg (no other damping), with a 1.5 x 6 m tank,
  // 3 m deep on a floor 1 m above the keel (h/B = 0.5, the multimodal regime; first mode
  // w_t = 2.17 rad/s), damped at 5 % of critical per mode (a baffled tank). The ship's roll radius
  // of gyration sweeps its roll frequency through the tank's (about 3.3 to 1.5 rad/s with the
  // water frozen): the roll decays fastest near tuning and least at the ends (Frahm's tank), for
  // the nonlinear modal system and for its linear limit alike; the modes keep the tank's water
  // exactly. (Faster still, near the third mode's 3.9 rad/s, the tank damps the roll again: a
  // 1.2 m radius leaves 0.11 of it.)
  const Barge b;
  const double rho = kRho, lt = 1.5, bt = 6.0, depth = 3.0;
  const double w_tank = std::sqrt(kG * kPi / bt * std::tanh(kPi / bt * depth));
  for (auto model : {runtime::TankModel::kMultimodal, runtime::TankModel::kLinearSloshing}) {
    auto decay = [&](double radius, double* w_roll) {
      auto s = b.Setup();
      const double water = rho * lt * bt * depth;
      s.mass_kg = kRho * 800.0 - water;
      s.cog_ship_m = Vec3(0, 0, (1.0 * kRho * 800.0 - water * (1.0 + depth / 2.0)) / s.mass_kg);
      s.radii_of_gyration_m = Vec3(radius, 6.0, 6.0);
      s.reference_ship_m = Vec3(0, 0, 1.0);  // roll alone turns the ship about O: here G
      s.active = {false, false, false, true, false, false};
      s.position0[3] = 4.0 * kPi / 180.0;
      s.dt_s = 0.05;
      s.t_end_s = 60.0;
      runtime::SwsTank tank;
      tank.name = "deep tank";
      tank.grid.x0_m = -lt / 2.0;
      tank.grid.y0_m = -bt / 2.0;
      tank.grid.z0_m = 1.0;
      tank.grid.length_x_m = lt;
      tank.grid.length_y_m = bt;
      tank.options.rho_kg_m3 = rho;
      tank.depth_m = depth;
      tank.model = model;
      tank.modal.damping_ratio = 0.05;
      s.tanks = {tank};
      const auto r = runtime::Simulate(s);
      INFO(r.reason);
      REQUIRE(r.outcome == "survived");
      for (const auto& v : r.series.tank_volume_m3) CHECK(v[0] == Approx(lt * bt * depth).epsilon(1e-14));
      // The ship's own roll frequency with the tank's water frozen: g GM / r^2 about G, GM from
      // the box (KB 2 m, BM = B^2 / 12 T) at KG 1 m, the water's own inertia about its centroid
      // and its lever (2.5 m above G) included.
      const double gm = 2.0 + 100.0 / 48.0 - 1.0, inertia = s.mass_kg * radius * radius + water * ((bt * bt + depth * depth) / 12.0 + 2.5 * 2.5);
      *w_roll = std::sqrt(kG * kRho * 800.0 * gm / inertia);
      double late = 0.0;
      for (std::size_t i = 0; i < r.series.t_s.size(); ++i)
        if (r.series.t_s[i] >= 40.0) late = std::max(late, std::abs(r.series.position[i][3]));
      return late / s.position0[3];
    };
    std::vector<double> radii{1.6, 1.9, 2.1, 2.4, 2.8, 3.6}, left, wr;
    for (double rg : radii) {
      double w = 0.0;
      left.push_back(decay(rg, &w));
      wr.push_back(w);
    }
    std::size_t best = 0;
    for (std::size_t i = 0; i < left.size(); ++i) {
      INFO("model " << static_cast<int>(model) << ": roll radius " << radii[i] << " m, roll " << wr[i] << " rad/s, tank " << w_tank
                    << " rad/s: roll left after 40-60 s " << left[i]);
      CHECK(left[i] > 0.0);
      if (left[i] < left[best]) best = i;
    }
    INFO("model " << static_cast<int>(model) << ": most damped at roll " << wr[best] << " rad/s (tank " << w_tank << " rad/s)");
    CHECK(best > 0);
    CHECK(best + 1 < radii.size());
    CHECK(left[best] < 0.5 * std::min(left.front(), left.back()));
  }
}

TEST_CASE("Simulation: the diffraction force at a heading between the database's is interpolated in the angle", "[unit][runtime]") {
  // Headings 90, 180 and 350 deg: a component at 135 deg gets the mean of the first two; one at
  // 5 deg lies 15 deg along the 100 deg arc across north from 350 to 90 deg; one at 270 deg 90 deg
  // along the 170 deg arc from 180 to 350; one at 90 deg the table's own. With 90 and 180 alone,
  // 270 deg lies between none (each arc spans at most 180 deg): refused, naming the headings.
  loading::SimulationCase sim;
  sim.case_file.path = "case.toml";
  sim.spec.database = "ship.h5";
  loading::SimulationCase::Tables tb;
  tb.omega_rad_s = {0.5, 1.0};
  tb.headings_rad = {kPi / 2.0, kPi, core::DegToRad(350.0)};
  core::Matrix6Xcd x(6, 3);
  x.setZero();
  x(1, 0) = {1.0, 2.0};   // 90 deg
  x(1, 1) = {3.0, -2.0};  // 180 deg
  x(1, 2) = {5.0, 0.0};   // 350 deg
  tb.diffraction = {{x, x}};
  tb.added_mass = {{core::Matrix66::Zero(), core::Matrix66::Zero()}};
  tb.damping = tb.added_mass;
  sim.tables = tb;
  sim.setup.hydro = runtime::HydroInput{};
  sim.setup.hydro->heel_rad = {0.0};
  auto at = [&](double heading_deg) {
    const runtime::Sea sea = runtime::Sea::Regular(1.0, 2.0 * kPi / 0.75, core::DegToRad(heading_deg), std::nullopt, kRho, kG);
    return loading::SetupWithSea(sim, sea).hydro->diffraction.at(0).at(0)[1];
  };
  CHECK(std::abs(at(135.0) - std::complex<double>(2.0, 0.0)) < 1e-12);
  CHECK(std::abs(at(90.0) - std::complex<double>(1.0, 2.0)) < 1e-12);
  const double s = 15.0 / 100.0;
  CHECK(std::abs(at(5.0) - ((1.0 - s) * std::complex<double>(5.0, 0.0) + s * std::complex<double>(1.0, 2.0))) < 1e-12);
  const double u = 90.0 / 170.0;
  CHECK(std::abs(at(270.0) - ((1.0 - u) * std::complex<double>(3.0, -2.0) + u * std::complex<double>(5.0, 0.0))) < 1e-12);
  tb.headings_rad = {kPi / 2.0, kPi};
  tb.diffraction = {{x.leftCols(2), x.leftCols(2)}};
  sim.tables = tb;
  try {
    (void)at(270.0);
    FAIL("expected an InputError");
  } catch (const core::InputError& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("the wave heading 270 deg lies between none of its headings (90, 180 deg"));
  }
}

TEST_CASE("Simulation: an opening's first immersion is located inside the step", "[verification][runtime]") {
  // The barge of the flooding test held still (surge alone free, which a beam sea does not load),
  // its side opening 1 to 2 m above
  // the calm level, in a 1.5 m, 8 s beam sea whose trough is at the opening at t = 0: the crest
  // first reaches the opening's lower edge where eta(0, -6, t) = 1 m, found here by bisection on
  // the wave itself; at a 0.1 s step the run places it within 5 ms (linear in the margin inside the
  // step; before, at the step's end).
  const FloodingBarge barge;
  const double k = std::pow(2.0 * kPi / 8.0, 2) / kG;
  const auto sea = runtime::Sea::Regular(1.5, 8.0, kPi / 2.0, std::nullopt, kRho, kG, -(kPi + 6.0 * k));
  std::vector<runtime::LumpCompartment> comps{runtime::LumpCompartment("room", barge.room, 1.0)};
  runtime::FloodOpening side;
  side.name = "damage";
  side.polygon_ship_m = {Vec3(-1, -6, 4.0), Vec3(1, -6, 4.0), Vec3(1, -6, 5.0), Vec3(-1, -6, 5.0)};
  const runtime::FloodingModel flooding(std::move(comps), {side});
  runtime::SimulationSetup s = barge.Setup(sea, flooding);
  s.active = {true, false, false, false, false, false};
  s.dt_s = 0.1;
  s.t_end_s = 6.0;
  REQUIRE(sea.Elevation(0.0, -6.0, 0.0) < 0.0);
  const auto r = runtime::Simulate(s);
  double lo = 0.0, hi = 4.0;  // eta - 1 < 0 at 0, > 0 at 4 s (the crest at 4 s)
  REQUIRE(sea.Elevation(0.0, -6.0, hi) > 1.0);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (sea.Elevation(0.0, -6.0, mid) < 1.0 ? lo : hi) = mid;
  }
  REQUIRE(r.opening_immersed_s.size() == 1);
  INFO("located at " << r.opening_immersed_s[0] << " s, the wave reaches the edge at " << lo << " s; surge " << r.series.position.back()[0] << " m");
  CHECK(std::abs(r.series.position.back()[0]) < 1e-6);
  CHECK(std::abs(r.opening_immersed_s[0] - lo) < 0.005);
}

TEST_CASE("Simulation: trapped air stops the flooding where its pressure balances the head", "[verification][runtime]") {
  // The barge held still (surge alone free), its 8 x 6 x 6 m compartment (keel to deck: earth z
  // from -3 to 3 m) closed but for a side opening 2.5 to 1.5 m below the calm sea. The air cannot
  // leave: the water rises until p_atm (V0 / V_air)^n - p_atm = rho g (0 - h), h the inside level
  // (n = 1 isothermal, 1.4 adiabatic), solved here by bisection; with a 0.01 m^2 vent it goes on
  // filling towards the sea level.
  const FloodingBarge barge;
  const runtime::Sea calm({}, std::nullopt, kRho, kG);
  auto run = [&](runtime::AirSpec::Law law, double vent, double duration) {
    std::vector<runtime::LumpCompartment> comps{runtime::LumpCompartment("room", barge.room, 1.0)};
    runtime::AirSpec air;
    air.law = law;
    air.vent_area_m2 = vent;
    comps[0].SetAir(air);
    runtime::FloodOpening side;
    side.name = "damage";
    side.polygon_ship_m = {Vec3(-1, -6, 0.5), Vec3(1, -6, 0.5), Vec3(1, -6, 1.5), Vec3(-1, -6, 1.5)};
    const runtime::FloodingModel flooding(std::move(comps), {side});
    runtime::SimulationSetup s = barge.Setup(calm, flooding);
    s.active = {true, false, false, false, false, false};
    s.dt_s = 0.05;
    s.t_end_s = duration;
    const auto r = runtime::Simulate(s);
    REQUIRE(r.outcome == "survived");
    CHECK(r.worst_conservation < 1e-12);
    const auto pose = runtime::PoseOf(r.series.position.back(), s.reference_ship_m);
    return flooding.compartments()[0].State(pose, r.series.water_m3.back()[0]).level_z_earth_m;
  };
  auto balance = [&](double n) {
    double lo = -3.0, hi = 0.0;
    for (int it = 0; it < 200; ++it) {
      const double h = 0.5 * (lo + hi);
      const double gauge = runtime::AirSpec::kAtmosphere_pa * (std::pow(6.0 / (3.0 - h), n) - 1.0);
      (gauge < kRho * kG * (0.0 - h) ? lo : hi) = h;
    }
    return lo;
  };
  const double iso = run(runtime::AirSpec::Law::kIsothermal, 0.0, 200.0), adi = run(runtime::AirSpec::Law::kAdiabatic, 0.0, 200.0);
  INFO("isothermal: level " << iso << " m (balance " << balance(1.0) << "); adiabatic: " << adi << " m (" << balance(1.4) << ")");
  CHECK(iso == Approx(balance(1.0)).margin(1e-3));
  CHECK(adi == Approx(balance(1.4)).margin(1e-3));
  CHECK(adi < iso);  // the stiffer air lets less in
  const double vented = run(runtime::AirSpec::Law::kIsothermal, 0.01, 600.0), free = run(runtime::AirSpec::Law::kNone, 0.0, 200.0);
  INFO("vented: " << vented << " m; no air model: " << free << " m");
  CHECK(std::abs(vented) < 0.01);  // to the sea level
  CHECK(std::abs(free) < 1e-3);
}
