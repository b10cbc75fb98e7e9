// `breach hrm CASE -o damaged.vtp|.gdf`: the reshaped (damaged) hull and the damaged condition.
#include <cstdio>
#include <memory>

#include "breach/core/case_file.h"
#include "breach/core/error.h"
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
  meshtool::WriteOptions w;
  w.title = "reshaped hull of " + c.ship.name;
  meshtool::WriteMesh(a.output, reshaped, w);
  if (!a.plot.empty()) PlotGz(a.plot, {{"damaged", &d.gz}}, c.ship.name + " (damaged)");
  auto j = DamageJson(d);
  j["reshaped_mesh"] = {{"output", a.output}, {"panels", reshaped.num_panels()}, {"volume_m3", check.stats.volume},
                        {"check_passed", check.passed()}};
  if (a.json) {
    PrintJson(j);
  } else {
    PrintDamage(d);
    std::printf("  reshaped hull: %s (%zu panels, enclosed volume %.3f m^3, mesh check %s)\n", a.output.c_str(), reshaped.num_panels(),
                check.stats.volume, check.passed() ? "PASS" : "FAIL");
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
