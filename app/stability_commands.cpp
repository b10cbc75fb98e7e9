// `breach hydrostatics` and `breach gz`: hydrostatics, equilibrium, GZ curves and IMO criteria.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/meshtool/hydrostatics.h"
#include "breach/meshtool/io.h"
#include "breach/report/plot.h"
#include "commands.h"
#include "stability.h"

namespace breach::app {
namespace {

using core::DegToRad;
using core::InputError;
using core::RadToDeg;
using core::Vec3;

struct HydroArgs {
  std::string input;
  std::optional<double> draft, heel_deg, trim_deg;
  bool equilibrium = false, centroid_rule = false, json = false;
};

struct GzArgs {
  std::string input, heel_range = "-10:80:1", csv, plot;
  bool fixed_trim = false, json = false;
  double axis_deg = 0.0;
};

nlohmann::json Vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

int RunHydrostatics(const HydroArgs& a) {
  StabilitySetup s = LoadStability(a.input);
  meshtool::HydrostaticsOptions o = s.options;
  o.centroid_rule = a.centroid_rule;
  nlohmann::json j;
  j["input"] = a.input;
  j["hull"] = s.info.kind == meshtool::HullKind::kClosed      ? "closed"
              : s.info.kind == meshtool::HullKind::kOpenDeck ? "open at its deck (kept dry)"
                                                               : "wetted surface cut at the waterline";
  meshtool::FloatingPosition pos;
  meshtool::Hydrostatics hs;
  if (s.info.kind == meshtool::HullKind::kWaterlineCut) {
    if (a.equilibrium || (a.heel_deg && *a.heel_deg != 0) || (a.trim_deg && *a.trim_deg != 0) ||
        (a.draft && std::abs(*a.draft - s.info.waterline_z_m) > 1e-9))
      throw InputError("this mesh is a wetted surface that ends at its waterline z = " + std::to_string(s.info.waterline_z_m) +
                           " m: it is valid only at that position (no other draft, heel, trim or equilibrium); give a closed hull for those",
                       {a.input, 0, 0, -1});
    pos.z_m = s.info.waterline_z_m;
    hs = meshtool::ComputeHydrostatics(s.hull, pos, o);
  } else if (a.equilibrium) {
    if (!o.mass_kg) throw InputError("--equilibrium needs the mass: give a case file with ship.mass_kg or ship.displacement_m3");
    meshtool::FloatingPosition start;
    start.z_m = a.draft.value_or(s.draft_guess_m);
    start.heel_rad = DegToRad(a.heel_deg.value_or(0.0));
    start.trim_rad = DegToRad(a.trim_deg.value_or(0.0));
    const auto eq = meshtool::SolveEquilibrium(s.hull, o, start);
    pos = eq.position;
    hs = eq.hydrostatics;
    j["equilibrium"] = {{"iterations", eq.iterations},
                        {"residual_force_rel", eq.residual_force_rel},
                        {"residual_moment_rel", eq.residual_moment_rel},
                        {"residual_force_n", hs.residual_force_n},
                        {"residual_moment_nm", Vec(hs.residual_moment_nm)}};
  } else {
    pos.z_m = a.draft.value_or(s.draft_guess_m);
    pos.heel_rad = DegToRad(a.heel_deg.value_or(0.0));
    pos.trim_rad = DegToRad(a.trim_deg.value_or(0.0));
    hs = meshtool::ComputeHydrostatics(s.hull, pos, o);
  }
  j["position"] = {{"z_at_pivot_m", pos.z_m}, {"heel_deg", RadToDeg(pos.heel_rad)}, {"trim_deg", RadToDeg(pos.trim_rad)},
                   {"pivot_m", Vec(o.pivot_m)}};
  j["hydrostatics"] = HydrostaticsJson(hs);
  if (a.json) {
    PrintJson(j);
  } else {
    std::printf("hydrostatics: %s (%s)\n", a.input.c_str(), j["hull"].get<std::string>().c_str());
    std::printf("  position: z = %.4f m at (x, y) = (%.3f, %.3f), heel %.4f deg, trim %.4f deg\n", pos.z_m, o.pivot_m.x(),
                o.pivot_m.y(), RadToDeg(pos.heel_rad), RadToDeg(pos.trim_rad));
    if (j.contains("equilibrium"))
      std::printf("  equilibrium in %d iterations, residuals: force %.2e, moment %.2e (relative)\n", j["equilibrium"]["iterations"].get<int>(),
                  j["equilibrium"]["residual_force_rel"].get<double>(), j["equilibrium"]["residual_moment_rel"].get<double>());
    PrintHydrostatics(hs);
  }
  return kExitOk;
}

std::vector<double> ParseRange(const std::string& text) {
  double a, b, step;
  char c1, c2;
  std::istringstream in(text);
  if (!(in >> a >> c1 >> b >> c2 >> step) || c1 != ':' || c2 != ':' || !(step > 0) || !(b >= a))
    throw InputError("--heel-range: expected FROM:TO:STEP in degrees with TO >= FROM and STEP > 0, found '" + text + "'");
  if (std::abs(a) > 180 || std::abs(b) > 180)
    throw InputError("--heel-range: heel angles beyond 180 deg are not meaningful (found '" + text + "')");
  std::vector<double> out;
  for (int i = 0;; ++i) {
    const double d = a + i * step;
    if (d > b + 1e-9 * step) break;
    out.push_back(DegToRad(d));
    if (out.size() > 100000) throw InputError("--heel-range: more than 100000 angles");
  }
  return out;
}

int RunGz(const GzArgs& a) {
  StabilitySetup s = LoadStability(a.input);
  if (s.info.kind == meshtool::HullKind::kWaterlineCut)
    throw InputError("a GZ curve needs a closed hull, or one declared open at its deck (this mesh is a wetted surface cut at its waterline)",
                     {a.input, 0, 0, -1});
  meshtool::GzOptions g;
  g.heel_rad = ParseRange(a.heel_range);
  g.free_trim = !a.fixed_trim;
  g.heel_axis_rad = DegToRad(a.axis_deg);
  g.downflooding_points_m = s.downflooding_points;
  const auto curve = meshtool::ComputeGzCurve(s.hull, s.options, g);
  const auto j = GzJson(curve);
  if (!a.csv.empty()) WriteGzCsv(a.csv, curve);
  if (!a.plot.empty()) PlotGz(a.plot, {{"intact", &curve}}, s.name);
  if (a.json) {
    PrintJson(j);
  } else {
    PrintGz(curve);
    if (!a.csv.empty()) std::printf("  table: %s\n", a.csv.c_str());
    if (!a.plot.empty()) std::printf("  plot: %s\n", a.plot.c_str());
  }
  for (const auto& p : curve.points)
    if (!p.converged) return kExitNumericalError;
  return kExitOk;
}

}  // namespace

void AddStabilityCommands(CLI::App& app, Runner* run) {
  auto h = std::make_shared<HydroArgs>();
  CLI::App* c = app.add_subcommand("hydrostatics", "Hydrostatics at a floating position, or the free-floating equilibrium");
  c->add_option("input", h->input, "Case file (.toml) or hull mesh")->required();
  c->add_option("--draft", h->draft, "Waterplane height z (m, ship frame) at the reference point's x, y");
  c->add_option("--heel", h->heel_deg, "Heel, degrees (positive = starboard down)");
  c->add_option("--trim", h->trim_deg, "Trim, degrees (positive = bow down)");
  c->add_flag("--equilibrium", h->equilibrium, "Find sinkage, heel and trim for the case's mass and centre of gravity");
  c->add_flag("--centroid-rule", h->centroid_rule, "One-point panel quadrature as WAMIT uses (for comparisons)");
  c->add_flag("--json", h->json, "Print one JSON object on stdout");
  c->callback([run, h] { *run = [h] { return RunHydrostatics(*h); }; });

  auto g = std::make_shared<GzArgs>();
  CLI::App* gz = app.add_subcommand("gz", "Intact GZ curve at constant displacement, with IMO IS Code 2008 criteria");
  gz->add_option("case", g->input, "Case file (.toml)")->required();
  gz->add_option("--heel-range", g->heel_range, "FROM:TO:STEP in degrees (default -10:80:1)");
  gz->add_flag("--fixed-trim", g->fixed_trim, "Keep the upright trim (default: free trim)");
  gz->add_option("--axis", g->axis_deg, "Heel axis direction in the ship's xy-plane, degrees from +x towards +y");
  gz->add_option("--csv", g->csv, "Write the curve as CSV");
  gz->add_option("--plot", g->plot, "Write a PNG plot of the curve and criteria");
  gz->add_flag("--json", g->json, "Print one JSON object on stdout");
  gz->callback([run, g] { *run = [g] { return RunGz(*g); }; });
}

}  // namespace breach::app
