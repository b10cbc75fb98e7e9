#include "breach/runtime/shallow_water.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "breach/core/error.h"

namespace breach::runtime {
namespace {

using core::Vec3;

// Toro's WAF limiter function A(r, |c|) (Toro, "Shock-capturing methods for free-surface shallow
// flows", 2001, ch. 10): A = 1 is the first-order upwind flux, A = |c| the second-order WAF flux.
inline double LimiterA(WafLimiter limiter, double r, double c) {
  switch (limiter) {
    case WafLimiter::kNone:
      return 1.0;
    case WafLimiter::kNoLimiter:
      return c;
    case WafLimiter::kMinbee:
      if (r <= 0.0) return 1.0;
      return r <= 1.0 ? 1.0 - (1.0 - c) * r : c;
    case WafLimiter::kVanLeer:
      if (r <= 0.0) return 1.0;
      return 1.0 - (1.0 - c) * 2.0 * r / (1.0 + r);
    case WafLimiter::kSuperbee:
      if (r <= 0.0) return 1.0;
      if (r <= 0.5) return 1.0 - 2.0 * (1.0 - c) * r;
      if (r <= 1.0) return c;
      if (r <= 2.0) return 1.0 - (1.0 - c) * r;
      return 2.0 * c - 1.0;
  }
  return 1.0;
}

// The upwind-to-local ratio of a jump. A local jump within `tol` of zero (round-off) counts as
// none: r = 1 when the upwind side has none either (smooth), r = 0 (upwind) otherwise. Both
// choices are independent of the direction of the axis, so mirrored flows stay mirrored (a
// round-off jump of either sign would otherwise switch the limiter between its extremes and
// amplify round-off asymmetry into the flow).
double Ratio(double upwind, double local, double tol) {
  if (std::abs(local) > tol) return upwind / local;
  return std::abs(upwind) > tol ? 0.0 : 1.0;
}

// Velocity of discharge q in depth h, desingularised in films thinner than eps (Kurganov &
// Petrova 2007): q / h where h >> eps, tending to zero with h below it, so that a film of a
// few molecules left by a draining front cannot carry an unbounded speed.
double Velocity(double h, double q, double eps) {
  if (h >= eps) return q / h;  // the two forms agree there
  const double h2 = h * h, h4 = h2 * h2, e4 = eps * eps * eps * eps;
  return std::sqrt(2.0) * h * q / std::sqrt(h4 + std::max(h4, e4));
}

double Sign(double c) { return c > 0.0 ? 1.0 : (c < 0.0 ? -1.0 : 0.0); }

// One line of cells with two ghost cells at each end: depth, normal and tangential discharge,
// G, the in-plane effective acceleration along the line (f) and its potential b (b' = -f / G, a
// length: the floor as the water feels it). Cells 2..n+1 are the line's; face k lies between
// cells k and k+1 (k = 1..n+1).
struct Line {
  std::vector<double> h, qn, qt, g, f, b, vel_n, vel_t, celerity, fh, fn_left, fn_right, ft, theta;
  void Resize(int n) {  // kept between sweeps: sized once per length
    const auto m = static_cast<std::size_t>(n + 4);
    if (h.size() == m) return;
    for (auto* v : {&h, &qn, &qt, &g, &f, &b, &vel_n, &vel_t, &celerity, &fh, &fn_left, &fn_right, &ft, &theta})
      v->assign(m, 0.0);
  }
};

// The potential b of the line's in-plane acceleration, by the trapezoidal rule between cell
// centres, mirrored into the ghost cells like the depth (a wall sees a level floor).
void Potential(Line& L, int n, double dx) {
  L.b[2] = 0.0;
  for (int k = 2; k <= n; ++k) {
    const double g = 0.5 * (L.g[k] + L.g[k + 1]);
    L.b[k + 1] = L.b[k] - (g > 0.0 ? 0.5 * (L.f[k] + L.f[k + 1]) * dx / g : 0.0);
  }
  L.b[1] = L.b[2], L.b[0] = L.b[3], L.b[n + 2] = L.b[n + 1], L.b[n + 3] = L.b[n];
}

// WAF-HLLC update of one line over dt (dt_dx = dt / dx) with the hydrostatic reconstruction of
// Audusse et al. (2004): at each face the depths are taken to the higher of the two floors,
// h* = max(0, h + b - max(b_L, b_R)), the Riemann problem is solved with them, and each side's
// momentum flux gains G (h^2 - h*^2) / 2, which is the in-plane acceleration's source, exact for
// water at rest (level in the effective gravity) and never making a depth negative. The wall
// faces (1 and n+1) carry no mass or tangential flux, exactly. Returns the largest Courant
// number of the waves the Riemann solver used (above 1 the caller repeats the step shorter).
double SweepLine(Line& L, int n, double dt_dx, WafLimiter limiter, double dry, double thin) {
  double courant = 0.0;
  const int m = n + 4;
  for (int k = 0; k < m; ++k) {
    const bool wet = L.h[k] > dry;
    L.vel_n[k] = wet ? Velocity(L.h[k], L.qn[k], thin) : 0.0;
    L.vel_t[k] = wet ? Velocity(L.h[k], L.qt[k], thin) : 0.0;
    L.celerity[k] = wet ? std::sqrt(std::max(0.0, L.g[k]) * L.h[k]) : 0.0;
  }
  for (int k = 1; k <= n + 1; ++k) {
    const double g = std::max(0.0, 0.5 * (L.g[k] + L.g[k + 1]));
    const double top = std::max(L.b[k], L.b[k + 1]);
    const double hl0 = L.h[k] > dry ? L.h[k] : 0.0, hr0 = L.h[k + 1] > dry ? L.h[k + 1] : 0.0;
    const double hl = std::max(0.0, hl0 + L.b[k] - top), hr = std::max(0.0, hr0 + L.b[k + 1] - top);
    const double side_l = 0.5 * g * (hl0 * hl0 - hl * hl), side_r = 0.5 * g * (hr0 * hr0 - hr * hr);
    if (hl <= dry && hr <= dry) {
      L.fh[k] = L.ft[k] = 0.0;
      L.fn_left[k] = side_l;
      L.fn_right[k] = side_r;
      continue;
    }
    const double ul = hl > dry ? L.vel_n[k] : 0.0, ur = hr > dry ? L.vel_n[k + 1] : 0.0;
    const double vl = L.vel_t[k], vr = L.vel_t[k + 1];
    const double al = std::sqrt(g * hl), ar = std::sqrt(g * hr);
    double sl, sr;
    if (hl <= dry) {
      sl = ur - 2.0 * ar;
      sr = ur + ar;
    } else if (hr <= dry) {
      sl = ul - al;
      sr = ul + 2.0 * al;
    } else {
      // Einfeldt's bounds (HLLE): the sides' characteristic speeds and those of the Roe
      // average, which keep the HLL family positive (Einfeldt, Munz, Roe & Sjogreen 1991) and
      // stay bounded when two thin layers collide, where the two-rarefaction depth estimate
      // grows without limit.
      const double rl = std::sqrt(hl), rr = std::sqrt(hr);
      const double u_roe = (rl * ul + rr * ur) / (rl + rr), c_roe = std::sqrt(0.5 * g * (hl + hr));
      sl = std::min(ul - al, u_roe - c_roe);
      sr = std::max(ur + ar, u_roe + c_roe);
    }
    const double den = hr * (ur - sr) - hl * (ul - sl);
    const double ss = den != 0.0 ? (sl * hr * (ur - sr) - sr * hl * (ul - sl)) / den : 0.5 * (sl + sr);
    // Fluxes: left state, left star, right star, right state.
    const double f1h = hl * ul, f1n = hl * ul * ul + 0.5 * g * hl * hl, f1t = hl * ul * vl;
    const double f4h = hr * ur, f4n = hr * ur * ur + 0.5 * g * hr * hr, f4t = hr * ur * vr;
    const double hsl = hl > 0.0 && sl != ss ? hl * (sl - ul) / (sl - ss) : 0.0;
    const double hsr = hr > 0.0 && sr != ss ? hr * (sr - ur) / (sr - ss) : 0.0;
    const double f2h = f1h + sl * (hsl - hl), f2n = f1n + sl * (hsl * ss - hl * ul), f2t = f1t + sl * (hsl * vl - hl * vl);
    const double f3h = f4h + sr * (hsr - hr), f3n = f4n + sr * (hsr * ss - hr * ur), f3t = f4t + sr * (hsr * vr - hr * vr);
    const double c1 = sl * dt_dx, c2 = ss * dt_dx, c3 = sr * dt_dx;
    courant = std::max({courant, std::abs(c1), std::abs(c3)});
    double a1 = 1.0, a2 = 1.0, a3 = 1.0;
    // At a wet/dry front (a dry cell on either side) the flux is first-order upwind: the jump
    // ratios of a vanishing depth mean nothing there. Elsewhere each wave's strength is the jump
    // of the Riemann invariant that changes across it: u - 2a for the left acoustic wave, u + 2a
    // for the right one (a jump of velocity at equal depths, as on a line of symmetry, is as
    // strong as a jump of depth), and the transverse velocity for the shear wave.
    const bool front = L.h[k] <= dry || L.h[k + 1] <= dry;
    if (limiter != WafLimiter::kNone && !front) {
      auto jm = [&](int f) { return (L.vel_n[f + 1] - 2.0 * L.celerity[f + 1]) - (L.vel_n[f] - 2.0 * L.celerity[f]); };
      auto jp = [&](int f) { return (L.vel_n[f + 1] + 2.0 * L.celerity[f + 1]) - (L.vel_n[f] + 2.0 * L.celerity[f]); };
      auto dv = [&](int f) { return L.vel_t[f + 1] - L.vel_t[f]; };
      const double tol = 1e-12 * (std::abs(L.vel_n[k]) + std::abs(L.vel_n[k + 1]) + std::abs(vl) + std::abs(vr) + L.celerity[k] + L.celerity[k + 1]);
      a1 = LimiterA(limiter, Ratio(c1 > 0.0 ? jm(k - 1) : jm(k + 1), jm(k), tol), std::min(1.0, std::abs(c1)));
      a2 = LimiterA(limiter, Ratio(c2 > 0.0 ? dv(k - 1) : dv(k + 1), dv(k), tol), std::min(1.0, std::abs(c2)));
      a3 = LimiterA(limiter, Ratio(c3 > 0.0 ? jp(k - 1) : jp(k + 1), jp(k), tol), std::min(1.0, std::abs(c3)));
    }
    const double w1 = Sign(c1) * a1, w2 = Sign(c2) * a2, w3 = Sign(c3) * a3;
    L.fh[k] = 0.5 * (f1h + f4h) - 0.5 * (w1 * (f2h - f1h) + w2 * (f3h - f2h) + w3 * (f4h - f3h));
    const double fn = 0.5 * (f1n + f4n) - 0.5 * (w1 * (f2n - f1n) + w2 * (f3n - f2n) + w3 * (f4n - f3n));
    L.ft[k] = 0.5 * (f1t + f4t) - 0.5 * (w1 * (f2t - f1t) + w2 * (f3t - f2t) + w3 * (f4t - f3t));
    L.fn_left[k] = fn + side_l;
    L.fn_right[k] = fn + side_r;
  }
  L.fh[1] = L.ft[1] = L.fh[n + 1] = L.ft[n + 1] = 0.0;  // walls
  // Positivity: a cell whose outgoing mass fluxes would empty it below zero has them scaled down
  // to what it holds (with the advective parts of their momentum fluxes, so the velocity stays
  // bounded; the pressure parts stay).
  for (int i = 2; i <= n + 1; ++i) {
    const double out = dt_dx * (std::max(L.fh[i], 0.0) - std::min(L.fh[i - 1], 0.0));
    L.theta[i] = out > L.h[i] ? L.h[i] / out : 1.0;
  }
  for (int k = 2; k <= n; ++k) {
    const double theta = L.fh[k] > 0.0 ? L.theta[k] : (L.fh[k] < 0.0 ? L.theta[k + 1] : 1.0);
    if (theta < 1.0) {
      L.fh[k] *= theta;
      L.ft[k] *= theta;
    }
  }
  for (int i = 2; i <= n + 1; ++i) {
    L.h[i] = std::max(0.0, L.h[i] - dt_dx * (L.fh[i] - L.fh[i - 1]));
    L.qn[i] -= dt_dx * (L.fn_left[i] - L.fn_right[i - 1]);
    L.qt[i] -= dt_dx * (L.ft[i] - L.ft[i - 1]);
    if (L.h[i] <= dry) {
      L.qn[i] = L.qt[i] = 0.0;
      continue;
    }
    // The exact solution keeps u within the range of the Riemann invariants u -+ 2a of the
    // cells it came from, and the transverse velocity within theirs (it is advected): where a
    // nearly emptied cell's momentum breaks that (at a front, after the positivity limit), its
    // velocity is brought back into the range. Mass is untouched.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, tlo = lo, thi = hi;
    for (int k = i - 1; k <= i + 1; ++k)
      if (L.h[k] > dry || k == i) {
        lo = std::min(lo, L.vel_n[k] - 2.0 * L.celerity[k]);
        hi = std::max(hi, L.vel_n[k] + 2.0 * L.celerity[k]);
        tlo = std::min(tlo, L.vel_t[k]);
        thi = std::max(thi, L.vel_t[k]);
      }
    const double un = std::clamp(Velocity(L.h[i], L.qn[i], thin), lo, hi), ut = std::clamp(Velocity(L.h[i], L.qt[i], thin), tlo, thi);
    if (L.h[i] < thin || un != L.qn[i] / L.h[i]) L.qn[i] = L.h[i] * un;
    if (L.h[i] < thin || ut != L.qt[i] / L.h[i]) L.qt[i] = L.h[i] * ut;
  }
  return courant;
}

}  // namespace

ShallowWater::ShallowWater(SwsGrid grid, SwsOptions options) : grid_(grid), options_(options) {
  auto side = [](int n, double length, const char* name) {
    if (n != 1 && n < 4)
      throw core::InputError(std::string("shallow water: ") + name + " = " + std::to_string(n) +
                             " cells is too coarse for the compartment: give 1 (a channel) or at least 4");
    if (!(length > 0.0) || !std::isfinite(length))
      throw core::InputError(std::string("shallow water: the floor's length along ") + (name[1] == 'x' ? "x" : "y") +
                             " must be positive, found " + std::to_string(length) + " m");
  };
  side(grid.nx, grid.length_x_m, "nx");
  side(grid.ny, grid.length_y_m, "ny");
  if (!(options.courant > 0.0 && options.courant <= 1.0))
    throw core::InputError("shallow water: the Courant number must lie in (0, 1] (the stable bound of each sweep), found " +
                           std::to_string(options.courant));
  if (!(options.rho_kg_m3 > 0.0)) throw core::InputError("shallow water: rho must be positive");
  if (!(options.dry_depth_m > 0.0) || !(options.thin_depth_m >= options.dry_depth_m))
    throw core::InputError("shallow water: the dry depth must be positive and the film depth at least as large");
  stride_ = grid.nx + 4;
  rows_ = grid.ny + 4;
  const auto cells = static_cast<std::size_t>(stride_) * static_cast<std::size_t>(rows_);
  h_.assign(cells, 0.0);
  hu_.assign(cells, 0.0);
  hv_.assign(cells, 0.0);
  g_.assign(cells, 0.0);
  fx_.assign(cells, 0.0);
  fy_.assign(cells, 0.0);
}

void ShallowWater::SetState(const std::function<double(double, double)>& depth, const std::function<double(double, double)>& u,
                            const std::function<double(double, double)>& v) {
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) {
      const double h = depth(x(i), y(j)), uu = u ? u(x(i), y(j)) : 0.0, vv = v ? v(x(i), y(j)) : 0.0;
      if (!(h >= 0.0) || !std::isfinite(h) || !std::isfinite(uu) || !std::isfinite(vv))
        throw core::InputError("shallow water: the initial state of cell (" + std::to_string(i) + ", " + std::to_string(j) +
                               ") at x = " + std::to_string(x(i)) + " m, y = " + std::to_string(y(j)) +
                               " m needs a finite depth >= 0 and finite velocities, found depth " + std::to_string(h) + " m");
      const std::size_t c = Index(i, j);
      h_[c] = h;
      hu_[c] = h * uu;
      hv_[c] = h * vv;
    }
  time_s_ = 0.0;
  inflow_volume_ = 0.0;
  substeps_ = 0;
}

