// `breach db build CASE -o ship.h5`: the hydrodynamic database over the case's [database] axes
// (conditions x heel x omega x heading): per (condition, heel) the equilibrium at that heel, the
// body for the panel method (intact: the wetted hull and its lid; damaged: the reshaped hull with
// its plating as thin walls) and a sweep whose checkpoint is kept in OUTPUT.parts/ until the
// database is written (a rerun recomputes nothing finished); then one file (docs/database.md).
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <limits>
#include <array>
#include <cctype>
#include <cmath>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "bem_support.h"
#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/database/bem_checkpoint.h"
#include "breach/database/export.h"
#include "breach/database/hydro_db.h"
#include "breach/database/refine.h"
#include "breach/hrm/remesh.h"
#include "breach/report/database_plots.h"
#include "breach/runtime/radiation.h"
#include "breach/loading/damage.h"
#include "commands.h"
#include "mpi_session.h"

namespace breach::app {
namespace {

using core::InputError;

struct DbArgs {
  std::string case_path, output;
  bool quiet = false, restart = false;
  std::size_t max_panels = 40'000;
  int threads = 0;  // 0: the cores (OpenMP's default)
};

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// The flooded free surface at the database's resolution: its triangles (centroids and areas)
// gathered into square cells of the panel size over the flooded compartments, one point per cell
// at the area-weighted centroid of its triangles, standing for their area. (The waterplane cut
// has thousands of small triangles; a point per panel is what the panels resolve, and the
// elevation at each costs an influence sum over the whole body.)
struct FreeSurfaceSample {
  std::vector<core::Vec3> points;
  std::vector<double> areas;
};
FreeSurfaceSample SampleFreeSurface(const std::vector<core::Vec3>& centroids, const std::vector<double>& areas, double cell_m) {
  std::map<std::pair<long long, long long>, std::pair<core::Vec3, double>> cells;  // ordered: the same points every run
  for (std::size_t i = 0; i < centroids.size(); ++i) {
    const auto key = std::make_pair(static_cast<long long>(std::floor(centroids[i].x() / cell_m)), static_cast<long long>(std::floor(centroids[i].y() / cell_m)));
    auto& [sum, area] = cells[key];
    if (area == 0.0) sum = core::Vec3::Zero();
    sum += areas[i] * centroids[i];
    area += areas[i];
  }
  FreeSurfaceSample out;
  for (const auto& [key, value] : cells) {
    if (!(value.second > 0.0)) continue;
    core::Vec3 p = value.first / value.second;
    p.z() = 0.0;
    // Rounded as the free surface's own points are (the same bytes on every machine).
    for (int k = 0; k < 2; ++k) p[k] = std::nearbyint(p[k] / hrm::kRemeshQuantumM) * hrm::kRemeshQuantumM;
    out.points.push_back(p);
    out.areas.push_back(value.second);
  }
  return out;
}

int BuildDatabase(const DbArgs& a) {
  if (core::FileExtension(a.case_path) != "toml") throw InputError("db build: expected a case file (.toml), found '" + a.case_path + "'");
  if (core::FileExtension(a.output) != "h5") throw InputError("db build: -o must name an .h5 file, found '" + a.output + "'");
  CheckOutputFile("db build: -o", a.output);  // the command line's validator checked it too; a caller may not have
  // Under mpirun the (condition, heel, omega) solves are dealt to the ranks (docs/database.md
  // "Distributed builds"); rank 0 gathers them through the checkpoints and writes the file.
  const MpiSession mpi;
  const bool root = mpi.rank == 0;
  if (a.threads > 0) omp_set_num_threads(a.threads);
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
  // What each entry's panel problem is, kept for the refinement's further frequencies.
  struct Problem {
    loading::FloatingBody body;
    core::Mesh lid, thin;
    bem::SymmetryPlanes planes;
    bem::SweepSpec spec;
    std::string part;
  };
  std::vector<Problem> problems;
  const std::size_t total = axes.conditions.size() * axes.heel_rad.size();
  std::size_t done = 0;
  loading::LoadingCondition first = loading::LoadCondition(a.case_path);
  for (std::size_t c = 0; c < axes.conditions.size(); ++c) {
    const std::string& name = axes.conditions[c];
    const bool damaged = name != "intact";
    const loading::LoadingCondition st = damaged ? ConditionWithDamage(a.case_path, name) : first;
    std::optional<loading::DamagedCondition> dmg;
    if (damaged) dmg = loading::AnalyseDamage(st);
    {
      // The condition's GZ curve, -10 to 90 deg in 1 deg steps (the damaged: lost buoyancy).
      meshtool::GzOptions g = loading::ReportGzOptions(st);
      if (axes.gz_heel_rad.empty()) axes.gz_heel_rad = g.heel_rad;
      const meshtool::GzCurve curve = meshtool::ComputeGzCurve(st.hull, dmg ? dmg->options : st.options, g);
      std::vector<double> gz;
      for (const auto& p : curve.points) gz.push_back(p.converged ? p.gz_m : std::numeric_limits<double>::quiet_NaN());
      axes.gz_m.push_back(gz);
    }
    for (std::size_t h = 0; h < axes.heel_rad.size(); ++h) {
      ++done;
      if (root)
        std::fprintf(stderr, "db: %s at heel %g deg (%zu of %zu)%s\n", name.c_str(), spec.heel_deg[h], done, total,
                     mpi.active ? (" over " + std::to_string(mpi.size) + " MPI ranks").c_str() : "");
      const meshtool::Equilibrium eq = loading::EquilibriumAtHeel(st, dmg ? &*dmg : nullptr, axes.heel_rad[h]);
      BemRequest req;
      req.input = a.case_path;
      req.omega_rad_s = axes.omega_rad_s;
      req.headings_deg = spec.headings_deg;
      req.lid = cs.bem ? cs.bem->lid : "auto";
      TakeCaseSolver(req, cs.bem);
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
        const double size = spec.panel_size_m > 0.0 ? spec.panel_size_m : cs.bem ? cs.bem->damaged_panel_size_m : 0.0;
        const double fine = spec.fine_panel_size_m > 0.0 ? spec.fine_panel_size_m : cs.bem ? cs.bem->damaged_fine_panel_size_m : 0.0;
        body = loading::DamagedBodyOf(st, *dmg, size, a.max_panels, &eq, fine);
        lid = LidMode(req) == "none" ? core::Mesh{} : body->lid;
        thin = body->plating;
      } else {
        intact_body = loading::BodyAtEquilibrium(st, eq);
      }
      const loading::FloatingBody& fb = damaged ? body->body : intact_body;
      // Field points: the case's, and a damaged entry's flooded free surface (its panels'
      // centroids at this heel): the interior elevation, whose peaks are the opening's piston and
      // sloshing resonances.
      e.field_points_m = spec.field_points_m;
      e.field_point_areas_m2.assign(spec.field_points_m.size(), 0.0);
      if (damaged) {
        const FreeSurfaceSample fs = SampleFreeSurface(body->free_surface_points, body->free_surface_areas_m2, body->fine_panel_size_m);
        e.field_points_m.insert(e.field_points_m.end(), fs.points.begin(), fs.points.end());
        e.field_point_areas_m2.insert(e.field_point_areas_m2.end(), fs.areas.begin(), fs.areas.end());
      }
      req.field_points_m = e.field_points_m;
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
      const std::string main_part = parts + part;
      const nlohmann::json key = database::SweepKey(sweep, ProgramIdentity());
      if (mpi.size > 1) {
        // This rank's share: frequency i of entry k goes to rank (i + k) mod N, the limits to
        // rank k mod N; each rank keeps its own checkpoint (MAIN.rankR) until rank 0 takes it in.
        const std::size_t k = done - 1, ranks = static_cast<std::size_t>(mpi.size), me = static_cast<std::size_t>(mpi.rank);
        bem::SweepSpec mine = sspec;
        mine.omega_rad_s.clear();
        for (std::size_t i = 0; i < sspec.omega_rad_s.size(); ++i)
          if ((i + k) % ranks == me) mine.omega_rad_s.push_back(sspec.omega_rad_s[i]);
        mine.frequency_limits = sspec.frequency_limits && k % ranks == me;
        if (!mine.omega_rad_s.empty() || mine.frequency_limits) {
          const bem::Sweep share(fb.wet.mesh, lid, mine, planes, thin);
          database::BemCheckpoint rank_checkpoint(main_part + ".rank" + std::to_string(mpi.rank), key, a.restart, true);
          BemProgress rank_progress(a.quiet || !root, std::nullopt, fb.wet.mesh.num_panels() + thin.num_panels());
          std::vector<bem::SweepObserver*> rank_observers{&rank_progress, &rank_checkpoint};
          InterruptToStop interrupt;
          if (!share.Run(rank_observers).complete) {
            std::fprintf(stderr, "db: rank %d stopped by Ctrl-C; %s keeps every finished frequency: rerun the same command to continue\n", mpi.rank, parts.c_str());
            MPI_Abort(MPI_COMM_WORLD, kExitIncomplete);
          }
        }
        Barrier(mpi);
      }
      if (!root) continue;  // rank 0 gathers, refines and writes
      database::BemCheckpoint checkpoint(main_part, key, a.restart, true);
      // The ranks' parts, this run's or those of a distributed run that stopped (a rank that died
      // loses only its unfinished solves); after --restart only this run's own.
      {
        const std::string stem = std::filesystem::path(main_part).filename().string() + ".rank";
        std::vector<std::filesystem::path> rank_parts;
        for (const auto& f : std::filesystem::directory_iterator(parts))
          if (f.path().filename().string().rfind(stem, 0) == 0) rank_parts.push_back(f.path());
        std::sort(rank_parts.begin(), rank_parts.end());
        for (const auto& f : rank_parts) {
          const std::string index = f.filename().string().substr(stem.size());
          const bool ours = mpi.size > 1 && !index.empty() && index.find_first_not_of("0123456789") == std::string::npos && std::stoi(index) < mpi.size;
          if (!a.restart || ours) checkpoint.Absorb(f.string());
          std::filesystem::remove(f);
        }
      }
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
      e.centre_of_buoyancy_m = eq.hydrostatics.centre_of_buoyancy_earth_m;
      e.displaced_volume_m3 = eq.hydrostatics.volume_m3;
      entries.push_back(std::move(e));
      problems.push_back({fb, lid, thin, planes, sspec, parts + part});
    }
  }
  if (!root) return kExitOk;  // the refinement and the file are rank 0's
  // Frequency refinement where a diagonal damping or a roll RAO is peaked: the new frequencies
  // are solved for every entry (one omega axis), from and into the same parts.
  if (spec.refine) {
    struct Stopped {};
    auto solve = [&](const std::vector<double>& mids) {
      std::fprintf(stderr, "db: refining: %zu more frequencies (%.5g to %.5g rad/s) for each of %zu entries\n", mids.size(), mids.front(), mids.back(), entries.size());
      for (std::size_t k = 0; k < entries.size(); ++k) {
        Problem& p = problems[k];
        bem::SweepSpec more = p.spec;
        more.omega_rad_s = mids;
        const bem::Sweep sweep(p.body.wet.mesh, p.lid, more, p.planes, p.thin);
        database::BemCheckpoint checkpoint(p.part, database::SweepKey(sweep, ProgramIdentity()), false, true);
        BemProgress progress(a.quiet, std::nullopt, p.body.wet.mesh.num_panels() + p.thin.num_panels());
        std::vector<bem::SweepObserver*> observers{&progress, &checkpoint};
        InterruptToStop interrupt;
        const bem::SweepResult r = sweep.Run(observers);
        if (!r.complete) throw Stopped{};
        auto& f = entries[k].result.frequencies;
        f.insert(f.end(), r.frequencies.begin(), r.frequencies.end());
        std::sort(f.begin(), f.end(), [](const bem::FrequencyRecord& x, const bem::FrequencyRecord& y) { return x.result.omega_rad_s < y.result.omega_rad_s; });
      }
    };
    auto series = [&](const std::vector<double>&) {
      std::vector<database::Series> out;
      // Floors: 1 % of the same quantity's largest value over every entry (and heading).
      std::array<double, 6> b_max{};
      double roll_max = 0.0;
      for (const auto& e : entries)
        for (const auto& f : e.result.frequencies) {
          for (int j = 0; j < 6; ++j) b_max[static_cast<std::size_t>(j)] = std::max(b_max[static_cast<std::size_t>(j)], std::abs(f.result.damping(j, j)));
          if (f.rao) roll_max = std::max(roll_max, f.rao->row(3).cwiseAbs().maxCoeff());
        }
      for (const auto& e : entries) {
        char where[96];
        std::snprintf(where, sizeof where, " of %s at %g deg", axes.conditions[e.condition].c_str(), spec.heel_deg[e.heel]);
        for (int j = 0; j < 6; ++j) {
          database::Series s{std::string("B") + char('1' + j) + char('1' + j) + where, {}, 0.01 * b_max[static_cast<std::size_t>(j)]};
          for (const auto& f : e.result.frequencies) s.values.push_back(f.result.damping(j, j));
          out.push_back(std::move(s));
        }
        for (std::size_t b = 0; b < axes.headings_rad.size(); ++b) {
          char name[64];
          std::snprintf(name, sizeof name, "roll RAO (heading %g deg)", spec.headings_deg[b]);
          database::Series s{name + std::string(where), {}, 0.01 * roll_max};
          for (const auto& f : e.result.frequencies) s.values.push_back(f.rao ? std::abs((*f.rao)(3, static_cast<Eigen::Index>(b))) : 0.0);
          out.push_back(std::move(s));
        }
      }
      return out;
    };
    database::RefineOptions ro;
    ro.tolerance = spec.refine_tolerance;
    ro.max_added = spec.refine_max_added;
    database::RefineResult refined;
    try {
      refined = database::RefineAtPeaks(axes.omega_rad_s, solve, series, ro);
    } catch (const Stopped&) {
      std::fprintf(stderr, "db: stopped by Ctrl-C while refining; %s keeps every finished frequency: rerun the same command to continue\n", parts.c_str());
      return kExitIncomplete;
    }
    axes.omega_added_reason.assign(axes.omega_rad_s.size(), "");
    for (const auto& f : refined.added) {
      axes.omega_rad_s.push_back(f.omega_rad_s);
      axes.omega_added_reason.push_back(f.reason);
    }
    std::vector<std::size_t> order(axes.omega_rad_s.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return axes.omega_rad_s[x] < axes.omega_rad_s[y]; });
    std::vector<double> w;
    std::vector<std::string> why;
    for (std::size_t k : order) {
      w.push_back(axes.omega_rad_s[k]);
      why.push_back(axes.omega_added_reason[k]);
    }
    axes.omega_rad_s = w;
    axes.omega_added_reason = why;
    std::fprintf(stderr, "db: refinement added %zu frequencies (largest remaining midpoint error %.3g %% of a peak, tolerance %.3g %%)%s\n", refined.added.size(),
                 100.0 * refined.worst_error, 100.0 * ro.tolerance, refined.capped ? "; capped by refine_max_added: raise it for the rest" : "");
  }
  // K(t) per entry, its state-space realisation and the consistency figures (docs/database.md).
  {
    const double w_max = axes.omega_rad_s.back();
    axes.irf_dt_s = spec.irf_step_s > 0.0 ? spec.irf_step_s : std::min(0.25, core::kPi / (4.0 * w_max));
    std::vector<double> t;
    for (std::size_t n = 0; axes.irf_dt_s * static_cast<double>(n) <= spec.irf_duration_s * (1.0 + 1e-12); ++n) t.push_back(axes.irf_dt_s * static_cast<double>(n));
    constexpr double kFit = 0.02;  // the state space within 2 %: R^2 >= 1 - 0.02^2
    for (auto& e : entries) {
      std::vector<core::Matrix66> a, b;
      for (const auto& f : e.result.frequencies) {
        a.push_back(f.result.added_mass);
        b.push_back(f.result.damping);
      }
      e.irf = runtime::ImpulseResponse(axes.omega_rad_s, b, t);
      const runtime::StateSpaceMemory ss = runtime::FitStateSpace(e.irf, 1.0 - kFit * kFit, 30, false);
      for (const auto& p : ss.pairs) e.state_space.push_back({p.i, p.j, p.a, p.b, p.c, p.r2});
      const runtime::OgilvieCheck og = runtime::CheckOgilvie(axes.omega_rad_s, a, b, e.result.limits.infinite, axes.irf_dt_s, e.irf);
      e.ogilvie_added_mass_error = og.added_mass_error;
      e.ogilvie_damping_error = og.damping_error;
      // The response at the frequency of the largest diagonal damping.
      double w_peak = axes.omega_rad_s.front(), b_peak = -1.0;
      for (std::size_t q = 0; q < b.size(); ++q)
        if (b[q].diagonal().maxCoeff() > b_peak) {
          b_peak = b[q].diagonal().maxCoeff();
          w_peak = axes.omega_rad_s[q];
        }
      e.state_space_response_error = runtime::StateSpaceResponseError(ss, e.irf, axes.irf_dt_s, w_peak);
      const std::string where = axes.conditions[e.condition] + " at " + Fmt(spec.heel_deg[e.heel]) + " deg";
      std::fprintf(stderr, "db: K(t) of %s (%zu samples, %.3g s step): Ogilvie's relations rebuild A within %.3g %%, B within %.3g %% of their peaks; state space of order <= %d, "
                   "its response within %.3g %% of the convolution's%s\n",
                   where.c_str(), t.size(), axes.irf_dt_s, 100.0 * og.added_mass_error, 100.0 * og.damping_error, ss.max_order(), 100.0 * e.state_space_response_error,
                   ss.unfitted.empty() ? "" : (", " + std::to_string(ss.unfitted.size()) + " pairs left to the convolution").c_str());
      if (og.added_mass_error > 0.02 || og.damping_error > 0.02)
        std::fprintf(stderr, "db: warning: %s: K(t) and A(inf) do not rebuild A and B within 2 %% (worst A%d%d at %.4g rad/s, B%d%d at %.4g rad/s): the frequency list ends where B is not yet small, or K(t) is cut before it decays (irf_duration_s)\n",
                     where.c_str(), og.added_mass_dof + 1, og.added_mass_dof + 1, og.added_mass_omega, og.damping_dof + 1, og.damping_dof + 1, og.damping_omega);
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
                     {"heel_deg", heel_deg}, {"omega_rad_s", d.axes.omega_rad_s}, {"headings_deg", heading_deg}, {"omega_added", d.omega_added}};
    for (std::size_t c = 0; c < d.axes.conditions.size(); ++c)
      for (std::size_t h = 0; h < nh; ++h) {
        const std::size_t k = c * nh + h;
        nlohmann::json e{{"condition", d.axes.conditions[c]}, {"heel_deg", heel_deg[h]}, {"z_m", d.z_m[k]}, {"trim_deg", core::RadToDeg(d.trim_rad[k])},
                         {"body_panels", d.body_panels[k]}, {"thin_panels", d.thin_panels[k]}, {"lid_panels", d.lid_panels[k]},
                         {"frequencies_failing_sanity", d.sanity_failures[k]}};
        if (!d.irf_added_mass_error.empty())
          e["irf_check"] = {{"added_mass_error", d.irf_added_mass_error[k]}, {"damping_error", d.irf_damping_error[k]}, {"state_space_response_error", d.state_space_error[k]}};
        j["entries"].push_back(e);
      }
    PrintJson(j);
    return kExitOk;
  }
  std::printf("%s: %s, written by %s from %s (hull %s)\n", path.c_str(), d.schema.c_str(), d.program.c_str(), d.case_path.c_str(), d.mesh_hash.c_str());
  std::printf("  rho %.6g kg/m^3, g %.6g m/s^2, water depth %s\n", d.rho_kg_m3, d.g_m_s2, d.depth_m < 0 ? "infinite" : (std::to_string(d.depth_m) + " m").c_str());
  std::printf("  %zu condition(s) x %zu heel(s) x %zu frequencies (%.4g to %.4g rad/s) x %zu heading(s)\n", d.axes.conditions.size(), nh, d.axes.omega_rad_s.size(),
              d.axes.omega_rad_s.front(), d.axes.omega_rad_s.back(), heading_deg.size());
  if (d.omega_added > 0) std::printf("  %zu of the frequencies added by the refinement at peaks (the variable omega_added says why)\n", d.omega_added);
  const bool irf = !d.irf_added_mass_error.empty();
  std::printf("  %-18s %9s %10s %9s %8s %8s %8s %-15s%s\n", "condition", "heel deg", "z m", "trim deg", "body", "thin", "lid", "failing sanity",
              irf ? " K(t): A, B rebuilt; state space (errors of the peak)" : "");
  for (std::size_t c = 0; c < d.axes.conditions.size(); ++c)
    for (std::size_t h = 0; h < nh; ++h) {
      const std::size_t k = c * nh + h;
      char checks[96] = "";
      if (irf) std::snprintf(checks, sizeof checks, " %.3g %%, %.3g %%; %.3g %%", 100 * d.irf_added_mass_error[k], 100 * d.irf_damping_error[k], 100 * d.state_space_error[k]);
      std::printf("  %-18s %9.3f %10.4f %9.4f %8.0f %8.0f %8.0f %3.0f of %-8zu%s\n", d.axes.conditions[c].c_str(), heel_deg[h], d.z_m[k], core::RadToDeg(d.trim_rad[k]),
                  d.body_panels[k], d.thin_panels[k], d.lid_panels[k], d.sanity_failures[k], d.axes.omega_rad_s.size(), checks);
    }
  return kExitOk;
}

