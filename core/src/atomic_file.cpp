#include "breach/core/atomic_file.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "breach/core/error.h"

namespace breach::core {

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write, bool binary) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const std::string tmp = (target.parent_path() / ("." + target.filename().string() + ".tmp" +
                                                   std::to_string(::getpid()) + "-" + std::to_string(std::random_device{}())))
                              .string();
  {
    std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!out) throw InputError("cannot write output file (does its folder exist and is it writable?)", {path, 0, 0, -1});
    try {
      write(out);
      out.flush();
      if (!out) throw InputError("writing failed (disk full?)", {path, 0, 0, -1});
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError("cannot move the finished file into place: " + ec.message(), {path, 0, 0, -1});
  }
}

std::string FileExtension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  if (!e.empty() && e[0] == '.') e.erase(0, 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

}  // namespace breach::core
