// First-order frequency-domain panel method in infinite or finite depth (docs/theory/bem.md).
//
// Potential formulation, constant phi on flat panels, collocation at centroids, with
//   G = 1/r + 1/r1 + W(R, V)   (green_deep.h; e^{+i omega t}, docs/conventions.md),
// Rankine terms integrated exactly over each panel and its free-surface image, the wave term W by
// the panel's centroid (one point). Per frequency:
//   D phi = S dphi/dn,   D_ik = 2 pi delta_ik - integral over panel k of dG/dn_q,
//                        S_ik = -integral over panel k of G,
// one LU (LAPACK zgetrf, OpenBLAS) for the 6 radiation problems (dphi_j/dn = n_j, unit velocity)
// and one diffraction problem per heading (dphi_S/dn = -dphi_I/dn). Outputs:
//   A_kj - i B_kj / omega = -rho integral of phi_j n_k dS,
//   X_k = i omega rho integral of (phi_I + phi_S) n_k dS     (Froude-Krylov: phi_I alone),
//   Haskind X_k = i omega rho integral of (phi_I n_k - phi_k dphi_I/dn) dS,
// per metre of incident-wave amplitude, with phi_I = (i g / omega) e^{K z} e^{-i K (x cos b + y sin b)}
// (finite depth: cosh k0(z + h) / cosh k0 h in place of e^{K z}, k0 in place of K)
// (wave travelling towards heading b, measured from +x towards +y; crest at the origin at t = 0).
// DOF order surge..yaw, rotations about `reference_point_m`. The mesh is the wetted surface below
// z = 0 with normals into the fluid.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <complex>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "breach/bem/green_finite.h"
#include "breach/bem/rankine.h"
#include "breach/bem/symmetry.h"
#include "breach/bem/wave.h"
#include "breach/core/dof.h"
#include "breach/core/mesh.h"

namespace breach::bem {

using Complex = std::complex<double>;

// The unknown of the integral equation. kPotential (the default): phi per panel from Green's
// identity, second order on smooth bodies, with irregular-frequency removal and symmetry.
// kSource: a source strength sigma per panel, phi = integral of sigma G and
//   dphi/dn at centroid i = -2 pi sigma_i + sum_k sigma_k integral over panel k of dG/dn_x,
// the scheme of the source codes (Hess & Smith; NEMOH, HydroStar, Capytaine): first order, for
// comparisons with them on their meshes; no lid (its irregular frequencies stay) and no symmetry.
enum class Formulation { kPotential, kSource };
// "potential" or "source" (the result files' and the command line's word).
const char* FormulationName(Formulation formulation);

// How each frequency's linear system is solved. kDense: the influence matrix formed in full and
// factorised by LAPACK (N^2 memory, N^3 time). kHMatrix: a hierarchical matrix (hmat-oss): the
// panels clustered by position, blocks of well-separated clusters compressed by adaptive cross
// approximation to `compression_tolerance`, the near field dense, an H-LU factorisation (about
// N log^2 N; docs/theory/bem.md "compressed operator"). kAuto: kHMatrix when one system has
// kAutoHMatrixUnknowns unknowns or more, or when the dense matrix would not fit in memory.
enum class LinearSolver { kDense, kHMatrix, kAuto };
// "dense", "hmatrix" or "auto".
const char* LinearSolverName(LinearSolver solver);
// The crossover measured by bench/bench_hmatrix.cpp (docs/performance.md).
inline constexpr std::size_t kAutoHMatrixUnknowns = 6000;
// The default H-matrix tolerance: A, B and X within 1e-4 of each coefficient's peak of the dense
// solver's on the damaged ro-ro through its flooded compartment's resonance (tests/test_bem_hmatrix.cpp).
inline constexpr double kDefaultCompressionTolerance = 1e-6;

struct BemOptions {
  double rho_kg_m3 = 1025.0;
  double gravity_m_s2 = 9.80665;
  core::Vec3 reference_point_m = core::Vec3::Zero();
  std::vector<double> headings_rad{0.0};
  double far_ratio = 4.0;          // Rankine panel integrals exact within this many diameters
  // Finite-depth frequency limits: the far sea-bed images summed by their multipole expansion
  // (bem/limits.h); false sums every image (for verification).
  bool limit_image_multipoles = true;
  // Water depth h (sea bed at z = -h); infinity for deep water. Finite depth uses
  // G = 1/r + 1/r1 + 1/r2 + W (green_finite.h), the bottom image r2 integrated exactly.
  double depth_m = std::numeric_limits<double>::infinity();
  bool keep_potentials = false;    // keep the panel potentials in the result (field points)
  // Exploit the planes of symmetry y = 0 and x = 0 when the wetted surface and the lid have them
  // (every panel mirrored by another within 1e-6 of the body's size; no panel on a plane): the
  // problem splits into 2 or 4 independent systems of N/2 or N/4 unknowns (docs/theory/bem.md).
  bool use_symmetry = true;
  // A wetted surface with gaps below the waterline (free edges that no other panel covers, as
  // peer codes' meshes sometimes have where a pontoon meets a column) is refused unless this is
  // set; then it is solved as meshed and mesh_note() says where the gaps are and how wide.
  bool accept_gaps = false;
  Formulation formulation = Formulation::kPotential;
  LinearSolver solver = LinearSolver::kAuto;
  // The relative accuracy of the compressed blocks (kHMatrix): in (0, 1e-2].
  double compression_tolerance = kDefaultCompressionTolerance;

