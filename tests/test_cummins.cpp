// Cummins' equation (runtime/radiation.h): the impulse response from B(w), the convolution
// integrator against the exact undamped oscillation, and the heave free decay of the BEMIO
// sphere against HydroChrono's published trace (../shared/reference/runtime/hydrochrono-sphere-decay.md).
#include <catch2/catch.hpp>
#include <cmath>

#include "breach/core/units.h"
#include "breach/database/bemio.h"
#include "breach/runtime/radiation.h"

using namespace breach;
using runtime::Vector6;

namespace {

const std::string kSphere = std::string(BREACH_TEST_DATA_DIR) + "/runtime/bemio-sphere.h5";

struct Extreme {
  double t, z;
};

// Extremes of a sampled trace, by the parabola through the extreme sample and its neighbours.
std::vector<Extreme> Extremes(const std::vector<double>& t, const std::vector<double>& z) {
  std::vector<Extreme> out{{t[0], z[0]}};
  for (std::size_t i = 1; i + 1 < z.size(); ++i) {
    if (!((z[i] >= z[i - 1] && z[i] > z[i + 1]) || (z[i] <= z[i - 1] && z[i] < z[i + 1]))) continue;
    const double c = z[i - 1] - 2.0 * z[i] + z[i + 1], d = c != 0.0 ? 0.5 * (z[i - 1] - z[i + 1]) / c : 0.0;
    out.push_back({t[i] + d * (t[i + 1] - t[i]), z[i] - 0.25 * (z[i - 1] - z[i + 1]) * d});
  }
  return out;
}

// The BEMIO sphere in heave only: mass 261,800 kg, A33(inf) and C33 from the file, our K(t) from
// the file's B(w) sampled every dt = 0.015 s (HydroChrono's step) up to `irf_end` s.
runtime::CumminsModel SphereHeave(double irf_end) {
  const database::BemioBody body = database::ReadBemio(kSphere);
  runtime::CumminsModel m;
  m.dt_s = 0.015;
  m.active = {false, false, true, false, false, false};
  m.mass = body.added_mass_infinite;
  m.mass(2, 2) += 261800.0;
  m.stiffness = body.stiffness;
  std::vector<double> t;
  for (int n = 0; n * m.dt_s <= irf_end + 1e-9; ++n) t.push_back(n * m.dt_s);
  m.irf = runtime::ImpulseResponse(body.omega_rad_s, body.damping, t);
  return m;
}

}  // namespace

TEST_CASE("Cummins: without memory the integrator is the undamped oscillator, at second order", "[verification][runtime]") {
  runtime::CumminsModel m;
  m.mass(2, 2) = 2.0e5;
  m.stiffness(2, 2) = 2.0e5 * 4.0;  // w0 = 2 rad/s
  m.active = {false, false, true, false, false, false};
  Vector6 x0 = Vector6::Zero();
  x0[2] = 1.0;
  std::vector<double> errors;
  for (double dt : {0.02, 0.01, 0.005}) {
    m.dt_s = dt;
    const auto s = runtime::SimulateCummins(m, x0, Vector6::Zero(), 20.0);
    double e = 0.0;
    for (std::size_t k = 0; k < s.t_s.size(); ++k) e = std::max(e, std::abs(s.x[k][2] - std::cos(2.0 * s.t_s[k])));
    errors.push_back(e);
  }
  INFO("errors " << errors[0] << ", " << errors[1] << ", " << errors[2]);
  CHECK(std::log2(errors[0] / errors[1]) == Approx(2.0).margin(0.1));
  CHECK(std::log2(errors[1] / errors[2]) == Approx(2.0).margin(0.1));
}

TEST_CASE("Cummins: our impulse response of the BEMIO sphere equals BEMIO's own", "[regression][runtime]") {
  const database::BemioBody body = database::ReadBemio(kSphere);
  REQUIRE(body.irf.size() > 100);
  const auto k = runtime::ImpulseResponse(body.omega_rad_s, body.damping, body.irf_t_s);
  double peak = 0.0, err = 0.0;
  for (std::size_t n = 0; n < k.size(); ++n) {
    peak = std::max(peak, std::abs(body.irf[n](2, 2)));
    err = std::max(err, std::abs(k[n](2, 2) - body.irf[n](2, 2)));
  }
  INFO("heave K: largest difference " << err << " of a peak " << peak << " kg/s^2");
  CHECK(err < 0.01 * peak);  // BEMIO spline-interpolates B before its own integral
}

