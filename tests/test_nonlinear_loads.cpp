// Incident waves (runtime/waves.h) and the nonlinear Froude-Krylov and hydrostatic loads
// (runtime/hull_loads.h): against the exact hydrostatics of meshtool, the closed-form linear
// Froude-Krylov force on a box, the dispersion relation and the spectrum's moments.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "breach/core/error.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/hydrostatics.h"
#include "breach/runtime/hull_loads.h"
#include "breach/runtime/waves.h"

using namespace breach;
using core::Vec3;
using runtime::Sea;

namespace {

constexpr double kRho = 1025.0, kG = 9.80665;

// A box L x B x D with its keel at z = 0, centred on x = y = 0.
core::Mesh Box(double l, double b, double d, int nx, int ny, int nz) {
  return meshtool::GenerateBox(Vec3(-l / 2, -b / 2, 0.0), Vec3(l / 2, b / 2, d), nx, ny, nz);
}

// The ship frame placed with its origin (the keel's centre) at the earth height -draft, heeled and
// trimmed about it: meshtool's floating position z_m = draft at the same attitude.
core::RigidTransform Placed(double draft, double heel, double trim = 0.0) {
  core::RigidTransform t;
  t.rotation = core::RotationFromAttitude(heel, trim, 0.0);
  t.translation = Vec3(0.0, 0.0, -draft);
  return t;
}

}  // namespace

TEST_CASE("Waves: the phase cosine the loads use is std::cos to 2 ulp of 1", "[unit][runtime]") {
  // 2e5 arguments spread over |x| < 1.6e6 (log-uniform from 1e-3) and the quadrant edges near
  // multiples of pi/4, against the correctly rounded std::cos; beyond 1.6e6 it is std::cos.
  double worst = 0.0;
  std::uint64_t state = 12345;
  auto next = [&]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < 200000; ++i) {
    const double x = (i % 2 ? -1.0 : 1.0) * std::pow(10.0, -3.0 + 9.2 * next());
    if (std::abs(x) >= 1.6e6) continue;
    worst = std::max(worst, std::abs(runtime::detail::PhaseCos(x) - std::cos(x)));
  }
  for (int k = -4000; k <= 4000; ++k)
    for (double d : {-1e-9, 0.0, 1e-9}) {
      const double x = k * std::numbers::pi / 4.0 + d;
      worst = std::max(worst, std::abs(runtime::detail::PhaseCos(x) - std::cos(x)));
    }
  INFO("largest difference " << worst);
  CHECK(worst <= 2.0 * std::numeric_limits<double>::epsilon());
  CHECK(runtime::detail::PhaseCos(3e7) == std::cos(3e7));
}

