// `breach mesh ...`: check, repair, transform, generate, render, convert.
#include <cmath>
#include <cstdio>
#include <iostream>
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

std::vector<double> FieldByName(const core::Mesh& mesh, const std::string& name) {
  std::vector<double> v(mesh.num_panels());
  for (std::size_t i = 0; i < mesh.num_panels(); ++i) {
    const auto g = mesh.Geometry(i);
    if (name == "area") v[i] = g.area;
    else if (name == "normal_z") v[i] = g.normal.z();
    else if (name == "z") v[i] = g.centroid.z();
    else if (name == "tag") v[i] = mesh.tags.empty() ? 0.0 : mesh.tags[i];
    else if (name == "diameter") v[i] = g.diameter;
    else throw InputError("unknown field '" + name + "': expected area, normal_z, z, diameter or tag");
  }
  return v;
}

struct CheckArgs {
  std::string input;
  double omega_max = 0.0;
  bool json = false;
};

struct RepairArgs {
  std::string input, output;
  double tolerance_rel = 1e-6;
  bool keep_degenerate = false;
  bool json = false;
};

struct TransformArgs {
  std::string input, output;
  std::vector<double> translate;
  double heel_deg = 0, trim_deg = 0, yaw_deg = 0, scale = 1.0;
  bool json = false;
};

struct GenerateArgs {
  std::string shape, output;
  double length = 0, beam = 0, height = 0, radius = 0, draft = 0, panel_size = 0;
  std::vector<double> centre;
  bool closed = false, json = false;
};

struct RenderArgs {
  std::string input, output, view = "iso", field;
  int width = 1200, height = 800;
  std::optional<double> waterline;
  bool no_edges = false, tags = false, json = false;
};

struct ConvertArgs {
  std::string input, output;
  int refine = 0;
  bool json = false;
};

int Count(double extent, double h) { return std::max(1, static_cast<int>(std::ceil(extent / h - 1e-9))); }
// Segments around an axis: a multiple of 4, so that the body keeps the planes x = 0 and y = 0
// (the panel method then solves four systems of a quarter of the size).
int CountAround(double circumference, double h) { return 4 * ((Count(circumference, h) + 3) / 4); }

core::Mesh Generate(const GenerateArgs& a) {
  auto need = [&](double v, const char* name) {
    if (!(v > 0)) throw InputError(std::string("mesh generate ") + a.shape + ": --" + name + " must be given and positive");
    return v;
  };
  if (a.shape == "roro") {
    meshtool::RoroParticulars p;
    if (a.length > 0) p.length_m = a.length;
    if (a.beam > 0) p.beam_m = a.beam;
    return meshtool::GenerateRoro(p, a.panel_size > 0 ? a.panel_size : 3.0);
  }
  const double h = need(a.panel_size, "panel-size");
  if (a.shape == "box") {
    const double L = need(a.length, "length"), B = need(a.beam, "beam"), H = need(a.height, "height");
    const double T = a.draft > 0 ? a.draft : 0.0;
    return meshtool::GenerateBox(Vec3(-L / 2, -B / 2, -T), Vec3(L / 2, B / 2, H - T), Count(L, h), Count(B, h), Count(H, h));
  }
  if (a.shape == "cylinder") {
    const double R = need(a.radius, "radius"), H = need(a.height, "height");
    const double T = a.draft > 0 ? a.draft : H;
    return meshtool::GenerateCylinder(R, -T, H - T, CountAround(2 * core::kPi * R, h), Count(H, h), Count(R, h),
                                      !a.closed && std::abs(H - T) < 1e-12);
  }
  if (a.shape == "sphere") {
    const double R = need(a.radius, "radius");
    const Vec3 c = a.centre.size() == 3 ? Vec3(a.centre[0], a.centre[1], a.centre[2]) : Vec3::Zero();
    return meshtool::GenerateSphere(R, c, Count(core::kPi * R, h), CountAround(2 * core::kPi * R, h));
  }
  if (a.shape == "hemisphere") {
    const double R = need(a.radius, "radius");
    return meshtool::GenerateHemisphere(R, Count(0.5 * core::kPi * R, h), CountAround(2 * core::kPi * R, h), a.closed, Count(R, h));
  }
  if (a.shape == "wigley") {
    const double L = need(a.length, "length"), B = need(a.beam, "beam"), T = need(a.draft, "draft");
    return meshtool::GenerateWigley(L, B, T, Count(L, h), Count(T, h), a.closed);
  }
  throw InputError("unknown shape '" + a.shape + "': expected box, cylinder, sphere, hemisphere, wigley or roro");
}

nlohmann::json Summary(const core::Mesh& m) {
  Vec3 lo, hi;
  m.BoundingBox(&lo, &hi);
  const auto in = core::Integrate(m);
  return {{"panels", m.num_panels()},
          {"vertices", m.num_vertices()},
          {"area_m2", in.area},
          {"volume_m3", in.volume[0]},
          {"bounding_box_m", {{lo.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), hi.z()}}}};
}

}  // namespace

