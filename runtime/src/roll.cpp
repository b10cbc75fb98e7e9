#include "breach/runtime/roll.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "breach/core/error.h"
#include "text.h"

namespace breach::runtime {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::array<double, 2>;
constexpr double kPi = 3.14159265358979323846;

using detail::Num;

// The equation per unit inertia: phi'' = (M cos(w t + a) - B1 phi' - B2 phi' |phi'| - C phi) / I.
struct Rhs {
  double beta1, beta2, w2, forcing, omega, phase;
  void operator()(const State& x, State& dx, double t) const {
    dx[0] = x[1];
    dx[1] = forcing * std::cos(omega * t + phase) - beta1 * x[1] - beta2 * x[1] * std::abs(x[1]) - w2 * x[0];
  }
};

Rhs RhsOf(const RollModel& m) {
  const double i = m.inertia_kg_m2;
  return {m.b1_nms / i, m.b2_nms2 / i, m.stiffness_nm / i, m.moment_nm / i, m.omega_rad_s, m.phase_rad};
}

void CheckFinite(const State& x, double t) {
  if (!std::isfinite(x[0]) || !std::isfinite(x[1]))
    throw core::NumericalError("roll: the motion became non-finite at t = " + Num(t) +
                               " s (phi = " + Num(x[0]) + " rad): the integration is unstable; a smaller time step is needed");
}

// The free decay per unit inertia (parameters beta1, beta2, w2, phi0, rate0) at the record's
// times, by RK4 in sub-steps of at most 0.05 / w0 within each sampling interval.
std::vector<double> Decay(const Eigen::Matrix<double, 5, 1>& p, const std::vector<double>& t) {
  const Rhs rhs{p[0], p[1], std::max(p[2], 1e-12), 0.0, 0.0, 0.0};
  odeint::runge_kutta4<State> stepper;
  State x{p[3], p[4]};
  std::vector<double> out(t.size());
  out[0] = x[0];
  const double w0 = std::sqrt(std::max(p[2], 1e-12));
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double span = t[i + 1] - t[i];
    const int n = std::max(1, static_cast<int>(std::ceil(span * w0 / 0.05)));
    const double h = span / n;
    for (int k = 0; k < n; ++k) stepper.do_step(rhs, x, t[i] + k * h, h);
    if (!std::isfinite(x[0])) return std::vector<double>(t.size(), std::numeric_limits<double>::quiet_NaN());
    out[i + 1] = x[0];
  }
  return out;
}

struct Extremum {
  double t, phi;
};

// Local extrema of phi (successive ones alternate in sign for a decay), refined by the parabola
// through the sample and its two neighbours.
std::vector<Extremum> Extrema(const DecayRecord& r) {
  std::vector<Extremum> out;
  const auto& p = r.phi_rad;
  // A release from rest: the first sample is the first extremum when the angle then falls.
  if (p[0] != 0.0 && std::abs(p[1]) < std::abs(p[0]) && (p[1] - p[0]) * p[0] < 0.0) out.push_back({r.t_s[0], p[0]});
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const bool max = p[i] >= p[i - 1] && p[i] > p[i + 1] && p[i] > 0.0;
    const bool min = p[i] <= p[i - 1] && p[i] < p[i + 1] && p[i] < 0.0;
    if (!max && !min) continue;
    const double curvature = p[i - 1] - 2.0 * p[i] + p[i + 1];
    const double d = curvature != 0.0 ? 0.5 * (p[i - 1] - p[i + 1]) / curvature : 0.0;
    const double h = 0.5 * (r.t_s[i + 1] - r.t_s[i - 1]);
    const Extremum e{r.t_s[i] + d * h, p[i] - 0.25 * (p[i - 1] - p[i + 1]) * d};
    // Keep one extremum per half swing: a same-signed neighbour (noise) keeps the larger.
    if (!out.empty() && (out.back().phi > 0.0) == (e.phi > 0.0)) {
      if (std::abs(e.phi) > std::abs(out.back().phi)) out.back() = e;
      continue;
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace

void RollModel::Validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw core::InputError(std::string("roll: ") + name + " must be positive and finite, found " + Num(v));
  };
  auto non_negative = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw core::InputError(std::string("roll: ") + name + " must be finite and >= 0, found " + Num(v));
  };
  positive(inertia_kg_m2, "the inertia I + A44 (kg m^2)");
  positive(stiffness_nm, "the roll stiffness C (N m/rad)");
  non_negative(b1_nms, "the linear damping B1 (N m s/rad)");
  non_negative(b2_nms2, "the quadratic damping B2 (N m s^2/rad^2)");
  if (!std::isfinite(moment_nm) || !std::isfinite(omega_rad_s) || !std::isfinite(phase_rad))
    throw core::InputError("roll: the wave moment, its frequency and phase must be finite");
}

