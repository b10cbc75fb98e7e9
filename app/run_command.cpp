// `breach run [CASE]`: the main job on a case (by default the bundled damaged ro-ro).
// Check, render and export the hull; hydrostatics, equilibrium and the intact GZ curve; the damaged
// condition (Hull Reshaped Method); with a [bem] section, the intact hull's panel-method sweep.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/io.h"
#include "breach/meshtool/render.h"
#include "commands.h"
#include "damage.h"
#include "stability.h"
#include "breach/hrm/damage.h"

namespace breach::app {
namespace {

struct RunArgs {
  std::string case_path;
  std::string out_dir;
  bool json = false;
};

int Run(const RunArgs& a) {
  namespace fs = std::filesystem;
  const std::string case_path = a.case_path.empty() ? DefaultCasePath() : a.case_path;
  if (core::FileExtension(case_path) != "toml") throw core::InputError("breach run expects a case file (.toml)", {case_path, 0, 0, -1});
  // The case and its hull, read once (validated for hydrostatics and the loading condition).
  const StabilitySetup st = LoadStability(case_path);
  const std::optional<core::Case>& cs = st.case_file;
  const core::Mesh& hull = st.hull;
  const std::string out_dir = a.out_dir.empty() ? ("breach-out/" + cs->ship.name) : a.out_dir;
  fs::create_directories(out_dir);
  std::fprintf(stderr, "breach run: case %s, output in %s\n", case_path.c_str(), out_dir.c_str());

  // 1. Check the hull.
  meshtool::CheckOptions check_options;
  check_options.g_m_s2 = cs->environment.g_m_s2;
  if (cs->bem && !cs->bem->omega_rad_s.empty())
    check_options.omega_max_rad_s = *std::max_element(cs->bem->omega_rad_s.begin(), cs->bem->omega_rad_s.end());
  const auto check = meshtool::CheckMesh(hull, check_options);

  // 2. Pictures and a ParaView file.
  std::vector<std::string> pictures;
  for (const char* view : {"iso", "starboard", "bow", "bottom"}) {
    meshtool::RenderOptions o;
    meshtool::SetNamedView(view, &o);
    o.waterplane_z = cs->ship.draft_m;
    o.colour_by_tag = !hull.tags.empty();
    const std::string png = (fs::path(out_dir) / (std::string("hull-") + view + ".png")).string();
    meshtool::WritePng(png, meshtool::RenderMesh(hull, o).image);
    pictures.push_back(png);
  }
  const std::string vtp = (fs::path(out_dir) / "hull.vtp").string();
  meshtool::WriteMesh(vtp, hull);

  // 3. Intact stability: hydrostatics at the design draft, free-floating equilibrium, GZ curve.
  meshtool::FloatingPosition design;
  design.z_m = st.draft_guess_m;
  const auto hs_design = meshtool::ComputeHydrostatics(st.hull, design, st.options);
  meshtool::FloatingPosition start = design;
  start.heel_rad = core::DegToRad(cs->ship.heel_deg);
  start.trim_rad = core::DegToRad(cs->ship.trim_deg);
  const auto eq = meshtool::SolveEquilibrium(st.hull, st.options, start);
  meshtool::GzOptions gz_options;
  for (int d = -10; d <= 80; ++d) gz_options.heel_rad.push_back(core::DegToRad(d));
  gz_options.downflooding_points_m = st.downflooding_points;
  const auto gz = meshtool::ComputeGzCurve(st.hull, st.options, gz_options);
  const std::string gz_csv = (fs::path(out_dir) / "gz-intact.csv").string();
  WriteGzCsv(gz_csv, gz);

  // 4. Damaged condition (Hull Reshaped Method) when the case declares compartments and openings:
  // lost-buoyancy and added-weight equilibria, damaged GZ, survival factor, the reshaped hull.
  std::optional<DamagedCondition> damage;
  std::string damaged_vtp;
  if (!cs->compartments.empty() && !cs->openings.empty()) {
    damage = AnalyseDamage(*cs, st);
    const core::Mesh reshaped = hrm::ReshapeHull(st.hull, damage->model);
    damaged_vtp = (fs::path(out_dir) / "hull-damaged.vtp").string();
    meshtool::WriteMesh(damaged_vtp, reshaped);
    WriteGzCsv((fs::path(out_dir) / "gz-damaged.csv").string(), damage->gz);
    for (const char* view : {"iso", "starboard"}) {
      meshtool::RenderOptions o;
      meshtool::SetNamedView(view, &o);
      o.waterplane_z = damage->lost_buoyancy.position.z_m;
      o.colour_by_tag = true;
      const std::string png = (fs::path(out_dir) / (std::string("hull-damaged-") + view + ".png")).string();
      meshtool::WritePng(png, meshtool::RenderMesh(reshaped, o).image);
      pictures.push_back(png);
    }
  }
  const std::string gz_png = (fs::path(out_dir) / "gz.png").string();
  if (damage)
    PlotGz(gz_png, {{"intact", &gz}, {"damaged", &damage->gz}}, cs->ship.name + ": intact and damaged");
  else
    PlotGz(gz_png, {{"intact", &gz}}, cs->ship.name + " (intact)");
  pictures.push_back(gz_png);

  // 5. The intact hull's hydrodynamic coefficients and RAOs at its equilibrium ([bem]).
  std::string bem_h5;
  if (cs->bem && !cs->bem->omega_rad_s.empty()) {
    BemRequest sweep;
    sweep.input = case_path;
    sweep.omega_rad_s = cs->bem->omega_rad_s;
    if (!cs->bem->headings_deg.empty()) sweep.headings_deg = cs->bem->headings_deg;
    sweep.lid = cs->bem->lid;
    bem_h5 = (fs::path(out_dir) / "bem.h5").string();
    sweep.output = bem_h5;
    sweep.plot = (fs::path(out_dir) / "bem.png").string();
    sweep.table = false;
    const FloatingBody body = FloatingBodyAt(st, eq);  // the equilibrium reported above
    RunBemSweep(sweep, &body);
    pictures.push_back(sweep.plot);
    pictures.push_back((fs::path(out_dir) / "bem-rao.png").string());
  }

  // 6. Report.
  core::Vec3 lo, hi;
  hull.BoundingBox(&lo, &hi);
  nlohmann::json j;
  j["case"] = case_path;
  j["ship"] = {{"name", cs->ship.name},
               {"mesh", cs->ship.mesh_path},
               {"length_m", hi.x() - lo.x()},
               {"beam_m", hi.y() - lo.y()},
               {"height_m", hi.z() - lo.z()},
               {"draft_m", cs->ship.draft_m ? nlohmann::json(*cs->ship.draft_m) : nlohmann::json()},
               {"cog_m", {cs->ship.cog_m.x(), cs->ship.cog_m.y(), cs->ship.cog_m.z()}}};
  j["mesh_check"] = ToJson(check);
  j["outputs"]["pictures"] = pictures;
  j["outputs"]["paraview"] = vtp;
  j["hydrostatics_design_draft"] = HydrostaticsJson(hs_design);
  j["equilibrium"] = {{"z_at_pivot_m", eq.position.z_m},
                      {"heel_deg", core::RadToDeg(eq.position.heel_rad)},
                      {"trim_deg", core::RadToDeg(eq.position.trim_rad)},
                      {"iterations", eq.iterations},
                      {"residual_force_rel", eq.residual_force_rel},
                      {"residual_moment_rel", eq.residual_moment_rel},
                      {"hydrostatics", HydrostaticsJson(eq.hydrostatics)}};
  j["gz_intact"] = GzJson(gz);
  j["outputs"]["gz_table"] = gz_csv;
  if (damage) {
    j["damaged"] = DamageJson(*damage);
    j["outputs"]["damaged_paraview"] = damaged_vtp;
  }
  if (!bem_h5.empty()) j["outputs"]["bem"] = bem_h5;
  j["compartments"] = cs->compartments.size();
  j["openings"] = cs->openings.size();
  if (a.json) {
    PrintJson(j);
  } else {
    std::printf("breach run: %s\n", cs->ship.name.c_str());
    std::printf("  hull %s: %.2f x %.2f x %.2f m (length x beam x height)\n", cs->ship.mesh_path.c_str(), hi.x() - lo.x(),
                hi.y() - lo.y(), hi.z() - lo.z());
    PrintCheckReport(check, cs->ship.mesh_path);
    std::printf("hydrostatics at the design draft %.3f m (even keel):\n", st.draft_guess_m);
    PrintHydrostatics(hs_design);
    std::printf("free-floating equilibrium: z %.4f m, heel %.4f deg, trim %.4f deg (%d iterations, residuals %.1e / %.1e)\n",
                eq.position.z_m, core::RadToDeg(eq.position.heel_rad), core::RadToDeg(eq.position.trim_rad), eq.iterations,
                eq.residual_force_rel, eq.residual_moment_rel);
    PrintGz(gz);
    if (damage) PrintDamage(*damage);
    std::printf("  %zu compartment(s), %zu opening(s) declared (used by the damage analysis)\n", cs->compartments.size(),
                cs->openings.size());
    for (const auto& p : pictures) std::printf("  picture: %s\n", p.c_str());
    std::printf("  ParaView: %s\n", vtp.c_str());
    if (!bem_h5.empty()) std::printf("  BEM results (HDF5, docs/formats.md): %s\n", bem_h5.c_str());
  }
  return check.passed() ? kExitOk : kExitCheckFailed;
}

}  // namespace

void AddRunCommand(CLI::App& app, Runner* run) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* r = app.add_subcommand("run", "Run the main job on a case (default: the bundled damaged ro-ro case)");
  r->add_option("case", args->case_path, "Case file (.toml); default data/cases/roro-demo/case.toml");
  r->add_option("-o,--output-dir", args->out_dir, "Folder for pictures and files (default breach-out/<ship name>)");
  r->add_flag("--json", args->json, "Print one JSON object on stdout");
  r->callback([run, args] { *run = [args] { return Run(*args); }; });
}

}  // namespace breach::app
