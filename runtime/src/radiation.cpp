#include "breach/runtime/radiation.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>
#include <string>

#include "breach/core/error.h"
#include "text.h"

namespace breach::runtime {
namespace {

constexpr double kPi = 3.14159265358979323846;

using detail::Num;

// integral over [a, b] of (ya + (y - ya)/(b - a) (w - a)) cos(w t) dw, exactly.
double Piece(double a, double b, double ya, double yb, double t) {
  const double h = b - a;
  if (std::abs(t) * h < 1e-4) {  // the trapezoid: relative error (t h)^2 < 1e-8 (exact at t = 0)
    return 0.5 * h * (ya * std::cos(a * t) + yb * std::cos(b * t));
  }
  const double s = (yb - ya) / h;
  // integral of cos = sin(w t)/t; of (w - a) cos = [(w - a) sin(w t)/t + cos(w t)/t^2]
  const double sa = std::sin(a * t), sb = std::sin(b * t), ca = std::cos(a * t), cb = std::cos(b * t);
  return ya * (sb - sa) / t + s * (h * sb / t + (cb - ca) / (t * t));
}

}  // namespace

int StateSpaceMemory::max_order() const {
  int r = 0;
  for (const auto& p : pairs) r = std::max(r, static_cast<int>(p.a.rows()));
  return r;
}

StateSpaceMemory FitStateSpace(const std::vector<core::Matrix66>& irf, double r2_min, int max_order, bool throw_if_unfitted) {
  if (irf.size() < 8) throw core::InputError("state-space memory: at least 8 samples of K are needed, found " + std::to_string(irf.size()));
  StateSpaceMemory out;
  double scale = 0.0;  // the largest |K| of any pair: pairs below 1e-6 of it are left out
  for (const auto& k : irf) scale = std::max(scale, k.cwiseAbs().maxCoeff());
  const std::size_t m = irf.size() - 1;  // samples h_1 .. h_m
  const auto rows = static_cast<Eigen::Index>(m / 2), cols = static_cast<Eigen::Index>(m - m / 2);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      double peak = 0.0, energy = 0.0;
      for (std::size_t s = 1; s <= m; ++s) {
        peak = std::max(peak, std::abs(irf[s](i, j)));
        energy += irf[s](i, j) * irf[s](i, j);
      }
      if (!(peak > 1e-6 * scale)) continue;
      // Hankel matrices of h_1.. and of the samples shifted by one.
      Eigen::MatrixXd h0(rows, cols - 1), h1(rows, cols - 1);
      for (Eigen::Index r = 0; r < rows; ++r)
        for (Eigen::Index c = 0; c + 1 < cols; ++c) {
          h0(r, c) = irf[static_cast<std::size_t>(r + c + 1)](i, j);
          h1(r, c) = irf[static_cast<std::size_t>(r + c + 2)](i, j);
        }
      const Eigen::BDCSVD<Eigen::MatrixXd> svd(h0, Eigen::ComputeThinU | Eigen::ComputeThinV);
      bool done = false;
      for (int order = 1; order <= max_order && order <= svd.singularValues().size() && !done; ++order) {
        const Eigen::VectorXd sig = svd.singularValues().head(order);
        if (!(sig[order - 1] > 0.0)) break;
        const Eigen::MatrixXd u = svd.matrixU().leftCols(order), v = svd.matrixV().leftCols(order);
        const Eigen::VectorXd isq = sig.cwiseSqrt().cwiseInverse(), sq = sig.cwiseSqrt();
        StateSpaceMemory::Pair p;
        p.i = i, p.j = j;
        p.a = isq.asDiagonal() * (u.transpose() * h1 * v) * isq.asDiagonal();
        p.b = sq.asDiagonal() * v.transpose().col(0);
        p.c = (u.row(0).transpose().array() * sq.array()).matrix();
        // Its samples c A^(s-1) b against the data.
        Eigen::VectorXd x = p.b;
        double err = 0.0;
        for (std::size_t s = 1; s <= m; ++s) {
          err += std::pow(p.c.dot(x) - irf[s](i, j), 2);
          x = p.a * x;
        }
        p.r2 = 1.0 - err / energy;
        // Stable (every eigenvalue inside the unit circle) and fitting.
        const double radius = Eigen::EigenSolver<Eigen::MatrixXd>(p.a, false).eigenvalues().cwiseAbs().maxCoeff();
        if (p.r2 >= r2_min && radius < 1.0) {
          out.pairs.push_back(std::move(p));
          done = true;
        }
      }
      if (!done && !throw_if_unfitted) {
        out.unfitted.push_back({i, j});
        continue;
      }
      if (!done)
        throw core::NumericalError("state-space memory: no realisation of order <= " + std::to_string(max_order) + " fits K_" +
                                   std::to_string(i + 1) + std::to_string(j + 1) + " to R^2 >= " + Num(r2_min) +
                                   "; use the direct convolution or a longer, smoother K");
    }
  return out;
}

