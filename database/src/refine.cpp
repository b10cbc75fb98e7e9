#include "breach/database/refine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "breach/core/error.h"

namespace breach::database {
namespace {

struct Interval {
  double lo = 0.0, hi = 0.0;
  std::string why;  // the series and peak that asked for it
};

std::string Percent(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g %%", 100.0 * v);
  return buf;
}

std::string Omega(double w) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5g rad/s", w);
  return buf;
}

// The series' scale: its largest |value| or its floor. InputError if it does not match the axis.
double Peak(const Series& s, std::size_t axis_size) {
  if (s.values.size() != axis_size) throw core::InputError("frequency refinement: series '" + s.name + "' does not match the frequency axis");
  double peak = s.floor;
  for (double v : s.values) peak = std::max(peak, std::abs(v));
  return peak;
}

}  // namespace

RefineResult RefineAtPeaks(const std::vector<double>& omega0, const std::function<void(const std::vector<double>&)>& solve,
                           const std::function<std::vector<Series>(const std::vector<double>&)>& series, const RefineOptions& o) {
  for (std::size_t i = 1; i < omega0.size(); ++i)
    if (!(omega0[i] > omega0[i - 1])) throw core::InputError("frequency refinement: the frequencies must ascend");
  RefineResult out;
  std::vector<double> axis = omega0;
  auto index_of = [&](double w) { return static_cast<std::size_t>(std::lower_bound(axis.begin(), axis.end(), w) - axis.begin()); };
  // Intervals to test by their midpoint: those beside each significant interior local peak of
  // every series, and those whose linear-interpolation error, estimated from the neighbouring
  // samples' second differences (h^2 |q''| / 8), exceeds the tolerance (a resonance's flanks).
  std::set<std::pair<double, double>> tested;  // solved at their midpoint and within tolerance, or queued
  auto candidates = [&](const std::vector<Series>& all, std::vector<Interval>& out_list) {
    std::set<std::pair<double, double>> queued;
    for (const Interval& iv : out_list) queued.insert({iv.lo, iv.hi});
    auto add = [&](std::size_t a, std::size_t b, const std::string& why) {
      const std::pair<double, double> key{axis[a], axis[b]};
      if (tested.count(key) || queued.count(key)) return;
      queued.insert(key);
      out_list.push_back({axis[a], axis[b], why});
    };
    for (const Series& s : all) {
      const double peak = Peak(s, axis.size());
      if (!(peak > 0.0) || axis.size() < 3) continue;
      std::vector<double> d2(axis.size(), 0.0);  // second divided differences at the interior nodes
      for (std::size_t i = 1; i + 1 < axis.size(); ++i) {
        const double h0 = axis[i] - axis[i - 1], h1 = axis[i + 1] - axis[i];
        d2[i] = 2.0 * ((s.values[i + 1] - s.values[i]) / h1 - (s.values[i] - s.values[i - 1]) / h0) / (h0 + h1);
      }
      for (std::size_t i = 1; i + 1 < axis.size(); ++i) {
        const double v = std::abs(s.values[i]);
        if (v >= o.significance * peak && v >= std::abs(s.values[i - 1]) && v >= std::abs(s.values[i + 1])) {
          add(i - 1, i, s.name + " peaked near " + Omega(axis[i]));
          add(i, i + 1, s.name + " peaked near " + Omega(axis[i]));
        }
      }
      for (std::size_t i = 0; i + 1 < axis.size(); ++i) {
        const double h = axis[i + 1] - axis[i];
        const double curvature = std::max(i > 0 ? std::abs(d2[i]) : 0.0, i + 2 < axis.size() ? std::abs(d2[i + 1]) : 0.0);
        if (h * h * curvature / 8.0 > o.tolerance * peak) add(i, i + 1, s.name + " curved sharply (" + Omega(axis[i]) + " to " + Omega(axis[i + 1]) + ")");
      }
    }
  };
  std::vector<Interval> todo;
  candidates(series(axis), todo);
  while (!todo.empty()) {
    // The midpoints of the intervals still wide enough to split, within the cap.
    std::vector<Interval> split;
    std::vector<double> mids;
    for (const Interval& iv : todo) {
      const double m = 0.5 * (iv.lo + iv.hi);
      if (iv.hi - iv.lo < o.min_spacing * m) continue;
      if (out.added.size() + mids.size() >= o.max_added) {
        out.capped = true;
        break;
      }
      split.push_back(iv);
      mids.push_back(m);
      tested.insert({iv.lo, iv.hi});
    }
    if (mids.empty()) break;
    std::vector<std::size_t> order(mids.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return mids[a] < mids[b]; });
    std::vector<double> sorted;
    for (std::size_t k : order) sorted.push_back(mids[k]);
    solve(sorted);
    std::vector<std::size_t> record(mids.size());  // mids[k]'s entry in out.added
    for (std::size_t k : order) {
      record[k] = out.added.size();
      out.added.push_back({mids[k], split[k].why});
    }
    axis.insert(axis.end(), sorted.begin(), sorted.end());
    std::sort(axis.begin(), axis.end());
    // Each split interval: does linear interpolation across it miss its midpoint?
    const std::vector<Series> now = series(axis);
    std::vector<double> peaks;
    for (const Series& s : now) peaks.push_back(Peak(s, axis.size()));
    std::vector<Interval> next;
    out.worst_error = 0.0;
    for (std::size_t k = 0; k < split.size(); ++k) {
      const Interval& iv = split[k];
      const std::size_t a = index_of(iv.lo), m = index_of(mids[k]), b = index_of(iv.hi);
      double worst = 0.0;
      std::string who;
      for (std::size_t q = 0; q < now.size(); ++q) {
        if (!(peaks[q] > 0.0)) continue;
        const Series& s = now[q];
        const double err = std::abs(s.values[m] - 0.5 * (s.values[a] + s.values[b])) / peaks[q];
        if (err > worst) {
          worst = err;
          who = s.name;
        }
      }
      out.worst_error = std::max(out.worst_error, worst);
      // The reason records by how much linear interpolation missed the new frequency.
      out.added[record[k]].reason += "; linear interpolation missed it by " + Percent(worst) + " of the peak (" + who + ")";
      if (worst > o.tolerance) {
        next.push_back({iv.lo, mids[k], iv.why});
        next.push_back({mids[k], iv.hi, iv.why});
      }
    }
    todo = std::move(next);
    candidates(now, todo);
  }
  return out;
}

}  // namespace breach::database
