#include "stability.h"

#include <cmath>
#include <cstdio>
#include <optional>

#include "breach/core/atomic_file.h"
#include "breach/core/case_file.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/dynamics/rigid_body.h"
#include "breach/meshtool/io.h"
#include "breach/report/plot.h"
#include "commands.h"

namespace breach::app {

using core::RadToDeg;
using core::Vec3;

StabilitySetup LoadStability(const std::string& path) {
  StabilitySetup s;
  std::optional<core::Case> cs;
  s.hull = LoadMeshOrCase(path, &cs);
  const std::string mesh_name = cs ? cs->ship.mesh_path : path;
  s.info = meshtool::ValidateHullForHydrostatics(s.hull, mesh_name, cs && cs->ship.open_deck);
  s.options.baseline_z_m = s.info.baseline_z_m;
  s.options.open_edge_points_m = s.info.open_edge_points_m;
  s.name = path;
  if (cs) {
    const auto& sh = cs->ship;
    s.name = sh.name;
    s.options.rho_kg_m3 = cs->environment.rho_kg_m3;
    s.options.g_m_s2 = cs->environment.g_m_s2;
    s.options.reference_point_m = sh.reference_point_m;
    s.options.pivot_m = sh.reference_point_m;
    s.options.mass_kg = sh.mass_kg ? *sh.mass_kg : *sh.displacement_m3 * cs->environment.rho_kg_m3;
    s.options.cog_m = sh.cog_m;
    s.draft_guess_m = sh.draft_m.value_or(s.info.kind == meshtool::HullKind::kWaterlineCut ? s.info.waterline_z_m : 0.0);
    s.downflooding_points = sh.downflooding_points_m;
    meshtool::ValidateLoadingCondition(s.hull, s.info, s.options, cs->path);
    s.case_file = std::move(cs);
  } else {
    s.draft_guess_m = s.info.kind == meshtool::HullKind::kWaterlineCut ? s.info.waterline_z_m : 0.0;
  }
  return s;
}

FloatingBody FloatingBodyAt(const StabilitySetup& s, const meshtool::Equilibrium& eq) {
  const core::Case& c = *s.case_file;
  FloatingBody b;
  b.wet = meshtool::ExtractWettedSurface(s.hull, eq.position, s.options);
  b.reference_point_m = Vec3(0, 0, -b.wet.waterplane_z_earth_m);
  b.rho_kg_m3 = c.environment.rho_kg_m3;
  b.g_m_s2 = c.environment.g_m_s2;
  b.depth_m = c.environment.water_depth_m;
  b.stiffness = eq.hydrostatics.stiffness;
  b.mass = dynamics::RigidBodyMass(*s.options.mass_kg, eq.hydrostatics.cog_earth_m, c.ship.radii_of_gyration_m);
  return b;
}

FloatingBody FloatingBodyOfCase(const std::string& path) {
  const StabilitySetup s = LoadStability(path);
  meshtool::FloatingPosition start;
  start.z_m = s.draft_guess_m;
  return FloatingBodyAt(s, meshtool::SolveEquilibrium(s.hull, s.options, start));
}

FloatingBody FloatingBodyOfMesh(const std::string& path) {
  FloatingBody b;
  b.wet = meshtool::ExtractWettedSurface(LoadMeshOrCase(path), meshtool::FloatingPosition{}, meshtool::HydrostaticsOptions{});
  return b;
}

namespace {
nlohmann::json Vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

nlohmann::json HydrostaticsJson(const meshtool::Hydrostatics& hs) {
  nlohmann::json c = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < 6; ++k) row.push_back(hs.stiffness(i, k));
    c.push_back(row);
  }
  nlohmann::json j = {{"volume_m3", hs.volume_m3},
                      {"displacement_kg", hs.displacement_kg},
                      {"wetted_area_m2", hs.wetted_area_m2},
                      {"centre_of_buoyancy_m", Vec(hs.centre_of_buoyancy_m)},
                      {"waterplane_area_m2", hs.waterplane_area_m2},
                      {"waterplane_centroid_m", Vec(hs.waterplane_centroid_m)},
                      {"waterplane_i_xx_m4", hs.i_xx_m4},
                      {"waterplane_i_yy_m4", hs.i_yy_m4},
                      {"waterplane_i_xy_m4", hs.i_xy_m4},
                      {"bm_t_m", hs.bm_t_m},
                      {"bm_l_m", hs.bm_l_m},
                      {"kb_m", hs.kb_m},
                      {"km_t_m", hs.km_t_m},
                      {"km_l_m", hs.km_l_m},
                      {"waterline_loops", hs.waterlines.size()},
                      {"waterline_length_m", hs.waterline_length_m},
                      {"stiffness_about_reference_point", c}};
  if (hs.gm_t_m) {
    j["gm_t_m"] = *hs.gm_t_m;
    j["gm_l_m"] = *hs.gm_l_m;
  }
  return j;
}

