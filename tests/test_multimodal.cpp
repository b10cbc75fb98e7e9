// The multimodal sloshing solver (runtime/multimodal.h) against closed forms and conservation
// laws: the linear natural frequencies (../shared/reference/physics.md), the third-order
// frequency shift of standing waves (Tadjbakhsh & Keller 1960) on both sides of the critical
// depth, energy conservation, the linear forced response, the momentum theorem for the pressure
// loads, and water at rest in a heeled tank against the rigid lump.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "breach/core/error.h"
#include "breach/runtime/multimodal.h"

using namespace breach;
using runtime::Multimodal;

namespace {

constexpr double kG = 9.81;  // physics.md's sloshing table uses g = 9.81
constexpr double kPi = std::numbers::pi;

runtime::FrameMotion AtRest() {
  runtime::FrameMotion m;
  m.gravity_m_s2 = core::Vec3(0.0, 0.0, -kG);
  return m;
}

runtime::ModalTank Tank(double breadth, double depth) {
  runtime::ModalTank t;
  t.y_min_m = -0.5 * breadth;
  t.breadth_m = breadth;
  t.length_x_m = 1.0;
  t.z_floor_m = -depth;  // the surface at rest on z = 0
  t.depth_m = depth;
  return t;
}

// Free oscillation from beta_mode = a: the mean angular frequency over `periods` periods of the
// mode's amplitude (upward zero crossings, linearly interpolated), and the amplitude of its first
// harmonic over those periods.
struct Oscillation {
  double omega = 0.0, amplitude = 0.0;
};
Oscillation FreeOscillation(runtime::SloshingModel model, double breadth, double depth, int mode, double a, int periods, int modes = 8) {
  runtime::ModalOptions o;
  o.model = model;
  o.modes = modes;
  Multimodal mm(Tank(breadth, depth), o);
  std::vector<double> beta(static_cast<std::size_t>(mode), 0.0);
  beta.back() = a;
  mm.SetState(beta);
  const double sigma = mm.NaturalFrequency(mode, kG);
  const double dt = 2.0 * kPi / sigma / 200.0;
  std::vector<double> t{0.0}, b{a};
  for (int s = 0; s < 200 * (periods + 2); ++s) {
    mm.Advance(dt, AtRest());
    t.push_back(mm.time_s());
    b.push_back(mm.beta()[static_cast<std::size_t>(mode - 1)]);
  }
  std::vector<double> up;
  for (std::size_t i = 1; i < b.size(); ++i)
    if (b[i - 1] < 0.0 && b[i] >= 0.0) up.push_back(t[i - 1] + (t[i] - t[i - 1]) * b[i - 1] / (b[i - 1] - b[i]));
  REQUIRE(up.size() > static_cast<std::size_t>(periods));
  Oscillation out;
  const double period = (up[static_cast<std::size_t>(periods)] - up[0]) / periods;
  out.omega = 2.0 * kPi / period;
  double c = 0.0, s = 0.0, tot = 0.0;
  for (std::size_t i = 1; i < b.size(); ++i) {
    if (t[i] < up[0] || t[i] > up[static_cast<std::size_t>(periods)]) continue;
    const double ph = out.omega * (t[i] - up[0]), w = t[i] - t[i - 1];
    c += b[i] * std::cos(ph) * w, s += b[i] * std::sin(ph) * w, tot += w;
  }
  out.amplitude = 2.0 * std::hypot(c, s) / tot;
  return out;
}

// Tadjbakhsh & Keller (1960): omega = sigma (1 + w2 (k a)^2), T = tanh(k h).
double TadjbakhshKeller(double kh) {
  const double t = std::tanh(kh), t2 = t * t;
  return (9.0 / (t2 * t2) - 12.0 / t2 - 3.0 - 2.0 * t2) / 64.0;
}

}  // namespace

