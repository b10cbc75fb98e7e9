// Flooding through openings and floodwater as a rigid lump (docs/theory/runtime.md "Flooding";
// Kong 2009, chapter 4).
//
// Hydraulic (Bernoulli) flow through an opening between two water levels: a strip of the opening
// at height z passes dQ = Cd sqrt(2 g H(z)) dA, the head H(z) the level difference where the strip
// is under both levels, the higher level minus z where it is under the higher one only, and none
// above both (Kong's Figure 4.1: submerged both sides, partly submerged on one or both, dry).
// The opening's area distribution over height is taken exactly from its polygon, so the integral
// is exact for any planar polygon at any attitude. A small opening may instead take the head at
// its centroid, Q = Cd A sign(dh) sqrt(2 g |dh|).
//
// A flooded compartment holds its water with the free surface horizontal in the earth frame
// (quasi-static): the level that holds the water's volume at the current attitude (with the
// compartment's permeability), and the water's centroid and free-surface moments from the
// compartment's geometry there (meshtool's exact hydrostatics of the compartment mesh).
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "breach/core/frames.h"
#include "breach/core/mesh.h"
#include "breach/runtime/waves.h"

namespace breach::runtime {

// A planar polygon's area below height z (earth frame), m^2, and the flow through it.
class OpeningFlow {
 public:
  // The polygon in the earth frame (at least three corners, planar within 1 % of its size);
  // InputError naming `name` for fewer corners or no area.
  OpeningFlow(const std::string& name, std::vector<core::Vec3> polygon_earth, double discharge_coefficient);

  double area_m2() const { return area_; }
  double z_min() const { return z_lo_; }
  double z_max() const { return z_hi_; }
  // Area of the part of the opening below height z.
  double AreaBelow(double z) const;
  // Volume flow (m^3/s) from side a to side b (negative: b to a) for water levels level_a and
  // level_b (earth z); a side with no water at all is a level below the opening. `small`: the
  // head at the centroid height.
  double Flow(double level_a, double level_b, double g_m_s2, bool small = false) const;

 private:
  std::string name_;
  std::vector<core::Vec3> polygon_;
  double cd_ = 0.6, area_ = 0.0, z_lo_ = 0.0, z_hi_ = 0.0, z_centroid_ = 0.0;
  core::Vec3 normal_ = core::Vec3::Zero();
  bool horizontal_ = false;
};

// The water in one compartment at one attitude.
struct LumpState {
  double water_m3 = 0.0;                  // volume of water (permeability applied)
  double level_z_earth_m = 0.0;           // height of its free surface, earth frame
  core::Vec3 centroid_ship_m = core::Vec3::Zero();  // centre of the water, ship frame
  double free_surface_area_m2 = 0.0;      // permeability applied
  double i_xx_m4 = 0.0, i_yy_m4 = 0.0;    // free surface's second moments about its centroid, earth-aligned (permeability applied)
  bool full = false;                      // the water fills the compartment's volume
  bool empty = false;
};

// The air above a compartment's floodwater (docs/theory/runtime.md "Air compression"): trapped
// while no opening of the compartment has a part above the water on both its sides, then
// compressed isothermally (p V = const) or adiabatically (p V^1.4 = const) from the atmosphere,
// escaping through a vent of area vent_area_m2 (discharge coefficient vent_cd) as an orifice flow.
struct AirSpec {
  enum class Law { kNone, kIsothermal, kAdiabatic };
  Law law = Law::kNone;
  double vent_area_m2 = 0.0, vent_cd = 0.6;
  static constexpr double kAtmosphere_pa = 101325.0, kDensity_kg_m3 = 1.225;  // ISA sea level
};

class LumpCompartment {
 public:
  // mesh: closed and outward (ship frame); permeability in (0, 1]. InputError naming the
  // compartment otherwise.
  LumpCompartment(std::string name, core::Mesh mesh, double permeability);

  const std::string& name() const { return name_; }
  double permeability() const { return mu_; }
  // InputError for a negative vent area or coefficient outside (0, 1].
  void SetAir(const AirSpec& air);
  const AirSpec& air() const { return air_; }
  // The water it can hold, mu V.
  double capacity_m3() const { return capacity_; }
  // The free surface, centroid and moments of `water_m3` at the attitude earth_from_ship (the
  // level to 1e-12 of the compartment's height, the volume to 1e-12 of its capacity). A volume
  // beyond the capacity is a full compartment, one below zero an empty one (an integrator's stage
  // may overshoot; the flow rules below stop the filling of a full one and the draining of an
  // empty one). NumericalError for a volume that is not finite.
  // level_guess: where to start the search for the level (the last one found; NaN: none).
  LumpState State(const core::RigidTransform& earth_from_ship, double water_m3, double level_guess = std::numeric_limits<double>::quiet_NaN()) const;
  // The water below the earth-frame level z (inverse of State's level), m^3.
  double WaterBelow(const core::RigidTransform& earth_from_ship, double level_z_earth_m) const;
  // Centre of the compartment's volume, ship frame.
  const core::Vec3& centroid_ship() const { return centroid_; }
  // Triangles of its surface (a warped quad counts four).
  std::size_t triangles() const { return triangles_.size(); }
  // Lowest and highest earth heights of the compartment.
  std::pair<double, double> HeightRange(const core::RigidTransform& earth_from_ship) const;

