#include "breach/database/wamit.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "breach/core/error.h"

namespace breach::database {
namespace {

using core::InputError;

// The numbers of one line, or InputError naming the file and line when a field is not a number
// or the count is not one of `counts`.
std::vector<double> Fields(const std::string& file, int line_no, const std::string& line, std::initializer_list<std::size_t> counts,
                           const std::string& expected) {
  std::istringstream in(line);
  std::vector<double> v;
  std::string word;
  while (in >> word) {
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0' || !std::isfinite(x))
      throw InputError("expected " + expected + ", found '" + word + "' in: " + line, {file, line_no, 0, -1});
    v.push_back(x);
  }
  if (std::find(counts.begin(), counts.end(), v.size()) == counts.end())
    throw InputError("expected " + expected + " (" + std::to_string(*counts.begin()) + (counts.size() > 1 ? " or more" : "") + " numbers), found " +
                         std::to_string(v.size()),
                     {file, line_no, 0, -1});
  return v;
}

int Dof(const std::string& file, int line_no, double x) {
  if (x != std::floor(x) || x < 1.0 || x > 6.0) throw InputError("expected a DOF from 1 to 6, found " + std::to_string(x), {file, line_no, 0, -1});
  return static_cast<int>(x) - 1;
}

}  // namespace

WamitBody ReadWamit(const std::string& path, double rho, double g) {
  WamitBody b;
  b.file = path;
  std::ifstream in(path);
  if (!in) throw InputError("cannot open the WAMIT file", {path});
  // Periods as they appear (a period's rows may come in any order), keyed by the period's text
  // value: -1 (omega 0) skipped, 0 the infinite frequency.
  std::map<double, core::Matrix66> a_by_per, b_by_per;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto v = Fields(path, n, line, {4, 5}, "PER I J A [B] (WAMIT .1)");
    const int i = Dof(path, n, v[1]), j = Dof(path, n, v[2]);
    const double per = v[0];
    if (per < 0.0) continue;  // omega = 0: not used
    if (per > 0.0 && v.size() != 5) throw InputError("expected PER I J A B for a period > 0, found 4 numbers", {path, n, 0, -1});
    a_by_per.try_emplace(per, core::Matrix66::Zero()).first->second(i, j) = v[3];
    if (per > 0.0) b_by_per.try_emplace(per, core::Matrix66::Zero()).first->second(i, j) = v[4];
  }
  if (n == 0) throw InputError("the WAMIT .1 file is empty", {path});
  if (auto it = a_by_per.find(0.0); it != a_by_per.end()) {
    b.added_mass_infinite = rho * it->second;
    b.has_infinite = true;
  }
  // Ascending omega = descending period.
  for (auto it = b_by_per.rbegin(); it != b_by_per.rend(); ++it) {
    const double w = 2.0 * std::numbers::pi / it->first;
    b.omega_rad_s.push_back(w);
    b.added_mass.push_back(rho * a_by_per.at(it->first));
    b.damping.push_back(rho * w * it->second);
  }
  if (b.omega_rad_s.size() < 2)
    throw InputError("expected at least two wave periods in the WAMIT .1 file, found " + std::to_string(b.omega_rad_s.size()), {path});

  const std::string stem = path.size() > 2 && path.substr(path.size() - 2) == ".1" ? path.substr(0, path.size() - 2) : path;
  // The .hst beside it: I J C, C / (rho g L^k).
  if (std::ifstream hst(stem + ".hst"); hst) {
    b.hydrostatics_file = stem + ".hst";
    n = 0;
    while (std::getline(hst, line)) {
      ++n;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const auto v = Fields(b.hydrostatics_file, n, line, {3}, "I J C (WAMIT .hst)");
      b.stiffness(Dof(b.hydrostatics_file, n, v[0]), Dof(b.hydrostatics_file, n, v[1])) = rho * g * v[2];
    }
  }
  // The .3 beside it.
  b.excitation_file = stem + ".3";
  std::ifstream x3(b.excitation_file);
  if (!x3) {
    b.excitation_file.clear();
    return b;
  }
  std::map<double, std::map<double, std::array<std::complex<double>, 6>>> x_by_per;  // period -> heading (deg) -> X
  n = 0;
  while (std::getline(x3, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto v = Fields(b.excitation_file, n, line, {7}, "PER BETA I Mod Pha Re Im (WAMIT .3)");
    if (!(v[0] > 0.0)) continue;  // the limits carry no excitation
    if (!b_by_per.count(v[0]))
      throw InputError("the period " + std::to_string(v[0]) + " s is not in " + path, {b.excitation_file, n, 0, -1});
    double beta = std::fmod(v[1], 360.0);
    if (beta < 0.0) beta += 360.0;
    auto& row = x_by_per[v[0]].try_emplace(beta).first->second;
    row[static_cast<std::size_t>(Dof(b.excitation_file, n, v[2]))] = rho * g * std::complex<double>(v[5], v[6]);
  }
  if (x_by_per.size() != b_by_per.size())
    throw InputError("expected the excitation at each of the " + std::to_string(b_by_per.size()) + " periods of " + path + ", found " +
                         std::to_string(x_by_per.size()),
                     {b.excitation_file});
  for (const auto& [beta, row] : x_by_per.begin()->second) b.headings_rad.push_back(beta * std::numbers::pi / 180.0);
  for (auto it = x_by_per.rbegin(); it != x_by_per.rend(); ++it) {
    if (it->second.size() != b.headings_rad.size())
      throw InputError("the period " + std::to_string(it->first) + " s has " + std::to_string(it->second.size()) + " headings, the first " +
                           std::to_string(b.headings_rad.size()),
                       {b.excitation_file});
    core::Matrix6Xcd x(6, static_cast<Eigen::Index>(b.headings_rad.size()));
    Eigen::Index k = 0;
    for (const auto& [beta, row] : it->second) {
      for (std::size_t i = 0; i < 6; ++i) x(static_cast<Eigen::Index>(i), k) = row[i];
      ++k;
    }
    b.excitation.push_back(x);
  }
  return b;
}

}  // namespace breach::database
