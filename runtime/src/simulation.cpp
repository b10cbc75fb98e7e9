#include "breach/runtime/simulation.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <complex>
#include <deque>
#include <span>
#include <optional>
#include <functional>
#include <variant>

#include "breach/core/error.h"
#include "breach/dynamics/rigid_body.h"
#include "breach/runtime/radiation.h"
#include "text.h"

namespace breach::runtime {

using core::InputError;
using core::Mat3;
using core::Vec3;
using detail::Num;

namespace {

constexpr const char* kDofName[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

Mat3 Skew(const Vec3& c) {
  Mat3 s;
  s << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
  return s;
}

// Euler-angle rates from the ship-frame angular velocity (R = Rz(psi) Ry(theta) Rx(phi)).
Vec3 EulerRates(double phi, double theta, const Vec3& w) {
  const double sp = std::sin(phi), cp = std::cos(phi), ct = std::cos(theta), tt = std::tan(theta);
  return Vec3(w.x() + sp * tt * w.y() + cp * tt * w.z(), cp * w.y() - sp * w.z(), (sp * w.y() + cp * w.z()) / ct);
}

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

}  // namespace

core::RigidTransform PoseOf(const Vector6& position, const Vec3& reference_ship) {
  core::RigidTransform t;
  t.rotation = core::RotationFromAttitude(position[3], position[4], position[5]);
  t.translation = position.head<3>() - t.rotation * reference_ship;
  return t;
}

void SimulationSetup::Validate() const {
  auto bad = [](const std::string& what) { throw InputError("simulation: " + what); };
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) bad("expected a ship mass > 0 kg, found " + Num(mass_kg));
  if (!cog_ship_m.allFinite() || !reference_ship_m.allFinite()) bad("the centre of gravity and the reference point must be finite");
  if (!(radii_of_gyration_m.minCoeff() > 0.0) || !radii_of_gyration_m.allFinite()) bad("expected radii of gyration > 0 m");
  if (!hull) bad("no hull mesh for the pressure loads");
  if (!sea) bad("no sea");
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) bad("expected a time step > 0 s, found " + Num(dt_s));
  if (!(t_end_s >= dt_s) || !std::isfinite(t_end_s)) bad("expected an end time of at least one step, found " + Num(t_end_s) + " s");
  if (roll_b1_nms < 0.0 || roll_b2_nms2 < 0.0 || !std::isfinite(roll_b1_nms) || !std::isfinite(roll_b2_nms2))
    bad("expected roll damping B1 and B2 >= 0, found " + Num(roll_b1_nms) + " and " + Num(roll_b2_nms2));
  if (!position0.allFinite() || !velocity0.allFinite()) bad("the initial position and velocity must be finite");
  bool any = false;
  for (bool a : active) any = any || a;
  if (!any) bad("every DOF is frozen; free at least one");
  if (flooding && water0_m3.size() != flooding->compartments().size())
    bad("expected an initial water volume for each of the " + std::to_string(flooding->compartments().size()) + " compartments, found " +
        std::to_string(water0_m3.size()));
  if (!(capsize_roll_rad > 0.0) || !(mean_heel_rad > 0.0) || !(mean_heel_window_s > 0.0)) bad("the capsize criteria must be positive");
  if (hydro) {
    const auto& h = *hydro;
    const std::size_t n = h.heel_rad.size();
    if (n == 0 || h.added_mass_infinite.size() != n) bad("the hydrodynamic input needs A_inf at each of its heel nodes");
    for (std::size_t i = 1; i < n; ++i)
      if (!(h.heel_rad[i] > h.heel_rad[i - 1])) bad("the hydrodynamic input's heels must ascend");
    if (!h.irf.empty()) {
      if (h.irf.size() != n) bad("the hydrodynamic input needs K(t) at each heel node or none");
      if (std::abs(h.irf_dt_s - dt_s) > 1e-9 * dt_s)
        bad("K(t) is sampled every " + Num(h.irf_dt_s) + " s; the time step must be the same, found " + Num(dt_s) + " s");
    }
    if (!h.constant_damping.empty() && h.constant_damping.size() != n) bad("the hydrodynamic input needs B at each heel node or none");
    if (!h.diffraction.empty()) {
      if (h.diffraction.size() != n) bad("the hydrodynamic input needs the diffraction at each heel node or none");
      for (const auto& d : h.diffraction)
        if (d.size() != sea->components().size())
          bad("the diffraction is given for " + std::to_string(d.size()) + " wave components, the sea has " + std::to_string(sea->components().size()));
    }
  }
  std::vector<bool> taken(flooding ? flooding->compartments().size() : 0, false);
  for (const auto& f : floodwater) {
    if (!flooding || f.compartment >= taken.size()) bad("a floodwater solver names compartment " + std::to_string(f.compartment) + ", which the flooding model does not have");
    if (taken[f.compartment]) bad("compartment " + flooding->compartments()[f.compartment].name() + " has two floodwater solvers");
    taken[f.compartment] = true;
  }
}

