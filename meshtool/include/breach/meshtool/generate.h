// Parametric meshes with outward normals (`breach mesh generate`). All dimensions in m.
// Closed meshes are watertight; "open" variants end at the waterline z = 0 like WAMIT/NEMOH meshes.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "breach/core/mesh.h"

namespace breach::meshtool {

// Closed box [lo, hi] with n[k] quads along axis k.
core::Mesh GenerateBox(const core::Vec3& lo, const core::Vec3& hi, int nx, int ny, int nz);

// Closed vertical cylinder, axis x = y = 0, radius r, from z_bottom to z_top; n_theta segments
// around, n_z along the side, n_r rings on the end discs (centre triangles). When open_top, the
// top disc is left out (a wetted surface ending at z_top).
core::Mesh GenerateCylinder(double radius, double z_bottom, double z_top, int n_theta, int n_z, int n_r,
                            bool open_top = false);

// Closed sphere of radius r centred at `centre`: n_lat bands from pole to pole, n_lon segments.
// Quads, with triangles at the poles; every vertex on the sphere.
core::Mesh GenerateSphere(double radius, const core::Vec3& centre, int n_lat, int n_lon);

// Lower hemisphere (z <= 0) of radius r centred at the origin: n_lat bands from the waterline to
// the pole. Open at z = 0, or closed by a flat lid disc (n_r rings) when closed is true.
core::Mesh GenerateHemisphere(double radius, int n_lat, int n_lon, bool closed, int n_r = 0);

// Horizontal disc of radius r at height z, normal up (+z): n_r rings of n_theta segments (triangles
// at the centre, quads outside), corners on the circle. An open surface: a thin plate for the
// panel method's thin-wall panels. Rings equally spaced, or (edge_clustered) at r sin(pi k / 2 n_r),
// fine at the rim where a plate's potential jump falls to zero like the square root of the
// distance.
core::Mesh GenerateDisc(double radius, double z, int n_theta, int n_r, bool edge_clustered = false);

// Wigley hull y = (B/2) (1 - (2x/L)^2) (1 - (z/T)^2), -L/2 <= x <= L/2, -T <= z <= 0, open at the
// waterline (nx panels along, nz down each side). With closed, a flat deck at z = 0 closes it.
core::Mesh GenerateWigley(double length, double beam, double draft, int nx, int nz, bool closed = false);

// A generic ro-ro ferry hull, closed, ship frame: x from the transom (x = 0) to the stem, y to
// port, z from the baseline. Flat bottom with a bilge radius, parallel midbody, fine ends with
// flare, a wide transom stern and a raked-up forefoot; side walls rise to the top of an enclosed
// full-length superstructure. The bulkhead deck height is a particular (for compartments and
// down-flooding points). data/hulls/roro.md documents the defaults.
struct RoroParticulars {
  double length_m = 170.0;             // transom to stem
  double beam_m = 27.0;
  double bulkhead_deck_m = 9.5;        // height of the bulkhead (vehicle) deck above the baseline
  double top_m = 15.0;                 // top of the enclosed superstructure: the mesh closes here
  double bilge_radius_m = 2.5;
  double midbody_start = 0.35;         // parallel midbody from midbody_start L ...
  double midbody_end = 0.62;           // ... to midbody_end L
  double transom_breadth_ratio = 0.88; // transom half-breadth / (B/2) at the top
  double transom_bottom_m = 5.2;       // height of the transom's lower edge above the baseline
  double stem_breadth_ratio = 0.0;     // stem half-breadth / (B/2): 0 = sharp stem, > 0 = flat stem cap
  double forefoot_height_m = 3.0;      // height of the keel at the stem
  double run_start = 0.28;             // bottom starts rising towards the transom aft of run_start L
  double forefoot_start = 0.85;        // and towards the stem forward of forefoot_start L
};
// panel_size_m: target panel edge (stations and girth spacing follow it).
core::Mesh GenerateRoro(const RoroParticulars& p, double panel_size_m);

// A named shape from its dimensions and a target panel edge (`breach mesh generate`): panel counts
// are the dimensions over panel_size_m rounded up, those around an axis a multiple of 4 (the panel
// method keeps the planes x = 0 and y = 0). box (length, beam, height; z = 0 at `draft`),
// cylinder (radius, height, draft: open at z = 0 when draft = height unless closed), sphere (radius,
// centre), hemisphere (radius, closed), wigley (length, beam, draft, closed), roro (length, beam;
// default panel 3 m). InputError naming a missing dimension or an unknown shape, or when the panel
// count, estimated before anything is built, exceeds max_panels.
struct ShapeSpec {
  std::string shape;
  double length = 0, beam = 0, height = 0, radius = 0, draft = 0, panel_size = 0;  // m
  std::vector<double> centre;                                                     // x, y, z (m)
  bool closed = false;
  // 2 million panels: about 150 MB of mesh, hydrostatics in seconds; the panel method's dense
  // solve needs 16 N^2 bytes, so 40,000 panels already fill this machine's 24 GiB.
  std::size_t max_panels = 2'000'000;
};
core::Mesh GenerateShape(const ShapeSpec& spec);

// Each panel split into four (quads at edge midpoints and the centroid, triangles at edge
// midpoints), `levels` times; shared edges keep shared midpoints, panel tags carry over. The
// surface is unchanged for flat panels (a warped quad's new centre point is its corner average):
// for convergence studies on a given mesh.
core::Mesh Refine(const core::Mesh& mesh, int levels = 1);

// Every quad split into two triangles along its shorter diagonal (a warped quad's surface then
// is those two flat triangles, not the four about its centre the hydrostatics take); triangles,
// vertices and tags kept. For the nonlinear loads, whose cost grows with the triangles and
// vertices they evaluate (the four-triangle split adds a vertex per warped quad).
core::Mesh Triangulate(const core::Mesh& mesh);

// Panel tags used by GenerateRoro.
inline constexpr int kTagShell = 1;         // bottom and sides up to the bulkhead deck
inline constexpr int kTagSuperstructure = 2;  // sides above the bulkhead deck
inline constexpr int kTagDeck = 3;          // the top closing the hull
inline constexpr int kTagTransom = 4;
inline constexpr int kTagStem = 5;

}  // namespace breach::meshtool
