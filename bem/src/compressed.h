// Internal to bem/: the compressed (hierarchical-matrix) solve of one panel-method system, behind
// a plain interface so that hmat-oss's header stays in compressed.cpp (docs/theory/bem.md
// "compressed operator").
#pragma once

#include <Eigen/Core>
#include <complex>
#include <cstddef>
#include <functional>
#include <vector>

#include "breach/core/mesh.h"

namespace breach::bem::detail {

// Fills a (and r, when not null) column-major, rows.size() x cols.size(), with the entries
// A(rows[i], cols[j]) and R(rows[i], cols[j]). smooth: the Rankine integrals by their monopole at
// every distance (see CompressedProblem). Called from several threads at once; must not throw.
using EntryBlock = std::function<void(const int* rows, int nr, const int* cols, int nc, std::complex<double>* a, std::complex<double>* r, bool smooth)>;

// A x = R v + b0 over n unknowns, one collocation point each (which clusters them): A square, R
// square on the same unknowns (its columns zero where v has no source: lid and thin panels).
// The near-field blocks of A and R are evaluated together, once, and R's go straight into the
// right-hand side; only R's far blocks are compressed and kept.
// The dense kernels switch from exact panel integrals to monopoles at a few panel diameters; a
// block compressed by cross approximation must be smooth, or its samples miss the switch (the
// dense and compressed results then differ by 1e-6 to 1e-3 whatever the tolerance). So the far
// blocks are compressed with the smooth (monopole) kernels, and the pairs in them for which
// `exact_pair` is true get the difference exact - smooth as a sparse correction: added to the
// right-hand side for R, and to A's products in the iterative refinement of the solution.
struct CompressedProblem {
  std::vector<core::Vec3> points;
  EntryBlock entries;
  std::function<bool(int i, int k)> exact_pair;
  double reach = 0.0;  // no pair farther apart than this (collocation point to point) is exact
};

struct CompressedFigures {
  double tolerance = 0.0;
  int max_rank = 0;                 // the largest rank of A's compressed blocks
  std::size_t bytes = 0;            // A's stored entries and its LU's, R's far blocks, 16 bytes each
  double ratio = 0.0;               // A's stored entries over N^2
  double residual = 0.0;            // max over columns of |A x - b| / |b|, A the compressed operator
  int refinements = 0;              // refinement steps taken
  std::size_t corrections = 0;      // exact-minus-smooth pairs in the far blocks
  double assembly_s = 0.0, factor_s = 0.0, solve_s = 0.0;
};

// Solves with hmat-oss: ACA+ to `tolerance` on admissible blocks (eta 2), near field dense, H-LU.
// rhs: on entry b0 (unknowns x columns), on exit x. v: the sources' values (unknowns x columns,
// zero rows where R's columns are zero).
// NumericalError naming omega if the factorisation fails or the residual exceeds 1e-3.
CompressedFigures SolveCompressed(const CompressedProblem& problem, const Eigen::MatrixXcd& v, Eigen::MatrixXcd& rhs, double tolerance,
                                  double omega);

// Bytes one compressed solve of n unknowns is expected to need at `tolerance` (planning, and the
// refusal of a mesh too large): A, its LU, R's far blocks, the corrections.
std::size_t EstimateCompressedBytes(std::size_t n, double tolerance);

}  // namespace breach::bem::detail