double ShallowWater::u(int i, int j) const {
  const std::size_t c = Index(i, j);
  return h_[c] > options_.dry_depth_m ? Velocity(h_[c], hu_[c], options_.thin_depth_m) : 0.0;
}

double ShallowWater::v(int i, int j) const {
  const std::size_t c = Index(i, j);
  return h_[c] > options_.dry_depth_m ? Velocity(h_[c], hv_[c], options_.thin_depth_m) : 0.0;
}

double ShallowWater::Volume() const {
  double s = 0.0;
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) s += h_[Index(i, j)];
  return s * grid_.dx() * grid_.dy();
}

Vec3 ShallowWater::Effective(const FrameMotion& m, double px, double py, double h, double uu, double vv) const {
  const Vec3 r(px, py, grid_.z0_m + 0.5 * h), vel(uu, vv, 0.0);
  const Vec3& w = m.angular_velocity_rad_s;
  return m.gravity_m_s2 - m.acceleration_m_s2 - m.angular_acceleration_rad_s2.cross(r) - w.cross(w.cross(r)) - 2.0 * w.cross(vel);
}

void ShallowWater::UpdateGravity(const FrameMotion& motion) {
  // G and the in-plane acceleration of the water at rest relative to the ship (gravity, the
  // frame's linear, angular and centripetal accelerations); the Coriolis part, which depends on
  // the velocity, stays in Sources.
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) {
      const std::size_t c = Index(i, j);
      const Vec3 f = Effective(motion, x(i), y(j), h_[c], 0.0, 0.0);
      const Vec3 coriolis = -2.0 * motion.angular_velocity_rad_s.cross(Vec3(u(i, j), v(i, j), 0.0));
      g_[c] = std::max(0.0, -(f.z() + coriolis.z()));
      fx_[c] = f.x();
      fy_[c] = f.y();
    }
}

