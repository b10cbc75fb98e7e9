// A progress line on stderr for long work: "label: i/n (pct %), elapsed, ETA".
#pragma once

#include <chrono>
#include <string>

namespace breach::core {

class Progress {
 public:
  // total = number of steps; quiet suppresses all output (e.g. for --json pipelines that want none).
  Progress(std::string label, std::size_t total, bool quiet = false);
  // Report that `done` steps are finished. Prints at most a few times per second.
  void Update(std::size_t done);
  // Final line with the total time.
  void Finish();

 private:
  std::string label_;
  std::size_t total_;
  bool quiet_;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace breach::core
