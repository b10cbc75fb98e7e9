// The compressed (H-matrix) panel-method solver against the dense one, per frequency, on floating
// hemispheres (R = 5 m, omega = 1.5 rad/s, one heading, no lid, no symmetry, deep water): time
// (assembly, factorisation, solves), peak memory of a process doing that one solve, the largest
// rank, the compression ratio and, where the dense solve also runs, the largest difference of A,
// B and X relative to each coefficient's peak over the six DOF. Each case runs in a child process
// so that its peak memory is its own. Prints the growth exponents and the crossover.
//   bench_hmatrix [max_n_lat] [dense_max_n] [tolerance]   (default 100: N = 40000; 8200; 1e-5)
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_util.h"
#include "breach/bem/solver.h"
#include "breach/meshtool/generate.h"

using namespace breach;

namespace {

struct Line {
  double n = 0, total = 0, assembly = 0, factor = 0, solve = 0, peak_mib = 0, ratio = 0, residual = 0;
  int rank = 0;
  double err_a = -1, err_b = -1, err_x = -1;  // filled in by the parent
  double a[36], b[36], x[12];
};

// Runs the solve in a child and returns its figures through a pipe.
Line Run(int n_lat, bem::LinearSolver solver, double tol) {
  int fd[2];
  if (pipe(fd) != 0) std::exit(2);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const auto hull = meshtool::GenerateHemisphere(5.0, n_lat, 4 * n_lat, false);
    bem::BemOptions o;
    o.use_symmetry = false;
    o.solver = solver;
    o.compression_tolerance = tol;
    const bem::BemSolver s(hull, o);
    const auto r = s.Solve(1.5);
    Line l;
    l.n = static_cast<double>(hull.num_panels());
    l.assembly = r.assembly_s;
    l.factor = r.factor_s;
    l.solve = r.solve_s;
    l.total = r.assembly_s + r.factor_s + r.solve_s;
    l.peak_mib = bench::PeakRssMiB();
    l.rank = r.max_rank;
    l.ratio = r.compression_ratio;
    l.residual = r.residual;
    for (int i = 0; i < 36; ++i) {
      l.a[i] = r.added_mass(i % 6, i / 6);
      l.b[i] = r.damping(i % 6, i / 6);
    }
    for (int i = 0; i < 6; ++i) {
      l.x[2 * i] = r.excitation(i, 0).real();
      l.x[2 * i + 1] = r.excitation(i, 0).imag();
    }
    if (write(fd[1], &l, sizeof l) != static_cast<ssize_t>(sizeof l)) _exit(3);
    _exit(0);
  }
  close(fd[1]);
  Line l;
  const ssize_t got = read(fd[0], &l, sizeof l);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != static_cast<ssize_t>(sizeof l)) {
    std::fprintf(stderr, "bench_hmatrix: the case n_lat = %d (%s) failed (status %d)\n", n_lat, bem::LinearSolverName(solver), status);
    l.n = 0;
  }
  return l;
}

// Largest |p - q| over the entries of the DOFs that carry the coefficient (diagonal above 1e-6 of
// the largest, rotations scaled by R^2: the hemisphere's roll, pitch and yaw about its centre
// are zero but for discretisation noise), relative to sqrt(|q_ii q_jj|); X relative to the
// largest |X_i|.
void Compare(Line& h, const Line& d) {
  h.err_a = h.err_b = h.err_x = 0.0;
  auto one = [](const double* p, const double* q) {
    double big = 0.0, err = 0.0;
    auto diag = [&](int i) { return std::abs(q[i + 6 * i]) / (i < 3 ? 1.0 : 25.0); };
    for (int i = 0; i < 6; ++i) big = std::max(big, diag(i));
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        if (diag(i) < 1e-6 * big || diag(j) < 1e-6 * big) continue;
        const int k = i + 6 * j;
        err = std::max(err, std::abs(p[k] - q[k]) / std::sqrt(std::abs(q[i + 6 * i] * q[j + 6 * j])));
      }
    return err;
  };
  h.err_a = one(h.a, d.a);
  h.err_b = one(h.b, d.b);
  double xmax = 0.0;
  for (int i = 0; i < 6; ++i) xmax = std::max(xmax, std::hypot(d.x[2 * i], d.x[2 * i + 1]));
  for (int i = 0; i < 6; ++i)
    h.err_x = std::max(h.err_x, std::hypot(h.x[2 * i] - d.x[2 * i], h.x[2 * i + 1] - d.x[2 * i + 1]) / xmax);
}

}  // namespace

