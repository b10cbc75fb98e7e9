#include "breach/runtime/multimodal.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "breach/core/error.h"
#include "breach/core/quadrature.h"
#include "text.h"

namespace breach::runtime {

using core::InputError;
using core::NumericalError;
using core::Vec3;
using detail::Num;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr int kWallPoints = 24;    // Gauss points up each side wall
constexpr int kPsiTermsMax = 4001; // the largest odd index of Psi's series
}  // namespace

// The frame motion as the tank's plane (ship y, z) feels it at the tank's origin (the centre of
// the water's surface at rest): the effective gravity g_s - a_T and the roll rate and acceleration.
struct Multimodal::Plane {
  double gx = 0.0, gz = -9.80665;
  double p = 0.0, pdot = 0.0;
};

Multimodal::Multimodal(ModalTank tank, ModalOptions options) : tank_(tank), options_(options) {
  const double b = tank_.breadth_m, h = tank_.depth_m;
  if (!(b > 0.0) || !(tank_.length_x_m > 0.0) || !std::isfinite(b) || !std::isfinite(tank_.length_x_m))
    throw InputError("multimodal: the tank needs a length and a breadth > 0 m, found " + Num(tank_.length_x_m) + " x " + Num(b) + " m");
  if (!(h > 0.0) || !std::isfinite(h)) throw InputError("multimodal: the water's depth at rest must be > 0 m, found " + Num(h));
  if (options_.modes < 1 || options_.modes > 32)
    throw InputError("multimodal: modes must be 1 to 32, found " + std::to_string(options_.modes));
  if (!(options_.damping_ratio >= 0.0 && options_.damping_ratio < 1.0))
    throw InputError("multimodal: the damping ratio must be in [0, 1), found " + Num(options_.damping_ratio));
  if (!(options_.rho_kg_m3 > 0.0)) throw InputError("multimodal: the density must be > 0, found " + Num(options_.rho_kg_m3));
  if (!(options_.max_phase_per_step > 0.0 && options_.max_phase_per_step <= 1.0))
    throw InputError("multimodal: max_phase_per_step must be in (0, 1], found " + Num(options_.max_phase_per_step));
  if (options_.quadrature_points != 0 && options_.quadrature_points < 2 * options_.modes + 4)
    throw InputError("multimodal: at least 2 N + 4 = " + std::to_string(2 * options_.modes + 4) + " quadrature points, found " +
                     std::to_string(options_.quadrature_points));
  n_ = options_.modes;
  nq_ = options_.quadrature_points > 0 ? options_.quadrature_points : 4 * n_ + 24;
  k_.resize(static_cast<std::size_t>(n_));
  for (int n = 1; n <= n_; ++n) k_[static_cast<std::size_t>(n - 1)] = n * kPi / b;
  const core::GaussLegendreRule rule = core::GaussLegendre01(nq_);
  xq_.resize(static_cast<std::size_t>(nq_));
  wq_.resize(static_cast<std::size_t>(nq_));
  cos_.resize(static_cast<std::size_t>(nq_ * n_));
  sin_.resize(static_cast<std::size_t>(nq_ * n_));
  for (int q = 0; q < nq_; ++q) {
    const auto qs = static_cast<std::size_t>(q);
    xq_[qs] = b * rule.x[qs];
    wq_[qs] = b * rule.w[qs];
    for (int n = 0; n < n_; ++n) {
      cos_[qs * static_cast<std::size_t>(n_) + static_cast<std::size_t>(n)] = std::cos(k_[static_cast<std::size_t>(n)] * xq_[qs]);
      sin_[qs * static_cast<std::size_t>(n_) + static_cast<std::size_t>(n)] = std::sin(k_[static_cast<std::size_t>(n)] * xq_[qs]);
    }
  }
  // Psi = -X Z + sum over odd m of a_m cos(k_m xi) exp(-k_m (Z + h)), a_m = 8 B^2 / (m pi)^3:
  // harmonic, dPsi/dX = -Z on the side walls and dPsi/dZ = X on the floor (the roll's normal
  // velocity there), the series being X's cosine series on the floor.
  for (int m = 1; m <= kPsiTermsMax; m += 2) {
    const double mp = m * kPi;
    psi_a_.push_back(8.0 * b * b / (mp * mp * mp));
    psi_k_.push_back(mp / b);
  }
  state_.assign(static_cast<std::size_t>(2 * n_), 0.0);
  Prepare();
}