std::vector<core::Matrix66> ImpulseResponse(const std::vector<double>& w, const std::vector<core::Matrix66>& b,
                                            const std::vector<double>& t) {
  if (w.size() < 2 || b.size() != w.size())
    throw core::InputError("impulse response: need at least two frequencies and one damping matrix each (found " +
                           std::to_string(w.size()) + " and " + std::to_string(b.size()) + ")");
  for (std::size_t k = 1; k < w.size(); ++k)
    if (!(w[k] > w[k - 1]) || !(w[0] >= 0.0))
      throw core::InputError("impulse response: the frequencies must ascend from >= 0, found " + Num(w[k]) + " after " +
                             Num(w[k - 1]));
  std::vector<core::Matrix66> out(t.size(), core::Matrix66::Zero());
  for (std::size_t n = 0; n < t.size(); ++n) {
    core::Matrix66 k = core::Matrix66::Zero();
    // From 0 to the first frequency B rises linearly from zero.
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        double s = w[0] > 0.0 ? Piece(0.0, w[0], 0.0, b[0](i, j), t[n]) : 0.0;
        for (std::size_t f = 0; f + 1 < w.size(); ++f) s += Piece(w[f], w[f + 1], b[f](i, j), b[f + 1](i, j), t[n]);
        k(i, j) = 2.0 / kPi * s;
      }
    out[n] = k;
  }
  return out;
}

