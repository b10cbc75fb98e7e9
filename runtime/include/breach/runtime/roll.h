// One degree of freedom in roll (docs/theory/runtime.md; Kong 2009, 7.2.1) and the
// identification of its damping from a free decay (the Froude energy method, Himeno 1981, and a
// least-squares fit of the equation itself):
//   (I + A) phi'' + B1 phi' + B2 phi' |phi'| + C phi = M cos(omega t + alpha)
// SI units, phi in rad. Integration by Boost.Odeint: classical fixed-step RK4, or the adaptive
// Dormand-Prince 5(4) pair with dense output at the requested times.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace breach::runtime {

struct RollModel {
  double inertia_kg_m2 = 0.0;     // I + A44, > 0
  double b1_nms = 0.0;            // linear damping, N m s/rad, >= 0
  double b2_nms2 = 0.0;           // quadratic damping, N m s^2/rad^2, >= 0
  double stiffness_nm = 0.0;      // C = rho g V GM, N m/rad, > 0
  double moment_nm = 0.0;         // M, amplitude of the wave moment
  double omega_rad_s = 0.0;       // its frequency
  double phase_rad = 0.0;         // alpha
  // InputError naming the field: inertia and stiffness positive and finite, damping >= 0.
  void Validate() const;
  double natural_frequency() const;  // sqrt(C / (I + A)), rad/s
};

enum class Integrator { kRk4, kDopri5 };

struct RollSeries {
  std::vector<double> t_s, phi_rad, rate_rad_s;
};

// phi at t = 0, dt, 2 dt, ... up to t_end (inclusive within round-off). RK4 steps of dt (an
// InputError if omega0 dt exceeds 2, beyond which RK4 is no longer accurate and soon unstable);
// Dopri5 adapts its steps to `tolerance` (absolute and relative) and reports at the same times.
// A state that becomes non-finite stops with a NumericalError naming the time.
RollSeries SimulateRoll(const RollModel& model, double phi0_rad, double rate0_rad_s, double dt_s, double t_end_s,
                        Integrator integrator = Integrator::kRk4, double tolerance = 1e-10);

// A free-decay record: times (increasing) and roll angles.
struct DecayRecord {
  std::vector<double> t_s, phi_rad;
};

// Reads a CSV with a header naming the columns: `t_s` and one of `roll_deg`, `roll_rad` (other
// columns are an error; comment lines start with #). InputError naming the file, the line and
// what was expected for a missing header, an unknown column, a value that is not a number, a time
// that does not increase, or fewer than 20 samples.
DecayRecord ReadDecayCsv(const std::string& path);

// The Froude energy method: per half swing between successive extrema (located to sub-sample
// accuracy by a parabola through three samples; the first sample counts when the record starts
// at the release) of mean amplitude phi_m, the loss
//   delta_phi = a phi_m + b phi_m^2   (least squares without intercept),
// then B1 = 2 a (I + A) w0 / pi, B2 = 3 b (I + A) / 4, w0 from the swings' mean period corrected
// for the linear damping (w0^2 = wd^2 + (B1 / 2(I + A))^2).
struct FroudeFit {
  double a = 0.0, b = 0.0;            // 1 and 1/rad
  double b1_nms = 0.0, b2_nms2 = 0.0;
  double omega0_rad_s = 0.0;
  std::size_t half_swings = 0;
  double rms_rad = 0.0;               // of the delta_phi fit
};

// The equation itself fitted to the whole record by Levenberg-Marquardt: B1, B2, C (per unit
// inertia internally) and the initial angle and rate, the model integrated by RK4 in sub-steps of
// the sampling interval; started from the Froude estimate.
struct OdeFit {
  double b1_nms = 0.0, b2_nms2 = 0.0, stiffness_nm = 0.0;
  double omega0_rad_s = 0.0;
  double rms_rad = 0.0;               // of the angle over the record
  int iterations = 0;
};

struct DecayFit {
  FroudeFit froude;
  OdeFit ode;
  double inertia_kg_m2 = 0.0;
  double amplitude_rad = 0.0;         // the first swing's amplitude
  // The equivalent linear damping at roll amplitude phi_a: B1 + 8 / (3 pi) w0 phi_a B2 (from the
  // ODE fit).
  double EquivalentLinear(double phi_a_rad) const;
};

// InputError for an inertia that is not positive, or a record with fewer than six extrema (three
// full swings) or whose swings do not decay.
DecayFit FitDecay(const DecayRecord& record, double inertia_kg_m2);

}  // namespace breach::runtime