  // Throws InputError naming the field and the violated bound: rho and g positive and finite, at
  // least one heading and every heading finite, depth positive (infinity: deep water), far_ratio
  // at least 1, the reference point finite, the compression tolerance in (0, 1e-2], no compressed
  // solver with the source formulation.
  void Validate() const;
  bool finite_depth() const { return std::isfinite(depth_m); }
};

struct FrequencyResult {
  double omega_rad_s = 0.0;
  double wavenumber_per_m = 0.0;  // k0: omega^2/g in deep water, k tanh(kh) = omega^2/g in finite depth
  core::Matrix66 added_mass = core::Matrix66::Zero();  // kg, kg m, kg m^2
  core::Matrix66 damping = core::Matrix66::Zero();     // kg/s, kg m/s, kg m^2/s
  core::Matrix6Xcd froude_krylov, diffraction, haskind;  // 6 x headings, N/m and N m/m; X = FK + diffraction part
  core::Matrix6Xcd excitation;                           // froude_krylov + diffraction
  // The damping from the energy radiated to infinity (Newman's relation), from the Haskind
  // excitation over the whole circle of headings (equally spaced, enough to resolve k times the
  // body's radius):  B_ij = k / (8 pi rho g c_g) Re integral_0^2pi X_i(b) conj(X_j(b)) db,
  // c_g the group velocity; and each DOF's largest Haskind excitation over those headings.
  // JudgeResult (sanity.h) compares them with `damping` and `excitation`.
  core::Matrix66 damping_far_field = core::Matrix66::Zero();
  Eigen::Matrix<double, 6, 1> haskind_peak = Eigen::Matrix<double, 6, 1>::Zero();
  double rcond = 0.0;                              // LAPACK's reciprocal condition estimate (1-norm); 0 with the H-matrix
  // The solver used ("dense" or "hmatrix") and, for the H-matrix, its figures: the tolerance, the
  // largest rank of a compressed block, the bytes of the stored operators (largest system), the
  // stored entries over N^2, and the relative residual |A x - b| / |b| of the solution (worst column).
  std::string solver = "dense";
  double compression_tolerance = 0.0;
  int max_rank = 0;
  double operator_bytes = 0.0;
  double compression_ratio = 1.0;
  double residual = 0.0;
  double assembly_s = 0.0, factor_s = 0.0, solve_s = 0.0;
  // Panel potentials (keep_potentials): columns 0..5 radiation (unit velocity), then the scattered
  // potential phi_S per heading; rows follow the panels (the thin panels' rows hold the jump mu),
  // then the lid's auxiliary unknowns.
  Eigen::MatrixXcd potentials;
};

// Bytes the solver needs at one frequency: one complex N x N matrix (two for the source
// formulation) plus right-hand sides and solutions; with the H-matrix (kHMatrix, or kAuto at
// kAutoHMatrixUnknowns unknowns or more) its estimated operators and LU at `tolerance`.
std::size_t EstimateMemoryBytes(std::size_t panels, std::size_t headings, Formulation formulation = Formulation::kPotential,
                                LinearSolver solver = LinearSolver::kDense, double tolerance = kDefaultCompressionTolerance);
// InputError when the solver chosen by `options` for `unknowns` unknowns (body, thin and lid
// panels of the largest system) would need more than 90 % of `available_bytes`: the estimate,
// the unknowns and the remedy in the message.
void CheckMemoryFits(std::size_t unknowns, const BemOptions& options, double available_bytes);

class BemSolver {
 public:
  // Throws InputError for options that fail Validate(), an empty mesh, a panel above z = 0 or
  // touching it with its centroid, a zero-area panel or a panel below the sea bed. `lid` (may be
  // empty): panels on the interior waterplane z = 0 for irregular-frequency removal (extended
  // integral equation, docs/theory/bem.md); never a real free surface (a flooded compartment's or
  // a moonpool's). `symmetry`: the planes to split the problem by, from DetectSymmetry on this
  // mesh and lid (detected here when not given; InputError if the mesh is not mirrored in them).
  // `thin`: zero-thickness surfaces wetted on both sides (plates, thin walls, the plating between
  // a flooded compartment and the sea; docs/theory/bem.md "thin walls"), below z = 0 like the
  // wetted surface, orientation free; their unknown is the jump of the potential across them,
  // mu = phi on the normal's side minus phi on the other. With thin panels the whole problem is
  // one system (no planes of symmetry: InputError if planes are given) and the potential
  // formulation is required.
  BemSolver(const core::Mesh& wetted, BemOptions options, const core::Mesh& lid = core::Mesh{},
            std::optional<SymmetryPlanes> symmetry = std::nullopt, const core::Mesh& thin = core::Mesh{});