 private:
  // Integrals over the surface's part under an earth-frame level, its triangles in the earth frame
  // (earth axes; no permeability).
  struct Cut {
    double volume = 0.0;
    core::Vec3 first = core::Vec3::Zero();  // int x dV
    double area = 0.0, fx = 0.0, fy = 0.0, fxx = 0.0, fyy = 0.0;  // free surface: int 1, x, y, x^2, y^2 dA
  };
  static Cut Below(const std::vector<std::array<core::Vec3, 3>>& earth_triangles, double level);

  std::string name_;
  core::Mesh mesh_;
  std::vector<std::array<core::Vec3, 3>> triangles_;  // ship frame
  double mu_ = 1.0, capacity_ = 0.0;
  AirSpec air_;
  core::Vec3 centroid_ = core::Vec3::Zero();
};

// One opening of the flooding model: a polygon in the ship frame between two sides, each the sea
// (-1) or a compartment (its index).
struct FloodOpening {
  std::string name;
  std::vector<core::Vec3> polygon_ship_m;
  double discharge_coefficient = 0.6;
  int side_a = -1, side_b = 0;
  bool small = false;  // head at the centroid (a small opening) instead of the strip integral
};

// The flooding of a ship through its openings (docs/theory/runtime.md "Flooding"): per opening the
// flow between the levels on its two sides, the sea's level there the incident wave's elevation
// at the opening's centroid, a compartment's level that of its water (LumpCompartment::State).
// A full compartment takes no inflow (its water cannot be compressed; the air in it is not modelled
// here), an empty one gives none.
class FloodingModel {
 public:
  // InputError naming the opening for a side that is neither -1 nor a compartment's index, or an
  // opening with the same compartment on both sides.
  FloodingModel(std::vector<LumpCompartment> compartments, std::vector<FloodOpening> openings);

  const std::vector<LumpCompartment>& compartments() const { return compartments_; }
  const std::vector<FloodOpening>& openings() const { return openings_; }

  struct Rates {
    std::vector<double> dvdt_m3_s;      // per compartment, into it
    std::vector<double> opening_m3_s;   // per opening, from side a to side b
    double from_sea_m3_s = 0.0;         // into the ship from the sea, all openings
    std::vector<LumpState> states;      // per compartment, at this attitude
    std::vector<double> outside_level_m;  // per opening: the sea's level at its centroid (earth z; NaN for an internal opening)
    // Per opening: the flow's mean speed through the wetted part of the opening, |q| / (Cd A
    // under the higher level), the unit normal of the opening pointing from side a to side b,
    // and its centroid (ship frame).
    std::vector<double> jet_speed_m_s;
    std::vector<core::Vec3> jet_direction_ship, opening_centroid_ship;
    // Per compartment: the air's gauge pressure (Pa; 0 when it is not trapped or not modelled) and
    // the rate of its amount, as a volume at atmospheric density (m^3/s).
    std::vector<double> air_gauge_pa, dair_m3_s;
  };
  // At time t with the ship at earth_from_ship and water_m3 per compartment, in a sea; g for the
  // flow. levels, when given: each lump's level search starts from its entry (when it has one per
  // lump) and the levels found are written back. NumericalError for a water volume that is not
  // finite.
  // Whether a compartment has an air law (the run then carries each one's air amount).
  bool HasAir() const {
    for (const auto& c : compartments_)
      if (c.air().law != AirSpec::Law::kNone) return true;
    return false;
  }
  // air_m3: per compartment the air's amount as a volume at atmospheric density (none: no air
  // model anywhere); a compartment whose air is trapped floods against its gauge pressure.
  Rates Evaluate(const Sea& sea, double t_s, const core::RigidTransform& earth_from_ship, const std::vector<double>& water_m3,
                 std::vector<double>* levels = nullptr, const std::vector<double>* air_m3 = nullptr) const;

 private:
  std::vector<LumpCompartment> compartments_;
  std::vector<FloodOpening> openings_;
};

}  // namespace breach::runtime