void Multimodal::Prepare() {
  const double b = tank_.breadth_m;
  lin_b_.assign(static_cast<std::size_t>(n_), 0.0);
  lin_x_ = lin_psi_ = lin_b_;
  for (int q = 0; q < nq_; ++q) {
    const auto qs = static_cast<std::size_t>(q);
    double psi = 0.0, psi_z = 0.0;
    Psi(xq_[qs], 0.0, &psi, nullptr, &psi_z);
    const double x = xq_[qs] - 0.5 * b;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n_); ++i) {
      const double c = cos_[qs * static_cast<std::size_t>(n_) + i];
      lin_b_[i] += wq_[qs] * c * (psi_z - x);
      lin_x_[i] += wq_[qs] * c * x;
      lin_psi_[i] += wq_[qs] * c * psi;
    }
  }
}

void Multimodal::SetDepth(double depth_m) {
  if (!(depth_m > 0.0) || !std::isfinite(depth_m)) throw InputError("multimodal: the water's depth at rest must be > 0 m, found " + Num(depth_m));
  const double old = tank_.depth_m;
  tank_.depth_m = depth_m;
  try {
    Check(state_);
  } catch (const NumericalError& e) {
    tank_.depth_m = old;
    throw InputError(std::string("multimodal: a depth of ") + Num(depth_m) + " m: " + e.what());
  }
  Prepare();
}

double Multimodal::NaturalFrequency(int n, double g) const {
  const double k = n * kPi / tank_.breadth_m;
  return std::sqrt(g * k * std::tanh(k * tank_.depth_m));
}

double Multimodal::Elevation(double y_m) const {
  const double xi = y_m - tank_.y_min_m;
  double z = 0.0;
  for (int n = 0; n < n_; ++n) z += state_[static_cast<std::size_t>(n)] * std::cos(k_[static_cast<std::size_t>(n)] * xi);
  return z;
}

void Multimodal::Psi(double xi, double z, double* psi, double* psi_x, double* psi_z, std::size_t terms) const {
  const double b = tank_.breadth_m, h = tank_.depth_m;
  const double x = xi - 0.5 * b;
  double s = -x * z, sx = -z, sz = -x;
  const double e1 = std::exp(-kPi * std::max(0.0, z + h) / b), e2 = e1 * e1;
  const double th = kPi * xi / b, c2 = std::cos(2.0 * th), s2 = std::sin(2.0 * th);
  double c = std::cos(th), sn = std::sin(th), e = e1;
  const double stop = 1e-17 * b;
  const std::size_t count = std::min(terms, psi_a_.size());
  for (std::size_t m = 0; m < count; ++m) {
    const double a = psi_a_[m] * e, ak = a * psi_k_[m];
    s += a * c;
    sx -= ak * sn;
    sz -= ak * c;
    if (ak < stop) break;
    const double cn = c * c2 - sn * s2;
    sn = sn * c2 + c * s2;
    c = cn;
    e *= e2;
  }
  *psi = s;
  if (psi_x) *psi_x = sx;
  if (psi_z) *psi_z = sz;
}

Multimodal::Plane Multimodal::PlaneOf(const FrameMotion& m) const {
  const Vec3 origin(tank_.x_min_m + 0.5 * tank_.length_x_m, tank_.y_min_m + 0.5 * tank_.breadth_m, tank_.z_floor_m + tank_.depth_m);
  const Vec3& w = m.angular_velocity_rad_s;
  const Vec3 a = m.acceleration_m_s2 + m.angular_acceleration_rad_s2.cross(origin) + w.cross(w.cross(origin));
  const Vec3 g = m.gravity_m_s2 - a;
  Plane p;
  p.gx = g.y();
  p.gz = g.z();
  p.p = w.x();
  p.pdot = m.angular_acceleration_rad_s2.x();
  return p;
}