namespace {

// The radiation memory of one heel node: mu(t_{n+1}) from the velocities v_0 .. v_n (trapezoid,
// v_0 at half weight), by the state-space recursion or the direct sum.
struct NodeMemory {
  const std::vector<core::Matrix66>* irf = nullptr;
  StateSpaceMemory ss;
  std::vector<Eigen::VectorXd> states;
  bool use_ss = false;
};

class Memory {
 public:
  Memory(const HydroInput& h, double dt) : dt_(dt) {
    if (h.irf.empty() || !h.constant_damping.empty()) return;
    for (const auto& k : h.irf) {
      NodeMemory m;
      m.irf = &k;
      if (h.state_space) {
        m.ss = FitStateSpace(k, 0.999, 30, false);
        m.use_ss = m.ss.unfitted.empty();
        for (const auto& p : m.ss.pairs) m.states.push_back(Eigen::VectorXd::Zero(p.a.rows()));
      }
      nodes_.push_back(std::move(m));
    }
    past_.assign(nodes_.size(), Vector6::Zero());
    next_.assign(nodes_.size(), Vector6::Zero());
  }
  bool on() const { return !nodes_.empty(); }
  // K(0) of node i.
  const core::Matrix66& k0(std::size_t i) const { return (*nodes_[i].irf)[0]; }
  // After the velocity v_n of step n is known: next_ = mu_past(t_{n+1}).
  void Advance(const Vector6& v, std::size_t n) {
    if (!on()) return;
    past_ = next_;
    const double w = n == 0 ? 0.5 : 1.0;
    history_.push_back(v);
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      auto& m = nodes_[i];
      Vector6 mu = Vector6::Zero();
      if (m.use_ss) {
        for (std::size_t q = 0; q < m.ss.pairs.size(); ++q) {
          const auto& p = m.ss.pairs[q];
          m.states[q] = p.a * m.states[q] + p.b * (w * v[p.j]);
          mu[p.i] += dt_ * p.c.dot(m.states[q]);
        }
      } else {
        const auto& k = *m.irf;
        const std::size_t next = n + 1;
        for (std::size_t j = 0; j <= n; ++j) {
          const std::size_t lag = next - j;
          if (lag >= k.size()) continue;
          mu += (j == 0 ? 0.5 : 1.0) * dt_ * (k[lag] * history_[j]);
        }
      }
      next_[i] = mu;
    }
  }
  // The past memory of node i at t_n + s dt (s in [0, 1]): linear between t_n and t_{n+1}.
  Vector6 Past(std::size_t i, double s) const { return (1.0 - s) * past_[i] + s * next_[i]; }
  bool state_space_used() const {
    for (const auto& m : nodes_)
      if (!m.use_ss) return false;
    return true;
  }

 private:
  double dt_;
  std::vector<NodeMemory> nodes_;
  std::vector<Vector6> past_, next_, history_;
};

// Linear weights of the heel nodes at heel phi (clamped to the end nodes).
void HeelWeights(const std::vector<double>& nodes, double phi, std::vector<double>& w, bool* outside) {
  w.assign(nodes.size(), 0.0);
  if (nodes.size() == 1) {
    w[0] = 1.0;
    return;
  }
  if (phi <= nodes.front() || phi >= nodes.back()) {
    if (outside) *outside = phi < nodes.front() - 1e-12 || phi > nodes.back() + 1e-12;
    w[phi <= nodes.front() ? 0 : nodes.size() - 1] = 1.0;
    return;
  }
  std::size_t i = 1;
  while (nodes[i] < phi) ++i;
  const double s = (phi - nodes[i - 1]) / (nodes[i] - nodes[i - 1]);
  w[i - 1] = 1.0 - s;
  w[i] = s;
}

using State = std::vector<double>;

struct Model {
  const SimulationSetup& s;
  const Memory& memory;
  std::size_t nc = 0;
  core::Matrix66 ship_mass = core::Matrix66::Zero();  // about O, ship frame
  // The step's start time and length, for the memory's interpolation.
  double t_step = 0.0, dt = 0.0;
  mutable double time_pressure = 0.0, time_radiation = 0.0, time_flooding = 0.0;
  mutable std::size_t evaluations = 0;
  mutable bool heel_outside = false;
  mutable double heel_outside_t = 0.0, heel_outside_phi = 0.0;
  mutable std::size_t wet_panels = 0;
  mutable std::vector<double> flood_levels{};  // the lumps' last levels: where the next search starts
  // The tanks' loads over the present step (ship frame, about O).
  Vector6 tank_loads = Vector6::Zero();
  // Compartments whose water a floodwater solver moves (its loads are in tank_loads).
  std::vector<char> by_solver{};

