#pragma once
// A dense column-major complex matrix for the large influence matrices (hundreds of MiB): its
// storage is aligned to 2 MiB and the kernel is asked for transparent huge pages on it
// (madvise), which removes most of the page faults of its first touch (one per 4 KiB page
// otherwise, each costly in a virtual machine) and of TLB misses during the LU. The entries are
// not initialised. Eigen views through map().
#include <complex>
#include <cstddef>
#include <memory>

#include <Eigen/Core>

namespace breach::core {

// The memory the kernel reports available (MemAvailable in /proc/meminfo), bytes; 0 if unknown.
std::size_t AvailableMemoryBytes();


class LargeComplexMatrix {
 public:
  LargeComplexMatrix() = default;
  LargeComplexMatrix(Eigen::Index rows, Eigen::Index cols);

  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  std::complex<double>* data() { return data_.get(); }
  const std::complex<double>* data() const { return data_.get(); }
  Eigen::Map<Eigen::MatrixXcd> map() { return {data_.get(), rows_, cols_}; }
  std::complex<double>& operator()(Eigen::Index i, Eigen::Index j) { return data_[static_cast<std::size_t>(j * rows_ + i)]; }
  std::complex<double> operator()(Eigen::Index i, Eigen::Index j) const { return data_[static_cast<std::size_t>(j * rows_ + i)]; }

 private:
  struct Free {
    void operator()(std::complex<double>* p) const;
  };
  std::unique_ptr<std::complex<double>[], Free> data_;
  Eigen::Index rows_ = 0, cols_ = 0;
};

}  // namespace breach::core
