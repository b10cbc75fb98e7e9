#include "breach/core/progress.h"

#include <cstdio>
#include <unistd.h>

namespace breach::core {

Progress::Progress(std::string label, std::size_t total, bool quiet)
    : label_(std::move(label)), total_(total), quiet_(quiet), start_(std::chrono::steady_clock::now()), last_print_(start_) {}

void Progress::Update(std::size_t done) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_print_ < std::chrono::milliseconds(250)) return;
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = done > 0 ? elapsed * static_cast<double>(total_ - done) / static_cast<double>(done) : 0.0;
  const char* end = isatty(STDERR_FILENO) ? "\r" : "\n";
  std::fprintf(stderr, "%s: %zu/%zu (%.0f %%), %.1f s elapsed, ETA %.1f s%s", label_.c_str(), done, total_,
               total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0, elapsed, eta, end);
}

void Progress::Finish() {
  if (quiet_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s: done, %zu steps in %.2f s\n", label_.c_str(), total_, elapsed);
}

}  // namespace breach::core
