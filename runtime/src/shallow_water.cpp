#include "breach/runtime/shallow_water.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "breach/core/error.h"

namespace breach::runtime {
namespace {

using core::Vec3;

// Toro's WAF limiter function A(r, |c|) (Toro, "Shock-capturing methods for free-surface shallow
// flows", 2001, ch. 10): A = 1 is the first-order upwind flux, A = |c| the second-order WAF flux.
[[gnu::always_inline]] inline double LimiterA(WafLimiter limiter, double r, double c) {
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

// Velocity of discharge q in depth h, desingularised in films thinner than eps (Kurganov &
// Petrova 2007): q / h where h >> eps, tending to zero with h below it, so that a film of a
// few molecules left by a draining front cannot carry an unbounded speed.
[[gnu::always_inline]] inline double Velocity(double h, double q, double eps) {
  if (h >= eps) return q / h;  // the two forms agree there
  const double h2 = h * h, h4 = h2 * h2, e4 = eps * eps * eps * eps;
  return std::sqrt(2.0) * h * q / std::sqrt(h4 + std::max(h4, e4));
}

[[gnu::always_inline]] inline double Sign(double c) { return c > 0.0 ? 1.0 : (c < 0.0 ? -1.0 : 0.0); }

// The strip a sweep works on: W lines side by side (W = 1 along x, a row; up to kStripWidth
// columns along y), n cells each with two ghost cells at each end, stored line-interleaved: cell
// k of line w at k W + w, so that every loop below runs over contiguous memory and the neighbour
// along the line is W away. Face k lies between cells k and k + 1 and is stored at the left
// cell's index (k = 1..n+1 are the line's faces, 1 and n+1 its walls).
constexpr int kStripWidth = 8;

// std::min and std::max by value: theirs return a reference, and a select between two array
// elements' addresses becomes a conditional load, which keeps GCC from vectorising the loop.
[[gnu::always_inline]] inline double Min(double a, double b) { return b < a ? b : a; }
[[gnu::always_inline]] inline double Max(double a, double b) { return a < b ? b : a; }

// The state a sweep reads, cells (n + 4) x W as above: depth, normal and tangential discharge,
// G and the in-plane acceleration along the line (f); and where it writes the updated depth and
// discharges (cells 2..n+1). Along x both are the grid's rows themselves.
struct StripState {
  const double *h, *qn, *qt, *g, *f;
  double *ho, *qno, *qto;
};

struct Strip {
  // The gathered state (along y) and, per face, the rise of the potential b of f (b' = -f / G,
  // a length: the floor as the water feels it).
  std::vector<double> h, qn, qt, g, f, b;
  // Per cell: the factor that turns a discharge into a velocity (0 in a dry cell), the normal
  // and tangential velocities, the celerity sqrt(G h), the Riemann invariants u -+ 2a.
  std::vector<double> vf, vn, vt, cel, rm, rp;
  // Per face: the mass, normal-momentum (each side's, with its reconstruction term) and
  // tangential fluxes; per cell: the positivity factor and the updated state.
  std::vector<double> fh, fnl, fnr, ft, theta, ho, qno, qto;
  void Resize(std::size_t m) {
    if (h.size() >= m) return;
    for (auto* v : {&h, &qn, &qt, &g, &f, &b, &vf, &vn, &vt, &cel, &rm, &rp, &fh, &fnl, &fnr, &ft, &theta, &ho, &qno, &qto})
      v->assign(m, 0.0);
  }
};

// Velocity factors of m cells: q * vf is Velocity(h, q, thin), 0 where dry.
[[gnu::always_inline]] inline void VelocityFactors(const double* h, double* vf, std::size_t m, double dry, double thin) {
  double films = 0.0;
#pragma omp simd reduction(+ : films)
  for (std::size_t c = 0; c < m; ++c) {
    const double inv = 1.0 / Max(h[c], thin);  // unconditional: a select, not a branch, vectorises
    vf[c] = h[c] > dry ? inv : 0.0;
    const double film = h[c] < thin ? 1.0 : 0.0;
    films += h[c] > dry ? film : 0.0;
  }
  if (films == 0.0) return;
  for (std::size_t c = 0; c < m; ++c)
    if (h[c] > dry && h[c] < thin) vf[c] = Velocity(h[c], 1.0, thin);
}

// Toro's limiter function for the ratio r = up / loc of the upwind and local jumps: the van Leer
// limiter in the form 2 up / (up + loc), one division and no branch; the others through r. A
// local jump within `tol` of zero (round-off) counts as none: r = 1 when the upwind side has none
// either (smooth), r = 0 (upwind) otherwise. Both choices are independent of the direction of
// the axis, so mirrored flows stay mirrored (a round-off jump of either sign would otherwise
// switch the limiter between its extremes and amplify round-off asymmetry into the flow).
template <WafLimiter kLimiter>
[[gnu::always_inline]] inline double Limit(double up, double loc, double tol, double c) {
  if constexpr (kLimiter == WafLimiter::kNoLimiter) {
    return c;
  } else if constexpr (kLimiter == WafLimiter::kVanLeer) {
    // Selects on one comparison each (no bool values): GCC vectorises those.
    const double sum = up + loc, product = up * loc;
    const double phi_big = product > 0.0 ? 2.0 * up / (product > 0.0 ? sum : 1.0) : 0.0;
    const double phi_small = std::abs(up) > tol ? 0.0 : 1.0;
    const double phi = std::abs(loc) > tol ? phi_big : phi_small;
    return 1.0 - (1.0 - c) * phi;
  } else {
    const double r_big = up / (std::abs(loc) > tol ? loc : 1.0), r_small = std::abs(up) > tol ? 0.0 : 1.0;
    return LimiterA(kLimiter, std::abs(loc) > tol ? r_big : r_small, c);
  }
}

// WAF-HLLC update of a strip of W lines of n cells over dt (dt_dx = dt / dx) with the
// hydrostatic reconstruction of Audusse et al. (2004): at each face the depths are taken to the
// higher of the two floors, h* = max(0, h + b - max(b_L, b_R)), the Riemann problem is solved
// with them, and each side's momentum flux gains G (h^2 - h*^2) / 2, which is the in-plane
// acceleration's source, exact for water at rest (level in the effective gravity) and never
// making a depth negative. The wall faces carry no mass or tangential flux, exactly. Writes the
// updated cells 2..n+1 into ho, qno, qto and returns the largest Courant number of the waves
// the Riemann solver used (above 1 the caller repeats the step shorter). Every loop is written
// without branches (selects) so that it vectorises.
template <WafLimiter kLimiter>
[[gnu::always_inline]] inline double SweepStrip(const StripState& in, Strip& S, int n, int W, double dx, double dt_dx, double dry, double thin) {
  double* __restrict vf = S.vf.data();
  double* __restrict vn = S.vn.data();
  double* __restrict vt = S.vt.data();
  double* __restrict cel = S.cel.data();
  double* __restrict rm = S.rm.data();
  double* __restrict rp = S.rp.data();
  double* __restrict b = S.b.data();
  const double* __restrict h = in.h;
  const double* __restrict qn = in.qn;
  const double* __restrict qt = in.qt;
  const double* __restrict gg = in.g;
  const double* __restrict ff = in.f;
  const int cells = (n + 4) * W;
  // The loops below select on one comparison of doubles at a time and hold no bool values:
  // that is what GCC 12 vectorises.
  double films = 0.0;
#pragma omp simd reduction(+ : films)
  for (int c = 0; c < cells; ++c) {
    const double inv = 1.0 / Max(h[c], thin), a = std::sqrt(Max(0.0, gg[c]) * Max(0.0, h[c]));
    const double v = h[c] > dry ? inv : 0.0, un = qn[c] * v, cc = h[c] > dry ? a : 0.0;
    vf[c] = v, vn[c] = un, vt[c] = qt[c] * v, cel[c] = cc;
    rm[c] = un - 2.0 * cc;
    rp[c] = un + 2.0 * cc;
    const double film = h[c] < thin ? 1.0 : 0.0;
    films += h[c] > dry ? film : 0.0;
  }
  if (films > 0.0)  // films thinner than `thin`: the desingularised velocity
    for (int c = 0; c < cells; ++c)
      if (h[c] > dry && h[c] < thin) {
        vf[c] = Velocity(h[c], 1.0, thin), vn[c] = qn[c] * vf[c], vt[c] = qt[c] * vf[c];
        rm[c] = vn[c] - 2.0 * cel[c], rp[c] = vn[c] + 2.0 * cel[c];
      }
  // The rise of the potential b of the in-plane acceleration across each face, db = b_R - b_L,
  // by the trapezoidal rule between the cell centres; none across the walls (the ghost cells
  // mirror b like the depth: a wall sees a level floor). Only these differences enter the
  // reconstruction, so b itself is never summed up.
  const int f_end = (n + 2) * W;
#pragma omp simd
  for (int f = W; f < f_end; ++f) {
    const double g = 0.5 * (gg[f] + gg[f + W]), fa = ff[f], fb = ff[f + W];
    const double step = 0.5 * (fa + fb) * dx / (g > 0.0 ? g : 1.0);
    b[f] = g > 0.0 ? -step : 0.0;
  }
  for (int w = 0; w < W; ++w) b[W + w] = b[(n + 1) * W + w] = 0.0;
  double* __restrict fh = S.fh.data();
  double* __restrict fnl = S.fnl.data();
  double* __restrict fnr = S.fnr.data();
  double* __restrict ft = S.ft.data();
  double courant = 0.0;
#pragma omp simd reduction(max : courant)
  for (int f = W; f < f_end; ++f) {
    const int r = f + W;
    const double g = Max(0.0, 0.5 * (gg[f] + gg[r]));
    // Both sides taken to the higher floor: h* = max(0, h - (max(b_L, b_R) - b)).
    const double rise = b[f], hl0 = h[f] > dry ? h[f] : 0.0, hr0 = h[r] > dry ? h[r] : 0.0;
    const double hl = Max(0.0, hl0 - Max(0.0, rise)), hr = Max(0.0, hr0 - Max(0.0, -rise));
    const double side_l = 0.5 * g * (hl0 * hl0 - hl * hl), side_r = 0.5 * g * (hr0 * hr0 - hr * hr);
    const double vnl = vn[f], vnr = vn[r], vl = vt[f], vr = vt[r];
    const double ul = hl > dry ? vnl : 0.0, ur = hr > dry ? vnr : 0.0;
    const double wettest = Max(hl, hr);  // <= dry: both sides dry
    const double sg = std::sqrt(g), rl = std::sqrt(hl), rr = std::sqrt(hr), al = sg * rl, ar = sg * rr;
    // Einfeldt's bounds (HLLE) between two wet sides: their characteristic speeds and those of
    // the Roe average, which keep the HLL family positive (Einfeldt, Munz, Roe & Sjogreen 1991)
    // and stay bounded when two thin layers collide, where the two-rarefaction depth estimate
    // grows without limit; against a dry side the speeds of the dry-bed front.
    const double rs = rl + rr;
    const double u_roe = (rl * ul + rr * ur) / (rs > 0.0 ? rs : 1.0), c_roe = sg * std::sqrt(0.5 * (hl + hr));
    const double sl_wet = hr > dry ? Min(ul - al, u_roe - c_roe) : ul - al;
    const double sr_wet = hr > dry ? Max(ur + ar, u_roe + c_roe) : ul + 2.0 * al;
    const double sl = hl > dry ? sl_wet : ur - 2.0 * ar, sr = hl > dry ? sr_wet : ur + ar;
    const double el = hl * (ul - sl), er = hr * (ur - sr), den = er - el;
    const double ss = den != 0.0 ? (sl * er - sr * el) / (den != 0.0 ? den : 1.0) : 0.5 * (sl + sr);
    // Fluxes: left state, left star, right star, right state.
    const double f1h = hl * ul, f1n = hl * ul * ul + 0.5 * g * hl * hl, f1t = hl * ul * vl;
    const double f4h = hr * ur, f4n = hr * ur * ur + 0.5 * g * hr * hr, f4t = hr * ur * vr;
    const double dl = sl - ss, dr = sr - ss;
    const double hsl_any = -el / (dl != 0.0 ? dl : 1.0), hsr_any = -er / (dr != 0.0 ? dr : 1.0);
    const double hsl_nz = dl != 0.0 ? hsl_any : 0.0, hsr_nz = dr != 0.0 ? hsr_any : 0.0;
    const double hsl = hl > 0.0 ? hsl_nz : 0.0, hsr = hr > 0.0 ? hsr_nz : 0.0;
    const double f2h = f1h + sl * (hsl - hl), f2n = f1n + sl * (hsl * ss - hl * ul), f2t = f1t + sl * (hsl * vl - hl * vl);
    const double f3h = f4h + sr * (hsr - hr), f3n = f4n + sr * (hsr * ss - hr * ur), f3t = f4t + sr * (hsr * vr - hr * vr);
    const double c1 = sl * dt_dx, c2 = ss * dt_dx, c3 = sr * dt_dx;
    courant = Max(courant, wettest > dry ? Max(std::abs(c1), std::abs(c3)) : 0.0);
    double a1 = 1.0, a2 = 1.0, a3 = 1.0;
    if constexpr (kLimiter != WafLimiter::kNone) {
      // At a wet/dry front (a dry cell on either side) the flux is first-order upwind: the jump
      // ratios of a vanishing depth mean nothing there. Elsewhere each wave's strength is the
      // jump of the Riemann invariant that changes across it: u - 2a for the left acoustic wave,
      // u + 2a for the right one (a jump of velocity at equal depths, as on a line of symmetry,
      // is as strong as a jump of depth), and the transverse velocity for the shear wave.
      const double shallower = Min(h[f], h[r]);  // <= dry: a wet/dry front
      const double tol = 1e-12 * (std::abs(vn[f]) + std::abs(vn[r]) + std::abs(vl) + std::abs(vr) + cel[f] + cel[r]);
      // (Every value loaded unconditionally, then selected: a load under a condition is a masked
      // gather, which keeps the loop from vectorising.)
      const double rm_b = rm[f] - rm[f - W], rm_a = rm[r + W] - rm[r], vt_b = vt[f] - vt[f - W], vt_a = vt[r + W] - vt[r];
      const double rp_b = rp[f] - rp[f - W], rp_a = rp[r + W] - rp[r];
      const double jm = rm[r] - rm[f], jm_up = c1 > 0.0 ? rm_b : rm_a;
      const double dv = vt[r] - vt[f], dv_up = c2 > 0.0 ? vt_b : vt_a;
      const double jp = rp[r] - rp[f], jp_up = c3 > 0.0 ? rp_b : rp_a;
      const double l1 = Limit<kLimiter>(jm_up, jm, tol, Min(1.0, std::abs(c1)));
      const double l2 = Limit<kLimiter>(dv_up, dv, tol, Min(1.0, std::abs(c2)));
      const double l3 = Limit<kLimiter>(jp_up, jp, tol, Min(1.0, std::abs(c3)));
      a1 = shallower > dry ? l1 : 1.0, a2 = shallower > dry ? l2 : 1.0, a3 = shallower > dry ? l3 : 1.0;
    }
    const double w1 = Sign(c1) * a1, w2 = Sign(c2) * a2, w3 = Sign(c3) * a3;
    const double fmass = 0.5 * (f1h + f4h) - 0.5 * (w1 * (f2h - f1h) + w2 * (f3h - f2h) + w3 * (f4h - f3h));
    const double fn = 0.5 * (f1n + f4n) - 0.5 * (w1 * (f2n - f1n) + w2 * (f3n - f2n) + w3 * (f4n - f3n));
    const double ftan = 0.5 * (f1t + f4t) - 0.5 * (w1 * (f2t - f1t) + w2 * (f3t - f2t) + w3 * (f4t - f3t));
    fh[f] = wettest > dry ? fmass : 0.0;
    ft[f] = wettest > dry ? ftan : 0.0;
    fnl[f] = wettest > dry ? fn + side_l : side_l;
    fnr[f] = wettest > dry ? fn + side_r : side_r;
  }
  for (int w = 0; w < W; ++w) fh[W + w] = ft[W + w] = fh[(n + 1) * W + w] = ft[(n + 1) * W + w] = 0.0;  // walls
  // Positivity: a cell whose outgoing mass fluxes would empty it below zero has them scaled down
  // to what it holds (with the advective parts of their momentum fluxes, so the velocity stays
  // bounded; the pressure parts stay).
  double* __restrict theta = S.theta.data();
  const int c_lo = 2 * W, c_hi = (n + 2) * W;
#pragma omp simd
  for (int c = c_lo; c < c_hi; ++c) {
    const double out = dt_dx * (Max(fh[c], 0.0) - Min(fh[c - W], 0.0));
    const double scale = h[c] / (out > h[c] ? out : 1.0);
    theta[c] = out > h[c] ? scale : 1.0;
  }
#pragma omp simd
  for (int c = c_lo; c < (n + 1) * W; ++c) {
    const double tl = theta[c], tr = theta[c + W];
    const double t = fh[c] > 0.0 ? tl : (fh[c] < 0.0 ? tr : 1.0);
    fh[c] *= t;
    ft[c] *= t;
  }
  // The update. The exact solution keeps u within the range of the Riemann invariants u -+ 2a of
  // the cells it came from, and the transverse velocity within theirs (it is advected): where a
  // nearly emptied cell's momentum breaks that (at a front, after the positivity limit), its
  // velocity is brought back into the range. Mass is untouched. Films thinner than `thin` are
  // done after, one by one, with the desingularised velocity.
  double* __restrict ho = in.ho;
  double* __restrict qno = in.qno;
  double* __restrict qto = in.qto;
  constexpr double inf = std::numeric_limits<double>::infinity();
  auto range = [&](int c, double& lo, double& hi, double& tlo, double& thi) {
    const double hm = h[c - W], hp = h[c + W], rmm = rm[c - W], rmp = rm[c + W], rpm = rp[c - W], rpp = rp[c + W];
    const double vtm = vt[c - W], vtp = vt[c + W];
    lo = Min(Min(hm > dry ? rmm : inf, rm[c]), hp > dry ? rmp : inf);
    hi = Max(Max(hm > dry ? rpm : -inf, rp[c]), hp > dry ? rpp : -inf);
    tlo = Min(Min(hm > dry ? vtm : inf, vt[c]), hp > dry ? vtp : inf);
    thi = Max(Max(hm > dry ? vtm : -inf, vt[c]), hp > dry ? vtp : -inf);
  };
  films = 0.0;
#pragma omp simd reduction(+ : films)
  for (int c = c_lo; c < c_hi; ++c) {
    const double hn = Max(0.0, h[c] - dt_dx * (fh[c] - fh[c - W]));
    const double qnn = qn[c] - dt_dx * (fnl[c] - fnr[c - W]);
    const double qtn = qt[c] - dt_dx * (ft[c] - ft[c - W]);
    double lo, hi, tlo, thi;
    range(c, lo, hi, tlo, thi);
    // u = q / h within [lo, hi] is q within [h lo, h hi] (h > 0): no division.
    const double qn_kept = Min(Max(qnn, hn * lo), hn * hi), qt_kept = Min(Max(qtn, hn * tlo), hn * thi);
    ho[c] = hn;
    qno[c] = hn > dry ? qn_kept : 0.0;
    qto[c] = hn > dry ? qt_kept : 0.0;
    const double film = hn < thin ? 1.0 : 0.0;
    films += hn > dry ? film : 0.0;
  }
  if (films > 0.0)
    for (int c = c_lo; c < c_hi; ++c) {
      const double hn = ho[c];
      if (hn <= dry || hn >= thin) continue;
      double lo, hi, tlo, thi;
      range(c, lo, hi, tlo, thi);
      qno[c] = hn * std::clamp(Velocity(hn, qn[c] - dt_dx * (fnl[c] - fnr[c - W]), thin), lo, hi);
      qto[c] = hn * std::clamp(Velocity(hn, qt[c] - dt_dx * (ft[c] - ft[c - W]), thin), tlo, thi);
    }
  return courant;
}

// The kernel for the case's limiter, compiled for the machine's vector instructions where GCC can
// choose at load time (AVX2 + FMA, else the x86-64 baseline).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
double SweepStripFor(WafLimiter limiter, const StripState& in, Strip& S, int n, int W, double dx, double dt_dx, double dry, double thin) {
  switch (limiter) {
    case WafLimiter::kNone:
      return SweepStrip<WafLimiter::kNone>(in, S, n, W, dx, dt_dx, dry, thin);
    case WafLimiter::kMinbee:
      return SweepStrip<WafLimiter::kMinbee>(in, S, n, W, dx, dt_dx, dry, thin);
    case WafLimiter::kVanLeer:
      return SweepStrip<WafLimiter::kVanLeer>(in, S, n, W, dx, dt_dx, dry, thin);
    case WafLimiter::kSuperbee:
      return SweepStrip<WafLimiter::kSuperbee>(in, S, n, W, dx, dt_dx, dry, thin);
    case WafLimiter::kNoLimiter:
      return SweepStrip<WafLimiter::kNoLimiter>(in, S, n, W, dx, dt_dx, dry, thin);
  }
  return 0.0;
}

// The rows thread `id` of `threads` owns, [first, last): contiguous blocks as even as they go.
// Every pass over the grid (Prepare, both sweeps, Check) uses the same blocks, so that each core
// keeps its rows in its own cache from one pass to the next; only a few rows at the blocks'
// edges travel between cores.
void RowBlock(int rows, int id, int threads, int& first, int& last) {
  const int q = rows / threads, r = rows % threads;
  first = id * q + std::min(id, r);
  last = first + q + (id < r ? 1 : 0);
}

// Rows of real cells a block of the y sweep computes beyond its own at a neighbour's edge. The
// line's two ghost cells there are real rows too, so every face flux of the block is that of the
// whole column but at the false wall the line ends in (no flux through it). A kept cell's update
// reads the fluxes of its two faces scaled by the positivity factors of the cells on either
// side, and those read the faces beyond them: two rows keep the false wall out of every kept
// cell; we take three. The blocks' cells are then those of the whole column, bit for bit
// (tests/test_sws.cpp checks two threads against one; with no halo it fails).
constexpr int kSweepHalo = 3;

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
  for (auto* v : {&saved_h_, &saved_hu_, &saved_hv_, &tmp_h_, &tmp_hu_, &tmp_hv_}) v->assign(cells, 0.0);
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

double ShallowWater::Prepare(const FrameMotion& motion) {
  // G and the in-plane acceleration of the water at rest relative to the ship (gravity, the
  // frame's linear, angular and centripetal accelerations); the Coriolis part, which depends on
  // the velocity, stays in Sources, but for its normal part, which is in G. At rest relative to
  // the ship the acceleration is affine in the position, f(r) = f0 + M r, so each cell costs a
  // few multiply-adds. In the same pass over the rows: the state saved for a repeat of the
  // sub-step, and the cells' fastest waves.
  const Vec3& w = motion.angular_velocity_rad_s;
  const Vec3& alpha = motion.angular_acceleration_rad_s2;
  auto linear = [&](const Vec3& r) -> Vec3 { return -alpha.cross(r) - w.cross(w.cross(r)); };
  const Vec3 f0 = motion.gravity_m_s2 - motion.acceleration_m_s2;
  const Vec3 mx = linear(Vec3::UnitX()), my = linear(Vec3::UnitY()), mz = linear(Vec3::UnitZ());
  const double dry = options_.dry_depth_m, thin = options_.thin_depth_m, dx = grid_.dx(), x0 = grid_.x0_m + 0.5 * dx;
  const double wx = w.x(), wy = w.y(), mxx = mx.x(), mxy = mx.y(), mxz = mx.z(), mzx = mz.x(), mzy = mz.y(), mzz = mz.z();
  const int nx = grid_.nx, ny = grid_.ny;
  double sx = 0.0, sy = 0.0;
#pragma omp parallel if (Parallel()) reduction(max : sx, sy)
  {
  int first = 0, last = ny;
  RowBlock(ny, omp_get_thread_num(), omp_get_num_threads(), first, last);
  for (int j = first; j < last; ++j) {
    thread_local std::vector<double> vf;
    vf.resize(static_cast<std::size_t>(nx));
    const std::size_t row = Index(0, j);
    const double* h = h_.data() + row;
    const double *hu = hu_.data() + row, *hv = hv_.data() + row;
    VelocityFactors(h, vf.data(), static_cast<std::size_t>(nx), dry, thin);
    const Vec3 base = f0 + my * y(j) + mz * grid_.z0_m;
    const double bx = base.x(), by = base.y(), bz = base.z();
    double *g = g_.data() + row, *fx = fx_.data() + row, *fy = fy_.data() + row;
    const double* v = vf.data();
#pragma omp simd
    for (int i = 0; i < nx; ++i) {
      const double px = x0 + i * dx, half = 0.5 * h[i], qu = hu[i], qv = hv[i];
      const double coriolis_z = -2.0 * (wx * qv - wy * qu) * v[i];
      g[i] = Max(0.0, -(bz + mxz * px + mzz * half + coriolis_z));
      fx[i] = bx + mxx * px + mzx * half;
      fy[i] = by + mxy * px + mzy * half;
    }
    std::copy_n(h, nx, saved_h_.data() + row);
    std::copy_n(hu, nx, saved_hu_.data() + row);
    std::copy_n(hv, nx, saved_hv_.data() + row);
    double rx = 0.0, ry = 0.0;
    RowSpeeds(j, v, rx, ry);
    sx = std::max(sx, rx), sy = std::max(sy, ry);
  }
  }
  return StepFromSpeeds(sx, sy);
}

void ShallowWater::RowSpeeds(int j, const double* vf, double& sx, double& sy) const {
  // The fastest wave of each sweep: |u| + a, and |u| + 2a where a wet cell borders a dry one (the
  // speed of a dry-bed front); a wall is no dry neighbour (a row at a wall takes itself as its
  // neighbour there, and the first and last cells are done apart).
  const double dry = options_.dry_depth_m;
  const int nx = grid_.nx, ny = grid_.ny;
  const std::size_t row = Index(0, j);
  const double* h = h_.data() + row;
  const double *hu = hu_.data() + row, *hv = hv_.data() + row, *g = g_.data() + row;
  const double* hb = j > 0 ? h - stride_ : h;
  const double* ht = j < ny - 1 ? h + stride_ : h;
  auto cell = [&](int i, double left, double right) {
    const double a = std::sqrt(Max(0.0, g[i]) * Max(0.0, h[i]));
    const double ax = (Min(left, right) <= dry ? 2.0 : 1.0) * a, ay = (Min(hb[i], ht[i]) <= dry ? 2.0 : 1.0) * a;
    const double ux = std::abs(hu[i] * vf[i]) + ax, uy = std::abs(hv[i] * vf[i]) + ay;
    sx = Max(sx, h[i] > dry ? ux : 0.0);
    sy = Max(sy, h[i] > dry ? uy : 0.0);
  };
  if (nx == 1) {
    cell(0, h[0], h[0]);
    return;
  }
  cell(0, h[0], h[1]);
  cell(nx - 1, h[nx - 2], h[nx - 1]);
  double mx = sx, my = sy;
#pragma omp simd reduction(max : mx, my)
  for (int i = 1; i < nx - 1; ++i) {
    const double hi = h[i], hl = h[i - 1], hr = h[i + 1], hd = hb[i], hu_ = ht[i], gi = g[i];
    const double a = std::sqrt(Max(0.0, gi) * Max(0.0, hi));
    const double ax = (Min(hl, hr) <= dry ? 2.0 : 1.0) * a, ay = (Min(hd, hu_) <= dry ? 2.0 : 1.0) * a;
    const double ux = std::abs(hu[i] * vf[i]) + ax, uy = std::abs(hv[i] * vf[i]) + ay;
    mx = Max(mx, hi > dry ? ux : 0.0);
    my = Max(my, hi > dry ? uy : 0.0);
  }
  sx = mx, sy = my;
}

double ShallowWater::StepFromSpeeds(double sx, double sy) const {
  double rate = 0.0;
  if (grid_.nx > 1) rate = std::max(rate, sx / grid_.dx());
  if (grid_.ny > 1) rate = std::max(rate, sy / grid_.dy());
  return rate > 0.0 ? options_.courant / rate : std::numeric_limits<double>::infinity();
}

double ShallowWater::Sweep(bool along_x, double dt, const Fields& in, const Fields& out) {
  const int n = along_x ? grid_.nx : grid_.ny, lines = along_x ? grid_.ny : grid_.nx;
  double courant = 0.0;
  const double d = along_x ? grid_.dx() : grid_.dy(), dt_dx = dt / d;
  const WafLimiter limiter = options_.limiter;
  const double dry = options_.dry_depth_m, thin = options_.thin_depth_m;
  const auto stride = static_cast<std::size_t>(stride_);
  // Normal and tangential discharge of the input and the output.
  const double *qn = along_x ? in.hu : in.hv, *qt = along_x ? in.hv : in.hu;
  double *qno = along_x ? out.hu : out.hv, *qto = along_x ? out.hv : out.hu;
  const double* f = along_x ? fx_.data() : fy_.data();
  const int nx = grid_.nx, ny = grid_.ny;
#pragma omp parallel if (Parallel()) reduction(max : courant)
  {
    int first = 0, last = ny;
    RowBlock(ny, omp_get_thread_num(), omp_get_num_threads(), first, last);
    thread_local Strip s;
    if (n == 1) {
      // A channel: no flow across it; the state goes through unchanged.
      for (int row = first; row < last; ++row) {
        const std::size_t at = Index(0, row);
        std::copy_n(in.h + at, nx, out.h + at);
        std::copy_n(in.hu + at, nx, out.hu + at);
        std::copy_n(in.hv + at, nx, out.hv + at);
      }
    } else if (along_x) {
      // Each of the block's rows is a line, contiguous already, read from `in` and written to
      // `out` in place. Its ghost cells first: reflective walls mirror the first two cells, the
      // normal discharge reversed.
      for (int row = first; row < last; ++row) {
        const std::size_t at = Index(-2, row);
        for (int k = 0; k < 2; ++k) {
          const std::size_t gl = Index(-1 - k, row), il = Index(k, row), gr = Index(nx + k, row), ir = Index(nx - 1 - k, row);
          in.h[gl] = in.h[il], in.hu[gl] = -in.hu[il], in.hv[gl] = in.hv[il], g_[gl] = g_[il];
          in.h[gr] = in.h[ir], in.hu[gr] = -in.hu[ir], in.hv[gr] = in.hv[ir], g_[gr] = g_[ir];
        }
        const StripState line{in.h + at, qn + at, qt + at, g_.data() + at, f + at, out.h + at, qno + at, qto + at};
        s.Resize(static_cast<std::size_t>(n + 4));
        courant = std::max(courant, SweepStripFor(limiter, line, s, n, 1, d, dt_dx, dry, thin));
      }
    } else {
      // The ghost rows at the walls, by the blocks that hold the rows they mirror, before any
      // block reads them (the barrier); `in` is not written otherwise in this sweep, so a block
      // may read its neighbours' rows freely.
      auto mirror = [&](int ghost, int row) {
        const std::size_t gr = Index(0, ghost), ir = Index(0, row);
        for (int i = 0; i < nx; ++i)
          in.h[gr + i] = in.h[ir + i], in.hu[gr + i] = in.hu[ir + i], in.hv[gr + i] = -in.hv[ir + i], g_[gr + i] = g_[ir + i];
      };
      if (first < last && first == 0) mirror(-1, 0), mirror(-2, 1);
      if (first < last && last == ny) mirror(ny, ny - 1), mirror(ny + 1, ny - 2);
#pragma omp barrier
      // The block's part of every column, kStripWidth columns at a time gathered a row segment at
      // a time (so that the strip streams memory and vectorises across it), with kSweepHalo rows
      // of the neighbouring blocks; only the block's own rows are written.
      const int lo = std::max(0, first - kSweepHalo), hi = std::min(ny, last + kSweepHalo);
      const int m = hi - lo;
      s.Resize(static_cast<std::size_t>(m + 4) * static_cast<std::size_t>(kStripWidth));
      for (int l0 = 0; l0 < lines && first < last; l0 += kStripWidth) {
        const int w = std::min(kStripWidth, lines - l0);
        // Column l0 + ww, line cell k (grid row lo + k - 2) sits at `at` + k * stride + ww.
        const std::size_t at = Index(l0, lo - 2), uw = static_cast<std::size_t>(w);
        double *sh = s.h.data(), *sqn = s.qn.data(), *sqt = s.qt.data(), *sg = s.g.data(), *sf = s.f.data();
        // (Short segments: copied inline, a library call for each would cost more than the
        // copy; the full width is a compile-time count.)
        auto gather = [&](auto width) {
          for (std::size_t k = 0; k < static_cast<std::size_t>(m + 4); ++k) {
            const std::size_t c = at + k * stride, o = k * width;
            for (std::size_t ww = 0; ww < width; ++ww) {
              sh[o + ww] = in.h[c + ww], sqn[o + ww] = qn[c + ww], sqt[o + ww] = qt[c + ww];
              sg[o + ww] = g_[c + ww], sf[o + ww] = f[c + ww];
            }
          }
        };
        if (w == kStripWidth)
          gather(std::integral_constant<std::size_t, kStripWidth>{});
        else
          gather(uw);
        const StripState strip{sh, sqn, sqt, sg, sf, s.ho.data(), s.qno.data(), s.qto.data()};
        courant = std::max(courant, SweepStripFor(limiter, strip, s, m, w, d, dt_dx, dry, thin));
        const double *sho = s.ho.data(), *sqno = s.qno.data(), *sqto = s.qto.data();
        auto scatter = [&](auto width) {
          for (std::size_t k = static_cast<std::size_t>(first - lo + 2); k < static_cast<std::size_t>(last - lo + 2); ++k) {
            const std::size_t c = at + k * stride, o = k * width;
            for (std::size_t ww = 0; ww < width; ++ww) out.h[c + ww] = sho[o + ww], qno[c + ww] = sqno[o + ww], qto[c + ww] = sqto[o + ww];
          }
        };
        if (w == kStripWidth)
          scatter(std::integral_constant<std::size_t, kStripWidth>{});
        else
          scatter(uw);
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
  double sx = 0.0, sy = 0.0;
  const int nx = grid_.nx;
#pragma omp parallel for schedule(static) reduction(max : sx, sy) if (Parallel())
  for (int j = 0; j < grid_.ny; ++j) {
    thread_local std::vector<double> vf;
    vf.resize(static_cast<std::size_t>(nx));
    VelocityFactors(h_.data() + Index(0, j), vf.data(), static_cast<std::size_t>(nx), options_.dry_depth_m, options_.thin_depth_m);
    double rx = 0.0, ry = 0.0;
    RowSpeeds(j, vf.data(), rx, ry);
    sx = std::max(sx, rx), sy = std::max(sy, ry);
  }
  return StepFromSpeeds(sx, sy);
}

void ShallowWater::Check() const {
  int bad = 0;
  const int nx = grid_.nx;
  constexpr double big = std::numeric_limits<double>::max();
#pragma omp parallel if (Parallel()) reduction(+ : bad)
  {
    int first = 0, last = grid_.ny;
    RowBlock(grid_.ny, omp_get_thread_num(), omp_get_num_threads(), first, last);
    for (int j = first; j < last; ++j) {
      const std::size_t row = Index(0, j);
      const double *h = h_.data() + row, *hu = hu_.data() + row, *hv = hv_.data() + row;
      for (int i = 0; i < nx; ++i) bad += h[i] >= 0.0 && h[i] <= big && std::abs(hu[i]) <= big && std::abs(hv[i]) <= big ? 0 : 1;
    }
  }
  if (bad == 0) return;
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
    double step = std::min(left, Prepare(motion));
    const double inflow0 = inflow_volume_;
    auto restore = [&] {
      for (int j = 0; j < grid_.ny; ++j) {
        const std::size_t row = Index(0, j);
        std::copy_n(saved_h_.data() + row, grid_.nx, h_.data() + row);
        std::copy_n(saved_hu_.data() + row, grid_.nx, hu_.data() + row);
        std::copy_n(saved_hv_.data() + row, grid_.nx, hv_.data() + row);
      }
      inflow_volume_ = inflow0;
    };
    // The step from the cells' speeds; repeated shorter when a Riemann problem's waves (a strong
    // collision's shock estimate) are faster than the bound allows. The first sweep takes the
    // state into the scratch fields, the second brings it back.
    const Fields state{h_.data(), hu_.data(), hv_.data()}, scratch{tmp_h_.data(), tmp_hu_.data(), tmp_hv_.data()};
    for (int attempt = 0;; ++attempt) {
      try {
        Sources(0.5 * step, motion, inflow);
        const bool x_first = substeps_ % 2 == 0;
        double courant = Sweep(x_first, step, state, scratch);
        courant = std::max(courant, Sweep(!x_first, step, scratch, state));
        if (courant > 1.0 && attempt < 20) {
          restore();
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
