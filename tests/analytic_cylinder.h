// Heave and surge radiation of a truncated vertical circular cylinder in water of finite depth, by matched
// eigenfunction expansions (the method of Yeung, R. W. (1981), "Added mass and damping of a
// vertical cylinder in finite-depth waters", Applied Ocean Research 3(3), 119-133). An exact
// solution for a body with sharp edges, independent of any panel method: the reference the panel
// method's convergence is measured against (tests/test_bem_cylinder.cpp).
//
// Radius a, draft T, depth h, clearance b = h - T; s = z + h. Time factor e^{+i omega t} (outgoing
// waves H^(2)). Heave, unit velocity: dphi/dz = 1 on the bottom (s = b, r < a).
//   Under the body (r < a, 0 < s < b): phi = (s^2 - r^2 / 2) / (2 b)
//                                         + sum_n alpha_n I0(lambda_n r) / I0(lambda_n a) cos(lambda_n s),
//   lambda_n = n pi / b.
//   Outside (r > a, 0 < s < h):        phi = sum_m beta_m R_m(r) / R_m(a) Z_m(s), Z_m orthonormal on (0, h),
//   Z_0 = cosh(k0 s) / N0 with R_0 = H0^(2)(k0 r); Z_m = cos(k_m s) / N_m with R_m = K0(k_m r).
// Continuity of phi on r = a, 0 < s < b (projected on cos(lambda_n s)) and of dphi/dr on 0 < s < h
// with dphi/dr = 0 on the wall (projected on Z_m) give a linear system for alpha. Added mass and
// damping from the pressure on the bottom; the damping also from the radiated energy flux
// (4 omega rho |beta_0|^2 / |H0^(2)(k0 a)|^2), a check of the matching.
#pragma once

namespace breach::test {

struct CylinderMode {
  double added_mass = 0.0;          // kg
  double damping = 0.0;             // kg/s, from the pressure on the body
  double damping_energy_flux = 0.0;  // kg/s, from the outgoing wave
  double wavenumber = 0.0;           // k0 (1/m)
  double group_velocity = 0.0;       // m/s
};

// modes: the number of eigenfunctions under the body (the exterior uses about modes h / b + 20).
CylinderMode TruncatedCylinderHeave(double radius, double draft, double depth, double omega, double gravity, double rho, int modes);

// Surge, phi = f(r, z) cos(theta) with df/dr = 1 on the wall: the interior functions
// I1(lambda_n r) / I1(lambda_n a) (r / a for n = 0), the exterior H1^(2)(k0 r) and K1(k_m r);
// energy flux 2 omega rho |beta_0|^2 / |H1^(2)(k0 a)|^2.
CylinderMode TruncatedCylinderSurge(double radius, double draft, double depth, double omega, double gravity, double rho, int modes);

}  // namespace breach::test