void Multimodal::Rhs(const std::vector<double>& y, const Plane& pl, std::vector<double>& dy) const {
  const std::size_t n = static_cast<std::size_t>(n_), nq = static_cast<std::size_t>(nq_);
  const double b = tank_.breadth_m, h = tank_.depth_m;
  const double g = std::hypot(pl.gx, pl.gz);
  dy.assign(2 * n, 0.0);
  if (options_.model == SloshingModel::kLinear) {
    // Linearised about the water at rest: J = (B/2) I, A = (B/2) diag(k_n tanh(k_n h)); the
    // roll's terms from Psi on z = 0.
    for (std::size_t i = 0; i < n; ++i) {
      const double k = k_[i], beta = y[i], r = y[n + i];
      const double bn = lin_b_[i], xn = lin_x_[i], psin = lin_psi_[i];
      dy[i] = k * std::tanh(k * h) * r + pl.p * bn * 2.0 / b;
      const double f = -pl.gx * xn - pl.gz * beta * 0.5 * b + pl.pdot * psin;
      dy[n + i] = -2.0 / b * f - 2.0 * options_.damping_ratio * NaturalFrequency(static_cast<int>(i + 1), g) * r;
    }
    return;
  }

  // The free surface, the modes' potential and gradient on it.
  std::vector<double> zeta(nq), zx(nq), phi(nq * n), phix(nq * n), phiz(nq * n);
  for (std::size_t q = 0; q < nq; ++q) {
    double z = 0.0, s = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      z += y[i] * cos_[q * n + i];
      s -= y[i] * k_[i] * sin_[q * n + i];
    }
    zeta[q] = z;
    zx[q] = s;
    // cosh(k (z + h)) / cosh(k h) and its z-derivative / k, without overflow for large k h.
    const double ep1 = std::exp(k_[0] * z), em1 = std::exp(-k_[0] * (z + 2.0 * h)), d1 = std::exp(-2.0 * k_[0] * h);
    double ep = 1.0, em = 1.0, d = 1.0;
    for (std::size_t i = 0; i < n; ++i) {
      ep *= ep1, em *= em1, d *= d1;
      const double cc = (ep + em) / (1.0 + d), ss = (ep - em) / (1.0 + d);
      phi[q * n + i] = cos_[q * n + i] * cc;
      phix[q * n + i] = -k_[i] * sin_[q * n + i] * cc;
      phiz[q * n + i] = k_[i] * cos_[q * n + i] * ss;
    }
  }
  Eigen::MatrixXd jm = Eigen::MatrixXd::Zero(n_, n_), am = Eigen::MatrixXd::Zero(n_, n_);
  for (std::size_t q = 0; q < nq; ++q)
    for (std::size_t a = 0; a < n; ++a) {
      const double wp = wq_[q] * phi[q * n + a];
      for (std::size_t c = 0; c < n; ++c) {
        jm(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(c)) += wp * cos_[q * n + c];
        am(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(c)) += wp * (phiz[q * n + c] - zx[q] * phix[q * n + c]);
      }
    }
  am = 0.5 * (am + am.transpose()).eval();  // symmetric in exact arithmetic (Green's identity)
  const bool rolling = pl.p != 0.0 || pl.pdot != 0.0;
  std::vector<double> psi(nq, 0.0), psix(nq, 0.0), psiz(nq, 0.0);
  if (rolling)
    for (std::size_t q = 0; q < nq; ++q) Psi(xq_[q], zeta[q], &psi[q], &psix[q], &psiz[q]);
  Eigen::VectorXd r(n_), bn = Eigen::VectorXd::Zero(n_), f = Eigen::VectorXd::Zero(n_);
  for (std::size_t i = 0; i < n; ++i) r[static_cast<Eigen::Index>(i)] = y[n + i];
  for (std::size_t q = 0; q < nq; ++q) {
    const double x = xq_[q] - 0.5 * b, z = zeta[q];
    double ux = pl.p * psix[q], uz = pl.p * psiz[q];
    for (std::size_t i = 0; i < n; ++i) ux += y[n + i] * phix[q * n + i], uz += y[n + i] * phiz[q * n + i];
    // Bernoulli in the tank frame without the time derivative of the modes' potential.
    const double bern = -(pl.gx * x + pl.gz * z) + pl.pdot * psi[q] + 0.5 * (ux * ux + uz * uz) - pl.p * (-z * ux + x * uz);
    const double kin = rolling ? (psiz[q] - zx[q] * psix[q]) - (x + z * zx[q]) : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      f[static_cast<Eigen::Index>(i)] += wq_[q] * bern * cos_[q * n + i];
      bn[static_cast<Eigen::Index>(i)] += wq_[q] * phi[q * n + i] * kin;
    }
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(jm);
  const Eigen::VectorXd diag = lu.matrixLU().diagonal().cwiseAbs();
  if (!(diag.minCoeff() > 1e-9 * diag.maxCoeff()))
    throw NumericalError("the modal system became singular (waves steeper than " + std::to_string(n_) + " modes can carry)");
  const Eigen::VectorXd beta_dot = lu.solve(am * r + pl.p * bn);
  const Eigen::VectorXd r_dot = -Eigen::PartialPivLU<Eigen::MatrixXd>(jm.transpose()).solve(f);
  for (std::size_t i = 0; i < n; ++i) {
    dy[i] = beta_dot[static_cast<Eigen::Index>(i)];
    dy[n + i] = r_dot[static_cast<Eigen::Index>(i)] - 2.0 * options_.damping_ratio * NaturalFrequency(static_cast<int>(i + 1), g) * y[n + i];
  }
}