TEST_CASE("multimodal: linear natural frequencies of a rectangular tank", "[verification][multimodal]") {
  // physics.md: L = 1.73 m, h = 0.6 m: 3.7674, 5.8931, 7.2999 rad/s; L = 1 m, h = 0.5 m: 5.3166.
  Multimodal mm(Tank(1.73, 0.6));
  CHECK(mm.NaturalFrequency(1, kG) == Approx(3.7674).epsilon(2e-5));
  CHECK(mm.NaturalFrequency(2, kG) == Approx(5.8931).epsilon(2e-5));
  CHECK(mm.NaturalFrequency(3, kG) == Approx(7.2999).epsilon(2e-5));
  // The time integration of both models recovers them from a small free oscillation of each mode
  // (amplitude 0.1 mm: the nonlinear shift is below 1e-7).
  for (auto model : {runtime::SloshingModel::kLinear, runtime::SloshingModel::kNonlinear})
    for (int mode = 1; mode <= 3; ++mode) {
      const Oscillation osc = FreeOscillation(model, 1.73, 0.6, mode, 1e-4, 10);
      INFO("model " << static_cast<int>(model) << " mode " << mode << ": " << osc.omega);
      CHECK(osc.omega == Approx(mm.NaturalFrequency(mode, kG)).epsilon(1e-5));
    }
}

TEST_CASE("multimodal: third-order frequency shift of standing waves (Tadjbakhsh & Keller)", "[verification][multimodal]") {
  // The first mode's frequency falls with amplitude above the critical depth h/L = 0.3368 (soft
  // spring) and rises below it (hard spring): omega / sigma - 1 = w2 (k a)^2 + O(a^4). Measured at
  // k a = 0.05 and 0.1 and extrapolated (Richardson, a^4 removed); the tolerance is 2 % of w2
  // (the a^6 term left, the truncation at 8 modes; found 0.05 %, 0.10 %, 1.2 % at h/L = 1, 0.5,
  // 0.25, where the expansion itself degrades as tanh(k h) falls).
  const double breadth = 1.0;
  for (double depth : {1.0, 0.5, 0.25}) {
    const double k = kPi / breadth, sigma = Multimodal(Tank(breadth, depth)).NaturalFrequency(1, kG);
    double shift[2] = {0.0, 0.0}, ka[2] = {0.0, 0.0};
    for (int j = 0; j < 2; ++j) {
      const Oscillation osc = FreeOscillation(runtime::SloshingModel::kNonlinear, breadth, depth, 1, (j + 1) * 0.05 / k, 30);
      shift[j] = osc.omega / sigma - 1.0;
      ka[j] = k * osc.amplitude;
    }
    const double w2_a = shift[0] / (ka[0] * ka[0]), w2_b = shift[1] / (ka[1] * ka[1]);
    const double r = (ka[1] * ka[1]) / (ka[0] * ka[0]);
    const double w2 = (r * w2_a - w2_b) / (r - 1.0);
    const double exact = TadjbakhshKeller(k * depth);
    INFO("h/L = " << depth << ": w2 " << w2_a << " (ka " << ka[0] << "), " << w2_b << " (ka " << ka[1] << "), extrapolated " << w2
                  << ", Tadjbakhsh & Keller " << exact);
    CHECK(std::abs(w2 - exact) < 0.02 * std::abs(exact));
    // The linear model has no shift.
    const Oscillation lin = FreeOscillation(runtime::SloshingModel::kLinear, breadth, depth, 1, 0.1 / k, 10);
    CHECK(lin.omega == Approx(sigma).epsilon(1e-6));
  }
}

TEST_CASE("multimodal: energy is conserved in a tank at rest", "[verification][multimodal]") {
  // k a = 0.2 in the physics.md tank: strongly nonlinear (mode 2 at a third of mode 1); the
  // undamped system conserves kinetic + potential energy; RK4's error at sigma_N dt = 0.25 is
  // about 1e-6 of it per period of the highest mode.
  runtime::ModalOptions o;
  Multimodal mm(Tank(1.73, 0.6), o);
  const double a = 0.2 / (kPi / 1.73);
  mm.SetState(std::vector<double>{a, 0.0, 0.0});
  const double e0 = mm.Energy(kG);
  double worst = 0.0, beta2 = 0.0;
  for (int s = 0; s < 400; ++s) {
    mm.Advance(0.05, AtRest());
    worst = std::max(worst, std::abs(mm.Energy(kG) - e0) / e0);
    beta2 = std::max(beta2, std::abs(mm.beta()[1]));
  }
  INFO("energy drift " << worst << " over " << mm.time_s() << " s; |beta2| up to " << beta2 << " m vs beta1 " << a);
  CHECK(worst < 2e-5);
  CHECK(beta2 > 0.05 * a);  // the second-order coupling is there
  CHECK(mm.Volume() == Approx(1.73 * 0.6));
}

