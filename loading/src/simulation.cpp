#include "breach/loading/simulation.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/database/bemio.h"
#include "breach/database/hdf5.h"
#include "breach/database/hydro_db.h"
#include "breach/database/wamit.h"
#include "breach/hrm/damage.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/io.h"
#include "breach/runtime/radiation.h"

namespace breach::loading {

using core::InputError;
using core::Vec3;

namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// O at the earth's x = y = 0, the ship at a floating position (pivot as the case's).
runtime::Vector6 PositionOf(const meshtool::FloatingPosition& p, const LoadingCondition& c) {
  const core::Mat3 r = core::RotationFromAttitude(p.heel_rad, p.trim_rad, 0.0);
  const Vec3 pivot(c.options.pivot_m.x(), c.options.pivot_m.y(), 0.0);
  Vec3 t = Vec3(0.0, 0.0, -p.z_m) - r * pivot;
  const Vec3 o = r * c.options.reference_point_m + t;
  runtime::Vector6 x = runtime::Vector6::Zero();
  x[2] = o.z();
  x[3] = p.heel_rad;
  x[4] = p.trim_rad;
  return x;
}

// Union-find over the compartments' connections.
std::size_t Root(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// The SOLAS damage's hole in the side shell: the damage box's outer face, from the keel (or the
// box's bottom) to the bulkhead deck.
std::vector<Vec3> SolasHole(const hrm::Opening& o, const core::OpeningSpec& spec, double depth_m) {
  const double y = spec.side == "port" ? o.box_hi.y() : o.box_lo.y();
  const double z0 = std::max(o.box_lo.z(), 0.0), z1 = std::min(o.box_hi.z(), depth_m);
  return {Vec3(o.box_lo.x(), y, z0), Vec3(o.box_hi.x(), y, z0), Vec3(o.box_hi.x(), y, z1), Vec3(o.box_lo.x(), y, z1)};
}

// Linear interpolation of a complex 6-vector over ascending omega; zero outside the table.
runtime::Vector6cd AtOmega(const std::vector<double>& omega, const std::vector<core::Matrix6Xcd>& x, std::size_t heading, double w, bool* outside) {
  if (w < omega.front() || w > omega.back()) {
    *outside = true;
    return runtime::Vector6cd::Zero();
  }
  std::size_t i = 1;
  while (i + 1 < omega.size() && omega[i] < w) ++i;
  const double s = (w - omega[i - 1]) / (omega[i] - omega[i - 1]);
  return (1.0 - s) * x[i - 1].col(static_cast<Eigen::Index>(heading)) + s * x[i].col(static_cast<Eigen::Index>(heading));
}

core::Matrix66 MatrixAtOmega(const std::vector<double>& omega, const std::vector<core::Matrix66>& m, double w) {
  if (w <= omega.front()) return m.front();
  if (w >= omega.back()) return m.back();
  std::size_t i = 1;
  while (omega[i] < w) ++i;
  const double s = (w - omega[i - 1]) / (omega[i] - omega[i - 1]);
  return (1.0 - s) * m[i - 1] + s * m[i];
}

// A sweep's or the command line's values over the case's: a wave amplitude or period makes the sea
// regular, hs or tp irregular.
void ApplyOverrides(core::SimulationSpec& spec, const SimulationOverrides& ov) {
  if (ov.amplitude_m) spec.wave_amplitude_m = *ov.amplitude_m, spec.wave = "regular";
  if (ov.period_s) spec.wave_period_s = *ov.period_s, spec.wave = "regular";
  if (ov.hs_m) spec.hs_m = *ov.hs_m, spec.wave = "irregular";
  if (ov.tp_s) spec.tp_s = *ov.tp_s, spec.wave = "irregular";
  if (ov.seed) spec.seed = *ov.seed;
  if (ov.heading_deg) spec.wave_heading_deg = *ov.heading_deg;
  if (ov.duration_s) spec.duration_s = *ov.duration_s;
}

}  // namespace

// Radiation and diffraction from another code's file (a BEMIO HDF5 file, or WAMIT's .1 with its
// .3): one condition, so one heel node. The coefficients and phases refer to the file's origin,
// `database_origin_m` in the ship frame (default O); they are moved to O. A total excitation
// (WAMIT's .3) less the linear Froude-Krylov force of the loads' own hull leaves the diffraction
// part the runtime adds to its nonlinear Froude-Krylov. False when the file is neither (a breach
// database).
bool UseForeignDatabase(SimulationCase& sim, const core::SimulationSpec& spec, double dt, double c33_here) {
  const std::string& path = spec.database;
  const bool wamit = path.size() > 2 && path.substr(path.size() - 2) == ".1";
  if (!wamit && !database::IsBemioFile(path)) return false;
  const core::Case& cs = sim.case_file;
  const double rho = cs.environment.rho_kg_m3, g = cs.environment.g_m_s2;
  std::vector<double> omega, headings;
  std::vector<core::Matrix66> added, damping;
  std::vector<core::Matrix6Xcd> x;
  core::Matrix66 a_inf = core::Matrix66::Zero();
  bool has_inf = false, total = false;
  double c33_file = std::numeric_limits<double>::quiet_NaN();
  std::string what;
  if (wamit) {
    auto w = database::ReadWamit(path, rho, g);
    omega = std::move(w.omega_rad_s);
    added = std::move(w.added_mass);
    damping = std::move(w.damping);
    a_inf = w.added_mass_infinite;
    has_inf = w.has_infinite;
    headings = std::move(w.headings_rad);
    x = std::move(w.excitation);
    total = true;
    if (!w.hydrostatics_file.empty()) c33_file = w.stiffness(2, 2);
    what = "WAMIT output " + path + (w.excitation_file.empty() ? " (no .3 beside it: no diffraction)" : " and " + w.excitation_file) +
           " (rho and g of the case)";
  } else {
    auto b = database::ReadBemio(path);
    omega = std::move(b.omega_rad_s);
    added = std::move(b.added_mass);
    damping = std::move(b.damping);
    a_inf = b.added_mass_infinite;
    has_inf = true;
    headings = std::move(b.headings_rad);
    total = b.scattering.empty();
    x = total ? std::move(b.excitation) : std::move(b.scattering);
    c33_file = b.stiffness(2, 2);
    what = "BEMIO file " + path + " (from " + b.code + (b.headings_given ? "" : "; no wave_dir: its one heading taken as 0 deg") + ")";
    if (std::abs(b.rho_kg_m3 - rho) > 1e-9 * rho || std::abs(b.g_m_s2 - g) > 1e-9 * g)
      sim.notes.push_back("the BEMIO file's rho " + Num(b.rho_kg_m3) + " and g " + Num(b.g_m_s2) + " differ from the case's " + Num(rho) + " and " + Num(g) +
                          ": its dimensional values are used as they are");
  }
  // No mesh hash to check it against: the heave stiffness rho g A_wp, which no reference point
  // changes, must be this hull's at the start within 5 %.
  if (std::isfinite(c33_file) && std::isfinite(c33_here) && c33_here > 0.0 && std::abs(c33_file - c33_here) > 0.05 * c33_here)
    throw InputError("database " + path + ": its heave stiffness C33 " + Num(c33_file) + " N/m differs from this hull's at the start, " + Num(c33_here) +
                         " N/m, by " + Num(100.0 * std::abs(c33_file - c33_here) / c33_here) + " % (more than 5 %): a file of another hull, draft or scale",
                     {cs.path, spec.line, 0, -1});
  const std::string hull_check = !std::isfinite(c33_file)   ? "no mesh hash or stiffness to check: it must be this hull's"
                                 : std::isfinite(c33_here) ? "no mesh hash: its C33 within " + Num(100.0 * std::abs(c33_file - c33_here) / c33_here) + " % of this hull's"
                                                           : "no mesh hash: its C33 not compared (the run starts flooded)";
  // Moved from the file's origin P to O: velocities v_P = v_O + w x r with r = P - O, so
  // [v_P; w] = T [v_O; w], T = [[I, -[r]x], [0, I]]; loads [F; M_O] = T^T [F; M_P]; the phase
  // from the crest at P to the crest at O, X_O = X_P e^{-i k (r_x cos b + r_y sin b)}.
  const Vec3 r = spec.database_origin_m.value_or(sim.setup.reference_ship_m) - sim.setup.reference_ship_m;
  core::Matrix66 t = core::Matrix66::Identity();
  t.block<3, 3>(0, 3) << 0.0, r.z(), -r.y(), -r.z(), 0.0, r.x(), r.y(), -r.x(), 0.0;  // -[r]x
  auto move = [&](const core::Matrix66& m) -> core::Matrix66 { return t.transpose() * m * t; };
  for (auto& m : added) m = move(m);
  for (auto& m : damping) m = move(m);
  a_inf = move(a_inf);
  const std::optional<double> depth = cs.environment.water_depth_m;
  for (std::size_t f = 0; f < x.size(); ++f) {
    const double k = runtime::Wavenumber(omega[f], depth, g);
    for (Eigen::Index b = 0; b < x[f].cols(); ++b) {
      const double beta = headings[static_cast<std::size_t>(b)];
      const std::complex<double> shift = std::polar(1.0, -k * (r.x() * std::cos(beta) + r.y() * std::sin(beta)));
      x[f].col(b) = (t.transpose().cast<std::complex<double>>() * x[f].col(b)) * shift;
    }
  }
  if (total && !x.empty()) {
    // The linear Froude-Krylov force of the loads' hull at the start's draft, upright, O over the
    // earth origin: F(a) = a X + a^2 Y + ..., so X = (4 F(a) - F(2 a)) / (2 a) (dynamic part, the
    // calm water's subtracted), real part at t = 0 and minus the imaginary at a quarter period.
    runtime::Vector6 p0 = runtime::Vector6::Zero();
    p0[2] = sim.setup.position0[2];
    const auto pose = runtime::PoseOf(p0, sim.setup.reference_ship_m);
    const runtime::Sea calm({}, depth, rho, g);
    const auto still = sim.hull->Evaluate(calm, 0.0, pose, sim.setup.reference_ship_m);
    auto dynamic = [&](const runtime::Sea& sea, double time) {
      const auto l = sim.hull->Evaluate(sea, time, pose, sim.setup.reference_ship_m);
      runtime::Vector6 v;
      v << l.force_n - still.force_n, l.moment_nm - still.moment_nm;
      return v;
    };
    const double a = 0.01;
    for (std::size_t f = 0; f < x.size(); ++f)
      for (Eigen::Index b = 0; b < x[f].cols(); ++b) {
        const double period = 2.0 * core::kPi / omega[f], beta = headings[static_cast<std::size_t>(b)];
        const runtime::Sea s1 = runtime::Sea::Regular(a, period, beta, depth, rho, g), s2 = runtime::Sea::Regular(2.0 * a, period, beta, depth, rho, g);
        const runtime::Vector6 re = (4.0 * dynamic(s1, 0.0) - dynamic(s2, 0.0)) / (2.0 * a);
        const runtime::Vector6 im = -(4.0 * dynamic(s1, period / 4.0) - dynamic(s2, period / 4.0)) / (2.0 * a);
        for (int i = 0; i < 6; ++i) x[f](i, b) -= std::complex<double>(re[i], im[i]);
      }
    what += "; its total excitation less the linear Froude-Krylov force of the loads' hull: the diffraction part";
  }
  runtime::HydroInput h;
  h.heel_rad = {sim.setup.position0[3]};
  SimulationCase::Tables tables;
  tables.omega_rad_s = omega;
  tables.headings_rad = headings;
  if (!x.empty()) tables.diffraction.push_back(x);
  tables.added_mass.push_back(added);
  tables.damping.push_back(damping);
  if (spec.radiation == "memory") {
    if (!has_inf) sim.notes.push_back("A(inf) taken as A at the highest frequency (the file has no PER = 0 block)");
    h.added_mass_infinite.push_back(has_inf ? a_inf : added.back());
    std::vector<double> tt;
    for (double q = 0.0; q <= 60.0 + 1e-9; q += dt) tt.push_back(q);
    h.irf.push_back(runtime::ImpulseResponse(omega, damping, tt));
  }
  h.irf_dt_s = dt;
  if (x.empty()) tables.headings_rad.clear();
  sim.tables = std::move(tables);
  sim.setup.hydro = std::move(h);
  sim.notes.push_back("radiation and diffraction from the " + what + ": one condition, no heel axis, about " +
                      (spec.database_origin_m ? "database_origin_m" : std::string("the reference point")) + "; " + hull_check + "; " +
                      (spec.radiation == "constant" ? "A and B constant at the wave frequency" : "Cummins' equation with K(t) to 60 s from its B"));
  return true;
}

SimulationCase PrepareSimulation(const LoadingCondition& intact, const SimulationOverrides& ov) {
  if (!intact.case_file) throw InputError("simulation: a case file is needed (the ship's mass, centre of gravity and radii of gyration)");
  const core::Case& cs = *intact.case_file;
  const std::string& file = cs.path;
  SimulationCase sim;
  sim.case_file = cs;
  sim.name = cs.ship.name;
  core::SimulationSpec spec = cs.simulation.value_or(core::SimulationSpec{});
  ApplyOverrides(spec, ov);
  if (spec.wave.empty()) spec.wave = spec.wave_amplitude_m > 0.0 ? "regular" : "calm";
  if (spec.wave == "irregular" && (!(spec.hs_m > 0.0) || !(spec.tp_s > 0.0)))
    throw InputError("[simulation]: an irregular sea needs hs_m > 0 and tp_s > 0", {file, spec.line, 0, -1});
  const bool has_damage = !cs.compartments.empty() && !cs.openings.empty();
  if (spec.condition.empty()) spec.condition = has_damage ? "damaged" : "intact";
  if (spec.condition == "damaged" && !has_damage)
    throw InputError("[simulation]: condition \"damaged\" needs the case's [[compartment]] and [[opening]] entries; this case has none",
                     {file, spec.line, 0, -1});
  sim.condition = spec.condition;

  // The hull for the pressure loads.
  core::Mesh pressure_hull = intact.hull;
  if (!spec.pressure_mesh.empty()) {
    pressure_hull = meshtool::ReadMesh(spec.pressure_mesh);
    if (cs.ship.mesh_scale != 1.0) pressure_hull.Scale(cs.ship.mesh_scale);
    meshtool::ValidateHullForHydrostatics(pressure_hull, spec.pressure_mesh, cs.ship.open_deck);
    sim.notes.push_back("nonlinear loads on " + spec.pressure_mesh + " (" + std::to_string(pressure_hull.num_panels()) + " panels)");
  }
  sim.hull = std::make_unique<runtime::HullPressure>(pressure_hull, spec.pressure_subdivision);

  // The starting equilibrium, of the hull the loads integrate (a coarser pressure mesh floats a
  // little differently from the ship's mesh).
  meshtool::FloatingPosition start;
  start.z_m = intact.draft_guess_m;
  start.heel_rad = core::DegToRad(cs.ship.heel_deg);
  start.trim_rad = core::DegToRad(cs.ship.trim_deg);
  std::optional<hrm::DamageModel> damage;
  if (spec.condition == "damaged") damage = hrm::BuildDamageModel(DamageSpecOf(cs), intact.hull);
  meshtool::HydrostaticsOptions eq_options = intact.options;
  if (spec.condition == "damaged" && spec.start == "flooded") eq_options.lost_spaces = hrm::LostSpaces(*damage);
  meshtool::Equilibrium eq;
  try {
    eq = meshtool::SolveStableEquilibrium(pressure_hull, eq_options, start);
  } catch (const core::NumericalError& e) {
    // No stable position (the loading capsizes): the run starts at the unstable equilibrium at the
    // start heel and shows the capsize.
    meshtool::EquilibriumOptions fixed;
    fixed.fix_heel = true;
    eq = meshtool::SolveEquilibrium(pressure_hull, eq_options, start, fixed);
    sim.notes.push_back(std::string("no stable floating position (") + e.what() + "): the run starts at the equilibrium at " +
                        Num(core::RadToDeg(start.heel_rad)) + " deg heel");
  }
  auto& s = sim.setup;
  s.mass_kg = *intact.options.mass_kg;
  sim.displacement_kg = s.mass_kg;
  s.cog_ship_m = intact.options.cog_m;
  s.radii_of_gyration_m = cs.ship.radii_of_gyration_m;
  s.reference_ship_m = intact.options.reference_point_m;
  s.position0 = PositionOf(eq.position, intact);
  s.position0[3] += core::DegToRad(spec.initial_heel_deg);
  s.position0[2] += spec.initial_heave_m;

  sim.spec = spec;
  sim.sea = MakeSea(sim, {}, &sim.wave_text);
  // Flooding: the flooded compartments and those the openings reach, connected ones merged.
  if (damage) {
    const auto& comps = damage->compartments;
    std::vector<std::size_t> parent(comps.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t i = 0; i < comps.size(); ++i)
      for (std::size_t j : comps[i].connected) parent[Root(parent, i)] = Root(parent, j);
    std::vector<bool> used(comps.size(), false);
    for (std::size_t i = 0; i < comps.size(); ++i)
      if (comps[i].flooded) used[i] = true;
    for (const auto& o : damage->openings)
      for (std::size_t r : o.reaches) used[r] = true;
    std::map<std::size_t, int> group;  // root -> lump index
    std::vector<core::Mesh> meshes;
    std::vector<double> volume, weighted_mu;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < comps.size(); ++i) {
      if (!used[Root(parent, i)] && !used[i]) continue;
      const std::size_t root = Root(parent, i);
      auto [it, fresh] = group.emplace(root, static_cast<int>(meshes.size()));
      if (fresh) {
        meshes.emplace_back();
        volume.push_back(0.0);
        weighted_mu.push_back(0.0);
        names.emplace_back();
      }
      const auto k = static_cast<std::size_t>(it->second);
      meshes[k].Append(comps[i].mesh);
      volume[k] += comps[i].volume_m3;
      weighted_mu[k] += comps[i].permeability * comps[i].volume_m3;
      names[k] += (names[k].empty() ? "" : "+") + comps[i].name;
    }
    // The air law of each lump: the same for all its compartments (their vents add up).
    std::vector<runtime::AirSpec> airs(meshes.size());
    std::vector<bool> air_set(meshes.size(), false);
    for (std::size_t i = 0; i < comps.size() && i < cs.compartments.size(); ++i) {
      auto it = group.find(Root(parent, i));
      if (it == group.end()) continue;
      const auto k = static_cast<std::size_t>(it->second);
      const auto& spec_c = cs.compartments[i];
      const auto law = spec_c.air == "isothermal"  ? runtime::AirSpec::Law::kIsothermal
                       : spec_c.air == "adiabatic" ? runtime::AirSpec::Law::kAdiabatic
                                                   : runtime::AirSpec::Law::kNone;
      if (air_set[k] && airs[k].law != law)
        throw InputError("compartment '" + spec_c.name + "': its air = \"" + spec_c.air + "\" differs from the compartments it is connected to (" + names[k] +
                             "): connected compartments share one air",
                         {file, spec_c.line, 0, -1});
      airs[k].law = law;
      airs[k].vent_area_m2 += spec_c.vent_area_m2;
      air_set[k] = true;
    }
    std::vector<runtime::LumpCompartment> lumps;
    for (std::size_t k = 0; k < meshes.size(); ++k) {
      const double mu = weighted_mu[k] / volume[k];
      lumps.emplace_back(names[k], meshes[k], mu);
      lumps.back().SetAir(airs[k]);
      if (airs[k].law != runtime::AirSpec::Law::kNone)
        sim.notes.push_back("air in " + names[k] + ": " + (airs[k].law == runtime::AirSpec::Law::kIsothermal ? "isothermal" : "adiabatic") +
                            " compression while trapped, vent " + Num(airs[k].vent_area_m2) + " m^2");
      if (names[k].find('+') != std::string::npos)
        sim.notes.push_back("compartments " + names[k] + " are connected: one floodwater lump (permeability " + Num(mu) + ")");
    }
    std::vector<runtime::FloodOpening> openings;
    std::vector<bool> open_to_sea(meshes.size(), false);
    for (const auto& o : damage->openings) {
      const core::OpeningSpec* spec_o = nullptr;
      for (const auto& os : cs.openings)
        if (os.name == o.name) spec_o = &os;
      if (o.reaches.empty()) continue;
      runtime::FloodOpening f;
      f.name = o.name;
      f.discharge_coefficient = o.discharge_coefficient;
      const double deck = cs.ship.depth_m > 0.0 ? cs.ship.depth_m : o.box_hi.z();
      f.polygon_ship_m = o.polygon_m.empty() && spec_o ? SolasHole(o, *spec_o, deck) : o.polygon_m;
      const int first = group.at(Root(parent, o.reaches.front()));
      if (o.kind == "internal") {
        if (o.reaches.size() < 2) continue;
        const int second = group.at(Root(parent, o.reaches[1]));
        if (first == second) continue;  // inside one lump
        f.side_a = first;
        f.side_b = second;
      } else {
        f.side_a = -1;
        f.side_b = first;
      }
      if (o.kind == "shell") open_to_sea[static_cast<std::size_t>(first)] = true;
      openings.push_back(f);
      sim.opening_names.push_back(o.name);
    }
    sim.compartment_names = names;
    sim.flooding = std::make_unique<runtime::FloodingModel>(std::move(lumps), std::move(openings));
    s.flooding = sim.flooding.get();
    // Floodwater moved by a solver (docs/case-file.md `floodwater`): the compartment's floor is
    // its mesh's bounding box at its lowest point (a box compartment's own floor).
    for (std::size_t i = 0; i < comps.size() && i < cs.compartments.size(); ++i) {
      const auto& spec_c = cs.compartments[i];
      if (spec_c.floodwater == "lump") continue;
      const auto it = group.find(Root(parent, i));
      const core::SourceLocation where{file, spec_c.line, 0, -1};
      if (it == group.end()) {
        sim.notes.push_back("compartment " + spec_c.name + ": floodwater = \"" + spec_c.floodwater + "\" unused (no opening reaches it)");
        continue;
      }
      const auto k = static_cast<std::size_t>(it->second);
      if (names[k].find('+') != std::string::npos)
        throw InputError("compartment '" + spec_c.name + "': floodwater = \"" + spec_c.floodwater + "\" needs a compartment of its own; it is connected (" +
                             names[k] + ": one lump)",
                         where);
      Vec3 lo, hi;
      comps[i].mesh.BoundingBox(&lo, &hi);
      runtime::FloodwaterSolver f;
      f.compartment = k;
      f.grid.x0_m = lo.x(), f.grid.y0_m = lo.y(), f.grid.z0_m = lo.z();
      f.grid.length_x_m = hi.x() - lo.x(), f.grid.length_y_m = hi.y() - lo.y();
      auto count = [](double len) { return len < 1.0 ? 1 : std::max(4, static_cast<int>(std::lround(len / 0.5))); };
      f.grid.nx = spec_c.cells.empty() ? count(f.grid.length_x_m) : spec_c.cells[0];
      f.grid.ny = spec_c.cells.empty() ? count(f.grid.length_y_m) : spec_c.cells[1];
      f.automatic = spec_c.floodwater == "auto";
      f.model = spec_c.floodwater == "multimodal" ? runtime::TankModel::kMultimodal
                : spec_c.floodwater == "linear"   ? runtime::TankModel::kLinearSloshing
                                                  : runtime::TankModel::kShallowWater;
      f.modal.modes = spec_c.modes;
      f.modal.damping_ratio = spec_c.damping_ratio;
      s.floodwater.push_back(f);
      std::string how = spec_c.floodwater == "sws"          ? "the shallow-water solver"
                        : spec_c.floodwater == "multimodal" ? "the multimodal method"
                        : spec_c.floodwater == "linear"     ? "linear sloshing"
                                                            : "the shallow-water solver while depth / breadth < 0.24, the multimodal method above";
      sim.notes.push_back("floodwater of " + spec_c.name + ": " + how + " on its " + Num(f.grid.length_x_m) + " x " + Num(f.grid.length_y_m) +
                          " m floor (" + std::to_string(f.grid.nx) + " x " + std::to_string(f.grid.ny) + " cells)");
    }
    s.water0_m3.assign(sim.flooding->compartments().size(), 0.0);
    if (spec.start == "flooded") {
      // Water at the sea level inside the flooded lumps at the damaged equilibrium.
      const auto pose = runtime::PoseOf(s.position0, s.reference_ship_m);
      for (std::size_t k = 0; k < sim.flooding->compartments().size(); ++k)
        if (open_to_sea[k]) s.water0_m3[k] = sim.flooding->compartments()[k].WaterBelow(pose, 0.0);
    }
  }