void Multimodal::Check(const std::vector<double>& y) const {
  const std::size_t n = static_cast<std::size_t>(n_);
  for (double v : y)
    if (!std::isfinite(v)) throw NumericalError("the modal amplitudes became non-finite");
  const double floor = -0.98 * tank_.depth_m;
  auto check = [&](double zeta, double xi) {
    if (!(zeta > floor))
      throw NumericalError("the free surface reached the floor at " + Num(xi) + " m across the tank (zeta = " + Num(zeta) +
                           " m, depth " + Num(tank_.depth_m) + " m): the tank dries, the shallow-water solver's regime");
  };
  double left = 0.0, right = 0.0;
  for (std::size_t i = 0; i < n; ++i) left += y[i], right += (i % 2 == 0 ? -1.0 : 1.0) * y[i];
  check(left, 0.0);
  check(right, tank_.breadth_m);
  for (std::size_t q = 0; q < static_cast<std::size_t>(nq_); ++q) {
    double z = 0.0;
    for (std::size_t i = 0; i < n; ++i) z += y[i] * cos_[q * n + i];
    check(z, xq_[q]);
  }
}

void Multimodal::SetState(std::span<const double> beta, std::span<const double> potential) {
  const std::size_t n = static_cast<std::size_t>(n_);
  if (beta.size() > n || potential.size() > n)
    throw InputError("multimodal: at most " + std::to_string(n_) + " modal amplitudes, found " + std::to_string(std::max(beta.size(), potential.size())));
  std::vector<double> y(2 * n, 0.0);
  std::copy(beta.begin(), beta.end(), y.begin());
  std::copy(potential.begin(), potential.end(), y.begin() + static_cast<std::ptrdiff_t>(n));
  try {
    Check(y);
  } catch (const NumericalError& e) {
    throw InputError(std::string("multimodal: the initial state is not valid: ") + e.what());
  }
  state_ = y;
  time_s_ = 0.0;
  substeps_ = 0;
}

