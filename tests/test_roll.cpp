// One-DOF roll (runtime/roll.h) against closed forms, and the decay fit on synthetic decays
// (../shared/reference/physics.md, "Roll decay identification").
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "breach/core/error.h"
#include "breach/runtime/roll.h"
#include "support/convergence.h"

using namespace breach;
using runtime::RollModel;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Linear roll: I phi'' + B phi' + C phi = M cos(w t), I = 1, w0 = 0.5 rad/s, 2 % of critical
// damping, forced at 0.8 w0, starting from rest at 10 deg.
RollModel Linear() {
  RollModel m;
  m.inertia_kg_m2 = 2.0e9;
  m.stiffness_nm = 2.0e9 * 0.25;
  m.b1_nms = 2.0 * 0.02 * 2.0e9 * 0.5;
  m.moment_nm = 0.05 * m.stiffness_nm;
  m.omega_rad_s = 0.4;
  return m;
}

// The exact solution (Kong 2009, 7.2.1): particular X cos(w t - psi) plus the damped homogeneous
// part that meets phi(0) = phi0, phi'(0) = 0.
double Exact(const RollModel& m, double phi0, double t) {
  const double i = m.inertia_kg_m2, c = m.stiffness_nm, b = m.b1_nms, w = m.omega_rad_s;
  const double re = c - i * w * w, im = b * w, den = re * re + im * im;
  const double xc = m.moment_nm * re / den, xs = m.moment_nm * im / den;  // X cos(w t - psi) = xc cos + xs sin
  const double w0 = std::sqrt(c / i), zeta = b / (2.0 * i * w0), wd = w0 * std::sqrt(1.0 - zeta * zeta);
  const double a = phi0 - xc;                       // phi(0)
  const double bb = (0.0 - xs * w + zeta * w0 * a) / wd;  // phi'(0) = 0
  return std::exp(-zeta * w0 * t) * (a * std::cos(wd * t) + bb * std::sin(wd * t)) + xc * std::cos(w * t) + xs * std::sin(w * t);
}

double MaxError(const runtime::RollSeries& s, const RollModel& m, double phi0) {
  double e = 0.0;
  for (std::size_t k = 0; k < s.t_s.size(); ++k) e = std::max(e, std::abs(s.phi_rad[k] - Exact(m, phi0, s.t_s[k])));
  return e;
}

// A reproducible Gaussian sequence (our own generator: the same numbers on every library).
struct Noise {
  std::uint64_t state = 88172645463325252ull;
  double Uniform() {
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    return (static_cast<double>(state >> 11) + 0.5) / 9007199254740992.0;
  }
  double Gauss() { return std::sqrt(-2.0 * std::log(Uniform())) * std::cos(2.0 * kPi * Uniform()); }
};

// A ro-ro-like decay from 25 deg: I + A = 2.4e9 kg m^2, w0 = 0.45 rad/s, B1 2 % of critical,
// B2 = 0.1 (I + A), sampled at 20 Hz for 38 half swings.
RollModel DecayModel() {
  RollModel m;
  m.inertia_kg_m2 = 2.4e9;
  m.stiffness_nm = 2.4e9 * 0.45 * 0.45;
  m.b1_nms = 2.0 * 0.02 * 2.4e9 * 0.45;
  m.b2_nms2 = 0.1 * 2.4e9;
  return m;
}

runtime::DecayRecord Synthetic(double noise_deg) {
  const RollModel m = DecayModel();
  const double t_end = 38.5 * kPi / m.natural_frequency();  // the release and 38 more extrema
  const runtime::RollSeries s = runtime::SimulateRoll(m, 25.0 * kPi / 180.0, 0.0, 0.05, t_end, runtime::Integrator::kDopri5, 1e-12);
  runtime::DecayRecord r{s.t_s, s.phi_rad};
  Noise n;
  for (double& p : r.phi_rad) p += noise_deg * kPi / 180.0 * n.Gauss();
  return r;
}

}  // namespace

TEST_CASE("Roll: linear forced roll equals the analytic solution; RK4 converges at fourth order", "[verification][runtime]") {
  const RollModel m = Linear();
  const double phi0 = 10.0 * kPi / 180.0, t0 = 2.0 * kPi / m.natural_frequency(), end = 10.0 * t0;
  std::vector<double> errors;
  for (int per_period : {25, 50, 100, 200}) errors.push_back(MaxError(runtime::SimulateRoll(m, phi0, 0.0, t0 / per_period, end), m, phi0));
  const auto orders = test::ObservedOrders(errors, 2.0);
  INFO("RK4 max error " << errors[0] << ", " << errors[1] << ", " << errors[2] << ", " << errors[3] << " rad; orders "
                        << orders[0] << ", " << orders[1] << ", " << orders[2]);
  for (double p : orders) CHECK(p == Approx(4.0).margin(0.2));
  CHECK(errors.back() < 1e-6 * phi0);  // 1e-6 relative at 200 steps a period
  const double dopri = MaxError(runtime::SimulateRoll(m, phi0, 0.0, t0 / 20, end, runtime::Integrator::kDopri5, 1e-12), m, phi0);
  INFO("Dopri5 (tolerance 1e-12) max error " << dopri << " rad");
  CHECK(dopri < 1e-9 * phi0);
}

