// Piston mode of a moonpool: a rectangular moonpool b x l through a box barge of draft h in deep
// water, the interior elevation RAO's peak (the barge held fixed in waves) against Molin's formula
// (J. Fluid Mech. 430, 2001; ../shared/reference/physics.md)
//   w0^2 = g / (h + b f(b / l)),  f(r) = (1/pi) [asinh(1/r) + asinh(r)/r + r/3 + (1 - (1 + r^2)^(3/2)) / (3 r^2)],
// derived for a moonpool in a hull of infinite extent: the barge here is 6 moonpool breadths wide.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>
#include <map>
#include <tuple>

#include "breach/bem/solver.h"
#include "breach/core/units.h"

using namespace breach;
using core::Vec3;

namespace {

double MolinF(double r) {
  return (std::asinh(1.0 / r) + std::asinh(r) / r + r / 3.0 + (1.0 - std::pow(1.0 + r * r, 1.5)) / (3.0 * r * r)) / core::kPi;
}

// The wetted surface of a box barge L x B, draft T, with a moonpool l x b (along x, y) at its
// centre: quads of size `h` (dividing the half-dimensions), normals into the water.
core::Mesh MoonpoolBarge(double L, double B, double T, double l, double b, double h) {
  core::Mesh m;
  std::map<std::tuple<long, long, long>, std::int32_t> index;
  auto vertex = [&](const Vec3& x) {
    const auto key = std::make_tuple(std::lround(x.x() * 1e6), std::lround(x.y() * 1e6), std::lround(x.z() * 1e6));
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    m.vertices.push_back(x);
    return index[key] = static_cast<std::int32_t>(m.vertices.size() - 1);
  };
  // A quad with corners a, a + u, a + u + v, a + v, turned so that its normal is along `out`.
  auto quad = [&](const Vec3& a, const Vec3& u, const Vec3& v, const Vec3& out) {
    std::int32_t c[4] = {vertex(a), vertex(a + u), vertex(a + u + v), vertex(a + v)};
    if (u.cross(v).dot(out) < 0.0) std::swap(c[1], c[3]);
    m.panels.push_back(core::Panel::Quad(c[0], c[1], c[2], c[3]));
  };
  auto count = [&](double len) { return static_cast<int>(std::lround(len / h)); };
  // Bottom, less the moonpool.
  const int nx = count(L), ny = count(B), nz = count(T);
  const double dx = L / nx, dy = B / ny, dz = T / nz;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double x = -0.5 * L + i * dx, y = -0.5 * B + j * dy;
      if (x + 0.5 * dx > -0.5 * l && x + 0.5 * dx < 0.5 * l && y + 0.5 * dy > -0.5 * b && y + 0.5 * dy < 0.5 * b) continue;
      quad({x, y, -T}, {dx, 0, 0}, {0, dy, 0}, {0, 0, -1});
    }
  for (int k = 0; k < nz; ++k) {
    const double z = -T + k * dz;
    for (int i = 0; i < nx; ++i) {
      quad({-0.5 * L + i * dx, -0.5 * B, z}, {dx, 0, 0}, {0, 0, dz}, {0, -1, 0});
      quad({-0.5 * L + i * dx, 0.5 * B, z}, {dx, 0, 0}, {0, 0, dz}, {0, 1, 0});
    }
    for (int j = 0; j < ny; ++j) {
      quad({-0.5 * L, -0.5 * B + j * dy, z}, {0, dy, 0}, {0, 0, dz}, {-1, 0, 0});
      quad({0.5 * L, -0.5 * B + j * dy, z}, {0, dy, 0}, {0, 0, dz}, {1, 0, 0});
    }
    // The moonpool's walls face its axis.
    const int mx = count(l), my = count(b);
    for (int i = 0; i < mx; ++i) {
      quad({-0.5 * l + i * l / mx, -0.5 * b, z}, {l / mx, 0, 0}, {0, 0, dz}, {0, 1, 0});
      quad({-0.5 * l + i * l / mx, 0.5 * b, z}, {l / mx, 0, 0}, {0, 0, dz}, {0, -1, 0});
    }
    for (int j = 0; j < my; ++j) {
      quad({-0.5 * l, -0.5 * b + j * b / my, z}, {0, b / my, 0}, {0, 0, dz}, {1, 0, 0});
      quad({0.5 * l, -0.5 * b + j * b / my, z}, {0, b / my, 0}, {0, 0, dz}, {-1, 0, 0});
    }
  }
  return m;
}