void Multimodal::Advance(double dt_s, const FrameMotion& motion) {
  if (dt_s == 0.0) return;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw InputError("multimodal: the step must be > 0 s, found " + Num(dt_s));
  const Plane pl = PlaneOf(motion);
  const double sigma = NaturalFrequency(n_, std::max(1e-6, std::hypot(pl.gx, pl.gz)));
  const int steps = std::max(1, static_cast<int>(std::ceil(dt_s * sigma / options_.max_phase_per_step)));
  const double h = dt_s / steps;
  const std::size_t m = state_.size();
  std::vector<double> k1, k2, k3, k4, tmp(m), next(m);
  for (int s = 0; s < steps; ++s) {
    try {
      Rhs(state_, pl, k1);
      for (std::size_t i = 0; i < m; ++i) tmp[i] = state_[i] + 0.5 * h * k1[i];
      Rhs(tmp, pl, k2);
      for (std::size_t i = 0; i < m; ++i) tmp[i] = state_[i] + 0.5 * h * k2[i];
      Rhs(tmp, pl, k3);
      for (std::size_t i = 0; i < m; ++i) tmp[i] = state_[i] + h * k3[i];
      Rhs(tmp, pl, k4);
      for (std::size_t i = 0; i < m; ++i) next[i] = state_[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      Check(next);
    } catch (const NumericalError& e) {
      throw NumericalError("multimodal sloshing at t = " + Num(time_s_) + " s: " + e.what());
    }
    state_ = next;
    time_s_ += h;
    ++substeps_;
  }
}

double Multimodal::Energy(double g) const {
  const std::size_t n = static_cast<std::size_t>(n_), nq = static_cast<std::size_t>(nq_);
  const double b = tank_.breadth_m, h = tank_.depth_m;
  double potential = 0.0, kinetic = 0.0;
  for (std::size_t q = 0; q < nq; ++q) {
    double z = 0.0;
    for (std::size_t i = 0; i < n; ++i) z += state_[i] * cos_[q * n + i];
    potential += 0.5 * g * wq_[q] * z * z;
  }
  if (options_.model == SloshingModel::kLinear) {
    for (std::size_t i = 0; i < n; ++i) kinetic += 0.25 * b * k_[i] * std::tanh(k_[i] * h) * state_[n + i] * state_[n + i];
  } else {
    // 1/2 R^T A R with A over the instantaneous water: 1/2 of the surface integral of phi dphi/dn.
    for (std::size_t q = 0; q < nq; ++q) {
      double z = 0.0, zx = 0.0;
      for (std::size_t i = 0; i < n; ++i) z += state_[i] * cos_[q * n + i], zx -= state_[i] * k_[i] * sin_[q * n + i];
      double ph = 0.0, px = 0.0, pz = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double k = k_[i], cc = std::cosh(k * (z + h)) / std::cosh(k * h), ss = std::sinh(k * (z + h)) / std::cosh(k * h);
        ph += state_[n + i] * cos_[q * n + i] * cc;
        px -= state_[n + i] * k * sin_[q * n + i] * cc;
        pz += state_[n + i] * k * cos_[q * n + i] * ss;
      }
      kinetic += 0.5 * wq_[q] * ph * (pz - zx * px);
    }
  }
  return options_.rho_kg_m3 * tank_.length_x_m * (kinetic + potential);
}

