// Import + check of a 1,000,000-triangle binary STL: seconds and peak memory.
// Targets (issue 2): under 3 s and under 1 GB. The STL is made in one process and measured in a
// fresh one (re-exec), so the peak memory is that of import + check alone.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "bench_util.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/io.h"

using namespace breach;

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "measure") {
    const double rss0 = bench::PeakRssMiB();
    const double t0 = bench::Seconds();
    const auto mesh = meshtool::ReadMesh(argv[2]);
    const double t1 = bench::Seconds();
    const auto report = meshtool::CheckMesh(mesh);
    const double t2 = bench::Seconds();
    std::printf("triangles            %zu\n", mesh.num_panels());
    std::printf("vertices             %zu\n", mesh.num_vertices());
    std::printf("import (assimp+merge) %.3f s\n", t1 - t0);
    std::printf("check                %.3f s\n", t2 - t1);
    std::printf("import + check       %.3f s   (target < 3 s)\n", t2 - t0);
    std::printf("peak RSS             %.0f MiB (process start %.0f MiB; target < 1024 MiB)\n", bench::PeakRssMiB(), rss0);
    std::printf("check passed         %s\n", report.passed() ? "yes" : "no");
    return 0;
  }
  const std::string path = (std::filesystem::temp_directory_path() / "breach-bench-1M.stl").string();
  // 501 x 1000 sphere: 499,000 quads and 2,000 triangles = 1,000,000 STL triangles.
  const auto sphere = meshtool::GenerateSphere(10.0, core::Vec3::Zero(), 501, 1000);
  meshtool::WriteMesh(path, sphere);
  std::printf("wrote %s (%.1f MB)\n", path.c_str(), static_cast<double>(std::filesystem::file_size(path)) / 1e6);
  std::fflush(stdout);
  execl("/proc/self/exe", argv[0], "measure", path.c_str(), static_cast<char*>(nullptr));
  std::perror("re-exec failed");
  return 1;
}
