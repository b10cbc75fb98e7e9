// Helpers shared by the commands: the bundled case, list and point options, JSON and table output.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fcntl.h>
#include <unistd.h>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "breach/core/dof.h"
#include "breach/core/error.h"
#include "breach/core/hash.h"
#include "breach/core/units.h"
#include "breach/report/run.h"
#include "breach/report/stability.h"
#include "commands.h"

namespace breach::app {

const std::string& ProgramIdentity() {
  static const std::string id = [] {
    const std::string version = std::string("breach ") + BREACH_VERSION;
    std::ifstream in("/proc/self/exe", std::ios::binary);
    if (!in) return version;
    core::Fnv1a h;
    std::vector<char> buffer(std::size_t{1} << 20);
    while (in) {
      in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      h.Add(buffer.data(), static_cast<std::size_t>(in.gcount()));
    }
    return version + " (build " + h.Hex() + ")";
  }();
  return id;
}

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

namespace {

// Empty when `dir` is a folder that takes a new file (a probe file is created and removed: a
// permission check alone says yes to root on a read-only file system such as /proc), else why not.
std::string FolderProblem(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return "the folder '" + dir.string() + "' does not exist";
  const std::string probe = (dir / (".breach-probe-" + std::to_string(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) return "the folder '" + dir.string() + "' cannot be written to";
  ::close(fd);
  ::unlink(probe.c_str());
  return "";
}

std::string OutputFileProblem(const std::string& path) {
  if (path.empty()) return "";
  const std::filesystem::path p = std::filesystem::absolute(path);
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) return "'" + path + "' is a folder, not a file";
  return FolderProblem(p.parent_path());
}

std::string OutputFolderProblem(const std::string& dir) {
  if (dir.empty()) return "";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return "cannot create the folder '" + dir + "' (" + ec.message() + ")";
  return FolderProblem(std::filesystem::absolute(dir));
}

}  // namespace

void CheckOutputFile(const std::string& option, const std::string& path) {
  const std::string why = OutputFileProblem(path);
  if (!why.empty()) throw core::InputError(option + ": " + why + " (nothing was computed)", {path, 0, 0, -1});
}

void PrepareOutputFolder(const std::string& option, const std::string& dir) {
  const std::string why = OutputFolderProblem(dir);
  if (!why.empty()) throw core::InputError(option + ": " + why + " (nothing was computed)", {dir, 0, 0, -1});
}

CLI::Validator OutputFile() {
  return CLI::Validator(
      [](std::string& path) {
        const std::string why = OutputFileProblem(path);
        return why.empty() ? why : why + " (nothing was computed)";
      },
      "FILE");
}

CLI::Validator OutputFolder() {
  return CLI::Validator(
      [](std::string& dir) {
        const std::string why = OutputFolderProblem(dir);
        return why.empty() ? why : why + " (nothing was computed)";
      },
      "DIR");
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

namespace {
// A value that prints as zero at the given resolution is printed as zero (no "-0.000").
}  // namespace

void PrintBemTable(const std::string& input, const bem::Sweep& sweep, const bem::SweepResult& result) {
  const core::Vec3& r = sweep.spec().options.reference_point_m;
  std::printf("%s: %zu panels (+%zu lid), reference point (%.3f, %.3f, %.3f) m\n", input.c_str(), sweep.num_panels(),
              sweep.num_lid_panels(), report::Shown(r.x(), 1e-3), report::Shown(r.y(), 1e-3), report::Shown(r.z(), 1e-3));
  // Roll beside the others: the motion that matters for a damaged ship (issue 16).
  std::printf("%9s %11s %11s %11s %11s %11s %11s %11s %11s\n", "omega", "A11", "A22", "A33", "A44", "B11", "B22", "B33",
              "B44");
  for (const auto& f : result.frequencies) {
    const auto& a = f.result.added_mass;
    const auto& b = f.result.damping;
    std::printf("%9.4f %11.4g %11.4g %11.4g %11.4g %11.4g %11.4g %11.4g %11.4g\n", f.result.omega_rad_s, a(0, 0), a(1, 1),
                a(2, 2), a(3, 3), b(0, 0), b(1, 1), b(2, 2), b(3, 3));
  }
  // For a case: the roll natural period (report::RollNaturalPeriod).
  if (const auto roll = report::RollNaturalPeriod(sweep.spec(), result)) std::printf("%s\n", report::RollPeriodText(*roll).c_str());
}

}  // namespace breach::app