TEST_CASE("Roll: free decay with linear damping is the damped oscillation; undamped roll keeps its energy",
          "[verification][runtime]") {
  RollModel m = Linear();
  m.moment_nm = 0.0;
  const double phi0 = 0.3, t0 = 2.0 * kPi / m.natural_frequency();
  CHECK(MaxError(runtime::SimulateRoll(m, phi0, 0.0, t0 / 200, 20.0 * t0), m, phi0) < 1e-6 * phi0);
  m.b1_nms = 0.0;
  const runtime::RollSeries s = runtime::SimulateRoll(m, phi0, 0.0, t0 / 200, 100.0 * t0);
  auto energy = [&](std::size_t k) {
    return 0.5 * m.inertia_kg_m2 * s.rate_rad_s[k] * s.rate_rad_s[k] + 0.5 * m.stiffness_nm * s.phi_rad[k] * s.phi_rad[k];
  };
  double drift = 0.0;
  for (std::size_t k = 0; k < s.t_s.size(); ++k) drift = std::max(drift, std::abs(energy(k) / energy(0) - 1.0));
  INFO("energy drift over 100 periods " << drift);
  CHECK(drift < 1e-6);
}

TEST_CASE("Decay fit: noise-free synthetic decays give back B1 and B2; noise degrades the fit gracefully",
          "[verification][runtime]") {
  const RollModel m = DecayModel();
  const runtime::DecayFit f = runtime::FitDecay(Synthetic(0.0), m.inertia_kg_m2);
  INFO("half swings " << f.froude.half_swings << "; Froude B1 " << f.froude.b1_nms / m.b1_nms - 1.0 << ", B2 "
                      << f.froude.b2_nms2 / m.b2_nms2 - 1.0 << "; ODE B1 " << f.ode.b1_nms / m.b1_nms - 1.0 << ", B2 "
                      << f.ode.b2_nms2 / m.b2_nms2 - 1.0 << ", C " << f.ode.stiffness_nm / m.stiffness_nm - 1.0
                      << ", rms " << f.ode.rms_rad << " rad, " << f.ode.iterations << " iterations");
  CHECK(f.froude.half_swings == 38);
  CHECK(f.ode.b1_nms == Approx(m.b1_nms).epsilon(1e-3));
  CHECK(f.ode.b2_nms2 == Approx(m.b2_nms2).epsilon(1e-2));
  CHECK(f.ode.stiffness_nm == Approx(m.stiffness_nm).epsilon(1e-5));
  CHECK(f.froude.b1_nms == Approx(m.b1_nms).epsilon(5e-4));  // measured 0.011 %
  CHECK(f.froude.b2_nms2 == Approx(m.b2_nms2).epsilon(5e-3));  // measured 0.23 %
  // B_eq at 10 deg from the fitted pair equals the one of the true pair.
  const double phi_a = 10.0 * kPi / 180.0, w0 = m.natural_frequency();
  CHECK(f.EquivalentLinear(phi_a) == Approx(m.b1_nms + 8.0 / (3.0 * kPi) * w0 * phi_a * m.b2_nms2).epsilon(2e-3));
  // Noise of 0.05 and 0.2 deg on every sample (a model test's gauge): the fit of the whole record
  // averages it out.
  for (double sigma : {0.05, 0.2}) {
    const runtime::DecayFit g = runtime::FitDecay(Synthetic(sigma), m.inertia_kg_m2);
    INFO("noise " << sigma << " deg: ODE B1 " << g.ode.b1_nms / m.b1_nms - 1.0 << ", B2 " << g.ode.b2_nms2 / m.b2_nms2 - 1.0
                  << ", rms " << g.ode.rms_rad * 180.0 / kPi << " deg");
    CHECK(g.ode.b1_nms == Approx(m.b1_nms).epsilon(sigma * 0.05));  // measured 0.03 % and 0.11 %
    CHECK(g.ode.b2_nms2 == Approx(m.b2_nms2).epsilon(sigma * 0.05));  // measured 0.02 % and 0.09 %
    CHECK(g.ode.rms_rad * 180.0 / kPi == Approx(sigma).epsilon(0.1));  // the residual is the noise
  }
}

TEST_CASE("Roll and decay fit: bad input gets one clear message", "[unit][runtime]") {
  RollModel m = Linear();
  CHECK_THROWS_WITH(runtime::SimulateRoll(m, 0.1, 0.0, 5.0, 100.0), Catch::Contains("too large for the natural period"));
  m.inertia_kg_m2 = -1.0;
  CHECK_THROWS_WITH(runtime::SimulateRoll(m, 0.1, 0.0, 0.1, 1.0), Catch::Contains("inertia"));
  const auto dir = std::filesystem::temp_directory_path() / "breach-test-decay";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    const auto p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
  };
  CHECK_THROWS_WITH(runtime::ReadDecayCsv(write("a.csv", "time,roll\n0,1\n")), Catch::Contains("a.csv:1") && Catch::Contains("'time'"));
  CHECK_THROWS_WITH(runtime::ReadDecayCsv(write("b.csv", "t_s,roll_deg\n0,1\n0.1,x\n")),
                    Catch::Contains("b.csv:3:2") && Catch::Contains("found 'x'"));
  CHECK_THROWS_WITH(runtime::ReadDecayCsv(write("c.csv", "t_s,roll_deg\n0,1\n0,2\n")), Catch::Contains("the time must increase"));
  std::string flat = "t_s,roll_deg\n";
  for (int k = 0; k < 30; ++k) flat += std::to_string(0.1 * k) + ",1\n";
  CHECK_THROWS_WITH(runtime::FitDecay(runtime::ReadDecayCsv(write("d.csv", flat)), 1e9), Catch::Contains("extrema"));
  std::filesystem::remove_all(dir);
}