TEST_CASE("Waves: the dispersion relation, Wheeler stretching and the spectrum's moments", "[verification][runtime]") {
  // Finite depth: omega^2 = g k tanh(k h) to round-off; deep water k = omega^2 / g.
  for (double w : {0.2, 0.5, 1.0, 2.0}) {
    for (double h : {5.0, 30.0, 300.0}) {
      const double k = runtime::Wavenumber(w, h, kG);
      CHECK(std::abs(kG * k * std::tanh(k * h) - w * w) <= 1e-13 * w * w);
    }
    CHECK(runtime::Wavenumber(w, std::nullopt, kG) == Approx(w * w / kG).epsilon(1e-15));
  }
  // The pressure vanishes on the surface (crest and trough), is hydrostatic plus the linear
  // dynamic part below, and tends to the linear pressure as the amplitude shrinks.
  const Sea sea = Sea::Regular(2.0, 9.0, 0.5, std::nullopt, kRho, kG);
  for (double t : {0.0, 1.3, 4.5}) {
    const double eta = sea.Elevation(3.0, -2.0, t);
    CHECK(std::abs(sea.Pressure(3.0, -2.0, eta - 1e-12, t, eta)) < 1e-6);
    CHECK(sea.Pressure(3.0, -2.0, eta + 0.1, t, eta) == 0.0);
    CHECK(sea.PressureAt(3.0, -2.0, eta - 1.5, t) == Approx(sea.Pressure(3.0, -2.0, eta - 1.5, t, eta)).epsilon(1e-14));
  }
  const Sea tiny = Sea::Regular(1e-4, 9.0, 0.5, 40.0, kRho, kG);
  const double z = -3.0, t = 2.0;
  const double p = tiny.Pressure(1.0, 2.0, z, t, tiny.Elevation(1.0, 2.0, t)) + kRho * kG * z;
  CHECK(p == Approx(tiny.LinearDynamicPressure(1.0, 2.0, z, t)).epsilon(1e-4));

  // JONSWAP and Pierson-Moskowitz: the density integrates to hs^2 / 16 (Simpson on a fine grid),
  // peaks at omega_p, and a seeded sea carries that energy in its components (99.5 % or more
  // of it lies in the band the components cover).
  for (double gamma : {1.0, 3.3, 7.0}) {
    runtime::Spectrum s;
    s.kind = gamma == 1.0 ? runtime::SpectrumKind::kPiersonMoskowitz : runtime::SpectrumKind::kJonswap;
    s.hs_m = 4.0;
    s.tp_s = 10.0;
    s.gamma = gamma;
    const double wp = 2.0 * std::numbers::pi / s.tp_s;
    double m0 = 0.0;
    const int n = 2000000;
    const double hi = 200.0 * wp, dw = hi / n;  // the tail beyond holds 1e-9 of m0
    for (int i = 1; i < n; ++i) m0 += s.Density(i * dw) * dw * (i % 2 ? 4.0 : 2.0) / 3.0;
    CHECK(m0 == Approx(s.m0()).epsilon(1e-6));
    CHECK(s.Density(wp) > s.Density(0.98 * wp));
    CHECK(s.Density(wp) > s.Density(1.02 * wp));
    const Sea irregular = Sea::Irregular(s, 1.5, 1800.0, 7, std::nullopt, kRho, kG);
    // n from the duration: 2 pi / d omega >= twice the record.
    const double band = 3.5 * wp;
    REQUIRE(irregular.components().size() >= static_cast<std::size_t>(band * 1800.0 / std::numbers::pi));
    double e = 0.0;
    for (const auto& c : irregular.components()) e += c.amplitude_m * c.amplitude_m / 2.0;
    CHECK(e / s.m0() > 0.990);
    CHECK(e / s.m0() < 1.005);
    // The same seed gives the same sea; another seed another one.
    const Sea again = Sea::Irregular(s, 1.5, 1800.0, 7, std::nullopt, kRho, kG);
    CHECK(again.Elevation(10.0, 5.0, 333.0) == irregular.Elevation(10.0, 5.0, 333.0));
    const Sea other = Sea::Irregular(s, 1.5, 1800.0, 8, std::nullopt, kRho, kG);
    CHECK(other.Elevation(10.0, 5.0, 333.0) != irregular.Elevation(10.0, 5.0, 333.0));
  }
  // Bad input: a clear message.
  runtime::Spectrum bad;
  bad.hs_m = -1.0;
  bad.tp_s = 8.0;
  CHECK_THROWS_WITH(bad.Validate(), Catch::Contains("hs_m > 0"));
  CHECK_THROWS_WITH(Sea::Regular(1.0, 0.0, 0.0, std::nullopt, kRho, kG), Catch::Contains("period_s > 0"));
}