  // Tanks: water on a floor by the shallow-water solver. The case's mass includes their water;
  // the pressures carry it, so it leaves the rigid body (its centre of gravity moved accordingly).
  for (const auto& t : cs.tanks) {
    runtime::SwsTank tank;
    tank.name = t.name;
    tank.grid.x0_m = t.x_min;
    tank.grid.y0_m = t.y_min;
    tank.grid.z0_m = t.floor_z;
    tank.grid.length_x_m = t.x_max - t.x_min;
    tank.grid.length_y_m = t.y_max - t.y_min;
    tank.grid.nx = t.cells_x;
    tank.grid.ny = t.cells_y;
    tank.options.rho_kg_m3 = cs.environment.rho_kg_m3;
    tank.depth_m = t.depth_m;
    const double water = cs.environment.rho_kg_m3 * tank.grid.length_x_m * tank.grid.length_y_m * t.depth_m;
    if (!(water < s.mass_kg))
      throw InputError("tank '" + t.name + "' holds " + Num(water) + " kg of water, more than the ship's mass " + Num(s.mass_kg) + " kg that includes it",
                       {file, t.line, 0, -1});
    const Vec3 centre(0.5 * (t.x_min + t.x_max), 0.5 * (t.y_min + t.y_max), t.floor_z + 0.5 * t.depth_m);
    s.cog_ship_m = (s.mass_kg * s.cog_ship_m - water * centre) / (s.mass_kg - water);
    s.mass_kg -= water;
    // The solver: the case's, or by the filling (runtime::kMultimodalMinDepthRatio).
    const double filling = t.depth_m / tank.grid.length_y_m;
    std::string model = t.model;
    if (model == "auto") model = filling >= runtime::kMultimodalMinDepthRatio ? "multimodal" : "sws";
    std::string how;
    if (model == "sws") {
      tank.model = runtime::TankModel::kShallowWater;
      how = std::to_string(t.cells_x) + " x " + std::to_string(t.cells_y) + " cells (shallow-water solver)";
    } else {
      if (!(t.depth_m > 0.0))
        throw InputError("tank '" + t.name + "': the " + model + " model needs water, found depth_m = 0", {file, t.line, 0, -1});
      tank.model = model == "multimodal" ? runtime::TankModel::kMultimodal : runtime::TankModel::kLinearSloshing;
      tank.modal.modes = t.modes;
      tank.modal.damping_ratio = t.damping_ratio;
      how = std::to_string(t.modes) + " modes across the tank (" + (model == "multimodal" ? "multimodal solver" : "linear sloshing") + ")";
    }
    if (t.model == "auto")
      how += ", chosen by the filling h/B = " + Num(filling) + (filling >= runtime::kMultimodalMinDepthRatio ? " >= " : " < ") +
             Num(runtime::kMultimodalMinDepthRatio);
    s.tanks.push_back(tank);
    sim.notes.push_back("tank " + t.name + ": " + Num(water / 1000.0) + " t of water on " + how + ", part of the case's mass");
  }