void ShallowWater::FillGhosts() {
  // Reflective walls: ghost cells mirror the first two cells, normal discharge reversed.
  const int nx = grid_.nx, ny = grid_.ny;
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < 2; ++k) {
      const std::size_t gl = Index(-1 - k, j), il = Index(k, j), gr = Index(nx + k, j), ir = Index(nx - 1 - k, j);
      h_[gl] = h_[il], hu_[gl] = -hu_[il], hv_[gl] = hv_[il], g_[gl] = g_[il];
      h_[gr] = h_[ir], hu_[gr] = -hu_[ir], hv_[gr] = hv_[ir], g_[gr] = g_[ir];
    }
  for (int i = -2; i < nx + 2; ++i)
    for (int k = 0; k < 2; ++k) {
      const std::size_t gb = Index(i, -1 - k), ib = Index(i, k), gt = Index(i, ny + k), it = Index(i, ny - 1 - k);
      h_[gb] = h_[ib], hu_[gb] = hu_[ib], hv_[gb] = -hv_[ib], g_[gb] = g_[ib];
      h_[gt] = h_[it], hu_[gt] = hu_[it], hv_[gt] = -hv_[it], g_[gt] = g_[it];
    }
}

double ShallowWater::Sweep(bool along_x, double dt) {
  const int n = along_x ? grid_.nx : grid_.ny, lines = along_x ? grid_.ny : grid_.nx;
  if (n == 1) return 0.0;  // a channel: no flow across it
  double courant = 0.0;
  const double dt_dx = dt / (along_x ? grid_.dx() : grid_.dy());
  const WafLimiter limiter = options_.limiter;
  const double dry = options_.dry_depth_m, thin = options_.thin_depth_m;
#pragma omp parallel
  {
    thread_local Line line;
    line.Resize(n);
#pragma omp for schedule(static) reduction(max : courant)
    for (int l = 0; l < lines; ++l) {
      auto at = [&](int k) { return along_x ? Index(k - 2, l) : Index(l, k - 2); };
      for (int k = 0; k < n + 4; ++k) {
        const std::size_t c = at(k);
        line.h[k] = h_[c];
        line.qn[k] = along_x ? hu_[c] : hv_[c];
        line.qt[k] = along_x ? hv_[c] : hu_[c];
        line.g[k] = g_[c];
        line.f[k] = along_x ? fx_[c] : fy_[c];
      }
      Potential(line, n, along_x ? grid_.dx() : grid_.dy());
      courant = std::max(courant, SweepLine(line, n, dt_dx, limiter, dry, thin));
      for (int k = 2; k < n + 2; ++k) {
        const std::size_t c = at(k);
        h_[c] = line.h[k];
        (along_x ? hu_[c] : hv_[c]) = line.qn[k];
        (along_x ? hv_[c] : hu_[c]) = line.qt[k];
      }
    }
  }
  return courant;
}

