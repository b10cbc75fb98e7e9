// The rigid body's mass matrix and its linear response in regular waves. DOF order surge..yaw
// (core::Dof); translations in m, rotations in rad; every matrix about one reference point, axes
// earth-aligned (docs/conventions.md).
#pragma once

#include "breach/core/dof.h"
#include "breach/core/frames.h"

namespace breach::dynamics {

// Rigid-body mass matrix about the reference point r, of a body of mass m (kg) whose centre of
// gravity lies at g - r = c (m) and whose radii of gyration about G along the axes are k (m):
//   M = [ m I       -m [c]x             ]
//       [ m [c]x     diag(m k^2) - m [c]x [c]x ]
// with [c]x the cross-product matrix (the inertia about r by the parallel-axis theorem). Units
// kg, kg m, kg m^2 by DOF pair.
core::Matrix66 RigidBodyMass(double mass_kg, const core::Vec3& cog_from_reference_m,
                             const core::Vec3& radii_of_gyration_m);

// Motion RAOs (per metre of wave amplitude; m/m and rad/m) from the equation of motion
//   [-omega^2 (M + A) + i omega B + C] xi = X        (e^{+i omega t})
// for every heading (column of X). A mode without mass, stiffness or coupling (a free body's
// yaw at rest) stays at zero.
core::Matrix6Xcd MotionRao(double omega_rad_s, const core::Matrix66& mass, const core::Matrix66& added_mass,
                           const core::Matrix66& damping, const core::Matrix66& stiffness,
                           const core::Matrix6Xcd& excitation);

}  // namespace breach::dynamics