TEST_CASE("Nonlinear loads: in calm water the pressure integral is meshtool's exact buoyancy at any heel and trim",
          "[verification][runtime]") {
  const core::Mesh hull = Box(20.0, 8.0, 6.0, 10, 4, 3);
  const runtime::HullPressure loads(hull);
  const Sea calm = Sea::Regular(0.0, 10.0, 0.0, std::nullopt, kRho, kG);
  const Vec3 ref(1.0, 0.5, 2.0);
  for (double heel_deg : {0.0, 7.0, 35.0, 120.0}) {
    for (double trim_deg : {0.0, 3.0}) {
      const double heel = heel_deg * std::numbers::pi / 180.0, trim = trim_deg * std::numbers::pi / 180.0;
      const auto pose = Placed(2.5, heel, trim);
      // meshtool at the same position: the waterplane z_m above the ship origin along the
      // vertical is 2.5 (the origin sits 2.5 below the calm surface).
      meshtool::FloatingPosition p;
      p.z_m = 2.5;
      p.heel_rad = heel;
      p.trim_rad = trim;
      meshtool::HydrostaticsOptions o;
      o.rho_kg_m3 = kRho;
      o.g_m_s2 = kG;
      const auto h = meshtool::ComputeHydrostatics(hull, p, o);
      const auto f = loads.Evaluate(calm, 0.0, pose, ref);
      const double buoyancy = kRho * kG * h.volume_m3;
      CHECK(f.force_n.z() == Approx(buoyancy).epsilon(1e-12));
      CHECK(std::abs(f.force_n.x()) <= 1e-9 * buoyancy);
      CHECK(std::abs(f.force_n.y()) <= 1e-9 * buoyancy);
      // The moment about the reference point is the buoyancy's at B.
      const Vec3 arm = pose.Apply(h.centre_of_buoyancy_m) - pose.Apply(ref);
      const Vec3 expected = arm.cross(Vec3(0.0, 0.0, buoyancy));
      CHECK((f.moment_nm - expected).norm() <= 1e-9 * buoyancy * 20.0);
    }
  }
}

TEST_CASE("Nonlinear loads: a small regular wave on a box gives the closed-form linear Froude-Krylov force", "[verification][runtime]") {
  // Box L x B x T = 20 x 10 x 5 m upright at its draft (the keel 5 m down, deck 3 m above), beam
  // sea (waves towards +y) at omega = 1.25 rad/s (k = 0.159 1/m, 39.5 m long). The dynamic part
  // (total minus calm) against the exact integral of rho g a e^{kz} cos(wt - ky) over the wetted
  // faces. Two errors add: the quadrature's (the pressure linear between vertices: second order
  // in the panel size, (k h)^2 / 8 = 3e-3 on 1 m panels) and the nonlinear part, O(a k) = 1.6e-3
  // at 0.01 m. At a = 1e-4 m only the first is left: it falls 4x per halving of the panels
  // (asserted order 2); on 0.25 m panels the rest is the nonlinear part, which halves with the
  // amplitude.
  const double l = 20.0, b = 10.0, tdraft = 5.0, w = 1.25;
  const double k = w * w / kG;
  const double iz = -1.0 / (k * k) + std::exp(-k * tdraft) * (tdraft / k + 1.0 / (k * k));  // int_{-T}^0 z e^{kz} dz
  const double s = std::sin(k * b / 2.0), c = std::cos(k * b / 2.0);
  auto exact = [&](double a, double t) {
    const double fy = -2.0 * kRho * kG * a * l * (1.0 - std::exp(-k * tdraft)) / k * std::sin(w * t) * s;
    const double fz = kRho * kG * a * l * std::exp(-k * tdraft) * (2.0 / k) * s * std::cos(w * t);
    const double mx = kRho * kG * a * l * iz * 2.0 * std::sin(w * t) * s +
                      kRho * kG * a * l * std::exp(-k * tdraft) * 2.0 * std::sin(w * t) * (s / (k * k) - (b / 2.0) * c / k);
    return Vec3(fy, fz, mx);
  };
  const core::Mesh hull = Box(l, b, 8.0, 20, 10, 16);
  const auto pose = Placed(tdraft, 0.0);
  const Vec3 ref(0.0, 0.0, tdraft);  // the calm waterplane's point above the keel centre: the earth origin
  const Sea calm = Sea::Regular(0.0, 10.0, 0.0, std::nullopt, kRho, kG);
  auto worst_error = [&](const runtime::HullPressure& loads, double a) {
    const auto still = loads.Evaluate(calm, 0.0, pose, ref);
    const Sea sea = Sea::Regular(a, 2.0 * std::numbers::pi / w, std::numbers::pi / 2.0, std::nullopt, kRho, kG);
    const Vec3 scale = exact(a, std::numbers::pi / (2.0 * w)).cwiseAbs().cwiseMax(exact(a, 0.0).cwiseAbs());
    double worst = 0.0;
    for (double t : {0.0, 0.7, 1.9, 3.1, 4.4}) {
      const auto f = loads.Evaluate(sea, t, pose, ref);
      const Vec3 ours(f.force_n.y() - still.force_n.y(), f.force_n.z() - still.force_n.z(), f.moment_nm.x() - still.moment_nm.x());
      const Vec3 ref_value = exact(a, t);
      for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(ours[i] - ref_value[i]) / scale[i]);
      CHECK(std::abs(f.force_n.x() - still.force_n.x()) <= 1e-6 * scale[1]);
    }
    return worst;
  };
  const runtime::HullPressure coarse(hull), medium(hull, 1), fine(hull, 2);
  const double e0 = worst_error(coarse, 1e-4), e1 = worst_error(medium, 1e-4), e2 = worst_error(fine, 1e-4);
  INFO("quadrature error at a = 1e-4 m on 1, 0.5, 0.25 m panels: " << e0 << ", " << e1 << ", " << e2);
  CHECK(e0 < 0.005);
  CHECK(std::log2(e0 / e1) == Approx(2.0).margin(0.2));
  CHECK(std::log2(e1 / e2) == Approx(2.0).margin(0.2));
  const double n1 = worst_error(fine, 0.01), n2 = worst_error(fine, 0.005);
  INFO("on 0.25 m panels: a = 0.01 m " << n1 << ", a = 0.005 m " << n2);
  CHECK(worst_error(coarse, 0.01) < 0.006);
  CHECK(n1 < 0.003);
  CHECK(n1 / n2 == Approx(2.0).epsilon(0.15));
}

