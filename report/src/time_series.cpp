#include "breach/report/time_series.h"

#include <cmath>

#include "breach/core/units.h"
#include "breach/report/plot.h"

namespace breach::report {

namespace {

const Rgb kPalette[] = {{0.0, 0.45, 0.74}, {0.85, 0.33, 0.10}, {0.47, 0.67, 0.19}, {0.49, 0.18, 0.56}, {0.30, 0.75, 0.93}};

PlotSpec Tile(const std::string& title, const std::string& y_label) {
  PlotSpec p;
  p.title = title;
  p.x_label = "time (s)";
  p.y_label = y_label;
  p.width_px = 1000;
  p.height_px = 560;
  return p;
}

}  // namespace

void PlotSimulation(const std::string& path, const loading::SimulationCase& sim, const runtime::SimulationResult& r) {
  const auto& ser = r.series;
  const auto& t = ser.t_s;
  std::vector<meshtool::Image> tiles;
  std::string head = sim.name + " (" + sim.condition + "): ";
  {
    PlotSpec p = Tile(head + "wave and openings", "height, earth z (m)");
    if (!ser.opening_outside_m.empty() && !ser.opening_outside_m.front().empty()) {
      for (std::size_t k = 0; k < ser.opening_outside_m.front().size(); ++k) {
        Series out, bottom;
        const std::string name = k < sim.opening_names.size() ? sim.opening_names[k] : "opening " + std::to_string(k + 1);
        out.label = "sea level at " + name;
        bottom.label = "lowest point of " + name;
        out.colour = bottom.colour = kPalette[k % 5];
        bottom.dashed = true;
        for (std::size_t i = 0; i < t.size(); ++i) {
          if (std::isfinite(ser.opening_outside_m[i][k])) {
            out.x.push_back(t[i]);
            out.y.push_back(ser.opening_outside_m[i][k]);
          }
          bottom.x.push_back(t[i]);
          bottom.y.push_back(ser.opening_bottom_m[i][k]);
        }
        if (!out.x.empty()) p.series.push_back(out);
        p.series.push_back(bottom);
      }
    } else {
      Series w;
      w.label = "wave elevation above the reference point";
      w.x = t;
      w.y = ser.wave_at_o_m;
      p.series.push_back(w);
    }
    p.notes.push_back(sim.wave_text);
    tiles.push_back(RenderPlot(p));
  }
  {
    PlotSpec p = Tile(head + "heave of the reference point", "earth z (m)");
    Series h;
    h.label = "heave";
    for (std::size_t i = 0; i < t.size(); ++i) h.x.push_back(t[i]), h.y.push_back(ser.position[i][2]);
    p.series.push_back(h);
    tiles.push_back(RenderPlot(p));
  }
  {
    PlotSpec p = Tile(head + "roll", "roll (deg)");
    Series h;
    h.label = "roll (positive: starboard down)";
    for (std::size_t i = 0; i < t.size(); ++i) h.x.push_back(t[i]), h.y.push_back(core::RadToDeg(ser.position[i][3]));
    p.series.push_back(h);
    if (r.ttc_s >= 0.0) p.vlines.push_back({r.ttc_s, "capsize (" + r.reason + ")", {0.8, 0.1, 0.1}});
    p.notes.push_back(r.outcome == "capsized" ? "capsized: TTC " + std::to_string(static_cast<long>(std::lround(r.ttc_s))) + " s"
                                              : (r.outcome == "survived" ? "survived " + std::to_string(static_cast<long>(std::lround(t.back()))) + " s" : "unstable: " + r.reason));
    tiles.push_back(RenderPlot(p));
  }
  {
    PlotSpec p = Tile(head + "floodwater", "volume (m^3)");
    p.y_from_zero = true;
    if (!ser.water_m3.empty()) {
      for (std::size_t k = 0; k < ser.water_m3.front().size(); ++k) {
        Series w;
        w.label = k < sim.compartment_names.size() ? sim.compartment_names[k] : "compartment " + std::to_string(k + 1);
        w.colour = kPalette[k % 5];
        for (std::size_t i = 0; i < t.size(); ++i) w.x.push_back(t[i]), w.y.push_back(ser.water_m3[i][k]);
        p.series.push_back(w);
      }
    } else {
      Series w;
      w.label = "no flooding modelled";
      w.x = {t.front(), t.back()};
      w.y = {0.0, 0.0};
      p.series.push_back(w);
    }
    tiles.push_back(RenderPlot(p));
  }
  meshtool::WritePng(path, ComposeGrid(tiles, 2));
}

}  // namespace breach::report
