#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <filesystem>
#include <iostream>

#include "breach/core/atomic_file.h"
#include "breach/core/dof.h"
#include "breach/core/error.h"
#include "breach/meshtool/io.h"
#include "commands.h"

namespace breach::app {

std::string DefaultCasePath() {
  if (const char* env = std::getenv("BREACH_DATA_DIR")) return std::string(env) + "/cases/roro-demo/case.toml";
  return std::string(BREACH_SOURCE_DIR) + "/data/cases/roro-demo/case.toml";
}

core::Mesh LoadMeshOrCase(const std::string& path, std::optional<core::Case>* case_out) {
  if (core::FileExtension(path) == "toml") {
    core::Case c = core::LoadCase(path);
    core::Mesh m = meshtool::ReadMesh(c.ship.mesh_path);
    if (c.ship.mesh_scale != 1.0) m.Scale(c.ship.mesh_scale);
    if (case_out) *case_out = std::move(c);
    return m;
  }
  return meshtool::ReadMesh(path);
}

void PrintJson(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

std::vector<double> ParseList(const std::string& text, const std::string& option) {
  std::vector<double> out;
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(s, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (used == 0 || used != s.size() || !std::isfinite(v))
      throw core::InputError(option + ": expected a number, found '" + s + "' in '" + text + "'");
    return v;
  };
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (parts.size() != 3) throw core::InputError(option + ": expected start:stop:count, found '" + text + "'");
    const double a = number(parts[0]), b = number(parts[1]), c = number(parts[2]);
    if (!(c >= 1) || c != std::floor(c) || c > 100000) throw core::InputError(option + ": the count must be a positive integer, found '" + parts[2] + "'");
    const int n = static_cast<int>(c);
    for (int i = 0; i < n; ++i) out.push_back(n == 1 ? a : a + (b - a) * i / (n - 1));
  } else {
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ',');) out.push_back(number(p));
  }
  if (out.empty()) throw core::InputError(option + ": the list is empty");
  return out;
}

std::vector<core::Vec3> ParsePoints(const std::string& text, const std::string& option) {
  std::vector<core::Vec3> points;
  if (text.empty()) return points;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, '/');) {
    const auto xyz = ParseList(item, option);
    if (xyz.size() != 3) throw core::InputError(option + ": each point is x,y,z (three numbers), found '" + item + "'");
    points.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  if (points.empty()) throw core::InputError(option + ": no point given");
  return points;
}

void PrintBemTable(const std::string& input, const bem::Sweep& sweep, const bem::SweepResult& result) {
  const core::Vec3& r = sweep.spec().options.reference_point_m;
  std::printf("%s: %zu panels (+%zu lid), reference point (%.3f, %.3f, %.3f) m\n", input.c_str(), sweep.num_panels(), sweep.num_lid_panels(), r.x(),
              r.y(), r.z());
  std::printf("%10s %12s %12s %12s %12s %12s %12s\n", "omega", "A11", "A33", "A55", "B11", "B33", "B55");
  using core::Dof;
  for (const auto& f : result.frequencies) {
    const auto& a = f.result.added_mass;
    const auto& b = f.result.damping;
    std::printf("%10.4f %12.5g %12.5g %12.5g %12.5g %12.5g %12.5g\n", f.result.omega_rad_s, core::At(a, Dof::kSurge, Dof::kSurge),
                core::At(a, Dof::kHeave, Dof::kHeave), core::At(a, Dof::kPitch, Dof::kPitch), core::At(b, Dof::kSurge, Dof::kSurge),
                core::At(b, Dof::kHeave, Dof::kHeave), core::At(b, Dof::kPitch, Dof::kPitch));
  }
}

namespace {
const char* SeverityName(meshtool::Severity s) {
  switch (s) {
    case meshtool::Severity::kError: return "error";
    case meshtool::Severity::kWarning: return "warning";
    default: return "info";
  }
}
}  // namespace

nlohmann::json ToJson(const meshtool::CheckReport& r) {
  const auto& s = r.stats;
  nlohmann::json j;
  j["passed"] = r.passed();
  j["statistics"] = {{"panels", s.panels},
                     {"triangles", s.triangles},
                     {"quads", s.quads},
                     {"vertices", s.vertices},
                     {"area_m2", s.area},
                     {"volume_m3", s.volume},
                     {"panel_area_min_m2", s.panel_area_min},
                     {"panel_area_max_m2", s.panel_area_max},
                     {"panel_area_mean_m2", s.panel_area_mean},
                     {"panel_size_max_m", s.panel_size_max},
                     {"aspect_ratio_max", s.aspect_ratio_max},
                     {"aspect_ratio_mean", s.aspect_ratio_mean},
                     {"boundary_edges", s.boundary_edges},
                     {"boundary_loops", s.boundary_loops},
                     {"open_at_waterline", s.open_at_waterline},
                     {"waterline_z_m", s.waterline_z},
                     {"components", s.components},
                     {"panels_per_wavelength", s.panels_per_wavelength}};
  j["findings"] = nlohmann::json::array();
  for (const auto& f : r.findings) {
    nlohmann::json e = {{"code", f.code}, {"severity", SeverityName(f.severity)}, {"message", f.message}, {"count", f.count}};
    if (!f.panels.empty()) e["panels"] = f.panels;
    if (!f.vertices.empty()) e["vertices"] = f.vertices;
    if (!f.edges.empty()) e["edges"] = f.edges;
    j["findings"].push_back(e);
  }
  return j;
}

void PrintCheckReport(const meshtool::CheckReport& r, const std::string& name) {
  const auto& s = r.stats;
  std::printf("mesh check: %s\n", name.c_str());
  std::printf("  panels %zu (%zu quads, %zu triangles), vertices %zu, components %zu\n", s.panels, s.quads, s.triangles,
              s.vertices, s.components);
  std::printf("  area %.6g m^2, enclosed volume %.6g m^3\n", s.area, s.volume);
  std::printf("  panel area min/mean/max %.4g / %.4g / %.4g m^2, largest panel %.4g m\n", s.panel_area_min, s.panel_area_mean,
              s.panel_area_max, s.panel_size_max);
  std::printf("  aspect ratio mean %.3g, max %.3g\n", s.aspect_ratio_mean, s.aspect_ratio_max);
  if (s.panels_per_wavelength > 0) std::printf("  panels per wavelength at omega max: %.3g\n", s.panels_per_wavelength);
  for (const auto& f : r.findings) {
    std::printf("  [%s] %s: %s\n", SeverityName(f.severity), f.code.c_str(), f.message.c_str());
    auto list = [](const char* what, const auto& v, auto fmt) {
      if (v.empty()) return;
      std::printf("      %s:", what);
      for (const auto& x : v) fmt(x);
      std::printf("\n");
    };
    list("panels", f.panels, [](std::int64_t p) { std::printf(" %lld", static_cast<long long>(p)); });
    list("vertices", f.vertices, [](std::int64_t p) { std::printf(" %lld", static_cast<long long>(p)); });
    list("edges", f.edges, [](const std::array<std::int32_t, 2>& e) { std::printf(" %d-%d", e[0], e[1]); });
  }
  std::printf("  result: %s\n", r.passed() ? "PASS" : "FAIL");
}

}  // namespace breach::app
