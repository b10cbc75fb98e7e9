// BEM, Rankine part: exact panel integrals against quadrature, the sphere's added mass in infinite
// fluid (closed form, convergence order), and the floating hemisphere's frequency limits against
// WAMIT (../shared/reference/bem/wamit-hemisphere-R5-h50/sphere.out, copied figures below).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "breach/bem/green_deep.h"
#include "breach/bem/limits.h"
#include "breach/bem/rankine.h"
#include "breach/bem/symmetry.h"
#include "breach/core/units.h"
#include "breach/meshtool/generate.h"
#include "support/convergence.h"

using namespace breach;
using core::Vec3;

namespace {

// Gauss-Legendre, 8 points on [0, 1].
constexpr double kGx[8] = {0.019855071751231856, 0.10166676129318664, 0.2372337950418355, 0.4082826787521751,
                           0.5917173212478249,   0.7627662049581645,  0.8983332387068134, 0.9801449282487681};
constexpr double kGw[8] = {0.05061426814518813, 0.11119051722668724, 0.15685332293894363, 0.18134189168918100,
                           0.18134189168918100, 0.15685332293894363, 0.11119051722668724, 0.05061426814518813};

// Integral of 1/r and its gradient over the unit square in z = 0, by 8x8 Gauss on 40x40 cells.
bem::SourceInfluence Quadrature(const Vec3& x) {
  bem::SourceInfluence q;
  const int cells = 40;
  for (int ci = 0; ci < cells; ++ci)
    for (int cj = 0; cj < cells; ++cj)
      for (int a = 0; a < 8; ++a)
        for (int b = 0; b < 8; ++b) {
          const Vec3 y((ci + kGx[a]) / cells, (cj + kGx[b]) / cells, 0.0);
          const double w = kGw[a] * kGw[b] / (cells * cells);
          const Vec3 d = x - y;
          const double r = d.norm();
          q.s += w / r;
          q.grad -= w * d / (r * r * r);
          q.omega += w * d.z() / (r * r * r);
        }
  return q;
}

}  // namespace