  // omega > 0. Throws NumericalError (with omega and a hint) if the system is singular or
  // ill-conditioned (rcond below 1e-10).
  FrequencyResult Solve(double omega_rad_s) const;

  // The incident, radiated (unit velocity, columns 0..5) and scattered potentials at field points
  // in the fluid (z <= 0, off the body), from a result computed with keep_potentials. A point
  // above z = 0, below the sea bed, or inside the body or on its surface is an InputError.
  struct FieldPotentials {
    Eigen::MatrixXcd incident;   // points x headings
    Eigen::MatrixXcd radiation;  // points x 6
    Eigen::MatrixXcd scattered;  // points x headings
  };
  FieldPotentials Field(const FrequencyResult& result, const std::vector<core::Vec3>& points) const;
  // The checks Field makes on its points (call before a long sweep).
  void CheckFieldPoints(const std::vector<core::Vec3>& points) const;

  // Unknowns of the body: wetted-surface panels, then thin panels (potentials rows in that order).
  std::size_t num_panels() const { return panels_.size(); }
  std::size_t num_thin_panels() const { return panels_.size() - num_body_; }
  // The planes of symmetry in use.
  SymmetryPlanes symmetry() const { return {sym_.mirror_x, sym_.mirror_y}; }
  std::size_t num_lid_panels() const { return lid_.size(); }
  // The wetted surface's radius of gyration about the reference point, sqrt(integral |x - x_ref|^2
  // dS / S): the length that brings rotations to the units of translations in JudgeResult.
  double length_scale_m() const { return length_scale_m_; }
  // Empty, or a remark on the mesh worth telling the user (components that abut or overlap
  // without shared edges: accepted, unlike a hole).
  const std::string& mesh_note() const { return mesh_note_; }
  const BemOptions& options() const { return options_; }
  // Whether each frequency is solved with the H-matrix (the options' solver and the system's size).
  bool compressed() const { return UseCompressed(); }

