// The rigid-body degrees of freedom, in the one order used by every matrix and vector of breach,
// and the one spelling of the matrices indexed by them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>
#include <string_view>

namespace breach::core {

// Index of a DOF in 6-vectors and 6x6 matrices. Translations in m along the ship-fixed axes,
// rotations in rad about them (right-handed; see docs/conventions.md).
enum class Dof : int { kSurge = 0, kSway = 1, kHeave = 2, kRoll = 3, kPitch = 4, kYaw = 5 };

inline constexpr int kNumDof = 6;
inline constexpr std::array<std::string_view, kNumDof> kDofNames = {"surge", "sway",  "heave",
                                                                   "roll",  "pitch", "yaw"};

constexpr int Index(Dof dof) { return static_cast<int>(dof); }
constexpr std::string_view Name(Dof dof) { return kDofNames[static_cast<int>(dof)]; }

// A 6x6 matrix indexed (Dof, Dof): mass, added mass, damping, stiffness. Units by DOF pair, e.g.
// kg, kg m, kg m^2 for a mass matrix.
using Matrix66 = Eigen::Matrix<double, kNumDof, kNumDof>;
// A complex 6 x n matrix, one column per wave heading: excitation forces, RAOs.
using Matrix6Xcd = Eigen::Matrix<std::complex<double>, kNumDof, Eigen::Dynamic>;

// m(i, j) with DOF names: At(m, Dof::kRoll, Dof::kRoll).
template <typename M>
auto& At(M& m, Dof row, Dof col) {
  return m(Index(row), Index(col));
}

}  // namespace breach::core