void PrintHydrostatics(const meshtool::Hydrostatics& hs) {
  std::printf("  volume %.6g m^3, displacement %.6g t, wetted area %.6g m^2\n", hs.volume_m3, hs.displacement_kg / 1000.0,
              hs.wetted_area_m2);
  std::printf("  centre of buoyancy (%.4f, %.4f, %.4f) m; KB %.4f m\n", hs.centre_of_buoyancy_m.x(), hs.centre_of_buoyancy_m.y(),
              hs.centre_of_buoyancy_m.z(), hs.kb_m);
  std::printf("  waterplane area %.6g m^2, centroid (%.4f, %.4f) m, %zu waterline loop(s), %.4g m long\n", hs.waterplane_area_m2,
              hs.waterplane_centroid_m.x(), hs.waterplane_centroid_m.y(), hs.waterlines.size(), hs.waterline_length_m);
  std::printf("  BM_T %.4f m, BM_L %.4f m, KM_T %.4f m, KM_L %.4f m\n", hs.bm_t_m, hs.bm_l_m, hs.km_t_m, hs.km_l_m);
  if (hs.gm_t_m) std::printf("  GM_T %.4f m, GM_L %.4f m\n", *hs.gm_t_m, *hs.gm_l_m);
  std::printf("  stiffness about the reference point: C33 %.6g N/m, C34 %.6g N, C35 %.6g N, C44 %.6g N m, C45 %.6g N m,\n"
              "    C46 %.6g N m, C55 %.6g N m, C56 %.6g N m\n",
              hs.stiffness(2, 2), hs.stiffness(2, 3), hs.stiffness(2, 4), hs.stiffness(3, 3), hs.stiffness(3, 4), hs.stiffness(3, 5),
              hs.stiffness(4, 4), hs.stiffness(4, 5));
}

nlohmann::json GzJson(const meshtool::GzCurve& curve) {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : curve.points) {
    nlohmann::json e = {{"heel_deg", RadToDeg(p.heel_rad)}, {"converged", p.converged}};
    if (p.converged) {
      e["gz_m"] = p.gz_m;
      e["kn_m"] = p.kn_m;
      e["z_m"] = p.z_m;
      e["trim_deg"] = RadToDeg(p.trim_rad);
    } else {
      e["failure"] = p.failure;
    }
    pts.push_back(e);
  }
  const auto& c = curve.criteria;
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& k : c.imo_checks) checks.push_back({{"criterion", k.name}, {"value", k.value}, {"required", k.required}, {"pass", k.pass}});
  nlohmann::json crit = {{"gm0_m", c.gm0_m},
                         {"area_0_30_m_rad", c.area_0_30_mrad},
                         {"area_0_40_m_rad", c.area_0_40_mrad},
                         {"area_30_40_m_rad", c.area_30_40_mrad},
                         {"area_limit_angle_deg", RadToDeg(c.area_limit_angle_rad)},
                         {"gz_max_m", c.gz_max_m},
                         {"angle_gz_max_deg", RadToDeg(c.angle_gz_max_rad)},
                         {"imo_is_code_2008_part_a_2_2", checks},
                         {"imo_pass", c.imo_pass}};
  crit["vanishing_angle_deg"] = c.vanishing_angle_rad ? nlohmann::json(RadToDeg(*c.vanishing_angle_rad)) : nlohmann::json();
  crit["downflooding_angle_deg"] = c.downflooding_angle_rad ? nlohmann::json(RadToDeg(*c.downflooding_angle_rad)) : nlohmann::json();
  return {{"points", pts},
          {"criteria", crit},
          {"upright", {{"z_m", curve.upright.position.z_m}, {"trim_deg", RadToDeg(curve.upright.position.trim_rad)}}}};
}