MotionSeries SimulateCummins(const CumminsModel& model, const Vector6& x0, const Vector6& v0, double t_end) {
  if (!(model.dt_s > 0.0) || !std::isfinite(model.dt_s) || !(t_end >= 0.0))
    throw core::InputError("Cummins: the time step must be positive and the end time >= 0, found dt = " + Num(model.dt_s) + " s");
  std::vector<int> dofs;
  for (int k = 0; k < 6; ++k)
    if (model.active[static_cast<std::size_t>(k)]) dofs.push_back(k);
  if (dofs.empty()) throw core::InputError("Cummins: every DOF is frozen; free at least one");
  const auto n = static_cast<Eigen::Index>(dofs.size());
  auto block = [&](const core::Matrix66& m) {
    Eigen::MatrixXd r(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) r(i, j) = m(dofs[static_cast<std::size_t>(i)], dofs[static_cast<std::size_t>(j)]);
    return r;
  };
  auto reduce = [&](const Vector6& v) {
    Eigen::VectorXd r(n);
    for (Eigen::Index i = 0; i < n; ++i) r[i] = v[dofs[static_cast<std::size_t>(i)]];
    return r;
  };
  const Eigen::MatrixXd m = block(model.mass), c = block(model.stiffness);
  if (Eigen::LLT<Eigen::MatrixXd>(0.5 * (m + m.transpose())).info() != Eigen::Success)
    throw core::InputError("Cummins: the mass matrix (M + A_inf) of the free DOFs is not positive definite");
  std::vector<Eigen::MatrixXd> k;
  for (const auto& kk : model.irf) k.push_back(block(kk));
  const double dt = model.dt_s;
  const Eigen::MatrixXd k0 = k.empty() ? Eigen::MatrixXd::Zero(n, n) : k[0];
  // Newmark (beta = 1/4, gamma = 1/2) with the newest memory term (dt/2) K(0) v_{n+1} implicit:
  // [M + (dt^2/4) (K0 + C)] a_{n+1} = F - mu_past - (dt/2) K0 (v_n + dt/2 a_n) - C (x_n + dt v_n + dt^2/4 a_n)
  const Eigen::PartialPivLU<Eigen::MatrixXd> lhs(m + 0.25 * dt * dt * (k0 + c));
  auto force = [&](double t) { return model.force ? reduce(model.force(t)) : Eigen::VectorXd(Eigen::VectorXd::Zero(n)); };
  std::vector<Eigen::VectorXd> vel;  // the velocity history for the memory
  Eigen::VectorXd x = reduce(x0), v = reduce(v0);
  vel.push_back(v);
  // a_0 from the equation at t = 0 (the memory integral is empty).
  Eigen::VectorXd a = m.partialPivLu().solve(force(0.0) - c * x);
  MotionSeries out;
  auto record = [&](double t) {
    Vector6 xs = Vector6::Zero(), vs = Vector6::Zero();
    for (Eigen::Index i = 0; i < n; ++i) xs[dofs[static_cast<std::size_t>(i)]] = x[i], vs[dofs[static_cast<std::size_t>(i)]] = v[i];
    if (!xs.allFinite() || !vs.allFinite())
      throw core::NumericalError("Cummins: the motion became non-finite at t = " + Num(t) + " s: the integration is unstable");
    out.t_s.push_back(t);
    out.x.push_back(xs);
    out.v.push_back(vs);
  };
  record(0.0);
  // State-space memory: per pair, S_{s+1} = A S_s + b w_s v_j(s), the past memory dt c . S_{s+1}.
  std::vector<int> slot(6, -1);
  for (Eigen::Index i = 0; i < n; ++i) slot[static_cast<std::size_t>(dofs[static_cast<std::size_t>(i)])] = static_cast<int>(i);
  std::vector<const StateSpaceMemory::Pair*> pairs;
  std::vector<Eigen::VectorXd> state;
  if (model.state_space)
    for (const auto& p : model.state_space->pairs)
      if (slot[static_cast<std::size_t>(p.i)] >= 0 && slot[static_cast<std::size_t>(p.j)] >= 0) {
        pairs.push_back(&p);
        state.push_back(Eigen::VectorXd::Zero(p.a.rows()));
      }
  const auto steps = static_cast<std::size_t>(std::floor(t_end / dt + 1e-9));
  for (std::size_t s = 0; s < steps; ++s) {
    const std::size_t next = s + 1;
    const double t = static_cast<double>(next) * dt;
    // The memory of the past velocities v_0 .. v_s at t_{s+1} (trapezoid: v_0 half weight).
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(n);
    if (model.state_space) {
      const double w = s == 0 ? 0.5 : 1.0;
      for (std::size_t q = 0; q < pairs.size(); ++q) {
        const auto& p = *pairs[q];
        state[q] = p.a * state[q] + p.b * (w * v[slot[static_cast<std::size_t>(p.j)]]);
        mu[slot[static_cast<std::size_t>(p.i)]] += dt * p.c.dot(state[q]);
      }
    } else {
      for (std::size_t j = 0; j <= s; ++j) {
        const std::size_t lag = next - j;
        if (lag >= k.size()) continue;
        mu += (j == 0 ? 0.5 : 1.0) * dt * (k[lag] * vel[j]);
      }
    }
    const Eigen::VectorXd rhs =
        force(t) - mu - 0.5 * dt * (k0 * (v + 0.5 * dt * a)) - c * (x + dt * v + 0.25 * dt * dt * a);
    const Eigen::VectorXd a1 = lhs.solve(rhs);
    x += dt * v + 0.25 * dt * dt * (a + a1);
    v += 0.5 * dt * (a + a1);
    a = a1;
    if (!model.state_space) vel.push_back(v);
    record(t);
  }
  return out;
}

