// Constant-coefficient linear motions (runtime/linear_motion.h) against the exact solution of the
// same equations (state-space eigen-decomposition, written here) and against the frequency
// domain's RAO (dynamics::MotionRao): coupled sway-roll (Kong 2009, 7.2.2), frozen DOFs, all six.
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/dynamics/rigid_body.h"
#include "breach/runtime/linear_motion.h"
#include "support/convergence.h"

using namespace breach;
using runtime::LinearModel;
using runtime::Vector6;

namespace {

using Cd = std::complex<double>;

// A ro-ro in beam seas at omega = 0.5 rad/s: sway and roll coupled through the mass (the added
// mass's A24 and the centre of gravity above the reference point), the damping and the
// excitation; couplings to the other DOFs present too, so freezing them is tested.
LinearModel Ship() {
  LinearModel m;
  core::Matrix66 mass = dynamics::RigidBodyMass(2.1e7, core::Vec3(0.0, 0.0, 3.5), core::Vec3(9.5, 42.5, 44.2));
  core::Matrix66 added = core::Matrix66::Zero();
  added.diagonal() << 1.0e6, 1.0e7, 3.0e7, 4.0e8, 3.0e10, 1.5e10;
  added(1, 3) = added(3, 1) = -5.0e7;
  added(0, 4) = added(4, 0) = 2.0e7;
  added(1, 5) = added(5, 1) = 3.0e7;
  m.mass = mass + added;
  m.damping.diagonal() << 1.0e5, 1.0e6, 4.0e6, 4.0e7, 2.0e9, 1.0e9;
  m.damping(1, 3) = m.damping(3, 1) = 2.0e6;
  m.damping(3, 5) = m.damping(5, 3) = 1.0e6;
  m.stiffness(2, 2) = 1025.0 * 9.80665 * 3500.0;
  m.stiffness(3, 3) = 1025.0 * 9.80665 * 20960.0 * 1.8;
  m.stiffness(4, 4) = 1025.0 * 9.80665 * 20960.0 * 300.0;
  m.stiffness(2, 4) = m.stiffness(4, 2) = -1.0e8;
  m.excitation << Cd(1e5, -2e4), Cd(2.0e6, 1.0e5), Cd(3.0e7, -4e6), Cd(1.0e7, -3.0e6), Cd(-5e7, 1e7), Cd(4e6, 2e6);
  m.amplitude_m = 1.5;
  m.omega_rad_s = 0.5;
  return m;
}

// The exact solution of the active DOFs' system z' = A z + Re{b e^{iwt}}: the particular
// Re{zeta e^{iwt}} with zeta = (i w - A)^-1 b, and e^{At} (z0 - zeta_re) by eigen-decomposition.
struct Exact {
  std::vector<int> dofs;
  Eigen::VectorXcd zeta, c;  // modal coefficients of the homogeneous part
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd vecs;
  double omega;
  Exact(const LinearModel& m, const Vector6& x0, const Vector6& v0) : omega(m.omega_rad_s) {
    for (int k = 0; k < 6; ++k)
      if (m.active[static_cast<std::size_t>(k)]) dofs.push_back(k);
    const auto n = static_cast<Eigen::Index>(dofs.size());
    Eigen::MatrixXd mm(n, n), bb(n, n), cc(n, n);
    Eigen::VectorXcd x(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      x[i] = m.amplitude_m * m.excitation[dofs[static_cast<std::size_t>(i)]];
      for (Eigen::Index j = 0; j < n; ++j) {
        mm(i, j) = m.mass(dofs[static_cast<std::size_t>(i)], dofs[static_cast<std::size_t>(j)]);
        bb(i, j) = m.damping(dofs[static_cast<std::size_t>(i)], dofs[static_cast<std::size_t>(j)]);
        cc(i, j) = m.stiffness(dofs[static_cast<std::size_t>(i)], dofs[static_cast<std::size_t>(j)]);
      }
    }
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    a.topRightCorner(n, n).setIdentity();
    a.bottomLeftCorner(n, n) = -mm.lu().solve(cc);
    a.bottomRightCorner(n, n) = -mm.lu().solve(bb);
    Eigen::VectorXcd b = Eigen::VectorXcd::Zero(2 * n);
    b.tail(n) = mm.cast<Cd>().lu().solve(x);
    zeta = (Cd(0.0, omega) * Eigen::MatrixXcd::Identity(2 * n, 2 * n) - a.cast<Cd>()).lu().solve(b);
    Eigen::EigenSolver<Eigen::MatrixXd> es(a);
    lambda = es.eigenvalues();
    vecs = es.eigenvectors();
    Eigen::VectorXcd z0(2 * n);
    for (Eigen::Index i = 0; i < n; ++i) {
      z0[i] = x0[dofs[static_cast<std::size_t>(i)]] - zeta[i].real();
      z0[n + i] = v0[dofs[static_cast<std::size_t>(i)]] - zeta[n + i].real();
    }
    c = vecs.lu().solve(z0);
  }
  Vector6 At(double t) const {
    const auto n = static_cast<Eigen::Index>(dofs.size());
    Eigen::VectorXcd z = vecs * (c.array() * (lambda.array() * t).exp()).matrix() + zeta * std::exp(Cd(0.0, omega * t));
    Vector6 x = Vector6::Zero();
    for (Eigen::Index i = 0; i < n; ++i) x[dofs[static_cast<std::size_t>(i)]] = z[i].real();
    return x;
  }
};

// Largest error over the record, each DOF relative to its own largest motion.
double MaxError(const runtime::MotionSeries& s, const Exact& e) {
  Vector6 peak = Vector6::Zero(), err = Vector6::Zero();
  for (std::size_t k = 0; k < s.t_s.size(); ++k) {
    const Vector6 x = e.At(s.t_s[k]);
    peak = peak.cwiseMax(x.cwiseAbs());
    err = err.cwiseMax((s.x[k] - x).cwiseAbs());
  }
  double worst = 0.0;
  for (int d = 0; d < 6; ++d)
    if (peak[d] > 0.0) worst = std::max(worst, err[d] / peak[d]);
  return worst;
}

}  // namespace

