// `breach hrm CASE -o damaged.vtp|.gdf`: the reshaped (damaged) hull and the damaged condition.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "breach/core/atomic_file.h"
#include "breach/core/case_file.h"
#include "breach/core/error.h"
#include "breach/hrm/lid.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/io.h"
#include "breach/report/stability.h"
#include "commands.h"

namespace breach::app {
namespace {

struct HrmArgs {
  std::string input, output, plot;
  bool json = false;
};

int RunHrm(const HrmArgs& a) {
  const loading::LoadingCondition intact = loading::LoadCondition(a.input);
  const loading::DamagedCondition d = loading::AnalyseDamage(intact);  // InputError without a case
  const core::Case& c = *intact.case_file;
  const core::Mesh reshaped = hrm::ReshapeHull(intact.hull, d.model);
  const auto check = meshtool::CheckMesh(reshaped);
  if (!check.passed()) {
    std::string why;
    for (const auto& f : check.findings)
      if (f.severity == meshtool::Severity::kError) {
        why += (why.empty() ? "" : "; ") + f.message;
        if (!f.panels.empty()) {
          why += " (panels";
          for (std::size_t i = 0; i < std::min<std::size_t>(f.panels.size(), 8); ++i) why += " " + std::to_string(f.panels[i]);
          why += f.panels.size() > 8 ? " ...)" : ")";
        }
      }
    throw core::NumericalError("the reshaped hull fails its own mesh check: " + why + "; nothing written");
  }
  const loading::DamagedWaterplanes planes = loading::WaterplanesOf(d, intact);
  const core::Mesh& lid = planes.lid;
  const core::Mesh& free_surface = planes.free_surface;
  const std::filesystem::path out(a.output);
  const std::string stem = (out.parent_path() / out.stem()).string(), ext = out.extension().string();
  const std::string lid_path = stem + "-lid" + ext, fs_path = stem + "-free-surface" + ext,
                    pts_path = stem + "-free-surface-points.csv";
  meshtool::WriteOptions w;
  w.title = "reshaped hull of " + c.ship.name;
  meshtool::WriteMesh(a.output, reshaped, w);
  meshtool::WriteMesh(lid_path, lid);
  if (!free_surface.panels.empty()) {
    meshtool::WriteMesh(fs_path, free_surface);
    report::WriteCentroidsCsv(pts_path, free_surface);
  }
  if (!a.plot.empty()) {
    const auto intact_gz = meshtool::ComputeGzCurve(intact.hull, intact.options, loading::ReportGzOptions(intact));
    report::PlotDamagedGz(a.plot, &intact_gz, d, c.ship.name);
  }
  auto j = report::DamageJson(d);
  j["reshaped_mesh"] = {{"output", a.output},
                        {"panels", reshaped.num_panels()},
                        {"volume_m3", check.stats.volume},
                        {"check_passed", check.passed()}};
  j["lid"] = {{"output", lid_path}, {"panels", lid.num_panels()}, {"area_m2", core::Integrate(lid).area}};
  j["free_surface"] = {{"output", free_surface.panels.empty() ? "" : fs_path},
                       {"field_points", free_surface.panels.empty() ? "" : pts_path},
                       {"panels", free_surface.num_panels()},
                       {"area_m2", core::Integrate(free_surface).area}};
  if (a.json) {
    PrintJson(j);
  } else {
    report::PrintDamage(d);
    std::printf("  reshaped hull: %s (%zu panels, enclosed volume %.3f m^3, mesh check %s)\n", a.output.c_str(),
                reshaped.num_panels(), check.stats.volume, check.passed() ? "PASS" : "FAIL");
    std::printf(
        "  waterplane lid: %s (%zu panels, %.2f m^2); flooded free surface: %s (%zu panels, %.2f m^2), field points "
        "%s\n",
        lid_path.c_str(), lid.num_panels(), core::Integrate(lid).area, fs_path.c_str(), free_surface.num_panels(),
        core::Integrate(free_surface).area, pts_path.c_str());
  }
  return kExitOk;
}

}  // namespace

void AddHrmCommand(CLI::App& app, Runner* run) {
  auto args = std::make_shared<HrmArgs>();
  CLI::App* h =
      app.add_subcommand("hrm", "Hull Reshaped Method: damaged hull mesh, damaged equilibrium, GZ and survival factor");
  h->add_option("case", args->input, "Case file with [[compartment]] and [[opening]]")->required();
  h->add_option("-o,--output", args->output, "Reshaped hull mesh (.vtp, .vtk, .gdf, .dat, .stl)")->required()->check(OutputFile());
  h->add_option("--plot", args->plot, "PNG plot of the damaged GZ curve")->check(OutputFile());
  h->add_flag("--json", args->json, "Print one JSON object on stdout");
  h->callback([run, args] { *run = [args] { return RunHrm(*args); }; });
}

}  // namespace breach::app