TEST_CASE("Rankine panel integrals are exact (against Gauss quadrature)", "[verification][bem]") {
  const Vec3 c[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const auto panel = bem::MakePanel(c, 4);
  for (const Vec3& x : {Vec3(0.5, 0.5, 1.0), Vec3(0.3, 0.2, 0.1), Vec3(2.0, 0.5, 0.3), Vec3(0.5, 0.5, -0.2), Vec3(1.5, 1.5, 0.0),
                        Vec3(-0.3, 0.4, 0.25)}) {
    INFO("x = " << x.transpose());
    const auto e = bem::SourceIntegral(panel, x, 1e30);
    const auto q = Quadrature(x);
    CHECK(std::abs(e.s - q.s) < 1e-8 * std::abs(q.s));
    CHECK((e.grad - q.grad).norm() < 1e-7 * q.grad.norm());
    CHECK(std::abs(e.omega - q.omega) < 1e-7 * std::max(1.0, std::abs(q.omega)));
  }
  // On the panel itself: the principal value (no normal component) and a finite potential.
  const auto self = bem::SourceIntegral(panel, {0.5, 0.5, 0.0}, 1e30);
  CHECK(std::abs(self.grad.z()) < 1e-12);
  CHECK(self.s == Approx(4.0 * std::log(1.0 + std::sqrt(2.0))).epsilon(1e-12));  // closed form for the unit square centre
  // Far field (monopole) beyond 4 diameters: within 0.5 %.
  const Vec3 far(0.5 + 4.0 * std::sqrt(2.0), 0.5, 0.3);
  CHECK(std::abs(bem::SourceIntegral(panel, far).s - bem::SourceIntegral(panel, far, 1e30).s) < 5e-3 * bem::SourceIntegral(panel, far, 1e30).s);
}

TEST_CASE("Sphere in infinite fluid: added mass rho 2/3 pi R^3, second-order convergence", "[verification][bem]") {
  const double exact = 2.0 / 3.0 * core::kPi;  // rho = 1, R = 1
  std::vector<double> e11, e33;
  for (int n : {8, 16, 32}) {
    bem::BemOptions o;
    o.rho_kg_m3 = 1.0;
    const auto a = bem::AddedMassLimit(meshtool::GenerateSphere(1.0, Vec3::Zero(), n, 2 * n), bem::FrequencyLimit::kInfiniteFluid, o);
    e11.push_back(std::abs(a(0, 0) - exact) / exact);
    e33.push_back(std::abs(a(2, 2) - exact) / exact);
    CHECK(std::abs(a(3, 3)) < 1e-3 * exact);  // a sphere rotating about its centre moves no fluid
  }
  for (std::size_t i = 0; i + 1 < e33.size(); ++i) {
    CHECK(test::ObservedOrder(e11[i], e11[i + 1]) > 1.8);
    CHECK(test::ObservedOrder(e33[i], e33[i + 1]) > 1.8);
  }
  CHECK(e33.back() < 3e-3);
}

TEST_CASE("Floating hemisphere R = 5: added mass at zero and infinite frequency against WAMIT", "[regression][bem]") {
  // WAMIT v6.415, sphere.out: A / rho (L = 1) about the body origin 2 m below the waterline
  // centre (ZBODY = -2), in 50 m depth. Zero frequency (period infinite) and infinite frequency
  // (period zero). A33 at zero frequency depends on the depth: it grows without bound as omega -> 0
  // in finite depth (WAMIT's own 225-234 for T = 40-60 s); its value at omega = 0 is the limit
  // without the divergent -(2/h) ln(k0 h) (bem/limits.h), compared in 50 m only.
  const double w0_11 = 130.9275, w0_15 = 261.8457, w0_55 = 523.6732;
  const double wi_11 = 71.70190, wi_33 = 130.9120, wi_15 = 143.3758, wi_55 = 286.6959;
  const auto hull = meshtool::GenerateHemisphere(5.0, 24, 96, false);
  auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  for (double depth : {50.0, std::numeric_limits<double>::infinity()}) {
    INFO("depth " << depth);
    bem::BemOptions o;
    o.rho_kg_m3 = 1.0;
    o.reference_point_m = {0, 0, -2};
    o.depth_m = depth;
    const auto a0 = bem::AddedMassLimit(hull, bem::FrequencyLimit::kZero, o);
    const auto ai = bem::AddedMassLimit(hull, bem::FrequencyLimit::kInfinite, o);
    CHECK(rel(a0(0, 0), w0_11) < 0.02);
    CHECK(rel(std::abs(a0(0, 4)), w0_15) < 0.02);
    CHECK(rel(a0(4, 4), w0_55) < 0.02);
    CHECK(rel(ai(0, 0), wi_11) < 0.02);
    CHECK(rel(ai(2, 2), wi_33) < 0.02);
    CHECK(rel(std::abs(ai(0, 4)), wi_15) < 0.02);
    CHECK(rel(ai(4, 4), wi_55) < 0.02);
    if (std::isfinite(depth)) {
      // In 50 m the bottom images bring A33(inf) to WAMIT's within 0.02 % (deep water: 0.08 %).
      CHECK(rel(ai(2, 2), wi_33) < 0.0003);
      CHECK(rel(a0(2, 2), 201.6527) < 0.02);  // observed 1.1 %
    }
  }
}

TEST_CASE("Frequency limits by planes of symmetry equal the full solve", "[verification][bem]") {
  // Two planes (hemisphere, reference point off both), one plane (the hemisphere shifted along x:
  // y = 0 only), in deep and finite depth, the three limits: every coefficient equal to the full
  // solve's to 1e-10 of the largest.
  const auto centred = meshtool::GenerateHemisphere(5.0, 8, 32, false);
  core::Mesh shifted = centred;
  for (auto& v : shifted.vertices) v.x() += 3.0;
  for (const core::Mesh* hull : {&centred, static_cast<const core::Mesh*>(&shifted)})
    for (double depth : {30.0, std::numeric_limits<double>::infinity()})
      for (auto limit : {bem::FrequencyLimit::kZero, bem::FrequencyLimit::kInfinite, bem::FrequencyLimit::kInfiniteFluid}) {
        INFO("shifted " << (hull == &shifted) << " depth " << depth << " limit " << static_cast<int>(limit));
        bem::BemOptions o;
        o.rho_kg_m3 = 1.0;
        o.reference_point_m = {0.7, -0.4, -2.0};
        o.depth_m = depth;
        const bem::SymmetryPlanes planes = bem::DetectSymmetry(*hull, core::Mesh{}, o);
        const auto split = bem::AddedMassLimit(*hull, limit, o, planes);
        CHECK(planes.Name() == (hull == &centred ? "x = 0, y = 0" : "y = 0"));
        o.use_symmetry = false;
        const auto full = bem::AddedMassLimit(*hull, limit, o);
        CHECK((split - full).cwiseAbs().maxCoeff() < 1e-10 * full.cwiseAbs().maxCoeff());
      }
}

namespace {

// Direct quadrature of the defining integral of the deep-water wave function:
// order 0: F = PV integral of e^{tv} J0(ta) / (t - 1); order 1: dF/da = -PV integral of
// t e^{tv} J1(ta) / (t - 1). The pole is subtracted on [0, 2]; the tail runs until e^{tv} < e^-40.
double WaveIntegralByQuadrature(double a, double v, int order) {
  auto f = [&](double t) {
    return order == 0 ? std::exp(t * v) * std::cyl_bessel_j(0.0, t * a) : -t * std::exp(t * v) * std::cyl_bessel_j(1.0, t * a);
  };
  const double f1 = f(1.0), h = std::min(0.05, 0.5 / a);
  double s = 0.0;
  for (double x = 0; x < 2 - 1e-12; x += h)
    for (int k = 0; k < 8; ++k) {
      const double t = x + kGx[k] * h;
      s += kGw[k] * h * (f(t) - f1) / (t - 1);
    }
  for (double x = 2; x < 2 + 40.0 / std::abs(v); x += h)
    for (int k = 0; k < 8; ++k) {
      const double t = x + kGx[k] * h;
      s += kGw[k] * h * f(t) / (t - 1);
    }
  return s;
}

}  // namespace

TEST_CASE("Deep-water Green function: wave term against quadrature of its defining integral", "[verification][bem]") {

  double worst = 0.0;
  for (double a : {0.01, 0.1, 1.0, 3.0, 10.0, 100.0})
    for (double v : {-0.05, -0.3, -1.0, -5.0, -20.0, -50.0}) {
      const auto g = bem::DeepWaveFunction(a, v);
      const double f = WaveIntegralByQuadrature(a, v, 0), fa = WaveIntegralByQuadrature(a, v, 1);
      INFO("a = " << a << ", v = " << v);
      CHECK(std::abs(g.f - f) <= 1e-6 * std::abs(f));
      CHECK(std::abs(g.df_da - fa) <= 1e-6 * std::abs(fa));
      worst = std::max(worst, std::abs(g.f - f) / std::abs(f));
    }
  CHECK(worst < 1e-9);  // observed: 2.4e-13
  // Dimensional wave part: radiation term and derivative identities.
  const double k = 0.4, r = 3.0, v = -1.5;
  const auto w = bem::InfiniteDepthWavePart(k, r, v);
  CHECK(w.w.imag() == Approx(-2.0 * core::kPi * k * std::exp(k * v) * std::cyl_bessel_j(0.0, k * r)));
  const double dr = 1e-5;
  const auto wp = bem::InfiniteDepthWavePart(k, r + dr, v), wm = bem::InfiniteDepthWavePart(k, r - dr, v);
  CHECK(std::abs((wp.w - wm.w) / (2 * dr) - w.dw_dr) < 1e-7 * std::abs(w.dw_dr));
  const auto vp = bem::InfiniteDepthWavePart(k, r, v + dr), vm = bem::InfiniteDepthWavePart(k, r, v - dr);
  CHECK(std::abs((vp.w - vm.w) / (2 * dr) - w.dw_dv) < 1e-7 * std::abs(w.dw_dv));
  // E1 against tabulated values (Abramowitz & Stegun table 5.6 / 5.1): E1(1) = 0.219383934395520.
  CHECK(bem::ExpIntE1({1.0, 0.0}).real() == Approx(0.219383934395520).epsilon(1e-13));
}