TEST_CASE("multimodal: linear forced sway response and loads against the closed form", "[verification][multimodal]") {
  // The tank swayed y = A cos(w t): beta_1'' + 2 xi sigma beta_1' + sigma^2 beta_1 = (4 T_1 / pi) y''
  // (the odd modes alike, (4 T_n / (n pi)) ... ), the sway force on the tank
  // F = -rho L_x (B h y'' + sum_n I_n beta_n''), I_n = -2 B^2 / (n pi)^2 for odd n (momentum).
  const double breadth = 1.73, depth = 0.6, amp = 1e-4, xi = 0.05;
  for (auto model : {runtime::SloshingModel::kLinear, runtime::SloshingModel::kNonlinear}) {
    runtime::ModalOptions o;
    o.model = model;
    o.damping_ratio = xi;
    o.rho_kg_m3 = 1000.0;
    Multimodal mm(Tank(breadth, depth), o);
    const double sigma = mm.NaturalFrequency(1, kG), w = 0.9 * sigma, dt = 2.0 * kPi / w / 100.0;
    double peak_beta = 0.0, peak_force = 0.0;
    const int steps = 100 * 60;  // damped transients fall by exp(-xi sigma t) < 1e-7 by the last 10 periods
    for (int s = 0; s < steps; ++s) {
      runtime::FrameMotion m = AtRest();
      m.acceleration_m_s2 = core::Vec3(0.0, -amp * w * w * std::cos(w * mm.time_s()), 0.0);
      if (s >= steps - 1000) {
        peak_beta = std::max(peak_beta, std::abs(mm.beta()[0]));
        peak_force = std::max(peak_force, std::abs(mm.Loads(m).force_n.y()));
      }
      mm.Advance(dt, m);
    }
    double force_c = 0.0, force_s = 0.0, beta1 = 0.0;
    for (int n = 1; n <= 15; n += 2) {
      const double sn = Multimodal(Tank(breadth, depth)).NaturalFrequency(n, kG), tn = std::tanh(n * kPi * depth / breadth);
      // beta_n = G_n amp w^2 e^{iwt} (-1), G_n = (4 T_n / (n pi)) / (sigma_n^2 - w^2 + 2 i xi sigma_n w)
      const double re = sn * sn - w * w, im = 2.0 * xi * sn * w, den = re * re + im * im;
      const double gr = 4.0 * tn / (n * kPi) * re / den, gi = -4.0 * tn / (n * kPi) * im / den;
      if (n == 1) beta1 = amp * w * w * std::hypot(gr, gi);
      if (n > o.modes) continue;
      // beta_n'' = -w^2 beta_n = amp w^4 G_n e^{iwt}
      const double in = -2.0 * breadth * breadth / ((n * kPi) * (n * kPi));
      force_c += in * amp * w * w * w * w * gr;
      force_s += in * amp * w * w * w * w * gi;
    }
    // F = -rho (B h y'' + sum I_n beta_n''), y'' = -amp w^2 e^{iwt}
    const double f = 1000.0 * std::hypot(-breadth * depth * amp * w * w + force_c, force_s);
    INFO("model " << static_cast<int>(model) << ": beta1 " << peak_beta << " vs " << beta1 << "; force " << peak_force << " vs " << f);
    CHECK(peak_beta == Approx(beta1).epsilon(2e-3));
    CHECK(peak_force == Approx(f).epsilon(5e-3));
  }
}