TEST_CASE("Cummins: the BEMIO sphere's heave decay meets HydroChrono's extremes", "[regression][runtime]") {
  // Heave only, mass 261,800 kg, A33(inf) and C33 from the file, our K(t) from the file's B(w),
  // released from rest 1 m above equilibrium, dt = 0.015 s (HydroChrono's).
  const runtime::CumminsModel m = SphereHeave(40.0);
  Vector6 x0 = Vector6::Zero();
  x0[2] = 1.0;
  const auto s = runtime::SimulateCummins(m, x0, Vector6::Zero(), 20.0);
  std::vector<double> z;
  for (const auto& x : s.x) z.push_back(x[2]);
  const auto ex = Extremes(s.t_s, z);
  const Extreme ref[] = {{2.205, -0.8698}, {4.410, 0.6425}, {6.600, -0.4773}, {8.790, 0.3520},
                         {10.980, -0.2627}, {13.170, 0.1931}, {15.345, -0.1449}, {17.535, 0.1058}};
  REQUIRE(ex.size() >= 9);
  for (int k = 0; k < 8; ++k) {
    INFO("extreme " << k + 1 << ": ours " << ex[k + 1].z << " m at " << ex[k + 1].t << " s, HydroChrono's " << ref[k].z
                    << " m at " << ref[k].t << " s");
    CHECK(std::abs(ex[k + 1].z - ref[k].z) < 0.02);         // 2 % of the initial displacement
    CHECK(std::abs(ex[k + 1].t - ref[k].t) < 0.01 * ref[k].t);  // 1 % of the time
  }
}

TEST_CASE("Cummins: the state-space memory agrees with the direct convolution on the BEMIO sphere's decay",
          "[verification][runtime]") {
  runtime::CumminsModel m = SphereHeave(15.0);
  std::vector<core::Matrix66> heave(m.irf.size(), core::Matrix66::Zero());  // the heave pair only
  for (std::size_t k = 0; k < heave.size(); ++k) heave[k](2, 2) = m.irf[k](2, 2);
  const runtime::StateSpaceMemory ss = runtime::FitStateSpace(heave, 0.9999);
  REQUIRE(ss.pairs.size() == 1);
  INFO("order " << ss.max_order() << ", R^2 " << ss.pairs[0].r2);
  CHECK(ss.max_order() <= 12);
  Vector6 x0 = Vector6::Zero();
  x0[2] = 1.0;
  const auto direct = runtime::SimulateCummins(m, x0, Vector6::Zero(), 20.0);
  m.state_space = &ss;
  const auto fitted = runtime::SimulateCummins(m, x0, Vector6::Zero(), 20.0);
  double worst = 0.0;
  for (std::size_t k = 0; k < direct.t_s.size(); ++k) worst = std::max(worst, std::abs(direct.x[k][2] - fitted.x[k][2]));
  INFO("largest difference " << worst << " m of a 1 m release");
  CHECK(worst < 0.01);
}

TEST_CASE("Ogilvie: the BEMIO sphere's A and B rebuilt from our K(t) and WAMIT's A(inf), and the state-space response", "[verification][runtime]") {
  // An independent consistency (Kramers-Kronig): WAMIT's A(w) for the sphere against A(inf) -
  // (1/w) int K sin(w t) dt with K from WAMIT's B(w) alone (240 frequencies to 12 rad/s); B against
  // int K cos(w t) dt. K to 60 s every 0.05 s; the frequencies from 0.5 rad/s. Measured: A within
  // 1.16 %, B within 1.15 % of their peaks, both worst at the last frequency, where the zero tail
  // begins; the state space of order 6 responds within 0.33 % of the direct sum.
  const database::BemioBody body = database::ReadBemio(kSphere);
  const double dt = 0.05;
  std::vector<double> t;
  for (int n = 0; n * dt <= 60.0 + 1e-9; ++n) t.push_back(n * dt);
  const auto k = runtime::ImpulseResponse(body.omega_rad_s, body.damping, t);
  std::vector<double> w;
  std::vector<core::Matrix66> a, b;
  for (std::size_t q = 0; q < body.omega_rad_s.size(); ++q)
    if (body.omega_rad_s[q] >= 0.5) {
      w.push_back(body.omega_rad_s[q]);
      a.push_back(body.added_mass[q]);
      b.push_back(body.damping[q]);
    }
  const runtime::OgilvieCheck c = runtime::CheckOgilvie(w, a, b, body.added_mass_infinite, dt, k);
  INFO("A: " << c.added_mass_error << " (DOF " << c.added_mass_dof + 1 << ", " << c.added_mass_omega << " rad/s); B: " << c.damping_error << " (DOF "
             << c.damping_dof + 1 << ", " << c.damping_omega << " rad/s)");
  CHECK(c.added_mass_error < 0.02);
  CHECK(c.damping_error < 0.02);
  // A wrong A(inf) is seen (the check can fail).
  core::Matrix66 wrong = body.added_mass_infinite;
  wrong(2, 2) *= 1.1;
  CHECK(runtime::CheckOgilvie(w, a, b, wrong, dt, k).added_mass_error > 0.05);
  // The state-space realisation's response to a sine at the heave resonance against the sum.
  const auto ss = runtime::FitStateSpace(k, 1.0 - 0.02 * 0.02, 30, false);
  CHECK(ss.unfitted.empty());
  const double e = runtime::StateSpaceResponseError(ss, k, dt, 1.5);
  INFO("state-space response error " << e << ", order " << ss.max_order());
  CHECK(e < 0.02);
}
