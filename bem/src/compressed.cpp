// The compressed solve of one panel-method system with hmat-oss (H-matrix, ACA+, H-LU); its
// header stays in this file.
#include "compressed.h"


#include <hmat/hmat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <array>
#include <set>
#include <utility>
#include <atomic>
#include <string>

#include "breach/core/error.h"

namespace breach::bem::detail {

namespace {

using Complex = std::complex<double>;

constexpr int kLeaf = 128;      // the largest cluster-tree leaf (a near-field block is at most kLeaf^2)
constexpr double kEta = 3.0;    // admissible: min(diameters) <= eta distance
// Admissible blocks smaller than this in both directions are evaluated whole and compressed by
// SVD (hmat-oss's default, 100, evaluated most of our far field whole: 1.7x the assembly time).
constexpr int kSvdBelow = 24;
// Iterative refinement: at most this many steps, until the relative residual is below the target.
constexpr int kRefineSteps = 8;
constexpr double kRefineTarget = 1e-10;

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// hmat-oss keeps one global state: initialised once per process, never finalised (it holds no
// resource the process's end does not release).
hmat_interface_t& Interface() {
  static hmat_interface_t hi;
  static std::once_flag once;
  std::call_once(once, [] {
    hmat_settings_t settings;
    hmat_get_parameters(&settings);
    settings.maxLeafSize = kLeaf;
    settings.coarsening = 0;
    settings.compressionMinLeafSize = kSvdBelow;
    hmat_set_parameters(&settings);
    hmat_init_default_interface(&hi, HMAT_DOUBLE_COMPLEX);
    if (hi.init() != 0) throw core::NumericalError("bem: the H-matrix library (hmat-oss) failed to initialise");
  });
  return hi;
}

// One matrix's assembly: A's (kA: its near-field blocks evaluated whole with R's, whose part of
// the right-hand side R v is added at once) or R's (kR: the blocks already added are zeros).
struct Pass {
  enum Kind { kA, kR } kind;
  const EntryBlock* fn;
  const Eigen::MatrixXcd* v;
  Eigen::MatrixXcd* rhs;
  std::set<std::array<int, 4>>* whole;    // blocks (first row, rows, first column, columns; hmat numbering) done whole in A's pass
  std::set<std::array<int, 4>>* partial;  // blocks sampled by rows and columns (smooth kernels) in A's pass
  const int** map;                        // hmat numbering -> ours (the one tree of rows and columns)
  std::mutex* lock;
};

// What hmat-oss hands to Compute for one block: its place and the maps to our numbering.
struct Block {
  const Pass* pass;
  int row_start, row_count, col_start, col_count;
  const int* rows;  // our indices of the block's rows (hmat order)
  const int* cols;
};

void Prepare(int row_start, int row_count, int col_start, int col_count, int* row_hmat2client, int*, int* col_hmat2client, int*, void* context,
             hmat_block_info_t* info) {
  info->block_type = hmat_block_full;
  *static_cast<const Pass*>(context)->map = row_hmat2client;
  info->user_data = new Block{static_cast<const Pass*>(context), row_start, row_count, col_start, col_count, row_hmat2client + row_start,
                              col_hmat2client + col_start};
  info->release_user_data = [](void* p) { delete static_cast<Block*>(p); };
}

// The entries of rows x cols (a and r may be null) over the threads: by columns with at least
// kChunk entries per piece, a single row by chunks of its columns, a single column by chunks of
// its rows.
void Evaluate(const EntryBlock& fn, const int* rows, int nr, const int* cols, int nc, Complex* a, Complex* r, bool smooth) {
  constexpr int kChunk = 512;
  const long total = static_cast<long>(nr) * nc;
  auto at = [](Complex* p, long offset) { return p ? p + offset : nullptr; };
  if (total < 2 * kChunk) {
    fn(rows, nr, cols, nc, a, r, smooth);
  } else if (nr == 1) {
    const int pieces = (nc + kChunk - 1) / kChunk;
#pragma omp parallel for schedule(dynamic, 1)
    for (int c = 0; c < pieces; ++c) {
      const int c0 = c * kChunk, cn = std::min(kChunk, nc - c0);
      fn(rows, 1, cols + c0, cn, at(a, c0), at(r, c0), smooth);
    }
  } else if (nc == 1) {
    const int pieces = (nr + kChunk - 1) / kChunk;
#pragma omp parallel for schedule(dynamic, 1)
    for (int c = 0; c < pieces; ++c) {
      const int r0 = c * kChunk, rn = std::min(kChunk, nr - r0);
      fn(rows + r0, rn, cols, 1, at(a, r0), at(r, r0), smooth);
    }
  } else {
    const int per = std::max(1, kChunk / nr), pieces = (nc + per - 1) / per;
#pragma omp parallel for schedule(dynamic, 1)
    for (int c = 0; c < pieces; ++c) {
      const int c0 = c * per, cn = std::min(per, nc - c0);
      fn(rows, nr, cols + c0, cn, at(a, static_cast<long>(c0) * nr), at(r, static_cast<long>(c0) * nr), smooth);
    }
  }
}

void Compute(void* data, int row0, int nr, int col0, int nc, void* out) {
  const Block* b = static_cast<const Block*>(data);
  const Pass& pass = *b->pass;
  auto* o = static_cast<Complex*>(out);
  const int* rows = b->rows + row0;
  const int* cols = b->cols + col0;
  const std::array<int, 4> key{b->row_start, b->row_count, b->col_start, b->col_count};
  const bool whole = row0 == 0 && col0 == 0 && nr == b->row_count && nc == b->col_count;
  bool done;
  {
    const std::lock_guard<std::mutex> g(*pass.lock);
    done = pass.whole->count(key) > 0;
    if (!whole && !done && pass.kind == Pass::kA) pass.partial->insert(key);
  }
  if (pass.kind == Pass::kR) {
    if (done)
      std::fill(o, o + static_cast<long>(nr) * nc, Complex(0.0));
    else
      Evaluate(*pass.fn, rows, nr, cols, nc, nullptr, o, true);
    return;
  }
  if (!whole || done) {  // a row or column of a far block (smooth), or a block already done whole
    Evaluate(*pass.fn, rows, nr, cols, nc, o, nullptr, !whole);
    return;
  }
  Eigen::MatrixXcd r(nr, nc);
  Evaluate(*pass.fn, rows, nr, cols, nc, o, r.data(), false);
  Eigen::MatrixXcd vb(nc, pass.v->cols());
  for (int j = 0; j < nc; ++j) vb.row(j) = pass.v->row(cols[j]);
  const Eigen::MatrixXcd rv = r * vb;
  const std::lock_guard<std::mutex> g(*pass.lock);
  if (!pass.whole->insert(key).second) return;
  for (int i = 0; i < nr; ++i) pass.rhs->row(rows[i]) += rv.row(i);
}

// The exact-minus-smooth pairs of the far blocks: A's as a sparse correction (entries i, k,
// value), R's times v added to rhs.
struct Correction {
  std::vector<int> i, k;
  std::vector<Complex> value;
};

Correction Corrections(const CompressedProblem& p, const std::set<std::array<int, 4>>& partial, const std::set<std::array<int, 4>>& whole,
                       const int* map, const Eigen::MatrixXcd& v, Eigen::MatrixXcd& rhs) {
  // Candidates: pairs of far blocks whose bounding boxes come within the reach, then by pair.
  std::vector<std::pair<int, int>> pairs;
  auto box = [&](int start, int count, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
    lo.setConstant(1e300);
    hi.setConstant(-1e300);
    for (int t = start; t < start + count; ++t) {
      lo = lo.cwiseMin(p.points[static_cast<std::size_t>(map[t])]);
      hi = hi.cwiseMax(p.points[static_cast<std::size_t>(map[t])]);
    }
  };
  for (const auto& blk : partial) {
    if (whole.count(blk)) continue;
    Eigen::Vector3d rlo, rhi, clo, chi;
    box(blk[0], blk[1], rlo, rhi);
    box(blk[2], blk[3], clo, chi);
    const Eigen::Vector3d gap = (clo - rhi).cwiseMax(rlo - chi).cwiseMax(0.0);
    if (gap.norm() > p.reach) continue;
    for (int a = blk[0]; a < blk[0] + blk[1]; ++a)
      for (int c = blk[2]; c < blk[2] + blk[3]; ++c)
        if (p.exact_pair(map[a], map[c])) pairs.emplace_back(map[a], map[c]);
  }
  Correction out;
  const auto np = static_cast<long>(pairs.size());
  out.i.resize(pairs.size());
  out.k.resize(pairs.size());
  out.value.resize(pairs.size());
  std::vector<Complex> rdiff(pairs.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (long t = 0; t < np; ++t) {
    const int i = pairs[static_cast<std::size_t>(t)].first, k = pairs[static_cast<std::size_t>(t)].second;
    Complex ae, re, as, rs;
    p.entries(&i, 1, &k, 1, &ae, &re, false);
    p.entries(&i, 1, &k, 1, &as, &rs, true);
    out.i[static_cast<std::size_t>(t)] = i;
    out.k[static_cast<std::size_t>(t)] = k;
    out.value[static_cast<std::size_t>(t)] = ae - as;
    rdiff[static_cast<std::size_t>(t)] = re - rs;
  }
  for (long t = 0; t < np; ++t) rhs.row(out.i[static_cast<std::size_t>(t)]) += rdiff[static_cast<std::size_t>(t)] * v.row(out.k[static_cast<std::size_t>(t)]);
  return out;
}

hmat_cluster_tree_t* Tree(const std::vector<core::Vec3>& points) {
  std::vector<double> xyz;
  xyz.reserve(3 * points.size());
  for (const auto& p : points)
    for (int k = 0; k < 3; ++k) xyz.push_back(p[k]);
  hmat_clustering_algorithm_t* median = hmat_create_clustering_median();
  hmat_clustering_algorithm_t* algo = hmat_create_clustering_max_dof(median, kLeaf);
  hmat_cluster_tree_t* tree = hmat_create_cluster_tree(xyz.data(), 3, static_cast<int>(points.size()), algo);
  hmat_delete_clustering(algo);
  hmat_delete_clustering(median);
  return tree;
}

// Owner of the trees and matrices of one solve (hmat-oss is a C interface).
struct Resources {
  hmat_interface_t& hi;
  hmat_cluster_tree_t* rows = nullptr;
  hmat_matrix_t *a = nullptr, *r = nullptr;
  ~Resources() {
    if (a) hi.destroy(a);
    if (r) hi.destroy(r);
    if (rows) hmat_delete_cluster_tree(rows);
  }
};

hmat_matrix_t* Assemble(hmat_interface_t& hi, const hmat_cluster_tree_t* rows, const hmat_cluster_tree_t* cols, const Pass& pass,
                        double tolerance) {
  hmat_admissibility_t* adm = hmat_create_admissibility_standard(kEta);
  hmat_matrix_t* m = hi.create_empty_hmatrix_admissibility(rows, cols, 0, adm);
  hmat_delete_admissibility(adm);
  if (!m) throw core::NumericalError("bem: the H-matrix library could not build the block structure");
  // The matrix's own threshold for its truncations (after each block's cross approximation, and
  // in the LU): hmat-oss's default (1e-4) would cap the accuracy whatever the compression's.
  hi.set_low_rank_epsilon(m, tolerance);
  hmat_assemble_context_t ctx;
  hmat_assemble_context_init(&ctx);
  ctx.user_context = const_cast<Pass*>(&pass);
  ctx.prepare = Prepare;
  ctx.block_compute = Compute;
  ctx.compression = hmat_create_compression_aca_plus(tolerance);
  ctx.lower_symmetric = 0;
  ctx.progress = nullptr;
  const int rc = hi.assemble_generic(m, &ctx);
  hmat_delete_compression(ctx.compression);
  if (rc != 0) {
    hi.destroy(m);
    throw core::NumericalError("bem: the H-matrix assembly failed");
  }
  return m;
}

}  // namespace

CompressedFigures SolveCompressed(const CompressedProblem& problem, const Eigen::MatrixXcd& v, Eigen::MatrixXcd& rhs, double tolerance, double omega) {
  CompressedFigures fig;
  fig.tolerance = tolerance;
  const auto n = static_cast<Eigen::Index>(problem.points.size());
  const Eigen::Index m = rhs.cols();
  auto t0 = std::chrono::steady_clock::now();
  const CompressedProblem& p = problem;
  Resources res{Interface()};
  res.rows = Tree(p.points);
  const Eigen::MatrixXcd b0 = rhs;
  std::set<std::array<int, 4>> whole, partial;
  const int* map = nullptr;
  std::mutex lock;
  // A, with R's near field into rhs on the way; then R's far field, its product with v added.
  const Pass pa{Pass::kA, &p.entries, &v, &rhs, &whole, &partial, &map, &lock};
  res.a = Assemble(res.hi, res.rows, res.rows, pa, tolerance);
  hmat_info_t info;
  res.hi.get_info(res.a, &info);
  fig.max_rank = info.largest_rk_mem_rank;
  fig.ratio = static_cast<double>(info.compressed_size) / (static_cast<double>(n) * static_cast<double>(n));
  fig.bytes = 16 * info.compressed_size;
  {
    const Pass pr{Pass::kR, &p.entries, &v, &rhs, &whole, &partial, &map, &lock};
    res.r = Assemble(res.hi, res.rows, res.rows, pr, tolerance);
    hmat_info_t ri;
    res.hi.get_info(res.r, &ri);
    fig.bytes += 16 * (ri.compressed_size - ri.full_size);
    Eigen::MatrixXcd vv = v;
    Complex one(1.0), beta(1.0);
    if (res.hi.gemv('N', &one, res.r, vv.data(), &beta, rhs.data(), static_cast<int>(m)) != 0)
      throw core::NumericalError("bem: the H-matrix product for the right-hand side failed");
    res.hi.destroy(res.r);
    res.r = nullptr;
  }
  const Correction corr = map ? Corrections(p, partial, whole, map, v, rhs) : Correction{};
  fig.corrections = corr.i.size();
  fig.bytes += corr.i.size() * (16 + 8);
  fig.assembly_s = Seconds(t0);
  // The residual is measured with the compressed operator itself (and the corrections).
  const Eigen::MatrixXcd b = rhs;
  t0 = std::chrono::steady_clock::now();
  hmat_matrix_t* lu = res.hi.copy(res.a);
  // The LU's blocks recompressed as they fill in, to the same tolerance (hmat-oss's default is
  // 1e-4 whatever the assembly's).
  res.hi.set_low_rank_epsilon(lu, tolerance);
  hmat_factorization_context_t fctx;
  hmat_factorization_context_init(&fctx);
  fctx.factorization = hmat_factorization_lu;
  fctx.progress = nullptr;
  const int rc = res.hi.factorize_generic(lu, &fctx);
  fig.factor_s = Seconds(t0);
  if (rc != 0) {
    res.hi.destroy(lu);
    throw core::NumericalError("bem: the H-matrix LU at omega = " + std::to_string(omega) +
                               " rad/s failed (a singular system: an irregular frequency, try the lid, or a bad mesh)");
  }
  hmat_info_t lu_info;
  res.hi.get_info(lu, &lu_info);
  fig.bytes = std::max(fig.bytes, 16 * (lu_info.compressed_size + info.compressed_size));
  t0 = std::chrono::steady_clock::now();
  // The solve, then iterative refinement against the compressed A: the H-LU is A's LU only to
  // about its own recompression tolerance times A's condition, which near a resonance of a damaged
  // hull's flooded compartment is large; each step (one product with A, one LU solve) removes that
  // part of the error and leaves the compression error of A itself.
  Complex one(1.0), zero(0.0);
  auto residual_of = [&](const Eigen::MatrixXcd& x, Eigen::MatrixXcd& r) {
    Eigen::MatrixXcd xx = x, ax = Eigen::MatrixXcd::Zero(n, m);
    res.hi.gemv('N', &one, res.a, xx.data(), &zero, ax.data(), static_cast<int>(m));
    for (std::size_t t = 0; t < corr.i.size(); ++t) ax.row(corr.i[t]) += corr.value[t] * x.row(corr.k[t]);
    r = b - ax;
    double worst = 0.0;
    for (Eigen::Index j = 0; j < m; ++j) {
      const double bn = b.col(j).norm();
      if (bn > 0.0) worst = std::max(worst, r.col(j).norm() / bn);
    }
    return worst;
  };
  int src = res.hi.solve_systems(lu, rhs.data(), static_cast<int>(m));
  Eigen::MatrixXcd r;
  fig.residual = src == 0 ? residual_of(rhs, r) : 1.0;
  for (int step = 0; src == 0 && step < kRefineSteps && fig.residual > kRefineTarget; ++step) {
    src = res.hi.solve_systems(lu, r.data(), static_cast<int>(m));
    if (src != 0) break;
    const Eigen::MatrixXcd x = rhs + r;
    Eigen::MatrixXcd r2;
    const double next = residual_of(x, r2);
    if (!(next < fig.residual)) break;  // no further gain (the LU's round-off)
    rhs = x;
    r = std::move(r2);
    fig.residual = next;
    ++fig.refinements;
  }
  res.hi.destroy(lu);
  if (src != 0) throw core::NumericalError("bem: the H-matrix solve at omega = " + std::to_string(omega) + " rad/s failed");
  fig.solve_s = Seconds(t0);
  if (!(fig.residual < 1e-3) || !rhs.allFinite()) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "bem: the H-matrix solve at omega = %g rad/s left a relative residual of %.3g (the LU of the compressed "
                  "operator is unstable: a near-singular system, an irregular frequency (try the lid) or a bad mesh)",
                  omega, fig.residual);
    throw core::NumericalError(buf);
  }
  return fig;
}

std::size_t EstimateCompressedBytes(std::size_t n, double tolerance) {
  // Fitted to bench_hmatrix's peak memory (hemispheres, N = 8100 to 20164: 7.2 kB per unknown
  // and tree level at 1e-5, 8.3 kB at 1e-6; the ranks grow like log(1/tol)), with a quarter more
  // for meshes of several parts, lids and thin walls.
  const double nn = static_cast<double>(n);
  const double levels = std::max(1.0, std::log2(std::max(2.0, nn / kLeaf)));
  const double per = 1024.0 * (4.5 + 0.65 * std::log10(1.0 / std::max(tolerance, 1e-14)));
  return static_cast<std::size_t>(1.25 * std::min(nn * levels * per, 32.0 * nn * nn));
}

}  // namespace breach::bem::detail
