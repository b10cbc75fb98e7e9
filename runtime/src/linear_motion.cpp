#include "breach/runtime/linear_motion.h"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <sstream>
#include <string>

#include "breach/core/error.h"
#include "text.h"

namespace breach::runtime {
namespace {

namespace odeint = boost::numeric::odeint;

using detail::Num;

std::vector<int> ActiveDofs(const LinearModel& m) {
  std::vector<int> a;
  for (int k = 0; k < 6; ++k)
    if (m.active[static_cast<std::size_t>(k)]) a.push_back(k);
  return a;
}

Eigen::MatrixXd Block(const core::Matrix66& m, const std::vector<int>& dofs) {
  const auto n = static_cast<Eigen::Index>(dofs.size());
  Eigen::MatrixXd b(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) b(i, j) = m(dofs[static_cast<std::size_t>(i)], dofs[static_cast<std::size_t>(j)]);
  return b;
}

// The active DOFs' first-order system z' = F(z, t), z = [x; v]:
//   v' = M^-1 (Re{a X e^{i w t}} - B v - C x).
struct System {
  Eigen::MatrixXd minv_b, minv_c;
  Eigen::VectorXcd minv_x;  // M^-1 a X
  double omega;
  Eigen::Index n;
  void operator()(const std::vector<double>& z, std::vector<double>& dz, double t) const {
    const Eigen::Map<const Eigen::VectorXd> x(z.data(), n), v(z.data() + n, n);
    Eigen::Map<Eigen::VectorXd> dx(dz.data(), n), dv(dz.data() + n, n);
    dx = v;
    const std::complex<double> phase = std::exp(std::complex<double>(0.0, omega * t));
    dv = (minv_x * phase).real() - minv_b * v - minv_c * x;
  }
};

}  // namespace

void LinearModel::Validate() const {
  if (!mass.allFinite() || !damping.allFinite() || !stiffness.allFinite() || !excitation.allFinite() ||
      !std::isfinite(amplitude_m) || !std::isfinite(omega_rad_s))
    throw core::InputError("linear motion: the mass, damping, stiffness and excitation must be finite");
  if (!(omega_rad_s >= 0.0)) throw core::InputError("linear motion: the wave frequency must be >= 0, found " + Num(omega_rad_s));
  const std::vector<int> dofs = ActiveDofs(*this);
  if (dofs.empty()) throw core::InputError("linear motion: every DOF is frozen; free at least one");
  const Eigen::MatrixXd m = Block(mass, dofs);
  Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (m + m.transpose()));
  if (llt.info() != Eigen::Success)
    throw core::InputError("linear motion: the mass matrix (M + A) of the free DOFs is not positive definite");
}

std::vector<double> NaturalFrequencies(const LinearModel& model) {
  model.Validate();
  const std::vector<int> dofs = ActiveDofs(model);
  const Eigen::MatrixXd m = Block(model.mass, dofs), c = Block(model.stiffness, dofs);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (c + c.transpose()), 0.5 * (m + m.transpose()),
                                                               Eigen::EigenvaluesOnly);
  std::vector<double> w;
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) w.push_back(std::sqrt(std::max(0.0, es.eigenvalues()[k])));
  std::sort(w.begin(), w.end());
  return w;
}

MotionSeries SimulateLinear(const LinearModel& model, const Vector6& x0, const Vector6& v0, double dt, double t_end) {
  model.Validate();
  if (!(dt > 0.0) || !std::isfinite(dt) || !(t_end >= 0.0) || !std::isfinite(t_end))
    throw core::InputError("linear motion: the time step must be positive and the end time >= 0, found dt = " + Num(dt) +
                           " s, end " + Num(t_end) + " s");
  const std::vector<double> w = NaturalFrequencies(model);
  if (w.back() * dt > 2.0)
    throw core::InputError("linear motion: the time step " + Num(dt) + " s is too large for the highest natural frequency " +
                           Num(w.back()) + " rad/s of the free DOFs (period " + Num(2.0 * 3.14159265358979 / w.back()) +
                           " s): RK4 needs dt <= " + Num(2.0 / w.back()) + " s, and about a twentieth of the period for accuracy");
  const std::vector<int> dofs = ActiveDofs(model);
  const auto n = static_cast<Eigen::Index>(dofs.size());
  const Eigen::MatrixXd m = Block(model.mass, dofs);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(m);
  Eigen::VectorXcd x(n);
  for (Eigen::Index i = 0; i < n; ++i) x[i] = model.amplitude_m * model.excitation[dofs[static_cast<std::size_t>(i)]];
  const System sys{lu.solve(Block(model.damping, dofs)), lu.solve(Block(model.stiffness, dofs)),
                   lu.solve(x), model.omega_rad_s, n};
  std::vector<double> z(static_cast<std::size_t>(2 * n));
  for (Eigen::Index i = 0; i < n; ++i) {
    z[static_cast<std::size_t>(i)] = x0[dofs[static_cast<std::size_t>(i)]];
    z[static_cast<std::size_t>(n + i)] = v0[dofs[static_cast<std::size_t>(i)]];
  }
  MotionSeries out;
  auto record = [&](double t) {
    Vector6 xs = Vector6::Zero(), vs = Vector6::Zero();
    for (Eigen::Index i = 0; i < n; ++i) {
      xs[dofs[static_cast<std::size_t>(i)]] = z[static_cast<std::size_t>(i)];
      vs[dofs[static_cast<std::size_t>(i)]] = z[static_cast<std::size_t>(n + i)];
    }
    if (!xs.allFinite() || !vs.allFinite())
      throw core::NumericalError("linear motion: the motion became non-finite at t = " + Num(t) + " s: the integration is unstable");
    out.t_s.push_back(t);
    out.x.push_back(xs);
    out.v.push_back(vs);
  };
  const auto steps = static_cast<std::size_t>(std::floor(t_end / dt + 1e-9));
  odeint::runge_kutta4<std::vector<double>> stepper;
  record(0.0);
  for (std::size_t k = 0; k < steps; ++k) {
    stepper.do_step(sys, z, static_cast<double>(k) * dt, dt);
    record(static_cast<double>(k + 1) * dt);
  }
  return out;
}

}  // namespace breach::runtime