int main(int argc, char** argv) {
  const int max_lat = argc > 1 ? std::atoi(argv[1]) : 100;
  const double dense_max = argc > 2 ? std::atof(argv[2]) : 8200;
  const double tol = argc > 3 ? std::atof(argv[3]) : 1e-5;
  std::printf("hemisphere R = 5 m, omega = 1.5 rad/s, 1 heading, deep water, no symmetry; H-matrix tolerance %g\n", tol);
  std::printf("errors: max |hmatrix - dense| over each coefficient's peak (A, B: sqrt(|A_ii A_jj|); X: largest |X_i|)\n");
  std::printf("%6s | %8s %8s %8s %8s %8s %5s %7s %8s | %8s %8s | %8s %8s %8s | %6s\n", "N", "assembly", "factor", "solve", "total", "peak MiB", "rank",
              "stored", "residual", "dense", "MiB", "err A", "err B", "err X", "ratio");
  std::vector<Line> h, d;
  for (int nl : {22, 32, 40, 45, 50, 60, 71, 85, 100}) {
    if (nl > max_lat) break;
    Line lh = Run(nl, bem::LinearSolver::kHMatrix, tol);
    Line ld;
    if (4.0 * nl * nl <= dense_max) {
      ld = Run(nl, bem::LinearSolver::kDense, tol);
      if (ld.n > 0 && lh.n > 0) Compare(lh, ld);
    }
    h.push_back(lh);
    d.push_back(ld);
    std::printf("%6.0f | %7.2fs %7.2fs %7.2fs %7.2fs %8.0f %5d %6.1f%% %8.1e |", lh.n, lh.assembly, lh.factor, lh.solve, lh.total, lh.peak_mib, lh.rank,
                100.0 * lh.ratio, lh.residual);
    if (ld.n > 0)
      std::printf(" %7.2fs %8.0f | %8.1e %8.1e %8.1e | %6.2f\n", ld.total, ld.peak_mib, lh.err_a, lh.err_b, lh.err_x, ld.total / lh.total);
    else
      std::printf(" %8s %8s | %8s %8s %8s | %6s\n", "-", "-", "-", "-", "-", "-");
    std::fflush(stdout);
  }
  // Growth exponents: least squares of log(time) and log(memory) against log(N), over the cases
  // from N = 4000 on (below, fixed costs dominate).
  auto slope = [&](const std::vector<Line>& v, bool memory) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int k = 0;
    for (const Line& l : v) {
      if (l.n < 4000) continue;
      const double x = std::log(l.n), y = std::log(memory ? l.peak_mib : l.total);
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
      ++k;
    }
    return k < 2 ? NAN : (k * sxy - sx * sy) / (k * sxx - sx * sx);
  };
  std::printf("\ngrowth N^p from N = 4000: H-matrix time p = %.2f, memory p = %.2f", slope(h, false), slope(h, true));
  std::vector<Line> dd;
  for (const Line& l : d)
    if (l.n > 0) dd.push_back(l);
  std::printf("; dense time p = %.2f, memory p = %.2f\n", slope(dd, false), slope(dd, true));
  for (std::size_t i = 0; i < h.size(); ++i)
    if (d[i].n > 0 && h[i].total < d[i].total) {
      std::printf("crossover: the H-matrix is faster from N = %.0f (%.2f s against %.2f s)\n", h[i].n, h[i].total, d[i].total);
      break;
    }
  return 0;
}