double RollModel::natural_frequency() const { return std::sqrt(stiffness_nm / inertia_kg_m2); }

RollSeries SimulateRoll(const RollModel& m, double phi0, double rate0, double dt, double t_end, Integrator integrator,
                        double tolerance) {
  m.Validate();
  if (!(dt > 0.0) || !std::isfinite(dt) || !(t_end >= 0.0) || !std::isfinite(t_end))
    throw core::InputError("roll: the time step must be positive and the end time >= 0, found dt = " + Num(dt) + " s, end " +
                           Num(t_end) + " s");
  const double w0 = m.natural_frequency();
  if (integrator == Integrator::kRk4 && w0 * dt > 2.0)
    throw core::InputError("roll: the time step " + Num(dt) + " s is too large for the natural period " + Num(2.0 * kPi / w0) +
                           " s (RK4 needs omega0 dt <= 2, i.e. dt <= " + Num(2.0 / w0) +
                           " s, and about a twentieth of the period for accuracy)");
  const Rhs rhs = RhsOf(m);
  const auto steps = static_cast<std::size_t>(std::floor(t_end / dt + 1e-9));
  RollSeries out;
  out.t_s.reserve(steps + 1);
  State x{phi0, rate0};
  auto record = [&](const State& s, double t) {
    CheckFinite(s, t);
    out.t_s.push_back(t);
    out.phi_rad.push_back(s[0]);
    out.rate_rad_s.push_back(s[1]);
  };
  if (integrator == Integrator::kRk4) {
    odeint::runge_kutta4<State> stepper;
    record(x, 0.0);
    for (std::size_t k = 0; k < steps; ++k) {
      stepper.do_step(rhs, x, static_cast<double>(k) * dt, dt);
      record(x, static_cast<double>(k + 1) * dt);
    }
  } else {
    std::vector<double> times(steps + 1);
    for (std::size_t k = 0; k <= steps; ++k) times[k] = static_cast<double>(k) * dt;
    auto stepper = odeint::make_dense_output(tolerance, tolerance, odeint::runge_kutta_dopri5<State>());
    odeint::integrate_times(stepper, rhs, x, times.begin(), times.end(), std::min(dt, 0.05 / w0), record);
  }
  return out;
}