TEST_CASE("Linear motions: coupled sway-roll equals the exact solution, RK4 at fourth order, the steady state the RAO",
          "[verification][runtime]") {
  LinearModel m = Ship();
  m.active = {false, true, false, true, false, false};  // sway-roll (Kong 7.2.2)
  Vector6 x0 = Vector6::Zero(), v0 = Vector6::Zero();
  x0[3] = 0.1;  // released at 5.7 deg of roll in the wave
  const Exact exact(m, x0, v0);
  const double t_roll = 2.0 * core::kPi / runtime::NaturalFrequencies(m).back();
  std::vector<double> errors;
  for (int per : {25, 50, 100, 200}) errors.push_back(MaxError(runtime::SimulateLinear(m, x0, v0, t_roll / per, 10.0 * t_roll), exact));
  const auto p = test::ObservedOrders(errors, 2.0);
  INFO("errors " << errors[0] << ", " << errors[1] << ", " << errors[2] << ", " << errors[3] << "; orders " << p[0] << ", "
                 << p[1] << ", " << p[2]);
  for (double q : p) CHECK(q == Approx(4.0).margin(0.25));
  CHECK(errors.back() < 1e-6);
  // Long after the release the motion is the frequency domain's: amplitude a |RAO| of
  // dynamics::MotionRao on the same (reduced) matrices.
  core::Matrix66 mass = core::Matrix66::Zero(), damping = core::Matrix66::Zero(), stiffness = core::Matrix66::Zero();
  core::Matrix6Xcd x = core::Matrix6Xcd::Zero(6, 1);
  for (int i : {1, 3}) {
    x(i, 0) = m.excitation[i];
    for (int j : {1, 3}) mass(i, j) = m.mass(i, j), damping(i, j) = m.damping(i, j), stiffness(i, j) = m.stiffness(i, j);
  }
  const core::Matrix6Xcd rao = dynamics::MotionRao(m.omega_rad_s, mass, core::Matrix66::Zero(), damping, stiffness, x);
  const double t_end = 400.0 * t_roll;  // sway's drift decays with B22 / (M22): ~ 30 periods
  const runtime::MotionSeries s = runtime::SimulateLinear(m, x0, v0, t_roll / 50, t_end);
  double amp = 0.0;
  const double wave_period = 2.0 * core::kPi / m.omega_rad_s;
  for (std::size_t k = 0; k < s.t_s.size(); ++k)
    if (s.t_s[k] > t_end - 2.0 * wave_period) amp = std::max(amp, std::abs(s.x[k][3]));
  INFO("steady roll amplitude " << amp << " rad, a |RAO| " << m.amplitude_m * std::abs(rao(3, 0)));
  CHECK(amp == Approx(m.amplitude_m * std::abs(rao(3, 0))).epsilon(2e-3));
  bool frozen_stay = true;  // surge, heave, pitch and yaw are frozen: exactly zero throughout
  for (const auto& xs : s.x) frozen_stay = frozen_stay && xs[0] == 0.0 && xs[2] == 0.0 && xs[4] == 0.0 && xs[5] == 0.0;
  CHECK(frozen_stay);
}

TEST_CASE("Linear motions: all six DOFs and other subsets equal the exact solution", "[verification][runtime]") {
  for (const std::array<bool, 6> active : {std::array<bool, 6>{true, true, true, true, true, true},
                                           std::array<bool, 6>{false, true, true, true, false, false},
                                           std::array<bool, 6>{false, false, true, false, true, false}}) {
    LinearModel m = Ship();
    m.active = active;
    m.stiffness(5, 5) = 1.0e9;  // a yaw restoring (moorings) so that every mode oscillates
    m.stiffness(0, 0) = 1.0e5;
    m.stiffness(1, 1) = 1.0e6;
    Vector6 x0 = Vector6::Zero(), v0 = Vector6::Zero();
    x0 << 0.5, -0.3, 0.2, 0.05, 0.01, -0.02;
    const Exact exact(m, x0, v0);
    const double t_min = 2.0 * core::kPi / runtime::NaturalFrequencies(m).back();
    const double e = MaxError(runtime::SimulateLinear(m, x0, v0, t_min / 100, 60.0 * t_min), exact);
    INFO("active " << active[0] << active[1] << active[2] << active[3] << active[4] << active[5] << ": error " << e);
    CHECK(e < 1e-5);
  }
}

TEST_CASE("Linear motions: bad input gets one clear message", "[unit][runtime]") {
  LinearModel m = Ship();
  m.active = {false, true, false, true, false, false};
  CHECK_THROWS_WITH(runtime::SimulateLinear(m, Vector6::Zero(), Vector6::Zero(), 10.0, 100.0),
                    Catch::Contains("too large for the highest natural frequency"));
  m.active.fill(false);
  CHECK_THROWS_WITH(runtime::SimulateLinear(m, Vector6::Zero(), Vector6::Zero(), 0.1, 1.0), Catch::Contains("every DOF is frozen"));
  m = Ship();
  m.mass(3, 3) = -1.0;
  CHECK_THROWS_WITH(runtime::SimulateLinear(m, Vector6::Zero(), Vector6::Zero(), 0.1, 1.0), Catch::Contains("not positive definite"));
}