 private:
  // The wave term at one frequency: nu = omega^2/g and, in finite depth, its table.
  struct WaveTerm {
    double nu = 0.0;
    const FiniteDepthGreen* finite = nullptr;
    std::vector<FiniteDepthGreen::Profile> profile;  // finite depth: per body panel centroid
    // W and its derivatives with respect to R and the source point's depth zeta for field point x,
    // and (dw_dz) with respect to the field point's depth: W is symmetric, so dw_dz is the source
    // derivative of the pair with x and q exchanged.
    void Evaluate(const core::Vec3& x, const core::Vec3& q, Complex& w, Complex& dw_dr, Complex& dw_dzeta, Complex& dw_dz) const;
    // The same between the centroids of body panels i and k.
    void EvaluatePanels(const core::Vec3& x, std::size_t i, const core::Vec3& q, std::size_t k, Complex& w, Complex& dw_dr, Complex& dw_dzeta,
                        Complex& dw_dz) const;
    // The same with the points' depth profiles when known (null: computed on the fly).
    void EvaluateWith(const core::Vec3& x, const FiniteDepthGreen::Profile* px, const core::Vec3& q, const FiniteDepthGreen::Profile* pq, Complex& w,
                      Complex& dw_dr, Complex& dw_dzeta, Complex& dw_dz) const;
    // The thin rows' second derivatives of W: e = nx . grad_x (nq . grad_q W), f = nx . grad_x W.
    // Deep water in closed form from W's first derivatives (W_V = K W + 2K / rho and Laplace's
    // equation); finite depth by central differences of dW/dn_q over +-delta along nx.
    void Second(const core::Vec3& x, const core::Vec3& nx, const core::Vec3& q, const FiniteDepthGreen::Profile* pq, const core::Vec3& nq,
                double delta, Complex& e, Complex& f) const;
    // Finite depth: the profile of body panel k's centroid and of the free surface z = 0 (lid
    // points), null when not prepared.
    const FiniteDepthGreen::Profile* Body(std::size_t k) const { return profile.empty() ? nullptr : &profile[k]; }
    const FiniteDepthGreen::Profile* Surface() const { return has_surface ? &surface : nullptr; }
    FiniteDepthGreen::Profile surface;
    bool has_surface = false;
  };
  // The finite-depth table covering the body, the lid and `extra` points (empty in deep water).
  std::unique_ptr<FiniteDepthGreen> MakeTable(const WaveCondition& wave, const std::vector<core::Vec3>& extra) const;
  bool finite_depth() const { return options_.finite_depth(); }
  // Influence of panel k (with its images and the wave term) at x: dipole and source integrals.
  // px: the depth profile of x when known (finite depth).
  // smooth: the Rankine parts by their monopole at every distance (the compressed operator's far
  // blocks; solver_compressed.cpp adds the difference where the exact integrals are used).
  void Influence(const core::Vec3& x, std::size_t k, const WaveTerm& wave, Complex& dipole, Complex& source,
                 const FiniteDepthGreen::Profile* px = nullptr, bool smooth = false) const;
  // Rankine integrals of body panel k and of its images (free surface, and sea bed in finite depth) at x.
  SourceInfluence RankineWithImages(const core::Vec3& x, std::size_t k, bool smooth = false) const;
  // The thin-wall rows' kernels at x (on a thin panel, normal nx) for panel k with its images and
  // the wave term: e = nx . grad_x (integral over panel k of dG/dn_q), f = nx . grad_x (integral
  // over panel k of G) (docs/theory/bem.md "thin walls").
  void ThinRowInfluence(const core::Vec3& x, const core::Vec3& nx, std::size_t k, const WaveTerm& wave, Complex& e, Complex& f, bool smooth = false) const;
  // The whole system with thin panels (body, thin, lid unknowns), no symmetry.
  void SolveWithThin(double omega, const WaveTerm& wave, const Eigen::MatrixXcd& vn, Eigen::MatrixXcd& solution, FrequencyResult& out) const;
  // Rankine part only (the panel and its images), real.
  void RankineInfluence(const core::Vec3& x, std::size_t k, double& dipole, double& source, bool smooth = false) const;
  // The same for two exchanged pairs, (xa, panel kb) and (xb, panel ka), whose distances to each
  // image are equal (centroids, related by an isometry): the monopoles share their square roots.
  void RankinePair(const core::Vec3& xa, std::size_t kb, const core::Vec3& xb, std::size_t ka, double& dip_ab, double& src_ab, double& dip_ba,
                   double& src_ba) const;
  // Normal velocities of the 6 + headings problems; incident potential and dphi_I/dn (optional).
  void BoundaryData(const WaveCondition& wave, Eigen::MatrixXcd& vn, Eigen::MatrixXcd* phi_inc, Eigen::MatrixXcd* dphi_inc) const;
  // damping_far_field and haskind_peak of `out` from the radiation potentials (body rows).
  void FarField(const WaveCondition& wave, const Eigen::MatrixXcd& phi_rad, FrequencyResult& out) const;
  // Integral over lid panel l of dG/dzeta = nu G (zeta = 0) at x.
  Complex LidInfluence(const core::Vec3& x, std::size_t l, const WaveTerm& wave, bool self, const FiniteDepthGreen::Profile* px = nullptr,
                       bool smooth = false) const;

