// `breach hrm CASE -o damaged.vtp|.gdf`: the reshaped (damaged) hull and the damaged condition.
#include <cstdio>
#include <memory>

#include "breach/core/case_file.h"
#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/hrm/lid.h"
#include <filesystem>
#include "breach/meshtool/check.h"
#include "breach/meshtool/io.h"
#include "commands.h"
#include "damage.h"

namespace breach::app {
namespace {

struct HrmArgs {
  std::string input, output, plot;
  bool json = false;
};

int RunHrm(const HrmArgs& a) {
  const core::Case c = core::LoadCase(a.input);
  const StabilitySetup intact = LoadStability(a.input);
  const DamagedCondition d = AnalyseDamage(c, intact);
  const core::Mesh reshaped = hrm::ReshapeHull(intact.hull, d.model);
  const auto check = meshtool::CheckMesh(reshaped);
  if (!check.passed()) throw core::NumericalError("the reshaped hull fails its own mesh check; nothing written");
  // Waterplane panels at the damaged equilibrium: the intact remainder's lid (for the BEM's
  // irregular-frequency removal) and the flooded free surface (for resonance analysis).
  const auto& position = d.lost_buoyancy.position;
  const double panel = 0.05 * std::sqrt(std::max(1.0, d.lost_buoyancy.hydrostatics.waterplane_area_m2));
  const core::Mesh lid = hrm::TriangulateWaterplane(d.lost_buoyancy.hydrostatics.waterline_segments, position,
                                                    d.options.reference_point_m, panel);
  std::vector<std::array<core::Vec3, 2>> free_segments;
  for (const auto& comp : d.model.compartments) {
    if (!comp.flooded) continue;
    meshtool::HydrostaticsOptions o = intact.options;
    o.lost_spaces.clear();
    o.open_edge_points_m.clear();
    o.mass_kg.reset();
    try {
      const auto h = meshtool::ComputeHydrostatics(comp.mesh, position, o);
      free_segments.insert(free_segments.end(), h.waterline_segments.begin(), h.waterline_segments.end());
    } catch (const core::NumericalError&) {
      // This compartment is clear of the water: no free surface in it.
    }
  }
  core::Mesh free_surface;
  if (!free_segments.empty())
    free_surface = hrm::TriangulateWaterplane(free_segments, position, d.options.reference_point_m, 0.25 * panel);
  const std::filesystem::path out(a.output);
  const std::string stem = (out.parent_path() / out.stem()).string(), ext = out.extension().string();
  const std::string lid_path = stem + "-lid" + ext, fs_path = stem + "-free-surface" + ext, pts_path = stem + "-free-surface-points.csv";
  meshtool::WriteOptions w;
  w.title = "reshaped hull of " + c.ship.name;
  meshtool::WriteMesh(a.output, reshaped, w);
  meshtool::WriteMesh(lid_path, lid);
  if (!free_surface.panels.empty()) {
    meshtool::WriteMesh(fs_path, free_surface);
    core::WriteFileAtomically(pts_path, [&](std::ostream& os) {
      os << "x_m,y_m,z_m\n";
      char buf[128];
      for (std::size_t i = 0; i < free_surface.num_panels(); ++i) {
        const auto g = free_surface.Geometry(i);
        std::snprintf(buf, sizeof buf, "%.10g,%.10g,%.10g\n", g.centroid.x(), g.centroid.y(), g.centroid.z());
        os << buf;
      }
    });
  }
  if (!a.plot.empty()) PlotGz(a.plot, {{"damaged", &d.gz}}, c.ship.name + " (damaged)");
  auto j = DamageJson(d);
  j["reshaped_mesh"] = {{"output", a.output}, {"panels", reshaped.num_panels()}, {"volume_m3", check.stats.volume},
                        {"check_passed", check.passed()}};
  j["lid"] = {{"output", lid_path}, {"panels", lid.num_panels()}, {"area_m2", core::Integrate(lid).area}};
  j["free_surface"] = {{"output", free_surface.panels.empty() ? "" : fs_path}, {"field_points", free_surface.panels.empty() ? "" : pts_path},
                       {"panels", free_surface.num_panels()}, {"area_m2", core::Integrate(free_surface).area}};
  if (a.json) {
    PrintJson(j);
  } else {
    PrintDamage(d);
    std::printf("  reshaped hull: %s (%zu panels, enclosed volume %.3f m^3, mesh check %s)\n", a.output.c_str(), reshaped.num_panels(),
                check.stats.volume, check.passed() ? "PASS" : "FAIL");
    std::printf("  waterplane lid: %s (%zu panels, %.2f m^2); flooded free surface: %s (%zu panels, %.2f m^2), field points %s\n",
                lid_path.c_str(), lid.num_panels(), core::Integrate(lid).area, fs_path.c_str(), free_surface.num_panels(),
                core::Integrate(free_surface).area, pts_path.c_str());
  }
  return kExitOk;
}

}  // namespace

void AddHrmCommand(CLI::App& app, Runner* run) {
  auto args = std::make_shared<HrmArgs>();
  CLI::App* h = app.add_subcommand("hrm", "Hull Reshaped Method: damaged hull mesh, damaged equilibrium, GZ and survival factor");
  h->add_option("case", args->input, "Case file with [[compartment]] and [[opening]]")->required();
  h->add_option("-o,--output", args->output, "Reshaped hull mesh (.vtp, .vtk, .gdf, .dat, .stl)")->required();
  h->add_option("--plot", args->plot, "PNG plot of the damaged GZ curve");
  h->add_flag("--json", args->json, "Print one JSON object on stdout");
  h->callback([run, args] { *run = [args] { return RunHrm(*args); }; });
}

}  // namespace breach::app
