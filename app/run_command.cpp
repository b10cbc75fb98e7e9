// `breach run [CASE]`: the main job on a case (by default the bundled damaged ro-ro).
// Today: read and check the hull, render it, export it for ParaView, and report its particulars.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "breach/core/error.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/io.h"
#include "breach/meshtool/render.h"
#include "commands.h"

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
  std::optional<core::Case> cs;
  const core::Mesh hull = LoadMeshOrCase(case_path, &cs);
  if (!cs) throw core::InputError("breach run expects a case file (.toml)", {case_path, 0, 0, -1});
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

  // 3. Report.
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
  j["outputs"] = {{"pictures", pictures}, {"paraview", vtp}};
  j["compartments"] = cs->compartments.size();
  j["openings"] = cs->openings.size();
  if (a.json) {
    PrintJson(j);
  } else {
    std::printf("breach run: %s\n", cs->ship.name.c_str());
    std::printf("  hull %s: %.2f x %.2f x %.2f m (length x beam x height)\n", cs->ship.mesh_path.c_str(), hi.x() - lo.x(),
                hi.y() - lo.y(), hi.z() - lo.z());
    PrintCheckReport(check, cs->ship.mesh_path);
    std::printf("  %zu compartment(s), %zu opening(s) declared (used by the damage analysis)\n", cs->compartments.size(),
                cs->openings.size());
    for (const auto& p : pictures) std::printf("  picture: %s\n", p.c_str());
    std::printf("  ParaView: %s\n", vtp.c_str());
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