TEST_CASE("multimodal: the pressure loads obey the momentum theorem at large amplitude", "[verification][multimodal]") {
  // Near resonance the waves grow to k a ~ 0.3 (strongly nonlinear); the sway force from the
  // integrated pressure must still equal -rho L_x (B h y'' + d^2/dt^2 sum_n I_n beta_n) (the
  // water's horizontal momentum), the heave force rho L_x (-B h g - d^2/dt^2 (1/2) int zeta^2).
  const double breadth = 1.73, depth = 0.6, amp = 0.008;
  runtime::ModalOptions o;
  o.rho_kg_m3 = 1000.0;
  Multimodal mm(Tank(breadth, depth), o);
  const double w = mm.NaturalFrequency(1, kG), dt = 0.005;
  std::vector<double> mx, mz, fy, fz, acc;
  double peak = 0.0;
  for (int s = 0; s < 2000; ++s) {
    runtime::FrameMotion m = AtRest();
    const double a = -amp * w * w * std::cos(w * mm.time_s());
    m.acceleration_m_s2 = core::Vec3(0.0, a, 0.0);
    const runtime::SwsLoads l = mm.Loads(m);
    double first = 0.0, second = 0.0;
    for (int n = 1; n <= o.modes; ++n) {
      if (n % 2 == 1) first += -2.0 * breadth * breadth / ((n * kPi) * (n * kPi)) * mm.beta()[static_cast<std::size_t>(n - 1)];
      second += 0.25 * breadth * mm.beta()[static_cast<std::size_t>(n - 1)] * mm.beta()[static_cast<std::size_t>(n - 1)];
    }
    mx.push_back(first), mz.push_back(second), fy.push_back(l.force_n.y()), fz.push_back(l.force_n.z()), acc.push_back(a);
    peak = std::max(peak, std::abs(mm.beta()[0]));
    mm.Advance(dt, m);
  }
  double worst_y = 0.0, worst_z = 0.0, scale_y = 0.0, scale_z = 0.0;
  for (std::size_t i = 1; i + 1 < fy.size(); ++i) {
    const double ddx = (mx[i + 1] - 2.0 * mx[i] + mx[i - 1]) / (dt * dt), ddz = (mz[i + 1] - 2.0 * mz[i] + mz[i - 1]) / (dt * dt);
    const double ey = -1000.0 * (breadth * depth * acc[i] + ddx), ez = 1000.0 * (-breadth * depth * kG - ddz);
    worst_y = std::max(worst_y, std::abs(fy[i] - ey));
    worst_z = std::max(worst_z, std::abs(fz[i] - ez));
    scale_y = std::max(scale_y, std::abs(ey));
    scale_z = std::max(scale_z, std::abs(ez + 1000.0 * breadth * depth * kG));
  }
  INFO("k a up to " << peak * kPi / breadth << "; sway force error " << worst_y << " of " << scale_y << " N; heave " << worst_z << " of "
                    << scale_z << " N (dynamic part)");
  CHECK(peak * kPi / breadth > 0.2);
  // Found 0.12 % and 0.06 % (the second difference's O(dt^2) included).
  CHECK(worst_y < 0.005 * scale_y);
  CHECK(worst_z < 0.005 * scale_z);
}

