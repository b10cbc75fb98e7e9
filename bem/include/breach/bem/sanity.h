// The sanity figures every panel-method result carries (docs/theory/bem.md, "Sanity figures"):
// checks that hold for any body in an ideal fluid, so a result that fails them is wrong whatever
// the mesh claims. Each figure is dimensionless; the DOFs are first brought to one set of units by
// a body length L (rotations times L, moments divided by L) and then normalised per DOF, so a
// roll or yaw coefficient weighs as much as a heave one.
//   added_mass_asymmetry, damping_asymmetry: max over i != j of |M_ij - M_ji| / sqrt(d_i d_j),
//     d_j = max(|M_jj|, 1e-3 max_k |M_kk|) (reciprocity: A and B are symmetric);
//   damping_min_eigenvalue: the smallest eigenvalue of D^-1/2 sym(B) D^-1/2 (B is positive
//     semi-definite: the body cannot take energy from a calm sea); a negative diagonal damping
//     gives -1 or less;
//   energy_error: max over j of |B_jj - B_jj,far| / d_j, where B_far is the damping from the
//     energy radiated to infinity (Newman's relation, the Haskind excitation over all headings);
//   haskind_error: max over DOFs and headings of |X_Haskind - X_direct| / s_j, s_j the DOF's
//     largest Haskind excitation over all headings (floored at 1e-3 of the largest DOF's).
#pragma once

#include <string>
#include <vector>

#include "breach/bem/solver.h"

namespace breach::bem {

struct SanityTolerances {
  double symmetry = 0.01;      // A and B symmetric within 1 % of their diagonals
  double definiteness = 0.01;  // normalised eigenvalues of B not below -1 %
  double energy = 0.02;        // the radiated-energy balance within 2 %
  double haskind = 0.02;       // Haskind and direct excitation within 2 %
};

struct SanityFigures {
  double added_mass_asymmetry = 0.0, damping_asymmetry = 0.0;
  double damping_min_eigenvalue = 0.0;
  double energy_error = 0.0, haskind_error = 0.0;
  int energy_dof = -1, haskind_dof = -1;  // the DOF (0..5) of the largest error, -1 when none
  // One sentence per figure beyond its tolerance (the DOF named), empty when all hold.
  std::vector<std::string> failures;
  bool ok() const { return failures.empty(); }
};

// The figures of one frequency's result. `length_m`: the body length that brings rotations to
// the units of translations (BemSolver::length_scale_m); > 0.
SanityFigures JudgeResult(const FrequencyResult& result, double length_m, const SanityTolerances& tolerances = {});

}  // namespace breach::bem
