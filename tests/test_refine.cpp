// Frequency refinement at peaks (database/refine.h) on analytic responses: a lightly damped
// resonance (|H| of a one-DOF oscillator, Q = 25) sampled every 0.05 rad/s is refined until linear
// interpolation between neighbours errs by less than 2 % of its peak everywhere (checked on a dense
// grid, not only at the midpoints tested), a smooth response adds nothing, and the cap holds.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "breach/core/error.h"
#include "breach/database/refine.h"

using namespace breach;

namespace {

// |H(w)| of x'' + (w0 / Q) x' + w0^2 x = f: peak Q / w0^2 near w0.
double Resonance(double w) {
  const double w0 = 0.5123, q = 25.0;
  return 1.0 / std::hypot(w0 * w0 - w * w, w0 * w / q);
}

double Smooth(double w) { return 1.0 + 0.3 * w; }

struct Probe {
  std::vector<double> solved;
  std::vector<database::Series> operator()(const std::vector<double>& axis) const {
    database::Series a{"B44", {}}, b{"B33", {}};
    for (double w : axis) {
      a.values.push_back(Resonance(w));
      b.values.push_back(Smooth(w));
    }
    return {a, b};
  }
};

std::vector<double> Axis() {
  std::vector<double> w;
  for (int i = 0; i <= 20; ++i) w.push_back(0.2 + 0.05 * i);
  return w;
}

}  // namespace

TEST_CASE("Frequency refinement: a resonance resolved to 2 % of its peak by linear interpolation, nothing added where smooth", "[unit][database]") {
  const std::vector<double> base = Axis();
  std::vector<double> added;
  const Probe probe;
  auto solve = [&](const std::vector<double>& w) {
    for (double x : w) {
      CHECK(std::find(base.begin(), base.end(), x) == base.end());
      CHECK(std::find(added.begin(), added.end(), x) == added.end());
    }
    CHECK(std::is_sorted(w.begin(), w.end()));
    added.insert(added.end(), w.begin(), w.end());
  };
  const database::RefineResult r = database::RefineAtPeaks(base, solve, probe);
  CHECK_FALSE(r.capped);
  REQUIRE(r.added.size() == added.size());
  CHECK(r.added.size() > 3);
  CHECK(r.added.size() < 40);
  for (const auto& f : r.added) {
    INFO(f.reason);
    CHECK(f.reason.rfind("B44 ", 0) == 0);  // "B44 peaked near ..." or "B44 curved sharply (...)"
    CHECK(f.reason.find("linear interpolation missed it by") != std::string::npos);
  }
  // The final axis: linear interpolation within 2 % (plus the midpoint test's own slack: 2.5 %)
  // of the peak on a grid 50 times finer than the coarsest spacing.
  std::vector<double> axis = base;
  axis.insert(axis.end(), added.begin(), added.end());
  std::sort(axis.begin(), axis.end());
  double peak = 0.0, worst = 0.0;
  for (double w : axis) peak = std::max(peak, Resonance(w));
  for (std::size_t i = 0; i + 1 < axis.size(); ++i)
    for (int k = 1; k < 50; ++k) {
      const double t = k / 50.0, w = axis[i] + t * (axis[i + 1] - axis[i]);
      worst = std::max(worst, std::abs(Resonance(w) - ((1 - t) * Resonance(axis[i]) + t * Resonance(axis[i + 1]))) / peak);
    }
  INFO(r.added.size() << " added; worst linear-interpolation error " << worst << " of the peak");
  CHECK(worst < 0.025);
  // Without refinement the same check fails badly (the test can fail).
  double coarse = 0.0;
  for (std::size_t i = 0; i + 1 < base.size(); ++i)
    for (int k = 1; k < 50; ++k) {
      const double t = k / 50.0, w = base[i] + t * (base[i + 1] - base[i]);
      coarse = std::max(coarse, std::abs(Resonance(w) - ((1 - t) * Resonance(base[i]) + t * Resonance(base[i + 1]))) / peak);
    }
  CHECK(coarse > 0.2);
  // The cap: at most max_added, said so.
  database::RefineOptions o;
  o.max_added = 3;
  std::vector<double> few;
  const auto capped = database::RefineAtPeaks(base, [&](const std::vector<double>& w) { few.insert(few.end(), w.begin(), w.end()); }, probe, o);
  CHECK(capped.capped);
  CHECK(few.size() <= 3);
  // A series of the wrong length, an axis that does not ascend: named.
  CHECK_THROWS_WITH(database::RefineAtPeaks({0.5, 0.4}, solve, probe), Catch::Contains("must ascend"));
  CHECK_THROWS_WITH(database::RefineAtPeaks(base, solve, [](const std::vector<double>&) { return std::vector<database::Series>{{"X1", {1.0}}}; }),
                    Catch::Contains("series 'X1' does not match"));
}