TEST_CASE("multimodal: water at rest in a heeled tank loads the ship as the rigid lump", "[verification][multimodal]") {
  // Heeled 10 deg to starboard: the modes settle (damped) to the tilted plane's projection; the
  // loads are its weight at the centroid of the tilted water: F = M g_s, M = r_c x F,
  // r_c = (0, t B^2 / (12 h), -h/2 + t^2 B^2 / (24 h)) from the tank's surface centre.
  const double breadth = 4.0, depth = 2.0, phi = 10.0 * kPi / 180.0, rho = 1000.0;
  for (auto model : {runtime::SloshingModel::kNonlinear, runtime::SloshingModel::kLinear}) {
    runtime::ModalOptions o;
    o.model = model;
    o.damping_ratio = 0.3;
    o.rho_kg_m3 = rho;
    runtime::ModalTank tank = Tank(breadth, depth);
    tank.length_x_m = 3.0;
    tank.x_min_m = 5.0;
    tank.y_min_m = 1.0;
    tank.z_floor_m = 2.0;
    Multimodal mm(tank, o);
    runtime::FrameMotion m;
    m.gravity_m_s2 = core::Vec3(0.0, kG * std::sin(phi), -kG * std::cos(phi));
    for (int s = 0; s < 600; ++s) mm.Advance(0.05, m);
    const runtime::SwsLoads l = mm.Loads(m);
    const double t = std::tan(phi), mass = rho * 3.0 * breadth * depth;
    const core::Vec3 rc(6.5, 3.0 + t * breadth * breadth / (12.0 * depth), 4.0 - 0.5 * depth + t * t * breadth * breadth / (24.0 * depth));
    const core::Vec3 f = mass * m.gravity_m_s2, mo = rc.cross(f);
    INFO("model " << static_cast<int>(model) << ": force " << l.force_n.transpose() << " vs " << f.transpose() << "; moment "
                  << l.moment_nm.transpose() << " vs " << mo.transpose() << "; wall rise " << mm.Elevation(5.0) << " vs " << t * 2.0);
    CHECK((l.force_n - f).norm() < 1e-3 * f.norm());
    CHECK((l.moment_nm - mo).norm() < 2e-3 * mo.norm());
    // The starboard wall's rise: the tilted plane's t B / 2 as its cosine series to mode 7 gives
    // it (sum over odd n <= 7 of 1/n^2 against pi^2/8: 0.9496 of it).
    CHECK(mm.Elevation(5.0) == Approx(t * 2.0 * 8.0 / (kPi * kPi) * (1.0 + 1.0 / 9.0 + 1.0 / 25.0 + 1.0 / 49.0)).epsilon(1e-3));
  }
}

TEST_CASE("multimodal: bad input and a tank that dries", "[unit][multimodal]") {
  runtime::ModalOptions o;
  o.modes = 0;
  CHECK_THROWS_AS(Multimodal(Tank(1.0, 0.5), o), core::InputError);
  CHECK_THROWS_AS(Multimodal(Tank(1.0, -0.5)), core::InputError);
  o.modes = 4;
  o.damping_ratio = 1.5;
  CHECK_THROWS_AS(Multimodal(Tank(1.0, 0.5), o), core::InputError);
  Multimodal mm(Tank(1.0, 0.5));
  CHECK_THROWS_AS(mm.SetState(std::vector<double>{0.6}), core::InputError);  // below the floor at a wall
  // Swayed hard at resonance the waves reach the floor: a diagnosis, not NaNs.
  mm.SetState(std::vector<double>{});
  const double w = mm.NaturalFrequency(1, kG);
  bool stopped = false;
  std::string message;
  try {
    for (int s = 0; s < 4000; ++s) {
      runtime::FrameMotion m = AtRest();
      m.acceleration_m_s2 = core::Vec3(0.0, -0.05 * w * w * std::cos(w * mm.time_s()), 0.0);
      mm.Advance(0.01, m);
    }
  } catch (const core::NumericalError& e) {
    stopped = true;
    message = e.what();
  }
  CHECK(stopped);
  INFO(message);
  CHECK((message.find("floor") != std::string::npos || message.find("singular") != std::string::npos));
  for (double b : mm.beta()) CHECK(std::isfinite(b));
}

