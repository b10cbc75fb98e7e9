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

// The piston frequency: the peak of |eta| at the moonpool's centre (barge fixed, head waves),
// by a scan and golden-section refinement.
double PistonPeak(const bem::BemSolver& solver, double w_lo, double w_hi, int scan) {
  auto eta = [&](double w) {
    const auto r = solver.Solve(w);
    const auto f = solver.Field(r, {Vec3(0, 0, 0)});
    return std::abs(w / 9.80665 * (f.incident(0, 0) + f.scattered(0, 0)));
  };
  double best = w_lo, best_eta = -1.0;
  const double step = (w_hi - w_lo) / scan;
  for (int i = 0; i <= scan; ++i) {
    const double w = w_lo + i * step, e = eta(w);
    if (e > best_eta) {
      best_eta = e;
      best = w;
    }
  }
  double a = best - step, c = best + step;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = c - g * (c - a), x2 = a + g * (c - a), f1 = eta(x1), f2 = eta(x2);
  for (int it = 0; it < 10; ++it) {
    if (f1 > f2) {
      c = x2;
      x2 = x1;
      f2 = f1;
      x1 = c - g * (c - a);
      f1 = eta(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (c - a);
      f2 = eta(x2);
    }
  }
  return 0.5 * (a + c);
}

}  // namespace

TEST_CASE("Moonpool piston mode: the interior elevation peak within 3 % of Molin's formula, two aspect ratios", "[verification][bem]") {
  // b = 10 m, draft 10 m, barge 60 x 60 m (so the first irregular frequency, about 1.07 rad/s,
  // stays above the scan). Measured: b/l = 1 (Molin 0.8159 rad/s): +0.53 %, +0.87 %, +1.27 % at
  // 5, 2.5, 1.25 m panels; b/l = 0.5 (0.7709 rad/s): +1.90 % at 2.5 m (+2.31 % at 1.25 m). The
  // formula's outer flow is that of a hull of infinite extent; the barge is 6 breadths wide.
  const double g = 9.80665, b = 10.0, draft = 10.0;
  std::vector<double> peaks;
  for (double r : {1.0, 0.5}) {
    const double l = b / r, w0 = std::sqrt(g / (draft + b * MolinF(r)));
    const std::vector<double> sizes = r == 1.0 ? std::vector<double>{5.0, 2.5, 1.25} : std::vector<double>{2.5};
    std::vector<double> w;
    for (double p : sizes) {
      bem::BemOptions o;
      o.keep_potentials = true;
      const bem::BemSolver solver(MoonpoolBarge(6 * b, 6 * b, draft, l, b, p), o);
      w.push_back(PistonPeak(solver, 0.8 * w0, 1.2 * w0, 8));
      INFO("b/l " << r << ", panels " << p << " m: Molin " << w0 << " rad/s, BEM " << w.back() << " (" << 100 * (w.back() / w0 - 1) << " %)");
      CHECK(std::abs(w.back() / w0 - 1.0) < 0.03);
    }
    if (w.size() == 3) {
      // Mesh-independent within 0.5 %: measured 0.82023, 0.82304, 0.82626 rad/s at 5, 2.5 and
      // 1.25 m (changes of 0.34 % and 0.39 %: not yet in the asymptotic range, whose order these
      // meshes do not show; the moonpool's sharp lower edges make it slow).
      INFO("peaks " << w[0] << ", " << w[1] << ", " << w[2]);
      CHECK(std::abs(w[2] - w[1]) < 0.005 * w0);
      CHECK(std::abs(w[1] - w[0]) < 0.005 * w0);
    }
  }
}