void ShallowWater::Sources(double dt, const FrameMotion& motion, std::span<const SwsInflow> inflow) {
  // The Coriolis acceleration -2 omega x v: in the plane a rotation of the velocity by the angle
  // -2 omega_z dt, applied exactly (it does no work); its normal part is in G.
  const double turn = -2.0 * motion.angular_velocity_rad_s.z() * dt;
  if (turn != 0.0) {
    const double cs = std::cos(turn), sn = std::sin(turn);
    for (int j = 0; j < grid_.ny; ++j)
      for (int i = 0; i < grid_.nx; ++i) {
        const std::size_t c = Index(i, j);
        const double qu = hu_[c], qv = hv_[c];
        hu_[c] = cs * qu - sn * qv;
        hv_[c] = sn * qu + cs * qv;
      }
  }
  const double area = grid_.dx() * grid_.dy();
  for (const SwsInflow& in : inflow) {
    std::vector<std::size_t> cells;
    double held = 0.0;
    for (int j = 0; j < grid_.ny; ++j)
      for (int i = 0; i < grid_.nx; ++i)
        if (x(i) >= in.x_lo_m && x(i) <= in.x_hi_m && y(j) >= in.y_lo_m && y(j) <= in.y_hi_m) {
          cells.push_back(Index(i, j));
          held += h_[Index(i, j)] * area;
        }
    if (cells.empty())
      throw core::InputError("shallow water: the opening x = [" + std::to_string(in.x_lo_m) + ", " + std::to_string(in.x_hi_m) +
                             "] m, y = [" + std::to_string(in.y_lo_m) + ", " + std::to_string(in.y_hi_m) +
                             "] m covers no cell centre of the grid (cells " + std::to_string(grid_.dx()) + " x " +
                             std::to_string(grid_.dy()) + " m)");
    double dv = in.rate_m3_s * dt;
    if (dv >= 0.0) {
      const double dh = dv / (area * static_cast<double>(cells.size()));
      for (std::size_t c : cells) {
        h_[c] += dh;
        hu_[c] += dh * in.u_m_s;
        hv_[c] += dh * in.v_m_s;
      }
    } else if (held > 0.0) {
      dv = std::max(dv, -held);
      const double keep = 1.0 + dv / held;  // each cell loses the same fraction of its water
      double removed = 0.0;
      for (std::size_t c : cells) {
        const double h0 = h_[c];
        h_[c] *= keep;
        hu_[c] *= keep;
        hv_[c] *= keep;
        removed += (h0 - h_[c]) * area;
      }
      dv = -removed;
    } else {
      dv = 0.0;
    }
    inflow_volume_ += dv;
  }
}

