// Reads the per-period blocks of a WAMIT .out file (the reference runs in tests/data/bem): added mass
// and damping (non-dimensional, L = 1: A / rho, B / (rho omega)), Haskind and diffraction exciting
// forces (X / (rho g A), modulus and phase in degrees) and motion RAOs for the first heading.
#pragma once

#include <array>
#include <complex>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace breach::test {

struct WamitPeriod {
  double period_s = 0.0, wavenumber = 0.0;
  double a[6][6] = {}, b[6][6] = {};
  bool has_a[6][6] = {};
  std::array<double, 6> haskind_mod{}, haskind_pha{}, diffraction_mod{}, diffraction_pha{};
  std::array<double, 6> rao_mod{}, rao_pha{};  // motion RAOs (first heading), when WAMIT printed them
  bool has_haskind = false, has_diffraction = false, has_rao = false;
};

inline std::vector<WamitPeriod> ReadWamitOut(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<WamitPeriod> out;
  std::string line;
  enum { kNone, kAddedMass, kHaskind, kDiffraction, kRao } section = kNone;
  while (std::getline(in, line)) {
    if (line.find("Wave period (sec) =") != std::string::npos) {
      WamitPeriod p;
      const auto e = line.find('=');
      std::istringstream s(line.substr(e + 1));
      s >> p.period_s;
      const auto k = line.find('=', e + 1);
      p.wavenumber = std::stod(line.substr(k + 1));
      out.push_back(p);
      section = kNone;
      continue;
    }
    if (out.empty()) continue;
    if (line.find("ADDED-MASS AND DAMPING") != std::string::npos) { section = kAddedMass; continue; }
    if (line.find("HASKIND EXCITING") != std::string::npos) { section = kHaskind; out.back().has_haskind = true; continue; }
    if (line.find("DIFFRACTION EXCITING") != std::string::npos) { section = kDiffraction; out.back().has_diffraction = true; continue; }
    if (line.find("RESPONSE AMPLITUDE") != std::string::npos) { section = kRao; out.back().has_rao = true; continue; }
    if (line.find("HYDRODYNAMIC PRESSURE") != std::string::npos ||
        line.find("*****") != std::string::npos || line.find("DRIFT") != std::string::npos) {
      section = kNone;
      continue;
    }
    std::istringstream s(line);
    if (section == kAddedMass) {
      int i, j;
      double a, b;
      if (s >> i >> j >> a >> b) {
        out.back().a[i - 1][j - 1] = a;
        out.back().b[i - 1][j - 1] = b;
        out.back().has_a[i - 1][j - 1] = true;
      }
    } else if (section == kRao) {
      int i;
      double m, ph;
      if (s >> i >> m >> ph && i >= 1 && i <= 6) {
        out.back().rao_mod[static_cast<std::size_t>(i - 1)] = m;
        out.back().rao_pha[static_cast<std::size_t>(i - 1)] = ph;
      }
    } else if (section == kHaskind || section == kDiffraction) {
      int i;
      double m, ph;
      if (s >> i >> m >> ph && i >= 1 && i <= 6) {
        if (section == kHaskind) {
          out.back().haskind_mod[static_cast<std::size_t>(i - 1)] = m;
          out.back().haskind_pha[static_cast<std::size_t>(i - 1)] = ph;
        } else {
          out.back().diffraction_mod[static_cast<std::size_t>(i - 1)] = m;
          out.back().diffraction_pha[static_cast<std::size_t>(i - 1)] = ph;
        }
      }
    }
  }
  return out;
}

}  // namespace breach::test
