// `breach mesh transform` and `breach mesh convert`.
#include <cmath>
#include <cstdio>
#include <memory>

#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/io.h"
#include "breach/meshtool/render.h"
#include "commands.h"

namespace breach::app {
namespace {

using core::InputError;
using core::Vec3;

struct TransformArgs {
  std::string input, output;
  std::vector<double> translate;
  double heel_deg = 0, trim_deg = 0, yaw_deg = 0, scale = 1.0;
  bool json = false;
};

struct ConvertArgs {
  std::string input, output;
  int refine = 0;
  bool triangulate = false;
  bool json = false;
};

}  // namespace

void AddMeshEditCommands(CLI::App& mesh, Runner* run) {
  AddMeshGenerateCommand(mesh, run);
  auto tr = std::make_shared<TransformArgs>();
  CLI::App* t = mesh.add_subcommand(
      "transform", "Scale, rotate (heel, trim, yaw about the origin) and translate a mesh, in that order");
  t->add_option("mesh", tr->input, "Input mesh")->required();
  t->add_option("-o,--output", tr->output, "Output mesh")->required()->check(OutputFile());
  t->add_option("--scale", tr->scale, "Scale factor");
  t->add_option("--heel", tr->heel_deg, "Heel, degrees (positive = starboard down)");
  t->add_option("--trim", tr->trim_deg, "Trim, degrees (positive = bow down)");
  t->add_option("--yaw", tr->yaw_deg, "Yaw, degrees (positive = bow to port)");
  t->add_option("--translate", tr->translate, "Translation dx dy dz (m)")->expected(3);
  t->add_flag("--json", tr->json, "Print one JSON object on stdout");
  t->callback([run, tr] {
    *run = [tr] {
      if (!(tr->scale > 0)) throw InputError("mesh transform: --scale must be positive");
      core::Mesh m = meshtool::ReadMesh(tr->input);
      m.Scale(tr->scale);
      core::RigidTransform x;
      x.rotation = core::RotationFromAttitude(core::DegToRad(tr->heel_deg), core::DegToRad(tr->trim_deg),
                                              core::DegToRad(tr->yaw_deg));
      if (tr->translate.size() == 3) x.translation = Vec3(tr->translate[0], tr->translate[1], tr->translate[2]);
      m.Transform(x);
      meshtool::WriteMesh(tr->output, m);
      auto j = MeshSummaryJson(m);
      j["output"] = tr->output;
      if (tr->json)
        PrintJson(j);
      else
        std::printf("mesh transform: wrote %s (%zu panels)\n", tr->output.c_str(), m.num_panels());
      return kExitOk;
    };
  });

  auto conv = std::make_shared<ConvertArgs>();
  CLI::App* cv = mesh.add_subcommand(
      "convert", "Convert between mesh formats (symmetric GDF/NEMOH input is expanded), optionally refined");
  cv->add_option("input", conv->input, "Input mesh")->required();
  cv->add_option("output", conv->output, "Output mesh (.gdf .dat .stl .vtk .vtp)")->required()->check(OutputFile());
  cv->add_option("--refine", conv->refine,
                 "Split every panel in four this many times (same surface, tags kept): for meshes too coarse for the "
                 "panel method")
      ->check(CLI::Range(0, 6));
  cv->add_flag("--triangulate", conv->triangulate,
               "Split every quad into two triangles along its shorter diagonal (after --refine): e.g. a hull for the "
               "time domain's nonlinear loads (pressure_mesh)");
  cv->add_flag("--json", conv->json, "Print one JSON object on stdout");
  cv->callback([run, conv] {
    *run = [conv] {
      meshtool::MeshFileInfo info;
      core::Mesh m = meshtool::Refine(meshtool::ReadMesh(conv->input, &info), conv->refine);
      if (conv->triangulate) m = meshtool::Triangulate(m);
      meshtool::WriteOptions w;
      w.ulen = info.ulen;
      w.gravity = info.gravity;
      if (!info.title.empty()) w.title = info.title;
      w.fields.push_back({"area", meshtool::PanelField(m, "area")});
      meshtool::WriteMesh(conv->output, m, w);
      auto j = MeshSummaryJson(m);
      j["output"] = conv->output;
      j["panels_in_file"] = info.panels_in_file;
      if (conv->json)
        PrintJson(j);
      else
        std::printf("mesh convert: %s (%zu panels in file, %zu after symmetry%s) -> %s\n", conv->input.c_str(),
                    info.panels_in_file, m.num_panels(), (std::string(conv->refine > 0 ? " and refinement" : "") + (conv->triangulate ? ", triangulated" : "")).c_str(),
                    conv->output.c_str());
      return kExitOk;
    };
  });
}

}  // namespace breach::app