TEST_CASE("Nonlinear loads: a long wave's crest over the deck is the hydrostatics of the raised level", "[verification][runtime]") {
  // A box (deck 0.5 m above the calm surface) heeled 5 deg in a 1 m wave 62 km long (T = 200 s):
  // over the 10 m beam the surface is level within 0.3 mm and the dynamic pressure is the
  // hydrostatic one of the raised level within k z = 5e-4. So the loads at any time are meshtool's
  // hydrostatics at the draft T + eta(t), the deck awash at the crest included.
  const core::Mesh hull = Box(20.0, 10.0, 5.5, 10, 5, 5);
  const runtime::HullPressure loads(hull, 1);
  const double period = 200.0, a = 1.0, heel = 5.0 * std::numbers::pi / 180.0;
  const Sea sea = Sea::Regular(a, period, std::numbers::pi / 2.0, std::nullopt, kRho, kG);
  const auto pose = Placed(5.0, heel);
  meshtool::HydrostaticsOptions o;
  o.rho_kg_m3 = kRho;
  o.g_m_s2 = kG;
  for (double phase : {0.0, 0.8, 1.6, 2.4, 3.2}) {
    const double t = phase / (2.0 * std::numbers::pi / period);
    const double eta = sea.Elevation(0.0, 0.0, t);
    meshtool::FloatingPosition p;
    p.z_m = 5.0 + eta;
    p.heel_rad = heel;
    const auto h = meshtool::ComputeHydrostatics(hull, p, o);
    const auto f = loads.Evaluate(sea, t, pose, Vec3(0, 0, 5.0));
    INFO("eta " << eta << " m");
    CHECK(f.force_n.z() == Approx(kRho * kG * h.volume_m3).epsilon(1e-3));
  }
  CHECK_THROWS_AS(runtime::HullPressure(core::Mesh{}), core::InputError);
}