struct ExportArgs {
  std::string database, format, output, condition;
  std::optional<double> heel_deg;
  double irf_duration_s = 100.0;
  std::size_t irf_samples = 1001;
};

// A file-name stem for one (condition, heel): "damaged:side" at 5 deg -> "damaged-side_heel5".
std::string StemOf(const std::string& condition, double heel_deg) {
  std::string c = condition;
  for (char& ch : c)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_') ch = '-';
  char buf[48];
  std::snprintf(buf, sizeof buf, "_heel%g", heel_deg);
  return c + buf;
}

int ExportDatabase(const ExportArgs& a) {
  if (a.format != "bemio" && a.format != "wamit" && a.format != "csv")
    throw InputError("db export: --format must be bemio, wamit or csv, found '" + a.format + "'");
  if (!(a.irf_duration_s > 0.0) || a.irf_samples < 2) throw InputError("db export: --irf-duration must be positive and --irf-samples at least 2");
  const database::DatabaseSummary d = database::ReadDatabaseSummary(a.database);
  std::vector<std::string> conditions = d.axes.conditions;
  if (!a.condition.empty()) conditions = {a.condition};  // ReadDatabaseSlice names what the file holds
  std::vector<std::size_t> heels;
  for (std::size_t h = 0; h < d.axes.heel_rad.size(); ++h)
    if (!a.heel_deg || std::abs(core::RadToDeg(d.axes.heel_rad[h]) - *a.heel_deg) < 1e-9) heels.push_back(h);
  if (heels.empty()) {
    std::string list;
    for (double h : d.axes.heel_rad) list += (list.empty() ? "" : ", ") + Fmt(core::RadToDeg(h));
    throw InputError("db export: " + a.database + " has no heel of " + Fmt(*a.heel_deg) + " deg (its heels: " + list + " deg)");
  }
  std::filesystem::create_directories(a.output);
  std::size_t files = 0;
  for (const auto& c : conditions)
    for (std::size_t h : heels) {
      const database::DatabaseSlice s = database::ReadDatabaseSlice(a.database, c, h);
      const std::string stem = (std::filesystem::path(a.output) / StemOf(c, core::RadToDeg(s.heel_rad))).string();
      std::vector<std::string> written;
      if (a.format == "bemio") {
        database::RadiationIrf irf;
        for (std::size_t k = 0; k < a.irf_samples; ++k) irf.t_s.push_back(a.irf_duration_s * static_cast<double>(k) / static_cast<double>(a.irf_samples - 1));
        irf.k = runtime::ImpulseResponse(s.omega_rad_s, s.damping, irf.t_s);
        database::WriteBemio(stem + ".h5", s, database::BodyPropertiesOf(s, c), &irf);
        written.push_back(stem + ".h5");
      } else if (a.format == "wamit") {
        written = database::WriteWamit(stem, s);
      } else {
        written = database::WriteCsv(stem, s);
      }
      for (const auto& w : written) std::fprintf(stderr, "db export: %s\n", w.c_str());
      files += written.size();
    }
  std::fprintf(stderr, "db export: %zu files (%s) in %s\n", files, a.format.c_str(), a.output.c_str());
  return kExitOk;
}