OgilvieCheck CheckOgilvie(const std::vector<double>& w, const std::vector<core::Matrix66>& a, const std::vector<core::Matrix66>& b, const core::Matrix66& a_inf,
                          double dt, const std::vector<core::Matrix66>& k) {
  if (w.empty() || a.size() != w.size() || b.size() != w.size() || k.size() < 2 || !(dt > 0.0))
    throw core::InputError("Ogilvie check: need frequencies with A and B each, two samples of K or more and a positive step");
  OgilvieCheck out;
  double b_all = 0.0;
  for (const auto& m : b) b_all = std::max(b_all, m.diagonal().cwiseAbs().maxCoeff());
  for (int j = 0; j < 6; ++j) {
    double a_peak = 0.0, b_peak = 0.0;
    for (std::size_t q = 0; q < w.size(); ++q) {
      a_peak = std::max(a_peak, std::abs(a[q](j, j)));
      b_peak = std::max(b_peak, std::abs(b[q](j, j)));
    }
    if (!(b_peak > 1e-6 * b_all)) continue;
    for (std::size_t q = 0; q < w.size(); ++q) {
      double ic = 0.0, is = 0.0;
      for (std::size_t n = 0; n < k.size(); ++n) {
        const double weight = (n == 0 || n + 1 == k.size()) ? 0.5 * dt : dt, t = dt * static_cast<double>(n);
        ic += weight * k[n](j, j) * std::cos(w[q] * t);
        is += weight * k[n](j, j) * std::sin(w[q] * t);
      }
      const double eb = std::abs(ic - b[q](j, j)) / b_peak;
      const double ea = a_peak > 0.0 ? std::abs(a_inf(j, j) - is / w[q] - a[q](j, j)) / a_peak : 0.0;
      if (eb > out.damping_error) {
        out.damping_error = eb;
        out.damping_dof = j;
        out.damping_omega = w[q];
      }
      if (ea > out.added_mass_error) {
        out.added_mass_error = ea;
        out.added_mass_dof = j;
        out.added_mass_omega = w[q];
      }
    }
  }
  return out;
}

double StateSpaceResponseError(const StateSpaceMemory& ss, const std::vector<core::Matrix66>& k, double dt, double omega) {
  const std::size_t n = k.size() * 2;
  std::vector<double> v(n);
  for (std::size_t s = 0; s < n; ++s) {
    const double t = dt * static_cast<double>(s), ramp = std::min(1.0, t / (0.25 * dt * static_cast<double>(n)));
    v[s] = ramp * std::sin(omega * t);
  }
  double worst = 0.0, scale = 0.0;
  for (const auto& p : ss.pairs) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p.a.rows());
    for (std::size_t s = 0; s < n; ++s) {
      // y_s = sum_{m=1}^{s} K_m v_{s-m}: the state after v_0 .. v_{s-1}.
      double direct = 0.0;
      for (std::size_t m = 1; m <= s && m < k.size(); ++m) direct += k[m](p.i, p.j) * v[s - m];
      const double model = s == 0 ? 0.0 : p.c.dot(x);
      worst = std::max(worst, std::abs(model - direct) * dt);
      scale = std::max(scale, std::abs(direct) * dt);
      x = s == 0 ? Eigen::VectorXd(p.b * v[0]) : Eigen::VectorXd(p.a * x + p.b * v[s]);
    }
  }
  return scale > 0.0 ? worst / scale : 0.0;
}

}  // namespace breach::runtime