void AddMeshCommands(CLI::App& app, Runner* run) {
  CLI::App* mesh = app.add_subcommand("mesh", "Import, check, repair, transform, generate, render and convert hull meshes");
  mesh->require_subcommand(1);

  auto check = std::make_shared<CheckArgs>();
  CLI::App* c = mesh->add_subcommand("check", "Check a mesh: watertightness, orientation, degenerate panels, statistics");
  c->add_option("mesh", check->input, "Mesh file (.gdf .dat .stl .obj .ply) or case file (.toml)")->required();
  c->add_option("--omega-max", check->omega_max, "Largest wave frequency of interest (rad/s) for the panels-per-wavelength check");
  c->add_flag("--json", check->json, "Print one JSON object on stdout");
  c->callback([run, check] {
    *run = [check] {
      std::optional<core::Case> cs;
      core::Mesh m = LoadMeshOrCase(check->input, &cs);
      meshtool::CheckOptions o;
      o.omega_max_rad_s = check->omega_max;
      if (cs) {
        o.g_m_s2 = cs->environment.g_m_s2;
        if (o.omega_max_rad_s == 0 && cs->bem && !cs->bem->omega_rad_s.empty())
          o.omega_max_rad_s = *std::max_element(cs->bem->omega_rad_s.begin(), cs->bem->omega_rad_s.end());
      }
      const auto report = meshtool::CheckMesh(m, o);
      if (check->json) {
        auto j = ToJson(report);
        j["mesh"] = check->input;
        PrintJson(j);
      } else {
        PrintCheckReport(report, check->input);
      }
      return report.passed() ? kExitOk : kExitCheckFailed;
    };
  });

  auto repair = std::make_shared<RepairArgs>();
  CLI::App* r = mesh->add_subcommand("repair", "Merge close vertices, drop degenerate panels, orient normals outward");
  r->add_option("mesh", repair->input, "Input mesh")->required();
  r->add_option("-o,--output", repair->output, "Repaired mesh (format from the extension)")->required();
  r->add_option("--tolerance", repair->tolerance_rel, "Merge distance as a fraction of the bounding-box diagonal (default 1e-6)");
  r->add_flag("--keep-degenerate", repair->keep_degenerate, "Do not drop degenerate panels");
  r->add_flag("--json", repair->json, "Print one JSON object on stdout");
  r->callback([run, repair] {
    *run = [repair] {
      core::Mesh m = meshtool::ReadMesh(repair->input);
      meshtool::RepairOptions o;
      o.merge_tolerance_rel = repair->tolerance_rel;
      o.drop_degenerate = !repair->keep_degenerate;
      const auto rep = meshtool::RepairMesh(m, o);
      const auto after = meshtool::CheckMesh(m);
      meshtool::WriteMesh(repair->output, m);
      if (repair->json) {
        PrintJson({{"input", repair->input},
                   {"output", repair->output},
                   {"merged_vertices", rep.merged_vertices},
                   {"dropped_degenerate", rep.dropped_degenerate},
                   {"flipped_for_consistency", rep.flipped_for_consistency},
                   {"flipped_outward", rep.flipped_outward},
                   {"actions", rep.actions},
                   {"check_after", ToJson(after)}});
      } else {
        std::printf("mesh repair: %s -> %s\n", repair->input.c_str(), repair->output.c_str());
        for (const auto& a : rep.actions) std::printf("  %s\n", a.c_str());
        std::printf("  check after repair: %s\n", after.passed() ? "PASS" : "FAIL (see 'breach mesh check')");
      }
      return after.passed() ? kExitOk : kExitCheckFailed;
    };
  });

  auto tr = std::make_shared<TransformArgs>();
  CLI::App* t = mesh->add_subcommand("transform", "Scale, rotate (heel, trim, yaw about the origin) and translate a mesh, in that order");
  t->add_option("mesh", tr->input, "Input mesh")->required();
  t->add_option("-o,--output", tr->output, "Output mesh")->required();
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
      x.rotation = core::RotationFromAttitude(core::DegToRad(tr->heel_deg), core::DegToRad(tr->trim_deg), core::DegToRad(tr->yaw_deg));
      if (tr->translate.size() == 3) x.translation = Vec3(tr->translate[0], tr->translate[1], tr->translate[2]);
      m.Transform(x);
      meshtool::WriteMesh(tr->output, m);
      auto j = Summary(m);
      j["output"] = tr->output;
      if (tr->json) PrintJson(j);
      else std::printf("mesh transform: wrote %s (%zu panels)\n", tr->output.c_str(), m.num_panels());
      return kExitOk;
    };
  });

  auto gen = std::make_shared<GenerateArgs>();
  CLI::App* g = mesh->add_subcommand("generate", "Parametric meshes: box, cylinder, sphere, hemisphere, wigley, roro");
  g->add_option("shape", gen->shape, "box | cylinder | sphere | hemisphere | wigley | roro")->required();
  g->add_option("-o,--output", gen->output, "Output mesh")->required();
  g->add_option("--panel-size", gen->panel_size, "Target panel edge (m)");
  g->add_option("--length", gen->length, "Length (m): box, wigley, roro");
  g->add_option("--beam", gen->beam, "Beam (m): box, wigley, roro");
  g->add_option("--height", gen->height, "Height (m): box, cylinder");
  g->add_option("--radius", gen->radius, "Radius (m): cylinder, sphere, hemisphere");
  g->add_option("--draft", gen->draft, "Draft (m): box and cylinder are placed with z = 0 at this draft; wigley");
  g->add_option("--centre", gen->centre, "Sphere centre x y z (m)")->expected(3);
  g->add_flag("--closed", gen->closed, "Hemisphere, wigley: close the waterplane with a lid");
  g->add_flag("--json", gen->json, "Print one JSON object on stdout");
  g->callback([run, gen] {
    *run = [gen] {
      const core::Mesh m = Generate(*gen);
      meshtool::WriteMesh(gen->output, m);
      auto j = Summary(m);
      j["output"] = gen->output;
      j["shape"] = gen->shape;
      if (gen->json) PrintJson(j);
      else std::printf("mesh generate %s: wrote %s (%zu panels, area %.6g m^2, volume %.6g m^3)\n", gen->shape.c_str(),
                       gen->output.c_str(), m.num_panels(), j["area_m2"].get<double>(), j["volume_m3"].get<double>());
      return kExitOk;
    };
  });

  auto ren = std::make_shared<RenderArgs>();
  CLI::App* rd = mesh->add_subcommand("render", "Render a mesh to PNG (shaded, edges, optional field and waterplane)");
  rd->add_option("mesh", ren->input, "Mesh file or case file")->required();
  rd->add_option("-o,--output", ren->output, "PNG file")->required();
  rd->add_option("--view", ren->view, "iso | starboard | port | bow | stern | top | bottom");
  rd->add_option("--width", ren->width, "Image width (pixels)");
  rd->add_option("--height", ren->height, "Image height (pixels)");
  rd->add_option("--waterline", ren->waterline, "Draw the waterplane z = this (m, mesh frame)");
  rd->add_option("--field", ren->field, "Colour panels by: area | normal_z | z | diameter | tag");
  rd->add_flag("--tags", ren->tags, "Colour panels by their tag");
  rd->add_flag("--no-edges", ren->no_edges, "Do not draw panel edges");
  rd->add_flag("--json", ren->json, "Print one JSON object on stdout");
  rd->callback([run, ren] {
    *run = [ren] {
      std::optional<core::Case> cs;
      core::Mesh m = LoadMeshOrCase(ren->input, &cs);
      meshtool::RenderOptions o;
      meshtool::SetNamedView(ren->view, &o);
      o.width_px = ren->width;
      o.height_px = ren->height;
      o.edges = !ren->no_edges;
      o.waterplane_z = ren->waterline;
      if (!o.waterplane_z && cs && cs->ship.draft_m) o.waterplane_z = cs->ship.draft_m;
      if (!ren->field.empty()) o.field = FieldByName(m, ren->field);
      o.colour_by_tag = ren->tags;
      const auto res = meshtool::RenderMesh(m, o);
      meshtool::WritePng(ren->output, res.image);
      if (ren->json)
        PrintJson({{"output", ren->output}, {"width_px", o.width_px}, {"height_px", o.height_px}, {"hit_pixels", res.hit_pixels},
                   {"pixel_size_m", res.pixel_size_m}});
      else
        std::printf("mesh render: wrote %s (%dx%d, %.4g m per pixel)\n", ren->output.c_str(), o.width_px, o.height_px, res.pixel_size_m);
      return kExitOk;
    };
  });

  auto conv = std::make_shared<ConvertArgs>();
  CLI::App* cv = mesh->add_subcommand("convert", "Convert between mesh formats (symmetric GDF/NEMOH input is expanded), optionally refined");
  cv->add_option("input", conv->input, "Input mesh")->required();
  cv->add_option("output", conv->output, "Output mesh (.gdf .dat .stl .vtk .vtp)")->required();
  cv->add_option("--refine", conv->refine,
                 "Split every panel in four this many times (same surface, tags kept): for meshes too coarse for the panel method")
      ->check(CLI::Range(0, 6));
  cv->add_flag("--json", conv->json, "Print one JSON object on stdout");
  cv->callback([run, conv] {
    *run = [conv] {
      meshtool::MeshFileInfo info;
      const core::Mesh m = meshtool::Refine(meshtool::ReadMesh(conv->input, &info), conv->refine);
      meshtool::WriteOptions w;
      w.ulen = info.ulen;
      w.gravity = info.gravity;
      if (!info.title.empty()) w.title = info.title;
      w.fields.push_back({"area", FieldByName(m, "area")});
      meshtool::WriteMesh(conv->output, m, w);
      auto j = Summary(m);
      j["output"] = conv->output;
      j["panels_in_file"] = info.panels_in_file;
      if (conv->json) PrintJson(j);
      else std::printf("mesh convert: %s (%zu panels in file, %zu after symmetry%s) -> %s\n", conv->input.c_str(), info.panels_in_file,
                       m.num_panels(), conv->refine > 0 ? " and refinement" : "", conv->output.c_str());
      return kExitOk;
    };
  });
}

}  // namespace breach::app
