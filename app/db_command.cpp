// `breach db build CASE -o ship.h5`: the hydrodynamic database over the case's [database] axes
// (conditions x heel x omega x heading): per (condition, heel) the equilibrium at that heel, the
// body for the panel method (intact: the wetted hull and its lid; damaged: the reshaped hull with
// its plating as thin walls) and a sweep whose checkpoint is kept in OUTPUT.parts/ until the
// database is written (a rerun recomputes nothing finished); then one file (docs/database.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bem_support.h"
#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/database/bem_checkpoint.h"
#include "breach/database/hydro_db.h"
#include "breach/loading/damage.h"
#include "commands.h"

namespace breach::app {
namespace {

using core::InputError;

struct DbArgs {
  std::string case_path, output;
  bool quiet = false, restart = false;
  std::size_t max_panels = 40'000;
};

int BuildDatabase(const DbArgs& a) {
  if (core::FileExtension(a.case_path) != "toml") throw InputError("db build: expected a case file (.toml), found '" + a.case_path + "'");
  if (core::FileExtension(a.output) != "h5") throw InputError("db build: -o must name an .h5 file, found '" + a.output + "'");
  const auto out_dir = std::filesystem::absolute(a.output).parent_path();
  if (!std::filesystem::is_directory(out_dir)) throw InputError("db build: the folder of '" + a.output + "' does not exist (nothing was computed)");
  const core::Case cs = core::LoadCase(a.case_path);
  core::DatabaseSpec spec = cs.database.value_or(core::DatabaseSpec{});
  // Defaults: the [bem] lists; intact, and damaged when the case has a damage.
  if (spec.omega_rad_s.empty() && cs.bem) spec.omega_rad_s = cs.bem->omega_rad_s;
  if (spec.headings_deg.empty()) spec.headings_deg = cs.bem && !cs.bem->headings_deg.empty() ? cs.bem->headings_deg : std::vector<double>{0.0};
  if (spec.omega_rad_s.empty()) throw InputError("db build: the case has no frequencies ([database] omega_rad_s or [bem] omega_rad_s)", {a.case_path, 0, 0, -1});
  const bool has_damage = !cs.compartments.empty() && !cs.openings.empty();
  if (spec.conditions.empty()) spec.conditions = has_damage ? std::vector<std::string>{"intact", "damaged"} : std::vector<std::string>{"intact"};
  for (const auto& c : spec.conditions)
    if (c != "intact" && !has_damage) throw InputError("db build: condition '" + c + "' needs [[compartment]] and [[opening]] entries", {a.case_path, spec.line, 0, -1});

  database::DatabaseAxes axes;
  axes.conditions = spec.conditions;
  for (double h : spec.heel_deg) axes.heel_rad.push_back(core::DegToRad(h));
  axes.omega_rad_s = spec.omega_rad_s;
  for (double b : spec.headings_deg) axes.headings_rad.push_back(core::DegToRad(b));
  const std::string parts = a.output + ".parts";
  std::filesystem::create_directories(parts);
  std::vector<database::DatabaseEntry> entries;
  const std::size_t total = axes.conditions.size() * axes.heel_rad.size();
  std::size_t done = 0;
  loading::LoadingCondition first = loading::LoadCondition(a.case_path);
  for (std::size_t c = 0; c < axes.conditions.size(); ++c) {
    const std::string& name = axes.conditions[c];
    const bool damaged = name != "intact";
    const loading::LoadingCondition st = damaged ? ConditionWithDamage(a.case_path, name) : first;
    std::optional<loading::DamagedCondition> dmg;
    if (damaged) dmg = loading::AnalyseDamage(st);
    for (std::size_t h = 0; h < axes.heel_rad.size(); ++h) {
      ++done;
      std::fprintf(stderr, "db: %s at heel %g deg (%zu of %zu)\n", name.c_str(), spec.heel_deg[h], done, total);
      const meshtool::Equilibrium eq = loading::EquilibriumAtHeel(st, dmg ? &*dmg : nullptr, axes.heel_rad[h]);
      BemRequest req;
      req.input = a.case_path;
      req.omega_rad_s = axes.omega_rad_s;
      req.headings_deg = spec.headings_deg;
      req.lid = cs.bem ? cs.bem->lid : "auto";
      req.quiet = a.quiet;
      database::DatabaseEntry e;
      e.condition = c;
      e.heel = h;
      e.z_m = eq.position.z_m;
      e.trim_rad = eq.position.trim_rad;
      std::optional<loading::DamagedBody> body;
      loading::FloatingBody intact_body;
      core::Mesh lid, thin;
      bem::SymmetryPlanes planes;
      if (damaged) {
        body = loading::DamagedBodyOf(st, *dmg, spec.panel_size_m, a.max_panels, &eq);
        lid = LidMode(req) == "none" ? core::Mesh{} : body->lid;
        thin = body->plating;
      } else {
        intact_body = loading::BodyAtEquilibrium(st, eq);
      }
      const loading::FloatingBody& fb = damaged ? body->body : intact_body;
      const bem::SweepSpec sspec = SweepSpecOf(req, fb);
      if (!damaged) {
        const LidAndSymmetry ls = LidOf(req, fb.wet, sspec, true);
        lid = ls.lid;
        planes = ls.planes;
      }
      CheckMemory(sspec, fb.wet.mesh.num_panels() + thin.num_panels(), lid.num_panels());
      const bem::Sweep sweep(fb.wet.mesh, lid, sspec, planes, thin);
      char part[64];
      std::snprintf(part, sizeof part, "/c%zu-h%zu.checkpoint", c, h);
      database::BemCheckpoint checkpoint(parts + part, database::SweepKey(sweep, std::string("breach ") + BREACH_VERSION), a.restart, true);
      TellResume(checkpoint);
      BemProgress progress(a.quiet, std::nullopt, fb.wet.mesh.num_panels() + thin.num_panels());
      std::vector<bem::SweepObserver*> observers{&progress, &checkpoint};
      InterruptToStop interrupt;
      e.result = sweep.Run(observers);
      if (!e.result.complete) {
        std::fprintf(stderr, "db: stopped by Ctrl-C; %s keeps every finished frequency: rerun the same command to continue\n", parts.c_str());
        return kExitIncomplete;
      }
      TellSanity(e.result);
      e.mass = *fb.mass;
      e.stiffness = *fb.stiffness;
      e.body_panels = fb.wet.mesh.num_panels();
      e.thin_panels = thin.num_panels();
      e.lid_panels = lid.num_panels();
      entries.push_back(std::move(e));
    }
  }
  database::DatabaseProvenance prov;
  prov.program = std::string("breach ") + BREACH_VERSION;
  prov.case_path = a.case_path;
  {
    std::ifstream in(a.case_path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    prov.case_text = ss.str();
  }
  prov.mesh_hash = core::GeometryHash({&first.hull});
  prov.rho_kg_m3 = cs.environment.rho_kg_m3;
  prov.g_m_s2 = cs.environment.g_m_s2;
  prov.depth_m = cs.environment.water_depth_m.value_or(std::numeric_limits<double>::infinity());
  database::WriteDatabase(a.output, axes, entries, prov);
  std::error_code ec;
  std::filesystem::remove_all(parts, ec);
  std::fprintf(stderr, "db: wrote %s (%zu conditions x %zu heels x %zu frequencies x %zu headings)\n", a.output.c_str(), axes.conditions.size(), axes.heel_rad.size(),
               axes.omega_rad_s.size(), axes.headings_rad.size());
  return kExitOk;
}

int DatabaseInfo(const std::string& path, bool json) {
  const database::DatabaseSummary d = database::ReadDatabaseSummary(path);
  std::vector<double> heel_deg, heading_deg;
  for (double h : d.axes.heel_rad) heel_deg.push_back(core::RadToDeg(h));
  for (double h : d.axes.headings_rad) heading_deg.push_back(core::RadToDeg(h));
  const std::size_t nh = heel_deg.size();
  if (json) {
    nlohmann::json j{{"file", path},         {"schema", d.schema}, {"program", d.program}, {"case", d.case_path}, {"mesh_hash", d.mesh_hash},
                     {"rho_kg_m3", d.rho_kg_m3}, {"g_m_s2", d.g_m_s2}, {"water_depth_m", d.depth_m}, {"conditions", d.axes.conditions},
                     {"heel_deg", heel_deg}, {"omega_rad_s", d.axes.omega_rad_s}, {"headings_deg", heading_deg}};
    for (std::size_t c = 0; c < d.axes.conditions.size(); ++c)
      for (std::size_t h = 0; h < nh; ++h) {
        const std::size_t k = c * nh + h;
        j["entries"].push_back({{"condition", d.axes.conditions[c]}, {"heel_deg", heel_deg[h]}, {"z_m", d.z_m[k]}, {"trim_deg", core::RadToDeg(d.trim_rad[k])},
                                {"body_panels", d.body_panels[k]}, {"thin_panels", d.thin_panels[k]}, {"lid_panels", d.lid_panels[k]},
                                {"frequencies_failing_sanity", d.sanity_failures[k]}});
      }
    PrintJson(j);
    return kExitOk;
  }
  std::printf("%s: %s, written by %s from %s (hull %s)\n", path.c_str(), d.schema.c_str(), d.program.c_str(), d.case_path.c_str(), d.mesh_hash.c_str());
  std::printf("  rho %.6g kg/m^3, g %.6g m/s^2, water depth %s\n", d.rho_kg_m3, d.g_m_s2, d.depth_m < 0 ? "infinite" : (std::to_string(d.depth_m) + " m").c_str());
  std::printf("  %zu condition(s) x %zu heel(s) x %zu frequencies (%.4g to %.4g rad/s) x %zu heading(s)\n", d.axes.conditions.size(), nh, d.axes.omega_rad_s.size(),
              d.axes.omega_rad_s.front(), d.axes.omega_rad_s.back(), heading_deg.size());
  std::printf("  %-18s %9s %10s %9s %8s %8s %8s %s\n", "condition", "heel deg", "z m", "trim deg", "body", "thin", "lid", "failing sanity");
  for (std::size_t c = 0; c < d.axes.conditions.size(); ++c)
    for (std::size_t h = 0; h < nh; ++h) {
      const std::size_t k = c * nh + h;
      std::printf("  %-18s %9.3f %10.4f %9.4f %8.0f %8.0f %8.0f %.0f of %zu\n", d.axes.conditions[c].c_str(), heel_deg[h], d.z_m[k], core::RadToDeg(d.trim_rad[k]), d.body_panels[k],
                  d.thin_panels[k], d.lid_panels[k], d.sanity_failures[k], d.axes.omega_rad_s.size());
    }
  return kExitOk;
}

}  // namespace

void AddDatabaseCommands(CLI::App& app, Runner* run) {
  auto* db = app.add_subcommand("db", "The hydrodynamic database: conditions x heel x frequency x heading in one HDF5 file");
  db->require_subcommand(1);
  auto args = std::make_shared<DbArgs>();
  auto* b = db->add_subcommand("build", "Build the database of a case's [database] section (docs/database.md, docs/case-file.md)");
  b->add_option("case", args->case_path, "Case file (.toml)")->required();
  b->add_option("-o,--output", args->output, "The database (.h5; netCDF-4 conventions, readable by xarray)")->required();
  b->add_flag("--quiet", args->quiet, "No progress lines within each sweep");
  b->add_flag("--restart", args->restart, "Discard the finished parts of an earlier, unfinished build (OUTPUT.parts/) instead of resuming");
  b->add_option("--max-panels", args->max_panels, "Damaged conditions: refuse more panels than this (default 40000)");
  b->callback([run, args] { *run = [args] { return BuildDatabase(*args); }; });
  auto info_path = std::make_shared<std::string>();
  auto info_json = std::make_shared<bool>(false);
  auto* i = db->add_subcommand("info", "What a database file holds: axes, provenance, per condition and heel the equilibrium, size and sanity");
  i->add_option("database", *info_path, "Database (.h5, from breach db build)")->required();
  i->add_flag("--json", *info_json, "Print one JSON object on stdout");
  i->callback([run, info_path, info_json] { *run = [info_path, info_json] { return DatabaseInfo(*info_path, *info_json); }; });
}

}  // namespace breach::app