double ShallowWater::StableStep() const {
  // The fastest wave of each sweep: |u| + a, and |u| + 2a where a wet cell borders a dry one (the
  // speed of a dry-bed front).
  double sx = 0.0, sy = 0.0;
  const double dry = options_.dry_depth_m;
  auto is_dry = [&](int i, int j) {
    return i >= 0 && i < grid_.nx && j >= 0 && j < grid_.ny && h_[Index(i, j)] <= dry;
  };
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) {
      const std::size_t c = Index(i, j);
      if (h_[c] <= dry) continue;
      const double a = std::sqrt(std::max(0.0, g_[c]) * h_[c]);
      const double fx = is_dry(i - 1, j) || is_dry(i + 1, j) ? 2.0 : 1.0;
      const double fy = is_dry(i, j - 1) || is_dry(i, j + 1) ? 2.0 : 1.0;
      sx = std::max(sx, std::abs(u(i, j)) + fx * a);
      sy = std::max(sy, std::abs(v(i, j)) + fy * a);
    }
  double rate = 0.0;
  if (grid_.nx > 1) rate = std::max(rate, sx / grid_.dx());
  if (grid_.ny > 1) rate = std::max(rate, sy / grid_.dy());
  return rate > 0.0 ? options_.courant / rate : std::numeric_limits<double>::infinity();
}