// The interior elevation |eta| / A at the moonpool's centre (barge fixed, head waves).
double Eta(const bem::BemSolver& solver, double w) {
  const auto r = solver.Solve(w);
  const auto f = solver.Field(r, {Vec3(0, 0, 0)});
  return std::abs(w / 9.80665 * (f.incident(0, 0) + f.scattered(0, 0)));
}

// The piston frequency: near a resonance |eta|^2 ~ C / ((w - wp)^2 + gamma^2), so 1 / |eta|^2 is
// a parabola in w whose vertex is wp, however narrow the peak: the parabola through the largest
// sample and its two neighbours on a grid of `step` (moved until the largest is inside).
double PistonPeak(const bem::BemSolver& solver, double guess, double step) {
  std::map<int, double> eta;
  auto at = [&](int k) {
    auto it = eta.find(k);
    return it != eta.end() ? it->second : eta[k] = Eta(solver, guess + k * step);
  };
  int best = 0;
  for (int moves = 0; moves < 20; ++moves) {
    if (at(best - 1) > at(best)) --best;
    else if (at(best + 1) > at(best)) ++best;
    else break;
  }
  const double y0 = 1.0 / std::pow(at(best - 1), 2), y1 = 1.0 / std::pow(at(best), 2), y2 = 1.0 / std::pow(at(best + 1), 2);
  return guess + step * (best + 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2));
}

// The largest |eta| of a scan of n + 1 frequencies over [lo, hi]: where the search starts.
double Scan(const bem::BemSolver& solver, double lo, double hi, int n) {
  double best = lo, best_eta = -1.0;
  for (int i = 0; i <= n; ++i) {
    const double w = lo + (hi - lo) * i / n, e = Eta(solver, w);
    if (e > best_eta) {
      best_eta = e;
      best = w;
    }
  }
  return best;
}

}  // namespace

TEST_CASE("Moonpool piston mode: the interior elevation peak within 3 % of Molin's formula, two aspect ratios, converging", "[verification][bem]") {
  // b = 10 m, draft 10 m, barge 60 x 60 m (so the first irregular frequency, about 1.07 rad/s,
  // stays above the scan). The formula's outer flow is that of a hull of infinite extent; the
  // barge is 6 breadths wide. Measured, b/l = 1 (Molin 0.81589 rad/s): 0.82291, 0.82603, 0.82801
  // rad/s at 2.5, 1.25, 0.625 m panels (+0.86, +1.24, +1.49 %): differences 3.12e-3, 1.99e-3,
  // observed order 0.65, the 2/3 of the flow round the moonpool's square lower edges (the
  // potential goes as r^(2/3) there); extrapolated 0.8315 (+1.9 %). b/l = 0.5 (0.77089 rad/s):
  // +1.90 % at 2.5 m.
  const double g = 9.80665, b = 10.0, draft = 10.0;
  for (double r : {1.0, 0.5}) {
    const double l = b / r, w0 = std::sqrt(g / (draft + b * MolinF(r)));
    const std::vector<double> sizes = r == 1.0 ? std::vector<double>{2.5, 1.25, 0.625} : std::vector<double>{2.5};
    std::vector<double> w;
    for (double p : sizes) {
      bem::BemOptions o;
      o.keep_potentials = true;
      const bem::BemSolver solver(MoonpoolBarge(6 * b, 6 * b, draft, l, b, p), o);
      const double guess = w.empty() ? Scan(solver, 0.8 * w0, 1.2 * w0, 16) : w.back();
      w.push_back(PistonPeak(solver, guess, 0.005 * w0));
      INFO("b/l " << r << ", panels " << p << " m: Molin " << w0 << " rad/s, BEM " << w.back() << " (" << 100 * (w.back() / w0 - 1) << " %)");
      CHECK(std::abs(w.back() / w0 - 1.0) < 0.03);
    }
    if (w.size() == 3) {
      const double d1 = w[1] - w[0], d2 = w[2] - w[1], order = std::log2(d1 / d2);
      const double extrapolated = w[2] + d2 / (d1 / d2 - 1.0);
      INFO("peaks " << w[0] << ", " << w[1] << ", " << w[2] << ": order " << order << ", extrapolated " << extrapolated);
      CHECK(std::abs(d2) < std::abs(d1));
      CHECK(order > 0.5);
      CHECK(order < 0.85);
      CHECK(std::abs(extrapolated / w0 - 1.0) < 0.03);
    }
  }
}