namespace {
// The first-harmonic amplitude of beta_1 over the last 10 periods of a tank swayed
// y = H cos(w t) from rest, damped by xi.
double SteadyAmplitude(double breadth, double depth, double h_amp, double w_ratio, double xi, double t_end) {
  runtime::ModalOptions o;
  o.damping_ratio = xi;
  Multimodal mm(Tank(breadth, depth), o);
  const double w = w_ratio * mm.NaturalFrequency(1, kG), period = 2.0 * kPi / w, dt = period / 100.0;
  const int steps = static_cast<int>(std::ceil(t_end / period)) * 100;
  double c = 0.0, s = 0.0;
  for (int i = 0; i < steps; ++i) {
    runtime::FrameMotion m = AtRest();
    m.acceleration_m_s2 = core::Vec3(0.0, -h_amp * w * w * std::cos(w * mm.time_s()), 0.0);
    mm.Advance(dt, m);
    if (i >= steps - 1000) {
      const double ph = w * mm.time_s();
      c += mm.beta()[0] * std::cos(ph), s += mm.beta()[0] * std::sin(ph);
    }
  }
  return 2.0 * std::hypot(c, s) / 1000.0;
}

// The third-order steady state (Moiseev's ordering, Faltinsen et al. 2000 section 6): the
// amplitude A of |sigma^2 - w^2 + 2 sigma^2 w2 (k A)^2 + 2 i xi sigma w| A = (4 T_1 / pi) H w^2,
// w2 Tadjbakhsh & Keller's; with w2 = 0 the linear response. Solved by bisection on the branch
// that continues the linear one.
double ThirdOrderAmplitude(double breadth, double depth, double h_amp, double w_ratio, double xi, bool nonlinear) {
  const double k = kPi / breadth, t1 = std::tanh(k * depth), sigma = std::sqrt(kG * k * t1), w = w_ratio * sigma;
  const double w2 = nonlinear ? TadjbakhshKeller(k * depth) : 0.0, p = 4.0 * t1 / kPi * h_amp * w * w;
  auto residual = [&](double a) {
    const double re = sigma * sigma - w * w + 2.0 * sigma * sigma * w2 * k * k * a * a, im = 2.0 * xi * sigma * w;
    return std::hypot(re, im) * a - p;
  };
  double lo = 0.0, hi = p / (2.0 * xi * sigma * w);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

TEST_CASE("multimodal: forced steady state against the third-order theory", "[verification][multimodal]") {
  // Off resonance, where the steady state is unique, the first mode's steady amplitude follows
  // the third-order amplitude equation the paper's modal system reduces to: in deep water
  // (h/L = 1, soft spring) swayed above resonance at k A ~ 0.15, and in the Faltinsen et al.
  // (2000) tank (L = 1.73 m, h = 0.6 m, just above the critical depth: nearly linear at third
  // order) with the paper's surge amplitude 0.032 m below resonance. Deep water: within 2 % of the
  // third-order amplitude (found 1.35 % at k A = 0.17, the next order's size) and at least 4 times
  // closer to it than to the linear one (8 % away). The paper's tank: within 4 % (found 3.1 %
  // below it): that forcing is far outside Moiseev's ordering (H k = 0.06 against (k A)^3 =
  // 0.003) and 2 w is near the second mode (sigma_2 = 1.56 sigma_1), so terms beyond the third
  // order show; the comparison with the paper's measured records needs its figures, which are
  // not in ../shared/reference.
  {
    const double b = 1.0, h = 1.0, hh = 0.004, r = 1.04, xi = 0.02;
    const double sim = SteadyAmplitude(b, h, hh, r, xi, 90.0);
    const double third = ThirdOrderAmplitude(b, h, hh, r, xi, true), lin = ThirdOrderAmplitude(b, h, hh, r, xi, false);
    INFO("deep: k A " << sim * kPi / b << "; simulated " << sim << " m, third order " << third << ", linear " << lin);
    CHECK(sim == Approx(third).epsilon(0.02));
    CHECK(std::abs(sim - third) < 0.25 * std::abs(lin - third));
  }
  {
    const double b = 1.73, h = 0.6, hh = 0.032, r = 0.85, xi = 0.02;
    const double sim = SteadyAmplitude(b, h, hh, r, xi, 120.0);
    const double third = ThirdOrderAmplitude(b, h, hh, r, xi, true), lin = ThirdOrderAmplitude(b, h, hh, r, xi, false);
    INFO("Faltinsen et al. tank: k A " << sim * kPi / b << "; simulated " << sim << " m, third order " << third << ", linear " << lin);
    CHECK(sim == Approx(third).epsilon(0.04));
  }
}
