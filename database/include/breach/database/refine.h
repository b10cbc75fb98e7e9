// Frequency refinement of a sweep where a response is peaked (the database's roll resonance,
// piston and sloshing modes of a damaged opening; docs/database.md "Frequency refinement").
// Around each local peak of any series (a diagonal damping, a roll RAO), the intervals beside it
// are bisected, the midpoints solved, and an interval is split again while linear interpolation
// between its ends misses the midpoint's value by more than `tolerance` of the series' peak.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace breach::database {

// One sampled response: values on the current frequency axis (same length, same order).
struct Series {
  std::string name;  // e.g. "B44 of damaged at 5 deg": it names the reason in the file
  std::vector<double> values;
  // Errors and peaks are measured against max(the series' largest |value|, floor): a response
  // that is round-off where it should vanish (the roll RAO of a symmetric hull in head seas)
  // is not refined against its own noise. Give e.g. 1 % of the same quantity's largest value
  // over all headings, conditions and heels.
  double floor = 0.0;
};

struct RefineOptions {
  double tolerance = 0.02;     // of the series' largest value
  double significance = 0.05;  // a local peak below this fraction of the series' largest is ignored
  double min_spacing = 1e-3;   // relative: no interval narrower than this times its omega is split
  std::size_t max_added = 64;  // frequencies added at most
};

struct AddedFrequency {
  double omega_rad_s = 0.0;
  std::string reason;
};

struct RefineResult {
  std::vector<AddedFrequency> added;  // in the order solved
  bool capped = false;                // max_added reached with intervals still failing
  double worst_error = 0.0;           // the largest midpoint error of the last intervals tested
};

// `omega`: the initial axis (ascending), already solved. `solve(new)`: solves the new
// frequencies (ascending, none on the axis). `series(axis)`: every response on the current axis
// (the initial one plus all added, ascending). InputError for an axis that does not ascend.
RefineResult RefineAtPeaks(const std::vector<double>& omega, const std::function<void(const std::vector<double>&)>& solve,
                           const std::function<std::vector<Series>(const std::vector<double>&)>& series, const RefineOptions& options = {});

}  // namespace breach::database
