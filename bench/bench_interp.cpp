// A full 6 x 6 A and B query of the database's interpolation at (heel, omega) on one core (issue
// 15: target under 200 ns): 7 heels x 40 frequencies, random queries inside the table.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "bench_util.h"
#include "breach/database/interpolation.h"

using namespace breach;

int main() {
  std::vector<double> heel, omega;
  for (int h = 0; h < 7; ++h) heel.push_back(-0.3 + 0.1 * h);
  for (int w = 0; w < 40; ++w) omega.push_back(0.2 + 0.03 * w);
  std::vector<std::vector<core::Matrix66>> a(heel.size(), std::vector<core::Matrix66>(omega.size())), b = a;
  for (std::size_t h = 0; h < heel.size(); ++h)
    for (std::size_t w = 0; w < omega.size(); ++w) {
      a[h][w] = core::Matrix66::Constant(1.0 + heel[h] * omega[w]);
      b[h][w] = core::Matrix66::Constant(std::sin(omega[w]) + heel[h]);
    }
  const database::HydroTable t(heel, omega, a, b);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> uh(heel.front(), heel.back()), uw(omega.front(), omega.back());
  constexpr int kQueries = 2000000;
  std::vector<double> qh(1024), qw(1024);
  for (int i = 0; i < 1024; ++i) {
    qh[static_cast<std::size_t>(i)] = uh(gen);
    qw[static_cast<std::size_t>(i)] = uw(gen);
  }
  core::Matrix66 am, bm;
  double sink = 0.0;
  const double t0 = bench::Seconds();
  for (int i = 0; i < kQueries; ++i) {
    t.AddedMassDamping(qh[static_cast<std::size_t>(i & 1023)], qw[static_cast<std::size_t>(i & 1023)], am, bm);
    sink += am(2, 2) + bm(3, 3);
  }
  const double t1 = bench::Seconds();
  std::printf("interpolated 6x6 A and B (monotone cubic in heel, cubic in omega): %.1f ns per query (target < 200 ns) [%g]\n", 1e9 * (t1 - t0) / kQueries, sink);
  return 0;
}