  void operator()(const State& y, State& dy, double t) const {
    ++evaluations;
    dy.assign(y.size(), 0.0);
    Vector6 pos, vel;
    for (int i = 0; i < 6; ++i) pos[i] = y[static_cast<std::size_t>(i)], vel[i] = y[static_cast<std::size_t>(6 + i)];
    const double phi = pos[3], theta = pos[4];
    const core::RigidTransform pose = PoseOf(pos, s.reference_ship_m);
    const Mat3& r = pose.rotation;
    const Mat3 rh = core::RotationFromAttitude(phi, theta, 0.0);  // the database's heeled, yaw-free axes
    const Vec3 v = vel.head<3>(), w = vel.tail<3>();
    const double g = s.sea->g(), rho = s.sea->rho();
    const Vec3& o = s.reference_ship_m;

    // Mass properties of the ship and its floodwater about O (ship frame).
    core::Matrix66 m = ship_mass;
    double m_tot = s.mass_kg;
    Vec3 first = s.mass_kg * (s.cog_ship_m - o);  // sum m_i c_i
    Vector6 tau = Vector6::Zero();
    const Vec3 down = r.transpose() * Vec3(0.0, 0.0, -g);
    tau.head<3>() += s.mass_kg * down;
    tau.tail<3>() += (s.cog_ship_m - o).cross(s.mass_kg * down);

    auto t0 = Clock::now();
    const auto loads = s.hull->Evaluate(*s.sea, t, pose, o);
    wet_panels = loads.wet_panels;
    tau.head<3>() += r.transpose() * loads.force_n;
    tau.tail<3>() += r.transpose() * loads.moment_nm;
    auto t1 = Clock::now();
    time_pressure += Seconds(t0, t1);

    if (s.flooding) {
      std::vector<double> water(y.begin() + 12, y.begin() + 12 + static_cast<std::ptrdiff_t>(nc));
      // The air's amounts follow the water and the sea's total (entries 13 + nc on).
      const bool air = y.size() == 13 + 2 * nc;
      std::vector<double> air_m3;
      if (air) air_m3.assign(y.begin() + 13 + static_cast<std::ptrdiff_t>(nc), y.end());
      const auto rates = s.flooding->Evaluate(*s.sea, t, pose, water, &flood_levels, air ? &air_m3 : nullptr);
      if (air)
        for (std::size_t i = 0; i < nc; ++i) dy[13 + nc + i] = rates.dair_m3_s[i];
      for (std::size_t i = 0; i < nc; ++i) {
        dy[12 + i] = rates.dvdt_m3_s[i];
        if (!by_solver.empty() && by_solver[i]) continue;  // its pressures are in tank_loads
        const auto& st = rates.states[i];
        const double mw = rho * st.water_m3;
        const Vec3 c = st.centroid_ship_m - o;
        const Mat3 sk = Skew(c);
        m.topLeftCorner<3, 3>() += mw * Mat3::Identity();
        m.block<3, 3>(0, 3) -= mw * sk;
        m.block<3, 3>(3, 0) += mw * sk;
        m.block<3, 3>(3, 3) -= mw * sk * sk;
        m_tot += mw;
        first += mw * c;
        tau.head<3>() += mw * down;
        tau.tail<3>() += c.cross(mw * down);
        dy[12 + i] = rates.dvdt_m3_s[i];
      }
      dy[12 + nc] = rates.from_sea_m3_s;
      // The momentum the flow brings through the shell openings: a jet of speed u into the ship
      // pushes it inwards (in or out alike), rho |q| u along the inward direction (docs/theory).
      for (std::size_t k = 0; k < rates.opening_m3_s.size(); ++k) {
        const auto& op = s.flooding->openings()[k];
        if (op.side_a >= 0 && op.side_b >= 0) continue;  // internal: the momentum stays inside
        const double q = rates.opening_m3_s[k];
        if (q == 0.0) continue;
        const Vec3 inward = op.side_a < 0 ? rates.jet_direction_ship[k] : Vec3(-rates.jet_direction_ship[k]);
        const Vec3 f = rho * std::abs(q) * rates.jet_speed_m_s[k] * inward;
        tau.head<3>() += f;
        tau.tail<3>() += (rates.opening_centroid_ship[k] - o).cross(f);
      }
    }
    auto t2 = Clock::now();
    time_flooding += Seconds(t1, t2);

    // Coriolis and centripetal terms of the rigid body (ship and water) about O.
    const Vec3 rg = first / m_tot;
    const Mat3 io = m.block<3, 3>(3, 3);
    tau.head<3>() -= m_tot * (w.cross(v) + w.cross(w.cross(rg)));
    tau.tail<3>() -= m_tot * rg.cross(w.cross(v)) + w.cross(io * w);

    // Radiation and diffraction in the database's axes (J = diag(Rh, Rh)).
    if (s.hydro) {
      const auto& h = *s.hydro;
      std::vector<double> wt;
      bool outside = false;
      HeelWeights(h.heel_rad, phi, wt, &outside);
      if (outside && !heel_outside) {
        heel_outside = true;
        heel_outside_t = t;
        heel_outside_phi = phi;
      }
      core::Matrix66 j = core::Matrix66::Zero();
      j.topLeftCorner<3, 3>() = rh;
      j.bottomRightCorner<3, 3>() = rh;
      core::Matrix66 ainf = core::Matrix66::Zero();
      for (std::size_t i = 0; i < wt.size(); ++i) ainf += wt[i] * h.added_mass_infinite[i];
      m += j.transpose() * ainf * j;
      const Vector6 ve = j * vel;
      Vector6 fe = Vector6::Zero();
      if (!h.constant_damping.empty()) {
        for (std::size_t i = 0; i < wt.size(); ++i)
          if (wt[i] != 0.0) fe -= wt[i] * (h.constant_damping[i] * ve);
      } else if (memory.on()) {
        const double sfrac = dt > 0.0 ? std::clamp((t - t_step) / dt, 0.0, 1.0) : 0.0;
        for (std::size_t i = 0; i < wt.size(); ++i)
          if (wt[i] != 0.0) fe -= wt[i] * (memory.Past(i, sfrac) + 0.5 * dt * (memory.k0(i) * ve));
      }
      if (!h.diffraction.empty()) {
        const auto& comps = s.sea->components();
        const double xo = pos[0], yo = pos[1];
        for (std::size_t c = 0; c < comps.size(); ++c) {
          const auto& wc = comps[c];
          const double phase = wc.omega_rad_s * t + wc.phase_rad -
                               wc.wavenumber_per_m * (xo * std::cos(wc.heading_rad) + yo * std::sin(wc.heading_rad));
          const std::complex<double> e = wc.amplitude_m * std::polar(1.0, phase);
          for (std::size_t i = 0; i < wt.size(); ++i)
            if (wt[i] != 0.0) fe += wt[i] * (h.diffraction[i][c] * e).real();
        }
      }
      tau += j.transpose() * fe;
    }
    time_radiation += Seconds(t2, Clock::now());

    tau += tank_loads;
    // Viscous roll damping.
    tau[3] -= s.roll_b1_nms * w.x() + s.roll_b2_nms2 * w.x() * std::abs(w.x());

    // The free DOFs' accelerations.
    std::vector<int> free;
    for (int i = 0; i < 6; ++i)
      if (s.active[static_cast<std::size_t>(i)]) free.push_back(i);
    const auto n = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd mf(n, n);
    Eigen::VectorXd rf(n);
    for (Eigen::Index a = 0; a < n; ++a) {
      rf[a] = tau[free[static_cast<std::size_t>(a)]];
      for (Eigen::Index b = 0; b < n; ++b) mf(a, b) = m(free[static_cast<std::size_t>(a)], free[static_cast<std::size_t>(b)]);
    }
    const Eigen::VectorXd acc = mf.partialPivLu().solve(rf);
    for (Eigen::Index a = 0; a < n; ++a) dy[static_cast<std::size_t>(6 + free[static_cast<std::size_t>(a)])] = acc[a];
    // Kinematics.
    const Vec3 xdot = r * v;
    const Vec3 edot = EulerRates(phi, theta, w);
    for (int i = 0; i < 3; ++i) dy[static_cast<std::size_t>(i)] = xdot[i], dy[static_cast<std::size_t>(3 + i)] = edot[i];
  }
};

