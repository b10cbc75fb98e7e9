#include "breach/report/database_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "breach/core/dof.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/meshtool/render.h"
#include "breach/report/plot.h"

namespace breach::report {
namespace {

// Conditions by colour, heels by shade: the first condition's blues, the next's oranges, ...
Rgb Colour(std::size_t condition, std::size_t heel, std::size_t heels) {
  static const Rgb kBase[] = {{0.0, 0.45, 0.74}, {0.85, 0.33, 0.10}, {0.47, 0.67, 0.19}, {0.49, 0.18, 0.56}, {0.30, 0.75, 0.93}};
  const Rgb b = kBase[condition % 5];
  const double t = heels > 1 ? 0.6 * static_cast<double>(heel) / static_cast<double>(heels - 1) : 0.0;  // lighter with heel
  return {b[0] + t * (1.0 - b[0]) * 0.8, b[1] + t * (1.0 - b[1]) * 0.8, b[2] + t * (1.0 - b[2]) * 0.8};
}

std::string Label(const database::DatabaseSlice& s) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s, heel %g deg", s.condition.c_str(), core::RadToDeg(s.heel_rad));
  return buf;
}

// Six panels (DOFs 1..6), each a curve per slice of value(slice, sample, dof) against x(slice).
meshtool::Image Grid(const std::string& title, const std::vector<database::DatabaseSlice>& slices, const std::vector<std::size_t>& cond,
                     const std::vector<std::size_t>& heel, std::size_t heels, const std::string& x_label,
                     const std::function<const std::vector<double>&(const database::DatabaseSlice&)>& x,
                     const std::function<double(const database::DatabaseSlice&, std::size_t, int)>& value, const std::function<std::string(int)>& y_label,
                     const std::function<std::string(int)>& name) {
  std::vector<meshtool::Image> tiles;
  for (int d = 0; d < 6; ++d) {
    PlotSpec spec;
    spec.title = title + ": " + name(d);
    spec.x_label = x_label;
    spec.y_label = y_label(d);
    spec.width_px = 820;
    spec.height_px = 520;
    for (std::size_t k = 0; k < slices.size(); ++k) {
      Series s;
      s.label = Label(slices[k]);
      s.colour = Colour(cond[k], heel[k], heels);
      s.dashed = cond[k] % 2 == 1;
      s.width_px = 2.0;
      const auto& xs = x(slices[k]);
      s.markers = xs.size() < 30;
      for (std::size_t i = 0; i < xs.size(); ++i) {
        s.x.push_back(xs[i]);
        s.y.push_back(value(slices[k], i, d));
      }
      spec.series.push_back(std::move(s));
    }
    tiles.push_back(RenderPlot(spec));
  }
  return ComposeGrid(tiles, 2);
}

}  // namespace

std::vector<std::string> PlotDatabase(const std::string& dir, const std::vector<database::DatabaseSlice>& slices, std::size_t heading_index) {
  if (slices.empty()) throw core::InputError("db plot: nothing to plot");
  const auto& first = slices.front();
  if (heading_index >= first.headings_rad.size())
    throw core::InputError("db plot: heading index " + std::to_string(heading_index) + " out of range (" + std::to_string(first.headings_rad.size()) + " headings)");
  // Conditions and heels by order of appearance.
  std::vector<std::string> conditions;
  std::vector<double> heels;
  std::vector<std::size_t> cond, heel;
  for (const auto& s : slices) {
    auto c = std::find(conditions.begin(), conditions.end(), s.condition);
    if (c == conditions.end()) c = conditions.insert(conditions.end(), s.condition);
    auto h = std::find(heels.begin(), heels.end(), s.heel_rad);
    if (h == heels.end()) h = heels.insert(heels.end(), s.heel_rad);
    cond.push_back(static_cast<std::size_t>(c - conditions.begin()));
    heel.push_back(static_cast<std::size_t>(h - heels.begin()));
  }
  std::filesystem::create_directories(dir);
  std::vector<std::string> written;
  auto write = [&](const std::string& name, const meshtool::Image& image) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    meshtool::WritePng(path, image);
    written.push_back(path);
  };
  auto omega = [](const database::DatabaseSlice& s) -> const std::vector<double>& { return s.omega_rad_s; };
  auto dof = [](int d) { return std::string(core::kDofNames[static_cast<std::size_t>(d)]); };
  auto pair = [&](const char* sym) {
    return [sym, dof](int d) { return std::string(sym) + std::to_string(d + 1) + std::to_string(d + 1) + " (" + dof(d) + ")"; };
  };
  auto mass_units = [](int d) { return std::string(d < 3 ? "kg" : "kg m^2"); };
  auto damping_units = [](int d) { return std::string(d < 3 ? "kg/s" : "kg m^2/s"); };
  const std::string w_label = "omega (rad/s)";
  write("added-mass.png", Grid("added mass", slices, cond, heel, heels.size(), w_label, omega,
                               [](const database::DatabaseSlice& s, std::size_t i, int d) { return s.added_mass[i](d, d); }, mass_units, pair("A")));
  write("damping.png", Grid("radiation damping", slices, cond, heel, heels.size(), w_label, omega,
                            [](const database::DatabaseSlice& s, std::size_t i, int d) { return s.damping[i](d, d); }, damping_units, pair("B")));
  char heading[48];
  std::snprintf(heading, sizeof heading, "heading %g deg", core::RadToDeg(first.headings_rad[heading_index]));
  const auto b = static_cast<Eigen::Index>(heading_index);
  write("excitation.png", Grid(std::string("exciting force, ") + heading, slices, cond, heel, heels.size(), w_label, omega,
                               [b](const database::DatabaseSlice& s, std::size_t i, int d) { return std::abs(s.excitation[i](d, b)); },
                               [](int d) { return std::string(d < 3 ? "|X| (N/m)" : "|X| (N m/m)"); }, [dof](int d) { return "X" + std::to_string(d + 1) + " (" + dof(d) + ")"; }));
  bool rao = true;
  for (const auto& s : slices) rao &= !s.rao.empty();
  if (rao)
    write("rao.png", Grid(std::string("motion RAO, ") + heading, slices, cond, heel, heels.size(), w_label, omega,
                          [b](const database::DatabaseSlice& s, std::size_t i, int d) {
                            const double v = std::abs(s.rao[i](d, b));
                            return d < 3 ? v : core::RadToDeg(v);
                          },
                          [](int d) { return std::string(d < 3 ? "m/m" : "deg/m"); }, [dof](int d) { return "RAO " + dof(d); }));
  bool irf = true;
  for (const auto& s : slices) irf &= !s.irf.empty();
  if (irf)
    write("irf.png", Grid("radiation impulse response", slices, cond, heel, heels.size(), "t (s)",
                          [](const database::DatabaseSlice& s) -> const std::vector<double>& { return s.irf_t_s; },
                          [](const database::DatabaseSlice& s, std::size_t i, int d) { return s.irf[i](d, d); },
                          [](int d) { return std::string(d < 3 ? "kg/s^2" : "kg m^2/s^2"); }, pair("K")));
  return written;
}

}  // namespace breach::report