SwsLoads Multimodal::Loads(const FrameMotion& motion) const {
  const std::size_t n = static_cast<std::size_t>(n_), nq = static_cast<std::size_t>(nq_);
  const double b = tank_.breadth_m, h = tank_.depth_m, rho = options_.rho_kg_m3;
  const bool linear = options_.model == SloshingModel::kLinear;
  const Plane pl = PlaneOf(motion);
  std::vector<double> dy;
  Rhs(state_, pl, dy);
  const bool rolling = pl.p != 0.0 || pl.pdot != 0.0;
  // The Bernoulli sum (p = -rho (Q - c)) at (xi, Z) in the water.
  auto bernoulli = [&](double xi, double z) {
    const double x = xi - 0.5 * b;
    double psi = 0.0, psix = 0.0, psiz = 0.0;
    if (rolling) Psi(xi, linear ? std::min(z, 0.0) : z, &psi, &psix, &psiz, 128);
    double phit = 0.0, ux = pl.p * psix, uz = pl.p * psiz;
    for (std::size_t i = 0; i < n; ++i) {
      const double k = k_[i], c = std::cos(k * xi), s = std::sin(k * xi);
      const double zz = linear ? std::min(z, 0.0) : z;
      const double cc = std::cosh(k * (zz + h)) / std::cosh(k * h), ss = std::sinh(k * (zz + h)) / std::cosh(k * h);
      phit += dy[n + i] * c * cc;
      ux -= state_[n + i] * k * s * cc;
      uz += state_[n + i] * k * c * ss;
    }
    double q = -(pl.gx * x + pl.gz * z) + pl.pdot * psi + phit;
    if (!linear) q += 0.5 * (ux * ux + uz * uz) - pl.p * (-z * ux + x * uz);
    return q;
  };
  // The constant of Bernoulli's equation: the mean surface pressure is zero.
  std::vector<double> zeta(nq);
  double c = 0.0, xm = 0.0, z2 = 0.0;
  for (std::size_t q = 0; q < nq; ++q) {
    double z = 0.0;
    for (std::size_t i = 0; i < n; ++i) z += state_[i] * cos_[q * n + i];
    zeta[q] = z;
    c += wq_[q] * bernoulli(xq_[q], z) / b;
    xm += wq_[q] * (xq_[q] - 0.5 * b) * z;
    z2 += wq_[q] * z * z;
  }
  // Floor and side walls, per metre of the tank's length: force (X, Z) and moment about the
  // tank's origin (X f_Z - Z f_X, the roll moment).
  double fx = 0.0, fz = 0.0, mx = 0.0;
  for (std::size_t q = 0; q < nq; ++q) {
    const double p = -rho * (bernoulli(xq_[q], -h) - c), x = xq_[q] - 0.5 * b;
    fz -= wq_[q] * p;
    mx -= x * wq_[q] * p;
  }
  const core::GaussLegendreRule wall = core::GaussLegendre01(kWallPoints);
  for (int side = 0; side < 2; ++side) {
    const double xi = side == 0 ? 0.0 : b, normal = side == 0 ? -1.0 : 1.0;
    double top = 0.0;
    for (std::size_t i = 0; i < n; ++i) top += state_[i] * (side == 0 || i % 2 == 1 ? 1.0 : -1.0);
    const double len = top + h;
    for (std::size_t k = 0; k < wall.x.size(); ++k) {
      const double z = -h + len * wall.x[k], w = len * wall.w[k];
      const double p = -rho * (bernoulli(xi, z) - c);
      fx += normal * p * w;
      mx -= z * normal * p * w;
    }
  }
  const double lx = tank_.length_x_m, mass = rho * Volume();
  const Vec3 origin(tank_.x_min_m + 0.5 * lx, tank_.y_min_m + 0.5 * b, tank_.z_floor_m + h);
  // Along x the water moves with the tank: its weight and inertia at its centroid.
  const Vec3 centroid = origin + Vec3(0.0, xm / (b * h), -0.5 * h + 0.5 * z2 / (b * h));
  const Vec3& w = motion.angular_velocity_rad_s;
  const Vec3 f = motion.gravity_m_s2 - motion.acceleration_m_s2 - motion.angular_acceleration_rad_s2.cross(centroid) - w.cross(w.cross(centroid));
  SwsLoads out;
  const Vec3 in_plane(0.0, lx * fx, lx * fz), along(mass * f.x(), 0.0, 0.0);
  out.force_n = in_plane + along;
  out.moment_nm = origin.cross(in_plane) + Vec3(lx * mx, 0.0, 0.0) + centroid.cross(along);
  return out;
}

}  // namespace breach::runtime
