// `breach simulate CASE` (one time-domain simulation of the case's [simulation] section: time
// series in HDF5 and CSV, a picture) and `breach ttc CASE` (until capsize or the end time, and
// sweeps over wave parameters and seeds: TTC table, probability of capsize, a picture).
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>

#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/progress.h"
#include "breach/core/units.h"
#include "breach/loading/simulation.h"
#include "breach/meshtool/render.h"
#include "breach/report/plot.h"
#include "breach/report/time_series.h"
#include "commands.h"
#include "mpi_session.h"

namespace breach::app {
namespace {

struct SimulateArgs {
  std::string input, output, csv, plot;
  std::optional<double> duration, amplitude, period, hs, tp, heading;
  std::optional<std::uint64_t> seed;
  bool json = false, quiet = false;
  // ttc
  std::vector<std::string> sweeps;
  std::size_t seeds = 1;
  int threads = 0;
};

std::string G(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

loading::SimulationOverrides OverridesOf(const SimulateArgs& a) {
  loading::SimulationOverrides o;
  o.duration_s = a.duration;
  o.amplitude_m = a.amplitude;
  o.period_s = a.period;
  o.hs_m = a.hs;
  o.tp_s = a.tp;
  o.heading_deg = a.heading;
  o.seed = a.seed;
  return o;
}

std::string DofList(const std::array<bool, 6>& active) {
  const char* names[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  std::string s;
  for (int k = 0; k < 6; ++k)
    if (active[static_cast<std::size_t>(k)]) s += (s.empty() ? "" : ", ") + std::string(names[k]);
  return s;
}

}  // namespace

void PrintSimulationSetup(const loading::SimulationCase& sim) {
  const auto& s = sim.setup;
  std::printf("simulate: %s, %s condition, %s\n", sim.name.c_str(), sim.condition.c_str(), sim.wave_text.c_str());
  std::printf("  start: %s; reference point at z = %.4g m, heel %.3g deg, trim %.3g deg; DOFs free: %s\n",
              sim.spec.start == "flooded" ? "damaged equilibrium, compartments flooded to the sea level" : "intact equilibrium (the damage opens at t = 0)",
              s.position0[2], core::RadToDeg(s.position0[3]), core::RadToDeg(s.position0[4]), DofList(s.active).c_str());
  std::printf("  %g s in steps of %g s (%s); nonlinear loads on %zu triangles; capsize: roll beyond %g deg, or mean heel beyond %g deg over %g s\n",
              s.t_end_s, s.dt_s, s.integrator == runtime::Integrator::kRk4 ? "RK4" : "Dormand-Prince 5(4) within each step", s.hull->triangles(),
              core::RadToDeg(s.capsize_roll_rad), core::RadToDeg(s.mean_heel_rad), s.mean_heel_window_s);
  if (s.flooding)
    for (std::size_t k = 0; k < s.flooding->compartments().size(); ++k)
      std::printf("  floodwater lump %s: capacity %.5g m^3 (permeability %.3g)\n", sim.compartment_names[k].c_str(), s.flooding->compartments()[k].capacity_m3(),
                  s.flooding->compartments()[k].permeability());
  for (const auto& n : sim.notes) std::printf("  note: %s\n", n.c_str());
}


nlohmann::json SimulationJson(const loading::SimulationCase& sim, const runtime::SimulationResult& r) {
  const auto& ser = r.series;
  double max_roll = 0.0;
  for (const auto& p : ser.position) max_roll = std::max(max_roll, std::abs(p[3]));
  nlohmann::json j{{"case", sim.case_file.path},
                   {"condition", sim.condition},
                   {"sea", sim.wave_text},
                   {"outcome", r.outcome},
                   {"reason", r.reason},
                   {"simulated_s", ser.t_s.empty() ? 0.0 : ser.t_s.back()},
                   {"dt_s", sim.setup.dt_s},
                   {"steps", r.steps},
                   {"max_roll_deg", core::RadToDeg(max_roll)},
                   {"final_heel_deg", ser.position.empty() ? 0.0 : core::RadToDeg(ser.position.back()[3])},
                   {"wall_clock_s", r.time_total_s},
                   {"time_pressure_s", r.time_pressure_s},
                   {"time_radiation_s", r.time_radiation_s},
                   {"time_flooding_s", r.time_flooding_s},
                   {"time_setup_s", r.time_setup_s},
                   {"notes", sim.notes}};
  j["ttc_s"] = r.ttc_s >= 0.0 ? nlohmann::json(r.ttc_s) : nlohmann::json(nullptr);
  if (!ser.water_m3.empty()) {
    nlohmann::json w = nlohmann::json::object();
    for (std::size_t k = 0; k < sim.compartment_names.size(); ++k) w[sim.compartment_names[k]] = ser.water_m3.back()[k];
    j["final_floodwater_m3"] = w;
    j["conservation_error"] = r.worst_conservation;
    nlohmann::json im = nlohmann::json::object();
    for (std::size_t k = 0; k < sim.opening_names.size(); ++k)
      im[sim.opening_names[k]] = r.opening_immersed_s[k] >= 0.0 ? nlohmann::json(r.opening_immersed_s[k]) : nlohmann::json(nullptr);
    j["opening_first_immersed_s"] = im;
  }
  j["floodwater_events"] = r.floodwater_events;
  return j;
}

void PrintSimulationResult(const loading::SimulationCase& sim, const runtime::SimulationResult& r) {
  const auto& ser = r.series;
  double max_roll = 0.0;
  for (const auto& p : ser.position) max_roll = std::max(max_roll, std::abs(p[3]));
  const double simulated = ser.t_s.empty() ? 0.0 : ser.t_s.back();
  if (r.outcome == "capsized")
    std::printf("  CAPSIZED: time to capsize %.1f s (%s)\n", r.ttc_s, r.reason.c_str());
  else if (r.outcome == "survived")
    std::printf("  survived %.0f s%s\n", simulated, r.reason.empty() ? "" : (" (" + r.reason + ")").c_str());
  else
    std::printf("  UNSTABLE: %s; the series is kept to %.2f s\n", r.reason.c_str(), simulated);
  std::printf("  largest roll %.2f deg, final heel %.2f deg, final heave %.3f m\n", core::RadToDeg(max_roll),
              ser.position.empty() ? 0.0 : core::RadToDeg(ser.position.back()[3]), ser.position.empty() ? 0.0 : ser.position.back()[2]);
  if (!ser.water_m3.empty()) {
    for (std::size_t k = 0; k < sim.compartment_names.size(); ++k)
      std::printf("  floodwater in %s: %.5g m^3 at the end\n", sim.compartment_names[k].c_str(), ser.water_m3.back()[k]);
    std::printf("  water conserved to %.2g of the compartments' capacity\n", r.worst_conservation);
  }
  for (const auto& e : r.floodwater_events) std::printf("  floodwater model switched: %s\n", e.c_str());
  std::printf("  %zu steps in %.3g s wall clock (%.4g x real time): setup (K(t)'s state-space fits) %.3g s, nonlinear loads %.3g s, radiation and "
              "diffraction %.3g s, flooding %.3g s\n",
              r.steps, r.time_total_s, r.time_total_s > 0 ? simulated / r.time_total_s : 0.0, r.time_setup_s, r.time_pressure_s, r.time_radiation_s,
              r.time_flooding_s);
}

namespace {

void WriteOutputs(const SimulateArgs& a, const loading::SimulationCase& sim, const runtime::SimulationResult& r) {
  if (!a.output.empty()) {
    loading::WriteSimulationH5(a.output, sim, r);
    if (!a.json) std::printf("  time series (HDF5, netCDF-4 layout): %s\n", a.output.c_str());
  }
  if (!a.csv.empty()) {
    loading::WriteSimulationCsv(a.csv, sim, r);
    if (!a.json) std::printf("  time series (CSV): %s\n", a.csv.c_str());
  }
  if (!a.plot.empty()) {
    report::PlotSimulation(a.plot, sim, r);
    if (!a.json) std::printf("  picture: %s\n", a.plot.c_str());
  }
}

int Simulate(const SimulateArgs& a, bool ttc_mode) {
  const loading::LoadingCondition cond = loading::LoadCondition(a.input);
  loading::SimulationCase sim = loading::PrepareSimulation(cond, OverridesOf(a));
  sim.setup.stop_at_capsize = ttc_mode;
  if (!a.json) {
    PrintSimulationSetup(sim);
    std::fflush(stdout);
  }
  core::Progress progress(ttc_mode ? "ttc" : "simulate", 1000, a.quiet || a.json);
  sim.setup.on_step = [&](double, double f) { progress.Update(static_cast<std::size_t>(f * 1000.0)); };
  const runtime::SimulationResult r = runtime::Simulate(sim.setup);
  progress.Finish();
  if (a.json) {
    PrintJson(SimulationJson(sim, r));
  } else {
    PrintSimulationResult(sim, r);
  }
  WriteOutputs(a, sim, r);
  if (r.outcome == "unstable") return kExitNumericalError;
  return kExitOk;
}

// "name=a:b:n" or "name=a,b,c".
std::pair<std::string, std::vector<double>> ParseSweep(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw core::InputError("--sweep: expected NAME=A:B:N or NAME=A,B,..., found \"" + text + "\"");
  const std::string name = text.substr(0, eq);
  if (name != "amplitude" && name != "period" && name != "hs" && name != "tp" && name != "heading")
    throw core::InputError("--sweep: expected a name among amplitude, period (regular waves), hs, tp (irregular), heading; found \"" + name + "\"");
  return {name, ParseList(text.substr(eq + 1), "--sweep " + name)};
}


// Wilson's score interval for k successes in n trials at 95 %.
std::pair<double, double> Wilson(std::size_t k, std::size_t n) {
  if (n == 0) return {0.0, 1.0};
  const double z = 1.959963984540054, p = static_cast<double>(k) / static_cast<double>(n), nn = static_cast<double>(n);
  const double centre = (p + z * z / (2 * nn)) / (1 + z * z / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / (1 + z * z / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace

runtime::SimulationResult RunSweepCell(const loading::SimulationCase& base, loading::SimulationOverrides o,
                                       const std::vector<std::pair<std::string, double>>& values, std::uint64_t seed) {
  for (const auto& [name, v] : values) {
    if (std::isnan(v)) continue;
    if (name == "amplitude") o.amplitude_m = v;
    if (name == "period") o.period_s = v;
    if (name == "hs") o.hs_m = v;
    if (name == "tp") o.tp_s = v;
    if (name == "heading") o.heading_deg = v;
  }
  o.seed = seed;
  const auto sea = loading::MakeSea(base, o);
  runtime::SimulationSetup setup = loading::SetupWithSea(base, *sea);
  setup.on_step = nullptr;  // runs go in parallel: no shared progress callback
  return runtime::Simulate(setup);
}

std::string RunTtcCells(const loading::SimulationCase& base, const loading::SimulationOverrides& overrides,
                        const std::vector<std::pair<std::string, std::vector<double>>>& axes, std::uint64_t seed0, std::vector<TtcRun>& runs,
                        const std::vector<std::size_t>& which, int threads, core::Progress& progress) {
  std::size_t done = 0;
  std::string first_error;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::size_t q = 0; q < which.size(); ++q) {
    TtcRun& run = runs[which[q]];
    try {
      std::vector<std::pair<std::string, double>> values;
      if (axes.size() > 0) values.push_back({axes[0].first, axes[0].second[run.i]});
      if (axes.size() > 1) values.push_back({axes[1].first, axes[1].second[run.j]});
      const auto result = RunSweepCell(base, overrides, values, seed0 + run.seed);
      run.outcome = result.outcome;
      run.ttc_s = result.ttc_s;
    } catch (const std::exception& e) {
#pragma omp critical
      if (first_error.empty()) first_error = e.what();
      run.outcome = "error";
    }
#pragma omp critical
    progress.Update(++done);
  }
  progress.Finish();
  return first_error;
}

TtcMap TabulateTtc(const std::vector<std::pair<std::string, std::vector<double>>>& axes, const std::vector<TtcRun>& runs, double duration_s) {
  TtcMap m;
  m.duration_s = duration_s;
  m.names = {axes.size() > 0 ? axes[0].first : "", axes.size() > 1 ? axes[1].first : ""};
  const std::vector<double> one{std::nan("")};
  m.ax0 = axes.size() > 0 ? axes[0].second : one;
  m.ax1 = axes.size() > 1 ? axes[1].second : one;
  std::vector<std::vector<double>> ttc(m.ax0.size() * m.ax1.size());
  std::vector<std::size_t> n(ttc.size(), 0), capsized(ttc.size(), 0), unstable(ttc.size(), 0);
  for (const auto& r : runs) {
    const std::size_t c = r.i * m.ax1.size() + r.j;
    ++n[c];
    if (r.outcome == "capsized") ++capsized[c], ttc[c].push_back(r.ttc_s);
    if (r.outcome == "unstable") ++unstable[c];
  }
  m.cells = nlohmann::json::array();
  m.median_ttc_s.assign(ttc.size(), duration_s);
  for (std::size_t i = 0; i < m.ax0.size(); ++i)
    for (std::size_t j = 0; j < m.ax1.size(); ++j) {
      const std::size_t c = i * m.ax1.size() + j;
      std::sort(ttc[c].begin(), ttc[c].end());
      const auto [lo, hi] = Wilson(capsized[c], n[c]);
      const double p = n[c] ? static_cast<double>(capsized[c]) / static_cast<double>(n[c]) : 0.0;
      nlohmann::json cell{{"runs", n[c]}, {"capsized", capsized[c]}, {"unstable", unstable[c]}, {"p_capsize", p}, {"p_low", lo}, {"p_high", hi}, {"ttc_s", ttc[c]}};
      if (!m.names[0].empty()) cell[m.names[0]] = m.ax0[i];
      if (!m.names[1].empty()) cell[m.names[1]] = m.ax1[j];
      m.cells.push_back(cell);
      // The median TTC when most runs capsized; the duration (survived) otherwise.
      if (2 * capsized[c] > n[c]) m.median_ttc_s[c] = ttc[c][ttc[c].size() / 2];
    }
  return m;
}

void WriteTtcCsv(const std::string& path, const std::string& what, const TtcMap& m, const std::vector<TtcRun>& runs, std::uint64_t seed0) {
  core::WriteFileAtomically(path, [&](std::ostream& os) {
    os << "# " << what << ": one row per run; ttc_s empty when it survived " << m.duration_s << " s\n";
    os << (m.names[0].empty() ? "" : m.names[0] + ",") << (m.names[1].empty() ? "" : m.names[1] + ",") << "seed,outcome,ttc_s\n";
    for (const auto& run : runs) {
      if (!m.names[0].empty()) os << m.ax0[run.i] << ",";
      if (!m.names[1].empty()) os << m.ax1[run.j] << ",";
      os << seed0 + run.seed << "," << run.outcome << ",";
      if (run.ttc_s >= 0.0) os << run.ttc_s;
      os << "\n";
    }
  });
}

void PlotTtcMap(const std::string& path, const loading::SimulationCase& base, const TtcMap& m) {
  // The TTC map: per value of the second axis (or one curve), the median TTC against the first
  // axis; cells where it survived are drawn at the duration.
  report::PlotSpec p;
  p.title = base.name + " (" + base.condition + "): time to capsize";
  const auto label = [](const std::string& name) {
    if (name == "amplitude") return std::string("wave amplitude (m)");
    if (name == "period") return std::string("wave period (s)");
    if (name == "hs") return std::string("significant wave height (m)");
    if (name == "tp") return std::string("peak period (s)");
    if (name == "heading") return std::string("wave heading (deg)");
    return name;
  };
  p.x_label = m.names[0].empty() ? "run" : label(m.names[0]);
  p.y_label = "median time to capsize (s)";
  p.y_from_zero = true;
  const report::Rgb palette[] = {{0.0, 0.45, 0.74}, {0.85, 0.33, 0.10}, {0.47, 0.67, 0.19}, {0.49, 0.18, 0.56}, {0.30, 0.75, 0.93}};
  for (std::size_t j = 0; j < m.ax1.size(); ++j) {
    report::Series s;
    s.markers = true;
    s.colour = palette[j % 5];
    const std::string unit = m.names[1] == "period" || m.names[1] == "tp" ? " s" : m.names[1] == "heading" ? " deg" : m.names[1].empty() ? "" : " m";
    s.label = m.names[1].empty() ? "median TTC" : m.names[1] + " = " + G(m.ax1[j]) + unit;
    for (std::size_t i = 0; i < m.ax0.size(); ++i) {
      s.x.push_back(m.names[0].empty() ? static_cast<double>(i) : m.ax0[i]);
      s.y.push_back(m.median_ttc_s[i * m.ax1.size() + j]);
    }
    p.series.push_back(s);
  }
  p.notes.push_back("at " + G(m.duration_s) + " s: survived (the simulated time; curves there may lie on one another)");
  meshtool::WritePng(path, report::RenderPlot(p));
}

namespace {

int Ttc(const SimulateArgs& a) {
  if (a.sweeps.empty() && a.seeds <= 1) return Simulate(a, true);
  const MpiSession mpi;
  const bool root = mpi.rank == 0;
  const loading::LoadingCondition cond = loading::LoadCondition(a.input);
  loading::SimulationCase base = loading::PrepareSimulation(cond, OverridesOf(a));
  base.setup.stop_at_capsize = true;
  std::vector<std::pair<std::string, std::vector<double>>> axes;
  for (const auto& s : a.sweeps) axes.push_back(ParseSweep(s));
  if (axes.size() > 2) throw core::InputError("--sweep: at most two sweeps (a TTC table is two-dimensional)");
  bool regular = false, irregular = false;
  for (const auto& [name, v] : axes) {
    regular = regular || name == "amplitude" || name == "period";
    irregular = irregular || name == "hs" || name == "tp";
  }
  if (regular && irregular) throw core::InputError("--sweep: amplitude and period are for regular waves, hs and tp for irregular seas; not both");
  if (a.seeds > 1 && !(irregular || base.spec.wave == "irregular"))
    throw core::InputError("--seeds: random seeds need an irregular sea (--sweep hs=... / tp=..., or wave = \"irregular\" in the case)");
  const std::vector<double> one{std::nan("")};
  const auto& ax0 = axes.size() > 0 ? axes[0].second : one;
  const auto& ax1 = axes.size() > 1 ? axes[1].second : one;
  std::vector<TtcRun> runs;
  for (std::size_t i = 0; i < ax0.size(); ++i)
    for (std::size_t j = 0; j < ax1.size(); ++j)
      for (std::size_t k = 0; k < a.seeds; ++k) runs.push_back({i, j, k, "", -1.0});
  if (!a.json && root) {
    PrintSimulationSetup(base);
    std::printf("  sweep: %zu runs", runs.size());
    for (const auto& [name, v] : axes) std::printf(", %s over %zu values", name.c_str(), v.size());
    if (a.seeds > 1) std::printf(", %zu seeds each", a.seeds);
    std::printf("\n");
  }
  const int threads = a.threads > 0 ? a.threads : omp_get_max_threads();
  std::vector<std::size_t> mine;  // this rank's runs
  for (std::size_t r = static_cast<std::size_t>(mpi.rank); r < runs.size(); r += static_cast<std::size_t>(mpi.size)) mine.push_back(r);
  if (root && !a.json && mpi.active) std::printf("  MPI: %d ranks, %d thread(s) each\n", mpi.size, threads);
  core::Progress progress("ttc sweep", mine.size(), a.quiet || a.json || !root);
  std::string first_error = RunTtcCells(base, OverridesOf(a), axes, a.seed ? *a.seed : base.spec.seed, runs, mine, threads, progress);
  if (mpi.active) {
    // Gather: each run was computed by one rank; the others hold zeros.
    const char* codes[] = {"", "survived", "capsized", "unstable", "error"};
    std::vector<double> local(2 * runs.size(), 0.0), all(2 * runs.size(), 0.0);
    for (std::size_t r : mine) {
      int code = 4;
      for (int c = 1; c < 4; ++c)
        if (runs[r].outcome == codes[c]) code = c;
      local[2 * r] = code;
      local[2 * r + 1] = runs[r].ttc_s;
    }
    int failed = first_error.empty() ? 0 : 1, any_failed = 0;
    MPI_Allreduce(local.data(), all.data(), static_cast<int>(all.size()), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&failed, &any_failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    for (std::size_t r = 0; r < runs.size(); ++r) {
      runs[r].outcome = codes[std::clamp(static_cast<int>(all[2 * r]), 0, 4)];
      runs[r].ttc_s = all[2 * r + 1];
    }
    if (any_failed && first_error.empty()) first_error = "a run failed on another rank (its message is on that rank's stderr)";
    if (!first_error.empty()) std::fprintf(stderr, "breach ttc (rank %d): %s\n", mpi.rank, first_error.c_str());
    if (!root) return first_error.empty() ? kExitOk : kExitInputError;
  }
  if (!first_error.empty()) throw core::InputError("ttc sweep: " + first_error);
  // Per grid cell: probability of capsize within the duration, its interval, TTC statistics.
  const TtcMap map = TabulateTtc(axes, runs, base.setup.t_end_s);
  const std::string n0 = map.names[0], n1 = map.names[1];
  if (!a.json) {
    std::printf("  %-10s %-10s %6s %9s %17s %10s %10s %10s\n", n0.c_str(), n1.c_str(), "runs", "capsized", "P (95 % interval)", "TTC min", "median", "max");
    for (std::size_t i = 0; i < ax0.size(); ++i)
      for (std::size_t j = 0; j < ax1.size(); ++j) {
        const nlohmann::json& c = map.cells[i * ax1.size() + j];
        const std::vector<double> ttc = c["ttc_s"];  // sorted
        const std::size_t unstable = c["unstable"];
        char t0[32] = "-", t1[32] = "-", t2[32] = "-";
        if (!ttc.empty()) {
          std::snprintf(t0, sizeof t0, "%.0f s", ttc.front());
          std::snprintf(t1, sizeof t1, "%.0f s", ttc[ttc.size() / 2]);
          std::snprintf(t2, sizeof t2, "%.0f s", ttc.back());
        }
        char v0[32] = "", v1[32] = "";
        if (!n0.empty()) std::snprintf(v0, sizeof v0, "%.4g", ax0[i]);
        if (!n1.empty()) std::snprintf(v1, sizeof v1, "%.4g", ax1[j]);
        std::printf("  %-10s %-10s %6zu %9zu %5.2f (%.2f-%.2f) %10s %10s %10s%s\n", v0, v1, c["runs"].get<std::size_t>(), c["capsized"].get<std::size_t>(),
                    c["p_capsize"].get<double>(), c["p_low"].get<double>(), c["p_high"].get<double>(), t0, t1, t2,
                    unstable ? (" (" + std::to_string(unstable) + " unstable)").c_str() : "");
      }
  }
  if (a.json) PrintJson({{"case", a.input}, {"duration_s", base.setup.t_end_s}, {"seeds", a.seeds}, {"cells", map.cells}, {"notes", base.notes}});
  if (!a.csv.empty()) {
    WriteTtcCsv(a.csv, "breach ttc sweep of " + a.input, map, runs, a.seed ? *a.seed : base.spec.seed);
    if (!a.json) std::printf("  table (CSV): %s\n", a.csv.c_str());
  }
  if (!a.plot.empty()) {
    PlotTtcMap(a.plot, base, map);
    if (!a.json) std::printf("  picture: %s\n", a.plot.c_str());
  }
  return kExitOk;
}

void AddCommon(CLI::App* c, SimulateArgs& a) {
  c->add_option("case", a.input, "Case file (.toml) with a [simulation] section (docs/case-file.md)")->required();
  c->add_option("--duration", a.duration, "Simulated time (s; default: the case's duration_s)");
  c->add_option("--amplitude", a.amplitude, "Regular-wave amplitude (m)");
  c->add_option("--period", a.period, "Regular-wave period (s)");
  c->add_option("--hs", a.hs, "Irregular sea: significant height (m)");
  c->add_option("--tp", a.tp, "Irregular sea: peak period (s)");
  c->add_option("--heading", a.heading, "Wave heading (deg; 90: beam sea from starboard)");
  c->add_option("--seed", a.seed, "Irregular sea: the random seed");
  c->add_option("--csv", a.csv, "Write the time series (or the sweep table) as CSV")->check(OutputFile());
  c->add_option("--plot", a.plot, "Write a picture (PNG)")->check(OutputFile());
  c->add_flag("--json", a.json, "Print the result as one JSON object on stdout");
  c->add_flag("-q,--quiet", a.quiet, "No progress line");
}

}  // namespace

void AddSimulateCommands(CLI::App& app, Runner* run) {
  auto args = std::make_shared<SimulateArgs>();
  auto* sim = app.add_subcommand("simulate", "Time-domain simulation of the case in 6 DOF: nonlinear Froude-Krylov and restoring, radiation, "
                                             "flooding through the openings (rigid lumps); time series and picture");
  AddCommon(sim, *args);
  sim->add_option("-o,--output", args->output, "Write the time series (HDF5, netCDF-4 layout)")->check(OutputFile());
  sim->callback([args, run]() { *run = [args]() { return Simulate(*args, false); }; });
  auto targs = std::make_shared<SimulateArgs>();
  auto* ttc = app.add_subcommand("ttc", "Time to capsize: simulate until a capsize criterion or the end time; sweeps over wave parameters and "
                                        "seeds give the probability of capsize");
  AddCommon(ttc, *targs);
  ttc->add_option("-o,--output", targs->output, "Write the time series of a single run (HDF5)")->check(OutputFile());
  ttc->add_option("--sweep", targs->sweeps, "NAME=A:B:N or NAME=A,B,...; NAME: amplitude, period, hs, tp, heading (at most two)");
  ttc->add_option("--seeds", targs->seeds, "Random seeds per sweep cell (irregular seas)");
  ttc->add_option("--threads", targs->threads, "Parallel runs (default: the cores)");
  ttc->callback([targs, run]() { *run = [targs]() { return Ttc(*targs); }; });
}

}  // namespace breach::app