  // Symmetry group {identity, mirror y, mirror x, both} (order 1, 2 or 4): for each panel of the
  // fundamental part (body then lid, indices into panels_ / lid_), its images under each element.
  struct Symmetry {
    int order = 1;
    bool mirror_y = false, mirror_x = false;
    std::vector<std::array<std::size_t, 4>> body, lid;
  };
  // The image tables of the planes given (InputError if a panel has no mirror image in them).
  void BuildSymmetry(SymmetryPlanes planes);
  // The solution (body unknowns, then the lid's) for all right-hand sides, full or by symmetry.
  void SolveSystem(double omega, const WaveTerm& wave, const Eigen::MatrixXcd& vn, Eigen::MatrixXcd& solution, FrequencyResult& out) const;
  void SolveSymmetric(double omega, const WaveTerm& wave, const Eigen::MatrixXcd& vn, Eigen::MatrixXcd& solution, FrequencyResult& out) const;
  // Whether this frequency's systems go to the H-matrix solver (options_.solver, their size).
  bool UseCompressed() const;
  // Unknowns of the largest system solved per frequency.
  std::size_t SystemUnknowns() const;
  // SolveSystem, SolveSymmetric and SolveWithThin with the compressed operator (solver_compressed.cpp).
  void SolveCompressed(double omega, const WaveTerm& wave, const Eigen::MatrixXcd& vn, Eigen::MatrixXcd& solution, FrequencyResult& out) const;
  // Symmetry: the normal velocities projected on each character (fundamental body panels x
  // columns), and the panels' solution from the characters' (body rows, then the lid's).
  std::vector<Eigen::MatrixXcd> ProjectOnCharacters(const Eigen::MatrixXcd& vn) const;
  Eigen::MatrixXcd FromCharacters(const std::vector<Eigen::MatrixXcd>& by_character, Eigen::Index columns) const;
  // The source formulation (Formulation::kSource): the panel potentials phi = S sigma.
  void SolveSource(double omega, const WaveTerm& wave, const Eigen::MatrixXcd& vn, Eigen::MatrixXcd& solution, FrequencyResult& out) const;

  BemOptions options_;
  std::vector<FlatPanel> panels_, images_, bottom_images_, lid_;  // panels_: body, then thin
  std::size_t num_body_ = 0;
  std::string mesh_note_;
  double length_scale_m_ = 1.0;
  Symmetry sym_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> generalized_normals_;  // n_j per panel
};

}  // namespace breach::bem