// Restoring of heave, roll and pitch by central differences of the loads and gravity at rest in
// calm water (the sea's mean level), for the time-step check.
Vector6 StiffnessDiagonal(const SimulationSetup& s, const Model& model, const State& y0) {
  Vector6 c = Vector6::Zero();
  const Sea calm({}, s.sea->depth_m(), s.sea->rho(), s.sea->g());
  SimulationSetup still = s;
  still.sea = &calm;
  still.hydro.reset();
  const Memory none(HydroInput{}, s.dt_s);
  Model m{still, none, model.nc, model.ship_mass};
  for (int k : {2, 3, 4}) {
    const double d = k == 2 ? 1e-3 : 1e-4;
    State a = y0, b = y0, da, db;
    for (int i = 6; i < 12; ++i) a[static_cast<std::size_t>(i)] = b[static_cast<std::size_t>(i)] = 0.0;
    a[static_cast<std::size_t>(k)] += d;
    b[static_cast<std::size_t>(k)] -= d;
    m(a, da, 0.0);
    m(b, db, 0.0);
    // -d(acceleration)/dq times the mass is the stiffness; the accelerations already divide by it.
    c[k] = -(da[static_cast<std::size_t>(6 + k)] - db[static_cast<std::size_t>(6 + k)]) / (2.0 * d);
  }
  return c;  // per unit mass: omega^2 of each DOF alone
}

}  // namespace

