// Helpers shared by the commands: the bundled case, list and point options, JSON and table output.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "breach/core/dof.h"
#include "breach/core/error.h"
#include "commands.h"

namespace breach::app {

std::string DefaultCasePath() {
  if (const char* env = std::getenv("BREACH_DATA_DIR")) return std::string(env) + "/cases/roro-demo/case.toml";
  return std::string(BREACH_SOURCE_DIR) + "/data/cases/roro-demo/case.toml";
}

nlohmann::json MeshSummaryJson(const core::Mesh& m) {
  core::Vec3 lo, hi;
  m.BoundingBox(&lo, &hi);
  const auto in = core::Integrate(m);
  return {{"panels", m.num_panels()},
          {"vertices", m.num_vertices()},
          {"area_m2", in.area},
          {"volume_m3", in.volume[0]},
          {"bounding_box_m", {{lo.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), hi.z()}}}};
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
    if (!(c >= 1) || c != std::floor(c) || c > 100000)
      throw core::InputError(option + ": the count must be a positive integer, found '" + parts[2] + "'");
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
  std::printf("%s: %zu panels (+%zu lid), reference point (%.3f, %.3f, %.3f) m\n", input.c_str(), sweep.num_panels(),
              sweep.num_lid_panels(), r.x(), r.y(), r.z());
  std::printf("%10s %12s %12s %12s %12s %12s %12s\n", "omega", "A11", "A33", "A55", "B11", "B33", "B55");
  using core::Dof;
  for (const auto& f : result.frequencies) {
    const auto& a = f.result.added_mass;
    const auto& b = f.result.damping;
    std::printf("%10.4f %12.5g %12.5g %12.5g %12.5g %12.5g %12.5g\n", f.result.omega_rad_s,
                core::At(a, Dof::kSurge, Dof::kSurge), core::At(a, Dof::kHeave, Dof::kHeave),
                core::At(a, Dof::kPitch, Dof::kPitch), core::At(b, Dof::kSurge, Dof::kSurge),
                core::At(b, Dof::kHeave, Dof::kHeave), core::At(b, Dof::kPitch, Dof::kPitch));
  }
}

}  // namespace breach::app
