#include "breach/core/large_matrix.h"

#include <fstream>
#include <string>

#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace breach::core {

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
}

LargeComplexMatrix::LargeComplexMatrix(Eigen::Index rows, Eigen::Index cols) : rows_(rows), cols_(cols) {
  const std::size_t bytes = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) * sizeof(std::complex<double>);
  if (bytes == 0) return;
  // Large matrices on 2 MiB boundaries with the huge-page hint; small ones as usual.
  const bool huge = bytes >= kHugePage;
  const std::size_t align = huge ? kHugePage : 64;
  const std::size_t size = (bytes + align - 1) / align * align;
  void* p = std::aligned_alloc(align, size);
  if (p == nullptr) throw std::bad_alloc();
  if (huge) madvise(p, size, MADV_HUGEPAGE);  // a hint: without it the matrix still works
  data_.reset(static_cast<std::complex<double>*>(p));
}

void LargeComplexMatrix::Free::operator()(std::complex<double>* p) const { std::free(p); }

std::size_t AvailableMemoryBytes() {
  std::ifstream mi("/proc/meminfo");
  std::string key, unit;
  double kb = 0.0;
  while (mi >> key >> kb >> unit)
    if (key == "MemAvailable:") return static_cast<std::size_t>(kb * 1024.0);
  return 0;
}

}  // namespace breach::core