SimulationResult Simulate(const SimulationSetup& s) {
  s.Validate();
  const auto start = Clock::now();
  SimulationResult out;
  const std::size_t nc = s.flooding ? s.flooding->compartments().size() : 0;
  const HydroInput none_hydro;
  Memory memory(s.hydro ? *s.hydro : none_hydro, s.dt_s);
  Model model{s, memory, nc};
  // The ship's mass matrix about O in the ship frame (the parallel-axis theorem).
  model.ship_mass = dynamics::RigidBodyMass(s.mass_kg, s.cog_ship_m - s.reference_ship_m, s.radii_of_gyration_m);
  const bool air = s.flooding && s.flooding->HasAir();
  State y(12 + nc + (s.flooding ? 1 : 0) + (air ? nc : 0), 0.0);
  for (int i = 0; i < 6; ++i) {
    y[static_cast<std::size_t>(i)] = s.position0[i];
    y[static_cast<std::size_t>(6 + i)] = s.active[static_cast<std::size_t>(i)] ? s.velocity0[i] : 0.0;
  }
  double capacity = 0.0;
  for (std::size_t i = 0; i < nc; ++i) {
    y[12 + i] = s.water0_m3[i];
    capacity += s.flooding->compartments()[i].capacity_m3();
  }
  if (s.flooding) {
    double w0 = 0.0;
    for (double v : s.water0_m3) w0 += v;
    y[12 + nc] = w0;  // the water already in counts as having come in
    // The air at atmospheric pressure in what the water leaves.
    if (air)
      for (std::size_t i = 0; i < nc; ++i) y[13 + nc + i] = s.flooding->compartments()[i].capacity_m3() - s.water0_m3[i];
  }

  // The time step against the highest natural frequency (RK4's accuracy limit omega dt <= 2).
  {
    const Vector6 w2 = StiffnessDiagonal(s, model, y);
    int worst = -1;
    for (int k : {2, 3, 4}) {
      if (!s.active[static_cast<std::size_t>(k)] || !(w2[k] > 0.0)) continue;
      const double w = std::sqrt(w2[k]);
      if (w > out.omega_max_rad_s) out.omega_max_rad_s = w, worst = k;
    }
    if (worst >= 0 && out.omega_max_rad_s * s.dt_s > 2.0)
      throw InputError("simulation: the time step " + Num(s.dt_s) + " s is too large for the " + kDofName[worst] + " natural frequency " +
                       Num(out.omega_max_rad_s) + " rad/s (RK4 needs omega dt <= 2): take dt <= " + Num(2.0 / out.omega_max_rad_s) + " s");
  }

  std::vector<std::variant<ShallowWater, Multimodal>> tanks;
  for (const auto& t : s.tanks) {
    const double d = t.depth_m;
    if (!(d >= 0.0) || !std::isfinite(d)) throw InputError("simulation: tank '" + t.name + "' needs a depth >= 0 m, found " + Num(d));
    if (t.model == TankModel::kShallowWater) {
      ShallowWater sws(t.grid, t.options);
      sws.SetState([d](double, double) { return d; });
      tanks.emplace_back(std::move(sws));
    } else {
      if (!(d > 0.0)) throw InputError("simulation: tank '" + t.name + "': the multimodal solver needs water, found a depth of 0 m");
      ModalTank mt;
      mt.x_min_m = t.grid.x0_m, mt.y_min_m = t.grid.y0_m, mt.z_floor_m = t.grid.z0_m;
      mt.length_x_m = t.grid.length_x_m, mt.breadth_m = t.grid.length_y_m, mt.depth_m = d;
      ModalOptions o = t.modal;
      o.model = t.model == TankModel::kMultimodal ? SloshingModel::kNonlinear : SloshingModel::kLinear;
      o.rho_kg_m3 = t.options.rho_kg_m3;
      tanks.emplace_back(Multimodal(mt, o));
    }
  }
  Vector6 previous_velocity = Vector6::Zero();
  for (int i = 0; i < 6; ++i) previous_velocity[i] = y[static_cast<std::size_t>(6 + i)];
  // The tanks over one step from the ship's state at its start: their loads for the step, then
  // their water advanced.
  FrameMotion motion;  // the ship's motion at the present step's start, as the water feels it
  auto step_tanks = [&](double dt) {
    model.tank_loads.setZero();
    if (tanks.empty() && s.floodwater.empty()) return;
    Vector6 pos, vel;
    for (int i = 0; i < 6; ++i) pos[i] = y[static_cast<std::size_t>(i)], vel[i] = y[static_cast<std::size_t>(6 + i)];
    const Mat3 r = core::RotationFromAttitude(pos[3], pos[4], pos[5]);
    const Vec3 v = vel.head<3>(), w = vel.tail<3>();
    const Vector6 dv = (vel - previous_velocity) / dt;
    const Vec3 alpha = dv.tail<3>();
    // Inertial acceleration of O in ship components, then of the ship-frame origin.
    const Vec3 a_o = dv.head<3>() + w.cross(v);
    const Vec3 to_origin = -s.reference_ship_m;
    FrameMotion m;
    m.gravity_m_s2 = r.transpose() * Vec3(0.0, 0.0, -s.sea->g());
    m.acceleration_m_s2 = a_o + alpha.cross(to_origin) + w.cross(w.cross(to_origin));
    m.angular_velocity_rad_s = w;
    m.angular_acceleration_rad_s2 = alpha;
    motion = m;
    for (auto& tank : tanks) {
      const SwsLoads l = std::visit([&](const auto& solver) { return solver.Loads(m); }, tank);
      model.tank_loads.head<3>() += l.force_n;
      model.tank_loads.tail<3>() += l.moment_nm + to_origin.cross(l.force_n);
      std::visit([&](auto& solver) { solver.Advance(dt, m); }, tank);
    }
    previous_velocity = vel;
  };

  // The floodwater solvers of flooded compartments (FloodwaterSolver).
  struct FloodSolver {
    const FloodwaterSolver* spec = nullptr;
    double mu = 1.0, capacity = 0.0;
    std::optional<ShallowWater> sws;
    std::optional<Multimodal> mms;
    double Area() const { return spec->grid.length_x_m * spec->grid.length_y_m; }
    // Its water, permeability applied (m^3).
    double Water() const { return mu * (sws ? sws->Volume() : mms->Volume()); }
    const char* Name() const { return sws ? "shallow-water solver" : (mms->options().model == SloshingModel::kLinear ? "linear sloshing" : "multimodal"); }
  };
  std::vector<FloodSolver> solvers;
  model.by_solver.assign(nc, 0);
  auto make_sws = [&](FloodSolver& f, const std::function<double(double, double)>& depth) {
    SwsOptions o = f.spec->options;
    o.rho_kg_m3 = s.sea->rho() * f.mu;
    f.mms.reset();
    f.sws.emplace(f.spec->grid, o);
    f.sws->SetState(depth);
  };
  auto make_mms = [&](FloodSolver& f, double depth, std::span<const double> beta) {
    ModalTank mt;
    const SwsGrid& g = f.spec->grid;
    mt.x_min_m = g.x0_m, mt.y_min_m = g.y0_m, mt.z_floor_m = g.z0_m, mt.length_x_m = g.length_x_m, mt.breadth_m = g.length_y_m, mt.depth_m = depth;
    ModalOptions o = f.spec->modal;
    o.model = f.spec->model == TankModel::kLinearSloshing ? SloshingModel::kLinear : SloshingModel::kNonlinear;
    o.rho_kg_m3 = s.sea->rho() * f.mu;
    f.sws.reset();
    f.mms.emplace(mt, o);
    f.mms->SetState(beta);
  };
  for (const auto& spec : s.floodwater) {
    FloodSolver f;
    f.spec = &spec;
    const auto& lump = s.flooding->compartments()[spec.compartment];
    f.mu = lump.permeability();
    f.capacity = lump.capacity_m3();
    const double depth = s.water0_m3[spec.compartment] / (f.mu * f.Area());
    bool modal = spec.model != TankModel::kShallowWater;
    if (spec.automatic) modal = depth / spec.grid.length_y_m >= kMultimodalMinDepthRatio;
    if (modal && !(depth > 0.0))
      throw InputError("simulation: compartment " + lump.name() + " starts empty: the multimodal method needs water (let the shallow-water solver take it first)");
    if (modal)
      make_mms(f, depth, {});
    else
      make_sws(f, [depth](double, double) { return depth; });
    model.by_solver[spec.compartment] = 1;
    solvers.push_back(std::move(f));
  }
  // Each solver's loads over the step.
  auto flood_loads = [&]() {
    if (solvers.empty()) return;
    const Vec3 to_origin = -s.reference_ship_m;
    for (const auto& f : solvers) {
      const SwsLoads l = f.sws ? f.sws->Loads(motion) : f.mms->Loads(motion);
      model.tank_loads.head<3>() += l.force_n;
      model.tank_loads.tail<3>() += l.moment_nm + to_origin.cross(l.force_n);
    }
  };
  // Each solver over the step just taken: the water that came in (y's volume change) through its
  // openings, shared as their flows at the step's start were, then the switch by the filling.
  auto flood_advance = [&](const State& before, double t, double dt) {
    if (solvers.empty()) return;
    const auto& openings = s.flooding->openings();
    Vector6 pos;
    for (int i = 0; i < 6; ++i) pos[i] = before[static_cast<std::size_t>(i)];
    std::vector<double> water(before.begin() + 12, before.begin() + 12 + static_cast<std::ptrdiff_t>(nc));
    const auto rates = s.flooding->Evaluate(*s.sea, t, PoseOf(pos, s.reference_ship_m), water);
    for (auto& f : solvers) {
      const std::size_t c = f.spec->compartment;
      const double rate = (y[12 + c] - before[12 + c]) / dt;  // m^3/s into the compartment
      std::vector<std::size_t> mine;
      std::vector<double> q;
      double sum = 0.0;
      for (std::size_t k = 0; k < openings.size(); ++k) {
        const double sign = openings[k].side_b == static_cast<int>(c) ? 1.0 : (openings[k].side_a == static_cast<int>(c) ? -1.0 : 0.0);
        if (sign == 0.0) continue;
        mine.push_back(k);
        q.push_back(sign * rates.opening_m3_s[k]);
        sum += q.back();
      }
      const SwsGrid& g = f.spec->grid;
      if (f.sws) {
        std::vector<SwsInflow> in;
        for (std::size_t m = 0; m < mine.size(); ++m) {
          const auto& poly = openings[mine[m]].polygon_ship_m;
          double xl = 1e300, xh = -1e300, yl = 1e300, yh = -1e300;
          for (const auto& p : poly) xl = std::min(xl, p.x()), xh = std::max(xh, p.x()), yl = std::min(yl, p.y()), yh = std::max(yh, p.y());
          // The footprint on the floor: the opening's extent, a band of two cells (at least) in
          // from the wall where the opening is a wall's (its extent there is a line).
          auto fit = [](double& lo, double& hi, double a, double len, double cell) {
            lo = std::clamp(lo, a, a + len), hi = std::clamp(hi, a, a + len);
            if (hi - lo < 2.0 * cell) {
              const double mid = std::clamp(0.5 * (lo + hi), a + cell, a + len - cell);
              lo = mid - cell, hi = mid + cell;
            }
          };
          fit(xl, xh, g.x0_m, g.length_x_m, g.dx());
          fit(yl, yh, g.y0_m, g.length_y_m, g.dy());
          SwsInflow si;
          si.x_lo_m = xl, si.x_hi_m = xh, si.y_lo_m = yl, si.y_hi_m = yh;
          // The step's volume change shared as the flows were (its excess spread evenly), as the
          // solver's gross volume (water / mu).
          si.rate_m3_s = (q[m] + (rate - sum) / static_cast<double>(mine.size())) / f.mu;
          // Entering water carries the jet's velocity along the floor (its momentum, which pushed
          // the ship inwards as it came in, goes on in the water).
          if (si.rate_m3_s > 0.0) {
            const std::size_t k = mine[m];
            const Vec3 inward = openings[k].side_b == static_cast<int>(c) ? rates.jet_direction_ship[k] : Vec3(-rates.jet_direction_ship[k]);
            si.u_m_s = rates.jet_speed_m_s[k] * inward.x();
            si.v_m_s = rates.jet_speed_m_s[k] * inward.y();
          }
          in.push_back(si);
        }
        f.sws->Advance(dt, motion, in);
      } else {
        const double depth_after = std::max(y[12 + c], 1e-12) / (f.mu * f.Area());
        try {
          f.mms->Advance(dt, motion);
          f.mms->SetDepth(depth_after);
        } catch (const core::Error& e) {
          if (!f.spec->automatic) throw;
          // Waves the modes cannot carry (violent flooding, the surface at the floor): back to the
          // shallow-water solver with the modes' last surface, at rest.
          const Multimodal old = *f.mms;
          const double depth = old.tank().depth_m, scale = depth_after / depth;
          make_sws(f, [&](double, double yy) { return std::max(0.0, scale * (depth + old.Elevation(yy))); });
          out.floodwater_events.push_back("t = " + Num(t + dt) + " s: " + s.flooding->compartments()[c].name() +
                                          ": multimodal -> shallow-water solver (the modes could not carry the waves: " + e.what() + ")");
          continue;
        }
      }
      if (!f.spec->automatic) continue;
      // The switch by the filling, with hysteresis; to the multimodal method only once the surface
      // is calm enough for standing waves: no cell more than half the mean depth from the plane
      // that fits it across the tank (a heel's steady tilt is not a wave).
      const double breadth = g.length_y_m, filling = f.Water() / (f.mu * f.Area()) / breadth;
      const char* from = f.Name();
      bool calm = false;
      if (f.sws && filling >= kMultimodalMinDepthRatio + 0.005) {
        const double mean = f.sws->Volume() / f.Area(), ym = g.y0_m + 0.5 * breadth;
        double sxy = 0.0, sxx = 0.0;
        for (int j = 0; j < g.ny; ++j) {
          double row = 0.0;
          for (int i = 0; i < g.nx; ++i) row += f.sws->depth(i, j) / g.nx;
          sxy += (f.sws->y(j) - ym) * (row - mean), sxx += (f.sws->y(j) - ym) * (f.sws->y(j) - ym);
        }
        const double slope = sxx > 0.0 ? sxy / sxx : 0.0;
        double worst = 0.0;
        for (int j = 0; j < g.ny; ++j)
          for (int i = 0; i < g.nx; ++i) worst = std::max(worst, std::abs(f.sws->depth(i, j) - mean - slope * (f.sws->y(j) - ym)));
        calm = worst < 0.5 * mean;
      }
      if (f.sws && calm) {
        // The free surface's transverse profile (mean along x) onto the modes; velocities dropped.
        const int modes = f.spec->modal.modes;
        std::vector<double> beta(static_cast<std::size_t>(modes), 0.0);
        const double mean = f.sws->Volume() / f.Area();
        for (int j = 0; j < g.ny; ++j) {
          double h = 0.0;
          for (int i = 0; i < g.nx; ++i) h += f.sws->depth(i, j) / g.nx;
          const double xi = (j + 0.5) * g.dy();
          for (int n = 1; n <= modes; ++n)
            beta[static_cast<std::size_t>(n - 1)] += 2.0 / breadth * (h - mean) * std::cos(n * 3.14159265358979323846 * xi / breadth) * g.dy();
        }
        try {
          make_mms(f, mean, beta);
        } catch (const core::InputError&) {
          make_mms(f, mean, {});  // too steep for the modes: from rest
        }
      } else if (f.mms && filling < kMultimodalMinDepthRatio - 0.005) {
        const double depth = f.mms->tank().depth_m;
        const Multimodal old = *f.mms;
        make_sws(f, [&](double, double yy) { return std::max(0.0, depth + old.Elevation(yy)); });
      } else {
        continue;
      }
      out.floodwater_events.push_back("t = " + Num(t + dt) + " s: " + s.flooding->compartments()[c].name() + ": " + from + " -> " + f.Name() +
                                      " (depth / breadth " + Num(filling) + ")");
    }
  };

  const std::size_t no = s.flooding ? s.flooding->openings().size() : 0;
  out.opening_immersed_s.assign(no, -1.0);
  auto& ser = out.series;
  auto record = [&](double t) {
    Vector6 pos, vel;
    for (int i = 0; i < 6; ++i) pos[i] = y[static_cast<std::size_t>(i)], vel[i] = y[static_cast<std::size_t>(6 + i)];
    ser.t_s.push_back(t);
    ser.position.push_back(pos);
    ser.velocity.push_back(vel);
    ser.wave_at_o_m.push_back(s.sea->Elevation(pos[0], pos[1], t));
    if (!tanks.empty()) {
      std::vector<double> vols;
      for (const auto& tank : tanks) vols.push_back(std::visit([](const auto& solver) { return solver.Volume(); }, tank));
      ser.tank_volume_m3.push_back(vols);
    }
    if (!solvers.empty()) {
      std::vector<double> vols;
      for (const auto& f : solvers) vols.push_back(f.Water());
      ser.floodwater_volume_m3.push_back(vols);
    }
    if (s.flooding) {
      std::vector<double> water(y.begin() + 12, y.begin() + 12 + static_cast<std::ptrdiff_t>(nc));
      double total = 0.0;
      for (double v : water) total += v;
      ser.water_m3.push_back(water);
      ser.from_sea_m3.push_back(y[12 + nc]);
      out.worst_conservation = std::max(out.worst_conservation, std::abs(total - y[12 + nc]) / std::max(capacity, 1e-300));
      const auto pose = PoseOf(pos, s.reference_ship_m);
      std::vector<double> air_m3;
      if (air) air_m3.assign(y.begin() + 13 + static_cast<std::ptrdiff_t>(nc), y.end());
      const auto rates = s.flooding->Evaluate(*s.sea, t, pose, water, nullptr, air ? &air_m3 : nullptr);
      ser.air_gauge_pa.push_back(rates.air_gauge_pa);
      std::vector<double> outside(no), bottom(no);
      for (std::size_t k = 0; k < no; ++k) {
        double lo = 1e300;
        for (const auto& p : s.flooding->openings()[k].polygon_ship_m) lo = std::min(lo, pose.Apply(p).z());
        bottom[k] = lo;
        outside[k] = rates.outside_level_m[k];
        if (out.opening_immersed_s[k] < 0.0 && std::isfinite(outside[k]) && lo < outside[k]) {
          // Located inside the step: the zero of the margin (lowest point above the outside
          // level), linear between the last output and this one.
          out.opening_immersed_s[k] = t;
          if (ser.t_s.size() >= 2 && ser.opening_bottom_m.size() == ser.t_s.size() - 1) {
            const double t0 = ser.t_s[ser.t_s.size() - 2];
            const double m0 = ser.opening_bottom_m.back()[k] - ser.opening_outside_m.back()[k], m1 = lo - outside[k];
            if (std::isfinite(m0) && m0 > 0.0) out.opening_immersed_s[k] = t0 + (t - t0) * m0 / (m0 - m1);
          }
        }
      }
      ser.opening_outside_m.push_back(outside);
      ser.opening_bottom_m.push_back(bottom);
      ser.opening_flow_m3_s.push_back(rates.opening_m3_s);
    }
  };
  out.time_setup_s = Seconds(start, Clock::now());
  record(0.0);
  memory.Advance(Vector6(Eigen::Map<const Vector6>(y.data() + 6)).eval(), 0);

  namespace ode = boost::numeric::odeint;
  ode::runge_kutta4<State> rk4;
  auto dopri = ode::make_controlled(s.tolerance, s.tolerance, ode::runge_kutta_dopri5<State>());
  const auto steps = static_cast<std::size_t>(std::floor(s.t_end_s / s.dt_s + 1e-9));
  std::deque<std::pair<double, double>> window;  // (t, heel) over the mean-heel window
  double window_sum = 0.0;
  out.outcome = "survived";
  const double length_scale = 1e4;
  for (std::size_t n = 0; n < steps; ++n) {
    const double t = static_cast<double>(n) * s.dt_s;
    model.t_step = t;
    model.dt = s.dt_s;
    const State before = y;
    try {
      step_tanks(s.dt_s);
      flood_loads();
      if (s.integrator == Integrator::kRk4) {
        rk4.do_step(std::ref(model), y, t, s.dt_s);
      } else {
        ode::integrate_adaptive(dopri, std::ref(model), y, t, t + s.dt_s, s.dt_s / 4.0);
      }
      flood_advance(before, t, s.dt_s);
    } catch (const core::Error& e) {
      y = before;
      out.outcome = "unstable";
      out.reason = "at t = " + Num(t) + " s: " + e.what();
      break;
    }
    const double t1 = static_cast<double>(n + 1) * s.dt_s;
    bool finite = true;
    for (double v : y) finite = finite && std::isfinite(v);
    if (!finite || std::abs(y[2]) > length_scale || model.wet_panels == 0) {
      y = before;
      out.outcome = "unstable";
      out.reason = !finite ? "the motion became non-finite between t = " + Num(t) + " and " + Num(t1) +
                                 " s (the step is too large for the motion, or the loads are singular)"
                           : "the ship left the water at t = " + Num(t1) + " s";
      break;
    }
    memory.Advance(Vector6(Eigen::Map<const Vector6>(y.data() + 6)).eval(), n + 1);
    record(t1);
    ++out.steps;
    for (const auto& f : solvers)
      out.worst_conservation = std::max(out.worst_conservation, std::abs(f.Water() - y[12 + f.spec->compartment]) / f.capacity);
    if (s.flooding && out.worst_conservation > 1e-9) {
      out.outcome = "unstable";
      out.reason = "the floodwater is not conserved at t = " + Num(t1) + " s (" + Num(out.worst_conservation) + " of the capacity)";
      break;
    }
    // Capsize criteria.
    const double phi0 = before[3], phi1 = y[3];
    if (out.ttc_s < 0.0 && std::abs(phi1) > s.capsize_roll_rad) {
      const double lim = phi1 > 0.0 ? s.capsize_roll_rad : -s.capsize_roll_rad;
      const double frac = std::abs(phi1 - phi0) > 0.0 ? std::clamp((lim - phi0) / (phi1 - phi0), 0.0, 1.0) : 1.0;
      out.ttc_s = t + frac * s.dt_s;
      out.outcome = "capsized";
      out.reason = "roll beyond " + Num(s.capsize_roll_rad * 180.0 / 3.14159265358979323846) + " deg";
    }
    window.emplace_back(t1, phi1);
    window_sum += phi1;
    while (!window.empty() && window.front().first < t1 - s.mean_heel_window_s + 0.5 * s.dt_s) {
      window_sum -= window.front().second;
      window.pop_front();
    }
    if (out.ttc_s < 0.0 && t1 >= s.mean_heel_window_s - 1e-9 && std::abs(window_sum / static_cast<double>(window.size())) > s.mean_heel_rad) {
      out.ttc_s = t1;
      out.outcome = "capsized";
      out.reason = "mean heel beyond " + Num(s.mean_heel_rad * 180.0 / 3.14159265358979323846) + " deg over the last " + Num(s.mean_heel_window_s) +
                   " s";
    }
    if (s.on_step) s.on_step(t1, static_cast<double>(n + 1) / static_cast<double>(steps));
    if (out.ttc_s >= 0.0 && s.stop_at_capsize) break;
  }
  if (model.heel_outside) {
    const std::string note = "heel " + Num(model.heel_outside_phi * 180.0 / 3.14159265358979323846) + " deg at t = " + Num(model.heel_outside_t) +
                             " s is outside the database's heels: its end node was used from there (clamped)";
    out.reason = out.reason.empty() ? note : out.reason + "; " + note;
  }
  out.time_pressure_s = model.time_pressure;
  out.time_radiation_s = model.time_radiation;
  out.time_flooding_s = model.time_flooding;
  out.rhs_evaluations = model.evaluations;
  out.time_total_s = Seconds(start, Clock::now());
  return out;
}

}  // namespace breach::runtime