int PlotDatabase(const std::string& path, const std::string& dir, std::optional<double> heading_deg) {
  const database::DatabaseSummary d = database::ReadDatabaseSummary(path);
  std::size_t heading = 0;
  if (heading_deg) {
    heading = d.axes.headings_rad.size();
    std::string list;
    for (std::size_t b = 0; b < d.axes.headings_rad.size(); ++b) {
      if (std::abs(core::RadToDeg(d.axes.headings_rad[b]) - *heading_deg) < 1e-9) heading = b;
      list += (list.empty() ? "" : ", ") + Fmt(core::RadToDeg(d.axes.headings_rad[b]));
    }
    if (heading == d.axes.headings_rad.size())
      throw InputError("db plot: " + path + " has no heading of " + Fmt(*heading_deg) + " deg (its headings: " + list + " deg)");
  }
  std::vector<database::DatabaseSlice> slices;
  for (const auto& c : d.axes.conditions)
    for (std::size_t h = 0; h < d.axes.heel_rad.size(); ++h) slices.push_back(database::ReadDatabaseSlice(path, c, h));
  for (const auto& f : report::PlotDatabase(dir, slices, heading)) std::fprintf(stderr, "db plot: %s\n", f.c_str());
  return kExitOk;
}

}  // namespace

int BuildCaseDatabase(const std::string& case_path, const std::string& output, bool quiet) {
  DbArgs a;
  a.case_path = case_path;
  a.output = output;
  a.quiet = quiet;
  return BuildDatabase(a);
}