void ShallowWater::Check() const {
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) {
      const std::size_t c = Index(i, j);
      if (!(h_[c] >= 0.0) || !std::isfinite(h_[c]) || !std::isfinite(hu_[c]) || !std::isfinite(hv_[c]))
        throw core::NumericalError("shallow water: at t = " + std::to_string(time_s_) + " s cell (" + std::to_string(i) + ", " +
                                   std::to_string(j) + ") has depth " + std::to_string(h_[c]) + " m and discharge (" +
                                   std::to_string(hu_[c]) + ", " + std::to_string(hv_[c]) +
                                   ") m^2/s: the solution lost positivity or finiteness (the state is kept at the last good "
                                   "sub-step; a smaller Courant number or a finer grid may help)");
    }
}

void ShallowWater::Advance(double dt, const FrameMotion& motion, std::span<const SwsInflow> inflow) {
  if (!(dt >= 0.0) || !std::isfinite(dt))
    throw core::InputError("shallow water: the time step must be finite and >= 0, found " + std::to_string(dt) + " s");
  double left = dt;
  while (left > 0.0) {
    UpdateGravity(motion);
    FillGhosts();
    double step = std::min(left, StableStep());
    saved_h_ = h_, saved_hu_ = hu_, saved_hv_ = hv_;  // same sizes: no allocation after the first
    const double inflow0 = inflow_volume_;
    auto restore = [&] {
      h_ = saved_h_, hu_ = saved_hu_, hv_ = saved_hv_;
      inflow_volume_ = inflow0;
    };
    // The step from the cells' speeds; repeated shorter when a Riemann problem's waves (a strong
    // collision's shock estimate) are faster than the bound allows.
    for (int attempt = 0;; ++attempt) {
      try {
        Sources(0.5 * step, motion, inflow);
        FillGhosts();
        const bool x_first = substeps_ % 2 == 0;
        double courant = Sweep(x_first, step);
        FillGhosts();
        courant = std::max(courant, Sweep(!x_first, step));
        if (courant > 1.0 && attempt < 20) {
          restore();
          FillGhosts();
          step *= options_.courant / courant;
          continue;
        }
        Sources(0.5 * step, motion, inflow);
        Check();
        break;
      } catch (const core::NumericalError&) {
        restore();
        throw;
      }
    }
    left = step < left ? left - step : 0.0;
    time_s_ += step;
    ++substeps_;
  }
}

