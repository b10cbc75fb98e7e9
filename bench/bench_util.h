// Small helpers for benchmarks: wall time and peak resident memory.
#pragma once

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

namespace breach::bench {

inline double Seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Peak resident set size of this process (VmHWM), MiB.
inline double PeakRssMiB() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kib = 0;
      in >> kib;
      return kib / 1024.0;
    }
    std::getline(in, key);
  }
  return 0.0;
}

}  // namespace breach::bench