std::vector<std::string> PlotCaseDatabase(const std::string& path, const std::string& dir) {
  const database::DatabaseSummary d = database::ReadDatabaseSummary(path);
  std::vector<database::DatabaseSlice> slices;
  for (const auto& c : d.axes.conditions)
    for (std::size_t h = 0; h < d.axes.heel_rad.size(); ++h) slices.push_back(database::ReadDatabaseSlice(path, c, h));
  return report::PlotDatabase(dir, slices, 0);
}

void AddDatabaseCommands(CLI::App& app, Runner* run) {
  auto* db = app.add_subcommand("db", "The hydrodynamic database: conditions x heel x frequency x heading in one HDF5 file");
  db->require_subcommand(1);
  auto args = std::make_shared<DbArgs>();
  auto* b = db->add_subcommand("build", "Build the database of a case's [database] section (docs/database.md, docs/case-file.md)");
  b->add_option("case", args->case_path, "Case file (.toml)")->required();
  b->add_option("-o,--output", args->output, "The database (.h5; netCDF-4 conventions, readable by xarray)")->required()->check(OutputFile());
  b->add_flag("--quiet", args->quiet, "No progress lines within each sweep");
  b->add_flag("--restart", args->restart, "Discard the finished parts of an earlier, unfinished build (OUTPUT.parts/) instead of resuming");
  b->add_option("--max-panels", args->max_panels, "Damaged conditions: refuse more panels than this (default 40000)");
  b->add_option("--threads", args->threads, "Threads per process (default: the cores; under mpirun give the cores per rank)")->check(CLI::PositiveNumber);
  b->callback([run, args] { *run = [args] { return BuildDatabase(*args); }; });
  auto info_path = std::make_shared<std::string>();
  auto info_json = std::make_shared<bool>(false);
  auto* i = db->add_subcommand("info", "What a database file holds: axes, provenance, per condition and heel the equilibrium, size and sanity");
  i->add_option("database", *info_path, "Database (.h5, from breach db build)")->required();
  i->add_flag("--json", *info_json, "Print one JSON object on stdout");
  i->callback([run, info_path, info_json] { *run = [info_path, info_json] { return DatabaseInfo(*info_path, *info_json); }; });
  auto ex = std::make_shared<ExportArgs>();
  auto* e = db->add_subcommand("export", "One file set per condition and heel in the formats users already have: WEC-Sim's BEMIO HDF5, WAMIT's .1 .3 .4 .hst (OpenFAST HydroDyn), CSV");
  e->add_option("database", ex->database, "Database (.h5, from breach db build)")->required();
  e->add_option("--format", ex->format, "bemio, wamit or csv")->required();
  e->add_option("-o,--output", ex->output, "Folder for the files (CONDITION_heelDEG.h5, .1, ..., -radiation.csv)")->required()->check(OutputFolder());
  e->add_option("--condition", ex->condition, "Only this condition (default: all)");
  e->add_option("--heel", ex->heel_deg, "Only this heel, deg (default: all)");
  e->add_option("--irf-duration", ex->irf_duration_s, "bemio: the radiation impulse response K(t) to this time, s (default 100, WEC-Sim's)");
  e->add_option("--irf-samples", ex->irf_samples, "bemio: samples of K(t) (default 1001, WEC-Sim's)");
  e->callback([run, ex] { *run = [ex] { return ExportDatabase(*ex); }; });
  struct PlotArgs {
    std::string database, output;
    std::optional<double> heading_deg;
  };
  auto pl = std::make_shared<PlotArgs>();
  auto* p = db->add_subcommand("plot", "Pictures of a database: A, B, |X|, RAO against omega (a curve per condition and heel) and K(t)");
  p->add_option("database", pl->database, "Database (.h5, from breach db build)")->required();
  p->add_option("-o,--output", pl->output, "Folder for the pictures (added-mass.png, damping.png, excitation.png, rao.png, irf.png)")->required()->check(OutputFolder());
  p->add_option("--heading", pl->heading_deg, "The heading of the excitation and RAO pictures, deg (default: the file's first)");
  p->callback([run, pl] { *run = [pl] { return PlotDatabase(pl->database, pl->output, pl->heading_deg); }; });
}

}  // namespace breach::app