void PrintGz(const meshtool::GzCurve& curve) {
  const auto& c = curve.criteria;
  std::printf("GZ curve (%zu angles), upright: z = %.4f m, trim %.4f deg, GM0 %.4f m\n", curve.points.size(),
              curve.upright.position.z_m, RadToDeg(curve.upright.position.trim_rad), c.gm0_m);
  std::printf("  %8s %10s %10s %10s %10s\n", "heel deg", "GZ m", "KN m", "z m", "trim deg");
  for (const auto& p : curve.points) {
    if (p.converged)
      std::printf("  %8.2f %10.5f %10.5f %10.5f %10.5f\n", RadToDeg(p.heel_rad), p.gz_m, p.kn_m, p.z_m, RadToDeg(p.trim_rad));
    else
      std::printf("  %8.2f   not converged: %s\n", RadToDeg(p.heel_rad), p.failure.c_str());
  }
  std::printf("  GZmax %.4f m at %.2f deg; vanishing angle %s; down-flooding angle %s\n", c.gz_max_m, RadToDeg(c.angle_gz_max_rad),
              c.vanishing_angle_rad ? (std::to_string(RadToDeg(*c.vanishing_angle_rad)) + " deg").c_str() : "beyond the range",
              c.downflooding_angle_rad ? (std::to_string(RadToDeg(*c.downflooding_angle_rad)) + " deg").c_str() : "none");
  std::printf("  IMO IS Code 2008, Part A 2.2:\n");
  for (const auto& k : c.imo_checks)
    std::printf("    %-46s %9.4f  (>= %.3f)  %s\n", k.name.c_str(), k.value, k.required, k.pass ? "pass" : "FAIL");
  std::printf("  overall: %s\n", c.imo_pass ? "PASS" : "FAIL");
}

void WriteGzCsv(const std::string& path, const meshtool::GzCurve& curve) {
  core::WriteFileAtomically(path, [&](std::ostream& out) {
    out << "heel_deg,gz_m,kn_m,z_m,trim_deg,converged\n";
    char buf[200];
    for (const auto& p : curve.points) {
      if (p.converged)
        std::snprintf(buf, sizeof buf, "%.6f,%.10f,%.10f,%.10f,%.10f,1\n", RadToDeg(p.heel_rad), p.gz_m, p.kn_m, p.z_m, RadToDeg(p.trim_rad));
      else
        std::snprintf(buf, sizeof buf, "%.6f,,,,,0\n", RadToDeg(p.heel_rad));
      out << buf;
    }
  });
}

void PlotGz(const std::string& path, const std::vector<std::pair<std::string, const meshtool::GzCurve*>>& curves,
            const std::string& title) {
  report::PlotSpec spec;
  spec.title = "GZ curve: " + title;
  spec.x_label = "heel angle (deg)";
  spec.y_label = "GZ (m)";
  const report::Rgb palette[] = {{0.0, 0.45, 0.74}, {0.85, 0.33, 0.10}, {0.47, 0.67, 0.19}};
  for (std::size_t k = 0; k < curves.size(); ++k) {
    report::Series s;
    s.label = curves[k].first;
    s.colour = palette[k % 3];
    for (const auto& p : curves[k].second->points)
      if (p.converged) {
        s.x.push_back(RadToDeg(p.heel_rad));
        s.y.push_back(p.gz_m);
      }
    spec.series.push_back(s);
  }
  const auto& c = curves.front().second->criteria;
  // The GM0 slope: GZ = GM0 phi (phi in rad), drawn to 1 rad.
  report::Series gm;
  gm.label = "GM0 slope (GM0 = " + std::to_string(c.gm0_m).substr(0, 5) + " m)";
  gm.colour = {0.4, 0.4, 0.4};
  gm.dashed = true;
  gm.width_px = 1.5;
  double ymax = 0.0;
  for (const auto& s : spec.series)
    for (double y : s.y) ymax = std::max(ymax, y);
  for (double d = 0; d <= 57.3; d += 1.0) {
    const double y = c.gm0_m * core::DegToRad(d);
    if (y > 1.2 * ymax) break;
    gm.x.push_back(d);
    gm.y.push_back(y);
  }
  spec.series.push_back(gm);
  spec.fills.push_back({0, 0.0, 30.0, {0.3, 0.6, 0.9}, 0.22, "area 0-30 deg"});
  spec.fills.push_back({0, 30.0, RadToDeg(c.area_limit_angle_rad), {0.9, 0.6, 0.2}, 0.22, "area 30-40 deg (or to down-flooding)"});
  if (c.downflooding_angle_rad) spec.vlines.push_back({RadToDeg(*c.downflooding_angle_rad), "down-flooding", {0.8, 0.1, 0.1}});
  if (c.vanishing_angle_rad) spec.vlines.push_back({RadToDeg(*c.vanishing_angle_rad), "vanishing", {0.3, 0.3, 0.3}});
  char buf[160];
  std::snprintf(buf, sizeof buf, "GZmax %.3f m at %.1f deg", c.gz_max_m, RadToDeg(c.angle_gz_max_rad));
  spec.notes.push_back(buf);
  std::snprintf(buf, sizeof buf, "areas 0-30 %.4f, 0-40 %.4f, 30-40 %.4f m rad", c.area_0_30_mrad, c.area_0_40_mrad, c.area_30_40_mrad);
  spec.notes.push_back(buf);
  spec.notes.push_back(std::string("IMO IS Code 2008 A 2.2: ") + (c.imo_pass ? "pass" : "FAIL"));
  meshtool::WritePng(path, report::RenderPlot(spec));
}

}  // namespace breach::app