DecayRecord ReadDecayCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError("cannot read the decay record", {path});
  DecayRecord r;
  std::string line;
  int line_no = 0, t_col = -1, phi_col = -1, columns = 0;
  double scale = 1.0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const auto a = cell.find_first_not_of(" \t"), b = cell.find_last_not_of(" \t");
      cells.push_back(a == std::string::npos ? std::string() : cell.substr(a, b - a + 1));
    }
    if (t_col < 0) {
      for (int c = 0; c < static_cast<int>(cells.size()); ++c) {
        const std::string& name = cells[static_cast<std::size_t>(c)];
        if (name == "t_s") t_col = c;
        else if (name == "roll_deg") phi_col = c, scale = kPi / 180.0;
        else if (name == "roll_rad") phi_col = c, scale = 1.0;
        else
          throw core::InputError("expected the header 't_s,roll_deg' or 't_s,roll_rad', found the column '" + name + "'",
                                 {path, line_no, c + 1});
      }
      if (t_col < 0 || phi_col < 0)
        throw core::InputError("expected a header naming the columns t_s and roll_deg (or roll_rad), found '" + line + "'",
                               {path, line_no});
      columns = static_cast<int>(cells.size());
      continue;
    }
    if (static_cast<int>(cells.size()) != columns)
      throw core::InputError("expected " + std::to_string(columns) + " values, found " + std::to_string(cells.size()),
                             {path, line_no});
    double v[2];
    const int cols[2] = {t_col, phi_col};
    for (int k = 0; k < 2; ++k) {
      const std::string& text = cells[static_cast<std::size_t>(cols[k])];
      char* end = nullptr;
      v[k] = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(v[k]))
        throw core::InputError("expected a number, found '" + text + "'", {path, line_no, cols[k] + 1});
    }
    if (!r.t_s.empty() && !(v[0] > r.t_s.back()))
      throw core::InputError("the time must increase: " + Num(v[0]) + " s follows " + Num(r.t_s.back()) + " s",
                             {path, line_no, t_col + 1});
    r.t_s.push_back(v[0]);
    r.phi_rad.push_back(v[1] * scale);
  }
  if (t_col < 0) throw core::InputError("expected a header 't_s,roll_deg' and samples, found no data", {path});
  if (r.t_s.size() < 20)
    throw core::InputError("a decay needs at least 20 samples, found " + std::to_string(r.t_s.size()), {path});
  return r;
}

double DecayFit::EquivalentLinear(double phi_a) const {
  return ode.b1_nms + 8.0 / (3.0 * kPi) * ode.omega0_rad_s * phi_a * ode.b2_nms2;
}