SwsLoads ShallowWater::Loads(const FrameMotion& motion) const {
  // Pressure rho G (eta - z): on the floor rho G h per unit area (along -z), on a wall
  // rho G h^2 / 2 per unit length at a third of the depth, both in the local depth.
  SwsLoads out;
  const double rho = options_.rho_kg_m3, dx = grid_.dx(), dy = grid_.dy(), z0 = grid_.z0_m;
  auto add = [&](const Vec3& at, const Vec3& f) {
    out.force_n += f;
    out.moment_nm += at.cross(f);
  };
  auto g_at = [&](int i, int j) { return std::max(0.0, -Effective(motion, x(i), y(j), depth(i, j), u(i, j), v(i, j)).z()); };
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) {
      const double h = depth(i, j);
      if (h <= 0.0) continue;
      const double g = g_at(i, j);
      add(Vec3(x(i), y(j), z0), Vec3(0.0, 0.0, -rho * g * h * dx * dy));
    }
  // The depth at a wall: the cell's level carried to the wall over half a cell, h -+ f d / (2 G)
  // (the hydrostatic reconstruction's: exact for water at rest in a steady effective gravity).
  auto wall_depth = [&](int i, int j, double along, double half, double sign) {
    const double g = g_at(i, j);
    const double h = depth(i, j);
    if (h <= 0.0 || g <= 0.0) return 0.0;
    return std::max(0.0, h + sign * along * half / g);
  };
  const double xl = grid_.x0_m, xr = grid_.x0_m + grid_.length_x_m, yl = grid_.y0_m, yr = grid_.y0_m + grid_.length_y_m;
  for (int j = 0; j < grid_.ny; ++j)
    for (int i : {0, grid_.nx - 1}) {
      const Vec3 f = Effective(motion, x(i), y(j), depth(i, j), 0.0, 0.0);
      if (i == 0) {
        const double h = wall_depth(i, j, f.x(), 0.5 * dx, -1.0), p = 0.5 * rho * g_at(i, j) * h * h * dy;
        add(Vec3(xl, y(j), z0 + h / 3.0), Vec3(-p, 0.0, 0.0));
      }
      if (i == grid_.nx - 1) {
        const double h = wall_depth(i, j, f.x(), 0.5 * dx, 1.0), p = 0.5 * rho * g_at(i, j) * h * h * dy;
        add(Vec3(xr, y(j), z0 + h / 3.0), Vec3(p, 0.0, 0.0));
      }
    }
  for (int i = 0; i < grid_.nx; ++i)
    for (int j : {0, grid_.ny - 1}) {
      const Vec3 f = Effective(motion, x(i), y(j), depth(i, j), 0.0, 0.0);
      if (j == 0) {
        const double h = wall_depth(i, j, f.y(), 0.5 * dy, -1.0), p = 0.5 * rho * g_at(i, j) * h * h * dx;
        add(Vec3(x(i), yl, z0 + h / 3.0), Vec3(0.0, -p, 0.0));
      }
      if (j == grid_.ny - 1) {
        const double h = wall_depth(i, j, f.y(), 0.5 * dy, 1.0), p = 0.5 * rho * g_at(i, j) * h * h * dx;
        add(Vec3(x(i), yr, z0 + h / 3.0), Vec3(0.0, p, 0.0));
      }
    }
  return out;
}

}  // namespace breach::runtime
