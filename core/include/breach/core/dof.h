// The rigid-body degrees of freedom, in the one order used by every matrix and vector of breach.
#pragma once

#include <array>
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

}  // namespace breach::core
