// breach resonance: the piston and sloshing resonances of a damaged case's flooded compartments
// (loading/resonance.h, docs/theory/resonance.md).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "breach/core/atomic_file.h"
#include "breach/core/case_file.h"
#include "breach/core/error.h"
#include "breach/core/format.h"
#include "breach/core/units.h"
#include "breach/database/bem_checkpoint.h"
#include "breach/loading/resonance.h"
#include "breach/report/resonance.h"
#include "breach/report/run.h"
#include "commands.h"

namespace breach::app {
namespace {

using core::InputError;

struct ResonanceArgs {
  std::string case_path, condition = "damaged", omega, heading, field, plot, output, periods = "4:25";
  double panel_size_m = 0.0, fine_panel_size_m = 0.0;
  std::size_t max_panels = 40'000;
  int max_solves = 8;
  double tolerance = 0.002;
  bool json = false, quiet = false, restart = false;
};

int Run(const ResonanceArgs& a) {
  if (core::FileExtension(a.case_path) != "toml") throw InputError("resonance: needs a case file (.toml) with compartments and openings, got '" + a.case_path + "'");
  if (a.condition.rfind("damaged", 0) != 0)
    throw InputError("resonance: --condition must be damaged or damaged:NAME (the resonances are those of a flooded compartment), got '" + a.condition + "'");
  if (!(a.tolerance > 0.0) || a.tolerance > 0.1) throw InputError("resonance: --tolerance must be in (0, 0.1] (a fraction of omega), got " + core::FormatNumber(a.tolerance));
  std::vector<double> periods;
  if (const auto colon = a.periods.find(':'); colon != std::string::npos) {
    try {
      periods = {std::stod(a.periods.substr(0, colon)), std::stod(a.periods.substr(colon + 1))};
    } catch (const std::exception&) {
      periods.clear();
    }
  }
  if (periods.size() != 2 || !(periods[0] > 0.0) || !(periods[1] > periods[0]))
    throw InputError("resonance: --periods is TMIN:TMAX in seconds with 0 < TMIN < TMAX, got '" + a.periods + "'");
  const core::Case cs = core::LoadCase(a.case_path);
  if (cs.compartments.empty() || cs.openings.empty())
    throw InputError(std::string("resonance: the case has no ") + (cs.compartments.empty() ? "[[compartment]]" : "[[opening]]") +
                         " entry: without a flooded compartment open to the sea there is no interior water to resonate",
                     {a.case_path, 0, 0, -1});

  BemRequest req;
  req.input = a.case_path;
  req.condition = a.condition;
  req.panel_size_m = a.panel_size_m;
  req.fine_panel_size_m = a.fine_panel_size_m;
  req.max_panels = a.max_panels;
  req.no_limits = true;
  req.quiet = a.quiet;
  req.table = false;
  req.restart = a.restart;
  req.output = a.output;
  req.cache = !a.output.empty();
  req.omega_rad_s = !a.omega.empty() ? ParseList(a.omega, "--omega") : (cs.bem ? cs.bem->omega_rad_s : std::vector<double>{});
  if (req.omega_rad_s.empty())
    throw InputError("resonance: give the frequencies to search with --omega (the case has no [bem] omega_rad_s)", {a.case_path, 0, 0, -1});
  if (req.omega_rad_s.size() < 3) throw InputError("resonance: --omega needs at least 3 frequencies to find a peak");
  req.headings_deg = !a.heading.empty() ? ParseList(a.heading, "--heading")
                                        : (cs.bem && !cs.bem->headings_deg.empty() ? cs.bem->headings_deg : std::vector<double>{90.0});
  const std::vector<core::Vec3> user_points = ParsePoints(a.field, "--field");
  req.field_points_m = user_points;

  std::optional<loading::ResonanceSetup> setup;
  std::optional<loading::ResonanceAnalysis> analysis;
  report::ResonanceContext context;
  context.title = cs.ship.name + " (" + a.condition + ")";
  context.heading_rad = req.headings_deg.front() * core::kPi / 180.0;
  context.period_min_s = periods[0];
  context.period_max_s = periods[1];
  const std::vector<double> user_omega = req.omega_rad_s;
  // Before any solve: the flooded surface, the estimates, and the frequencies with them.
  req.on_damaged = [&](const loading::DamagedCondition& d, const loading::DamagedBody& body, BemRequest& r) {
    const double g = cs.environment.g_m_s2;
    setup = loading::ResonanceSetupOf(d, body, g);
    if (!user_points.empty()) setup = loading::WithFieldPoints(*setup, body, user_points);
    r.field_points_m = setup->surface.points;
    const double lo = *std::min_element(user_omega.begin(), user_omega.end()), hi = *std::max_element(user_omega.begin(), user_omega.end());
    std::string all;
    bool any = false;
    for (const auto& e : setup->estimates) {
      all += (all.empty() ? "" : ", ") + e.name + " " + core::FormatNumber(e.omega_rad_s);
      if (e.omega_rad_s < lo || e.omega_rad_s > hi) continue;
      any = true;
      // Each estimate inside the range becomes a frequency of the grid (a peak near it is then
      // bracketed closely from the start).
      if (std::none_of(r.omega_rad_s.begin(), r.omega_rad_s.end(), [&](double w) { return std::abs(w - e.omega_rad_s) < 1e-3 * e.omega_rad_s; }))
        r.omega_rad_s.push_back(e.omega_rad_s);
    }
    if (!any)
      throw InputError("resonance: the frequencies " + core::FormatNumber(lo) + "-" + core::FormatNumber(hi) + " rad/s miss every estimate (" + all +
                           " rad/s): give a range that holds them with --omega",
                       {a.case_path, 0, 0, -1});
    std::sort(r.omega_rad_s.begin(), r.omega_rad_s.end());
  };
  req.on_result = [&](const bem::Sweep& sweep, const bem::SweepResult& result) {
    if (!a.quiet) std::fprintf(stderr, "resonance: refining the peaks (at most %d solves each)...\n", a.max_solves);
    analysis = AnalyseResonanceCached(*setup, sweep, result, a.tolerance, a.max_solves, a.output.empty() ? "" : a.output + ".resonance-cache", a.quiet);
    if (const auto roll = report::RollNaturalPeriod(sweep.spec(), result); roll && roll->why.empty()) context.roll_period_s = roll->period_s;
  };
  const loading::LoadingCondition intact = ConditionWithDamage(a.case_path, a.condition);
  RunDamagedBemSweep(req, intact, loading::AnalyseDamage(intact));
  if (!analysis) throw InputError("resonance: the sweep stopped before it finished; rerun the same command to continue");
  if (!a.plot.empty()) {
    report::PlotResonance(a.plot, *analysis, context);
    std::fprintf(stderr, "resonance: picture %s\n", a.plot.c_str());
  }
  if (a.json)
    PrintJson(report::ResonanceJson(*analysis, context));
  else
    report::PrintResonance(*analysis, context);
  return kExitOk;
}

}  // namespace

loading::ResonanceAnalysis AnalyseResonanceCached(const loading::ResonanceSetup& setup, const bem::Sweep& sweep, const bem::SweepResult& result,
                                                  double tolerance, int max_solves, const std::string& cache_path, bool quiet) {
  nlohmann::json key = database::SweepKey(sweep, ProgramIdentity());
  key["resonance_tolerance"] = tolerance;
  key["resonance_max_solves"] = max_solves;
  std::map<double, Eigen::MatrixXcd> held;
  std::size_t reused = 0, solved = 0;
  const std::size_t rows = setup.surface.points.size(), cols = sweep.spec().options.headings_rad.size();
  if (!cache_path.empty() && std::filesystem::exists(cache_path)) {
    try {
      std::ifstream in(cache_path);
      const nlohmann::json j = nlohmann::json::parse(in);
      if (j.at("key") == key)
        for (const auto& s : j.at("samples")) {
          const auto re = s.at("re").get<std::vector<double>>(), im = s.at("im").get<std::vector<double>>();
          if (re.size() != rows * cols || im.size() != re.size()) continue;
          Eigen::MatrixXcd e(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
          for (std::size_t k = 0; k < re.size(); ++k) e(static_cast<Eigen::Index>(k % rows), static_cast<Eigen::Index>(k / rows)) = {re[k], im[k]};
          held[s.at("omega_rad_s").get<double>()] = e;
        }
    } catch (const std::exception&) {
      held.clear();  // unreadable: recomputed and rewritten
    }
  }
  std::map<double, Eigen::MatrixXcd> used;
  auto solve = [&](double w) {
    Eigen::MatrixXcd e;
    if (const auto it = held.find(w); it != held.end()) {
      e = it->second;
      ++reused;
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      e = sweep.SolveFrequency(w).field->eta_fixed;
      ++solved;
      if (!quiet)
        std::fprintf(stderr, "resonance: omega %.5f rad/s solved for a peak in %.1f s\n", w,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    used[w] = e;
    return e;
  };
  loading::ResonanceAnalysis a = loading::AnalyseResonance(setup, sweep, result.frequencies, tolerance, max_solves, solve);
  if (!quiet && reused > 0)
    std::fprintf(stderr, "resonance: %zu of the peaks' %zu frequencies from the cache %s\n", reused, reused + solved, cache_path.c_str());
  if (!cache_path.empty() && solved > 0) {
    nlohmann::json j;
    j["format"] = "breach resonance cache 1";
    j["key"] = key;
    j["samples"] = nlohmann::json::array();
    for (const auto& [w, e] : used) {
      std::vector<double> re, im;
      for (Eigen::Index c = 0; c < e.cols(); ++c)
        for (Eigen::Index r = 0; r < e.rows(); ++r) {
          re.push_back(e(r, c).real());
          im.push_back(e(r, c).imag());
        }
      j["samples"].push_back({{"omega_rad_s", w}, {"re", re}, {"im", im}});
    }
    core::WriteFileAtomically(cache_path, [&](std::ostream& o) { o << j.dump(); });
  }
  return a;
}

void AddResonanceCommand(CLI::App& app, Runner* run) {
  auto args = std::make_shared<ResonanceArgs>();
  CLI::App* c = app.add_subcommand("resonance", "Piston-mode and sloshing resonances of a damaged case's flooded compartments (interior elevation RAO)");
  c->add_option("case", args->case_path, "Case file (.toml) with [[compartment]] and [[opening]] entries")->required();
  c->add_option("--condition", args->condition, "damaged (every shell opening; the default) or damaged:NAME (through the shell opening NAME alone)");
  c->add_option("--omega", args->omega, "Frequencies to search in rad/s: a,b,c or start:stop:count (default: the case's [bem] omega_rad_s); the estimates inside the range are added");
  c->add_option("--heading", args->heading, "Wave headings in degrees (default: the case's [bem] headings_deg, else 90)");
  c->add_option("--field", args->field, "Field points 'x,y,0/...' (m, earth frame at the damaged equilibrium) on the flooded free surface instead of its panels' centroids");
  c->add_option("--periods", args->periods, "Wave periods of interest TMIN:TMAX in s (default 4:25): the resonances inside are listed");
  c->add_option("--tolerance", args->tolerance, "Refine each peak until its frequency moves less than this fraction of omega (default 0.002)");
  c->add_option("--max-solves", args->max_solves, "At most this many extra frequencies solved per peak (default 8)");
  c->add_option("--panel-size", args->panel_size_m, "The remeshing panel size in m (default: the case's [bem] damaged_panel_size_m, else from the hull mesh)");
  c->add_option("--fine-panel-size", args->fine_panel_size_m, "The panel size over the flooded compartments (default: the case's [bem] damaged_fine_panel_size_m)");
  c->add_option("--max-panels", args->max_panels, "Refuse more panels than this (default 40000)");
  c->add_option("-o,--output", args->output, "Keep the grid's panel-method results in this file (.h5 or .json) and a cache beside it: a rerun solves only what changed");
  c->add_option("--plot", args->plot, "Picture of the interior elevation RAO with the peaks and estimates marked (.png)");
  c->add_flag("--json", args->json, "Print the results as JSON on stdout");
  c->add_flag("--quiet", args->quiet, "No progress line");
  c->add_flag("--restart", args->restart, "Discard the cache of an earlier run");
  c->callback([run, args] { *run = [args] { return Run(*args); }; });
}

}  // namespace breach::app
