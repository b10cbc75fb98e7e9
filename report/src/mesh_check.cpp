#include "breach/report/mesh_check.h"

#include <cstdio>

namespace breach::report {

namespace {
const char* SeverityName(meshtool::Severity s) {
  switch (s) {
    case meshtool::Severity::kError:
      return "error";
    case meshtool::Severity::kWarning:
      return "warning";
    default:
      return "info";
  }
}
}  // namespace

nlohmann::json CheckJson(const meshtool::CheckReport& r) {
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
                     {"panels_per_wavelength", s.panels_per_wavelength},
                     {"neighbour_area_ratio_max", s.neighbour_area_ratio_max},
                     {"facing_panels", s.facing_panels}};
  j["findings"] = nlohmann::json::array();
  for (const auto& f : r.findings) {
    nlohmann::json e = {
        {"code", f.code}, {"severity", SeverityName(f.severity)}, {"message", f.message}, {"count", f.count}};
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
  std::printf("  panel area min/mean/max %.4g / %.4g / %.4g m^2, largest panel %.4g m\n", s.panel_area_min,
              s.panel_area_mean, s.panel_area_max, s.panel_size_max);
  std::printf("  aspect ratio mean %.3g, max %.3g; largest area ratio of neighbours %.3g\n", s.aspect_ratio_mean,
              s.aspect_ratio_max, s.neighbour_area_ratio_max);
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

}  // namespace breach::report
