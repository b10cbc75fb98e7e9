// Physical constants and angle conversions. Everything inside breach is SI with angles in radians;
// degrees exist only at the user interface (case files, CLI options, reports).
#pragma once

#include <numbers>

namespace breach::core {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kStandardGravity_m_s2 = 9.80665;   // WAMIT's and Capytaine's default g
inline constexpr double kSeawaterDensity_kg_m3 = 1025.0;

constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace breach::core