  // Hydrodynamics from a database file.
  double dt = spec.time_step_s;
  if (!spec.database.empty() && UseForeignDatabase(sim, spec, dt > 0.0 ? dt : 0.05,
                                                     eq_options.lost_spaces.empty() ? eq.hydrostatics.stiffness(2, 2) : std::numeric_limits<double>::quiet_NaN())) {
    if (dt == 0.0) dt = 0.05;
  } else if (!spec.database.empty()) {
    const auto summary = database::ReadDatabaseSummary(spec.database);
    const std::string hash = core::GeometryHash({&intact.hull});
    if (summary.mesh_hash != hash)
      throw InputError("database " + spec.database + " was built for another hull (mesh hash " + summary.mesh_hash + ", this case's " + hash +
                           "): rebuild it with `breach db build " + file + "`",
                       {file, spec.line, 0, -1});
    const auto& conds = summary.axes.conditions;
    if (std::find(conds.begin(), conds.end(), spec.database_condition) == conds.end()) {
      std::string list;
      for (const auto& c : conds) list += (list.empty() ? "" : ", ") + c;
      throw InputError("database " + spec.database + " has no condition \"" + spec.database_condition + "\" (it has " + list + ")", {file, spec.line, 0, -1});
    }
    runtime::HydroInput h;
    std::vector<database::DatabaseSlice> slices;
    for (std::size_t i = 0; i < summary.axes.heel_rad.size(); ++i) slices.push_back(database::ReadDatabaseSlice(spec.database, spec.database_condition, i));
    h.heel_rad = summary.axes.heel_rad;
    if (dt == 0.0) dt = !slices.front().irf_t_s.empty() && slices.front().irf_t_s.size() > 1 ? slices.front().irf_t_s[1] - slices.front().irf_t_s[0] : 0.05;
    const double irf_end = slices.front().irf_t_s.empty() ? 60.0 : slices.front().irf_t_s.back();
    SimulationCase::Tables tables;
    tables.omega_rad_s = slices.front().omega_rad_s;
    tables.headings_rad = summary.axes.headings_rad;
    for (const auto& sl : slices) {
      if (spec.radiation == "memory") {
        h.added_mass_infinite.push_back(sl.added_mass_infinite);
        std::vector<double> t;
        for (double tt = 0.0; tt <= irf_end + 1e-9; tt += dt) t.push_back(tt);
        h.irf.push_back(runtime::ImpulseResponse(sl.omega_rad_s, sl.damping, t));
      }
      tables.diffraction.push_back(sl.diffraction);
      tables.added_mass.push_back(sl.added_mass);
      tables.damping.push_back(sl.damping);
    }
    sim.tables = std::move(tables);
    h.irf_dt_s = dt;
    sim.notes.push_back("radiation and diffraction from " + spec.database + " (condition " + spec.database_condition + ", " +
                        std::to_string(h.heel_rad.size()) + " heel(s)); " +
                        (spec.radiation == "constant" ? "A and B constant at the wave frequency" : "Cummins' equation with K(t) to " + Num(irf_end) + " s"));
    s.hydro = std::move(h);
  } else {
    sim.notes.push_back("no database: no radiation (added mass, wave damping) and no diffraction; hydrostatics, Froude-Krylov and the "
                        "viscous roll damping only");
  }
  if (dt == 0.0) dt = 0.05;
  spec.time_step_s = dt;
  s.dt_s = dt;
  s.t_end_s = spec.duration_s;
  s.integrator = spec.integrator == "dopri5" ? runtime::Integrator::kDopri5 : runtime::Integrator::kRk4;
  s.tolerance = spec.tolerance;
  s.roll_b1_nms = spec.roll_b1_nms;
  s.roll_b2_nms2 = spec.roll_b2_nms2;
  s.capsize_roll_rad = core::DegToRad(spec.capsize_roll_deg);
  s.mean_heel_rad = core::DegToRad(spec.capsize_mean_heel_deg);
  s.mean_heel_window_s = spec.capsize_mean_heel_window_s;
  if (!spec.dofs.empty()) {
    s.active = {false, false, false, false, false, false};
    const char* names[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
    for (const auto& d : spec.dofs)
      for (int k = 0; k < 6; ++k)
        if (d == names[k]) s.active[static_cast<std::size_t>(k)] = true;
  }
  s.hull = sim.hull.get();
  sim.spec = spec;
  sim.setup = SetupWithSea(sim, *sim.sea);
  if (sim.tables) {
    const auto& w = sim.tables->omega_rad_s;
    for (const auto& c : sim.sea->components())
      if (c.omega_rad_s < w.front() || c.omega_rad_s > w.back()) {
        sim.notes.push_back("wave components outside the database's frequencies (" + Num(w.front()) + " to " + Num(w.back()) +
                            " rad/s) have no diffraction force");
        break;
      }
  }
  return sim;
}

void UseBemSweep(SimulationCase& sim, const std::vector<double>& headings_rad, const bem::SweepResult& result, const std::string& source) {
  if (result.frequencies.size() < 2) throw InputError("simulation: the panel-method sweep " + source + " has fewer than two frequencies");
  runtime::HydroInput h;
  h.heel_rad = {sim.setup.position0[3]};
  SimulationCase::Tables tables;
  tables.headings_rad = headings_rad;
  tables.diffraction.emplace_back();
  tables.added_mass.emplace_back();
  tables.damping.emplace_back();
  for (const auto& f : result.frequencies) {
    tables.omega_rad_s.push_back(f.result.omega_rad_s);
    tables.diffraction[0].push_back(f.result.diffraction);
    tables.added_mass[0].push_back(f.result.added_mass);
    tables.damping[0].push_back(f.result.damping);
  }
  const double dt = sim.spec.time_step_s > 0.0 ? sim.spec.time_step_s : 0.05;
  if (sim.spec.radiation == "memory") {
    if (result.limits.computed) {
      h.added_mass_infinite.push_back(result.limits.infinite);
    } else {
      h.added_mass_infinite.push_back(tables.added_mass[0].back());
      sim.notes.push_back("A(inf) taken as A at the highest frequency (the sweep has no limits)");
    }
    std::vector<double> t;
    for (double tt = 0.0; tt <= 60.0 + 1e-9; tt += dt) t.push_back(tt);
    h.irf.push_back(runtime::ImpulseResponse(tables.omega_rad_s, tables.damping[0], t));
  }
  h.irf_dt_s = dt;
  sim.tables = std::move(tables);
  sim.setup.hydro = std::move(h);
  sim.setup.dt_s = dt;
  sim.spec.time_step_s = dt;
  sim.notes.erase(std::remove_if(sim.notes.begin(), sim.notes.end(), [](const std::string& n) { return n.rfind("no database", 0) == 0; }), sim.notes.end());
  sim.notes.push_back("radiation and diffraction from " + source + " (one heel: " + Num(core::RadToDeg(sim.setup.position0[3])) + " deg); " +
                      (sim.spec.radiation == "constant" ? "A and B constant at the wave frequency" : "Cummins' equation with K(t) to 60 s"));
  const runtime::Sea* sea = sim.sea.get();
  sim.setup = SetupWithSea(sim, *sea);
}

std::unique_ptr<runtime::Sea> MakeSea(const SimulationCase& sim, const SimulationOverrides& ov, std::string* text) {
  core::SimulationSpec spec = sim.spec;
  ApplyOverrides(spec, ov);
  const core::Case& cs = sim.case_file;
  const double rho = cs.environment.rho_kg_m3, g = cs.environment.g_m_s2;
  const std::optional<double> depth = cs.environment.water_depth_m;
  const double heading = core::DegToRad(spec.wave_heading_deg);
  std::string words;
  std::unique_ptr<runtime::Sea> sea;
  if (spec.wave == "regular") {
    sea = std::make_unique<runtime::Sea>(runtime::Sea::Regular(spec.wave_amplitude_m, spec.wave_period_s, heading, depth, rho, g));
    words = "regular waves, amplitude " + Num(spec.wave_amplitude_m) + " m, period " + Num(spec.wave_period_s) + " s, heading " +
            Num(spec.wave_heading_deg) + " deg";
  } else if (spec.wave == "irregular") {
    if (!(spec.hs_m > 0.0) || !(spec.tp_s > 0.0))
      throw InputError("[simulation]: an irregular sea needs hs_m > 0 and tp_s > 0", {cs.path, spec.line, 0, -1});
    runtime::Spectrum sp;
    sp.kind = spec.spectrum == "jonswap" ? runtime::SpectrumKind::kJonswap : runtime::SpectrumKind::kPiersonMoskowitz;
    sp.hs_m = spec.hs_m;
    sp.tp_s = spec.tp_s;
    sp.gamma = spec.gamma;
    sea = std::make_unique<runtime::Sea>(runtime::Sea::Irregular(sp, heading, spec.duration_s, spec.seed, depth, rho, g, spec.wave_components));
    words = std::string(spec.spectrum == "jonswap" ? "JONSWAP (gamma " + Num(spec.gamma) + ")" : "Pierson-Moskowitz") + " sea, Hs " + Num(spec.hs_m) +
            " m, Tp " + Num(spec.tp_s) + " s, heading " + Num(spec.wave_heading_deg) + " deg, seed " + std::to_string(spec.seed) + ", " +
            std::to_string(sea->components().size()) + " components";
  } else {
    sea = std::make_unique<runtime::Sea>(runtime::Sea({}, depth, rho, g));
    words = "calm water";
  }
  if (text) *text = words;
  return sea;
}

runtime::SimulationSetup SetupWithSea(const SimulationCase& sim, const runtime::Sea& sea) {
  runtime::SimulationSetup s = sim.setup;
  s.sea = &sea;
  if (!s.hydro || !sim.tables) return s;
  const auto& tb = *sim.tables;
  auto& h = *s.hydro;
  const auto& comps = sea.components();
  // Each component's heading between two of the database's: the pair whose arc (counter-clockwise,
  // at most 180 deg) holds it and is the shortest, the force linear in the angle between them
  // (exact at a database heading).
  struct Bracket {
    std::size_t a = 0, b = 0;
    double s = 0.0;
  };
  std::vector<Bracket> bracket(comps.size());
  for (std::size_t c = 0; c < comps.size() && !tb.diffraction.empty(); ++c) {
    double best = 1e300;
    bool found = false;
    for (std::size_t i = 0; i < tb.headings_rad.size(); ++i) {
      const double off = std::remainder(comps[c].heading_rad - tb.headings_rad[i], 2.0 * core::kPi);
      if (std::abs(off) < 1e-9) {
        bracket[c] = {i, i, 0.0};
        found = true;
        best = 0.0;
        break;
      }
      for (std::size_t j = 0; j < tb.headings_rad.size(); ++j) {
        if (j == i) continue;
        double arc = std::fmod(tb.headings_rad[j] - tb.headings_rad[i], 2.0 * core::kPi);
        if (arc < 0.0) arc += 2.0 * core::kPi;
        double pos = std::fmod(off, 2.0 * core::kPi);
        if (pos < 0.0) pos += 2.0 * core::kPi;
        if (arc > 0.0 && arc <= core::kPi + 1e-12 && pos <= arc && arc < best) {
          best = arc;
          bracket[c] = {i, j, pos / arc};
          found = true;
        }
      }
    }
    if (!found) {
      std::string list;
      for (double b : tb.headings_rad) list += (list.empty() ? "" : ", ") + Num(core::RadToDeg(b));
      throw InputError("database " + sim.spec.database + ": the wave heading " + Num(core::RadToDeg(comps[c].heading_rad)) +
                           " deg lies between none of its headings (" + list + " deg; interpolation spans at most 180 deg between two)",
                       {sim.case_file.path, sim.spec.line, 0, -1});
    }
  }
  h.diffraction.clear();
  bool outside = false;
  for (std::size_t node = 0; node < tb.diffraction.size(); ++node) {
    std::vector<runtime::Vector6cd> xd;
    for (std::size_t c = 0; c < comps.size(); ++c) {
      const auto& br = bracket[c];
      runtime::Vector6cd x = AtOmega(tb.omega_rad_s, tb.diffraction[node], br.a, comps[c].omega_rad_s, &outside);
      if (br.s > 0.0) x = (1.0 - br.s) * x + br.s * AtOmega(tb.omega_rad_s, tb.diffraction[node], br.b, comps[c].omega_rad_s, &outside);
      xd.push_back(x);
    }
    h.diffraction.push_back(std::move(xd));
  }
  if (sim.spec.radiation == "constant") {
    if (comps.size() != 1)
      throw InputError("[simulation]: radiation = \"constant\" needs a regular wave (one frequency)", {sim.case_file.path, sim.spec.line, 0, -1});
    h.added_mass_infinite.clear();
    h.constant_damping.clear();
    for (std::size_t node = 0; node < tb.added_mass.size(); ++node) {
      h.added_mass_infinite.push_back(MatrixAtOmega(tb.omega_rad_s, tb.added_mass[node], comps[0].omega_rad_s));
      h.constant_damping.push_back(MatrixAtOmega(tb.omega_rad_s, tb.damping[node], comps[0].omega_rad_s));
    }
  }
  return s;
}

void WriteSimulationH5(const std::string& path, const SimulationCase& sim, const runtime::SimulationResult& r) {
  const auto& ser = r.series;
  database::H5Writer f(path);
  f.Attribute("/", "schema", "breach time series 1");
  f.Attribute("/", "Conventions", "CF-1.8");
  f.Attribute("/", "title", "breach simulate: " + sim.name + " (" + sim.condition + "), " + sim.wave_text);
  f.Attribute("/", "outcome", r.outcome);
  f.Attribute("/", "reason", r.reason);
  f.Attribute("/", "ttc_s", r.ttc_s);
  f.Attribute("/", "conventions",
              "SI, angles in rad; earth frame z up with z = 0 the calm surface; heel, trim, yaw as R = Rz(yaw) Ry(trim) Rx(heel) (heel positive "
              "starboard down); surge, sway, heave: the earth position of the reference point; velocities in the ship frame; docs/conventions.md");
  std::string notes;
  for (const auto& n : sim.notes) notes += (notes.empty() ? "" : "\n") + n;
  f.Attribute("/", "notes", notes);
  f.Dimension("time", ser.t_s, "s");
  const std::size_t nt = ser.t_s.size();
  const char* pos_names[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  const char* vel_names[6] = {"u", "v", "w", "p", "q", "r"};
  for (int k = 0; k < 6; ++k) {
    std::vector<double> a(nt), b(nt);
    for (std::size_t i = 0; i < nt; ++i) a[i] = ser.position[i][k], b[i] = ser.velocity[i][k];
    f.Variable(pos_names[k], {"time"}, a, k < 3 ? "m" : "rad");
    f.Variable(std::string("velocity_") + vel_names[k], {"time"}, b, k < 3 ? "m/s" : "rad/s");
  }
  f.Variable("wave_elevation", {"time"}, ser.wave_at_o_m, "m");
  if (!ser.water_m3.empty()) {
    const std::size_t nc = ser.water_m3.front().size(), no = ser.opening_outside_m.front().size();
    std::vector<double> ci(nc), oi(no);
    std::iota(ci.begin(), ci.end(), 0.0);
    std::iota(oi.begin(), oi.end(), 0.0);
    f.Dimension("compartment", ci, "1");
    std::string cn, on;
    for (const auto& n : sim.compartment_names) cn += (cn.empty() ? "" : ", ") + n;
    for (const auto& n : sim.opening_names) on += (on.empty() ? "" : ", ") + n;
    f.Attribute("/compartment", "names", cn);
    std::vector<double> water;
    for (const auto& w : ser.water_m3) water.insert(water.end(), w.begin(), w.end());
    f.Variable("floodwater_volume", {"time", "compartment"}, water, "m3");
    f.Variable("inflow_volume", {"time"}, ser.from_sea_m3, "m3");
    if (no > 0) {
      f.Dimension("opening", oi, "1");
      f.Attribute("/opening", "names", on);
      std::vector<double> outside, bottom, flow;
      for (std::size_t i = 0; i < nt; ++i) {
        for (double v : ser.opening_outside_m[i]) outside.push_back(std::isfinite(v) ? v : -9999.0);
        bottom.insert(bottom.end(), ser.opening_bottom_m[i].begin(), ser.opening_bottom_m[i].end());
        flow.insert(flow.end(), ser.opening_flow_m3_s[i].begin(), ser.opening_flow_m3_s[i].end());
      }
      f.Variable("opening_outside_level", {"time", "opening"}, outside, "m");
      f.Attribute("/opening_outside_level", "comment", "-9999 for an internal opening (no sea outside)");
      f.Variable("opening_bottom_height", {"time", "opening"}, bottom, "m");
      f.Variable("opening_flow", {"time", "opening"}, flow, "m3/s");
    }
  }
  f.Commit();
}

void WriteSimulationCsv(const std::string& path, const SimulationCase& sim, const runtime::SimulationResult& r) {
  core::WriteFileAtomically(path, [&](std::ostream& out) {
    const auto& ser = r.series;
    out << "# breach simulate: " << sim.name << " (" << sim.condition << "), " << sim.wave_text << "; outcome " << r.outcome;
    if (r.ttc_s >= 0.0) out << ", TTC " << r.ttc_s << " s";
    out << "\n# angles in degrees here; earth position of the reference point; docs/conventions.md\n";
    out << "t_s,surge_m,sway_m,heave_m,roll_deg,pitch_deg,yaw_deg,wave_m";
    for (const auto& n : sim.compartment_names) out << ",water_" << n << "_m3";
    if (!ser.water_m3.empty()) out << ",inflow_m3";
    for (const auto& n : sim.opening_names) out << ",outside_" << n << "_m,bottom_" << n << "_m";
    out << "\n";
    out.precision(9);
    for (std::size_t i = 0; i < ser.t_s.size(); ++i) {
      out << ser.t_s[i];
      for (int k = 0; k < 6; ++k) out << "," << (k < 3 ? ser.position[i][k] : core::RadToDeg(ser.position[i][k]));
      out << "," << ser.wave_at_o_m[i];
      if (!ser.water_m3.empty()) {
        for (double w : ser.water_m3[i]) out << "," << w;
        out << "," << ser.from_sea_m3[i];
        for (std::size_t k = 0; k < ser.opening_outside_m[i].size(); ++k) {
          const double o = ser.opening_outside_m[i][k];
          out << ",";
          if (std::isfinite(o)) out << o;
          out << "," << ser.opening_bottom_m[i][k];
        }
      }
      out << "\n";
    }
  });
}

}  // namespace breach::loading