DecayFit FitDecay(const DecayRecord& r, double inertia) {
  if (!(inertia > 0.0) || !std::isfinite(inertia))
    throw core::InputError("decay fit: the roll inertia I + A44 must be positive (kg m^2), found " + Num(inertia));
  if (r.t_s.size() != r.phi_rad.size() || r.t_s.size() < 20)
    throw core::InputError("decay fit: a decay needs at least 20 samples of time and angle");
  const std::vector<Extremum> ex = Extrema(r);
  if (ex.size() < 6)
    throw core::InputError("decay fit: the record has " + std::to_string(ex.size()) +
                           " extrema; at least six (three full swings) are needed");
  DecayFit out;
  out.inertia_kg_m2 = inertia;
  out.amplitude_rad = std::abs(ex.front().phi);
  // Froude: delta = a m + b m^2 by least squares.
  FroudeFit& f = out.froude;
  double smm = 0, smmm = 0, smmmm = 0, sdm = 0, sdmm = 0, half_period = 0;
  std::vector<std::array<double, 2>> points;
  for (std::size_t k = 0; k + 1 < ex.size(); ++k) {
    const double a0 = std::abs(ex[k].phi), a1 = std::abs(ex[k + 1].phi);
    const double m = 0.5 * (a0 + a1), d = a0 - a1;
    points.push_back({m, d});
    smm += m * m, smmm += m * m * m, smmmm += m * m * m * m, sdm += d * m, sdmm += d * m * m;
    half_period += ex[k + 1].t - ex[k].t;
  }
  f.half_swings = points.size();
  const double det = smm * smmmm - smmm * smmm;
  if (!(std::abs(det) > 0.0)) throw core::InputError("decay fit: the swings do not decay (no damping to fit)");
  f.a = (sdm * smmmm - sdmm * smmm) / det;
  f.b = (smm * sdmm - smmm * sdm) / det;
  double rss = 0.0;
  for (const auto& p : points) rss += std::pow(p[1] - f.a * p[0] - f.b * p[0] * p[0], 2);
  f.rms_rad = std::sqrt(rss / static_cast<double>(points.size()));
  const double wd = kPi / (half_period / static_cast<double>(points.size()));
  f.omega0_rad_s = wd;
  for (int k = 0; k < 3; ++k) {  // w0^2 = wd^2 + (B1 / 2I)^2, B1 itself from w0
    f.b1_nms = 2.0 * f.a * inertia * f.omega0_rad_s / kPi;
    f.omega0_rad_s = std::sqrt(wd * wd + std::pow(f.b1_nms / (2.0 * inertia), 2));
  }
  f.b1_nms = 2.0 * f.a * inertia * f.omega0_rad_s / kPi;
  f.b2_nms2 = 3.0 * f.b * inertia / 4.0;
  if (!(f.a + f.b * out.amplitude_rad > 0.0)) throw core::InputError("decay fit: the swings do not decay (no damping to fit)");

  // Levenberg-Marquardt on the record, parameters (beta1, beta2, w0^2, phi0, rate0).
  const std::size_t n = r.t_s.size();
  Eigen::Matrix<double, 5, 1> p;
  const double dt0 = r.t_s[1] - r.t_s[0];
  p << std::max(0.0, f.b1_nms / inertia), std::max(0.0, f.b2_nms2 / inertia), f.omega0_rad_s * f.omega0_rad_s, r.phi_rad[0],
      (r.phi_rad[1] - r.phi_rad[0]) / dt0;
  auto residual = [&](const Eigen::Matrix<double, 5, 1>& q) {
    const std::vector<double> s = Decay(q, r.t_s);
    Eigen::VectorXd res(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) res[static_cast<Eigen::Index>(i)] = s[i] - r.phi_rad[i];
    return res;
  };
  Eigen::VectorXd res = residual(p);
  double cost = res.squaredNorm(), lambda = 1e-3;
  const double scale_rate = out.amplitude_rad * f.omega0_rad_s;
  int it = 0;
  bool converged = false;
  for (; it < 100; ++it) {
    Eigen::MatrixXd jac(static_cast<Eigen::Index>(n), 5);
    const double typical[5] = {std::max(std::abs(p[0]), 1e-3 * f.omega0_rad_s), std::max(std::abs(p[1]), 1e-3),
                               std::abs(p[2]), std::max(std::abs(p[3]), 1e-3 * out.amplitude_rad),
                               std::max(std::abs(p[4]), 1e-3 * scale_rate)};
    for (int k = 0; k < 5; ++k) {
      Eigen::Matrix<double, 5, 1> q = p;
      const double h = 1e-7 * typical[k];
      q[k] += h;
      jac.col(k) = (residual(q) - res) / h;
    }
    const Eigen::Matrix<double, 5, 5> jtj = jac.transpose() * jac;
    const Eigen::Matrix<double, 5, 1> jtr = jac.transpose() * res;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::Matrix<double, 5, 5> a = jtj;
      for (int k = 0; k < 5; ++k) a(k, k) *= 1.0 + lambda;
      const Eigen::Matrix<double, 5, 1> step = a.ldlt().solve(-jtr);
      Eigen::Matrix<double, 5, 1> q = p + step;
      q[0] = std::max(q[0], 0.0);
      q[1] = std::max(q[1], 0.0);
      const Eigen::VectorXd rq = residual(q);
      const double cq = rq.allFinite() ? rq.squaredNorm() : std::numeric_limits<double>::infinity();
      if (cq < cost) {
        const double gain = (cost - cq) / std::max(cost, 1e-300);
        p = q, res = rq, cost = cq;
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        converged = gain < 1e-14;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved || converged) break;
  }
  OdeFit& o = out.ode;
  o.b1_nms = p[0] * inertia;
  o.b2_nms2 = p[1] * inertia;
  o.stiffness_nm = p[2] * inertia;
  o.omega0_rad_s = std::sqrt(p[2]);
  o.rms_rad = std::sqrt(cost / static_cast<double>(n));
  o.iterations = std::min(it + 1, 100);  // the Jacobians formed
  return out;
}

}  // namespace breach::runtime
