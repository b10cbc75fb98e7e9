// Mesh quality and validity checks (`breach mesh check`) and repairs (`breach mesh repair`).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "breach/core/mesh.h"

namespace breach::meshtool {

enum class Severity { kInfo, kWarning, kError };

// One finding, naming the panels, edges or vertices involved (0-based indices; lists are capped
// at CheckOptions::max_listed entries, `count` is the full number).
struct Finding {
  std::string code;  // stable identifier, e.g. "boundary_edges", "inward_normals"
  Severity severity = Severity::kInfo;
  std::string message;
  std::size_t count = 0;
  std::vector<std::int64_t> panels;
  std::vector<std::array<std::int32_t, 2>> edges;  // vertex pairs
  std::vector<std::int64_t> vertices;
};

struct CheckOptions {
  // Vertices closer than duplicate_tolerance_rel * (bounding-box diagonal) are duplicates.
  double duplicate_tolerance_rel = 1e-6;
  // Panels with area below degenerate_area_rel * (mean panel area) are degenerate.
  double degenerate_area_rel = 1e-10;
  // A quad whose corners leave its mean plane by more than warp_tolerance_rel * diameter is non-planar.
  double warp_tolerance_rel = 1e-3;
  // Largest wave frequency of interest (rad/s); 0 skips the panels-per-wavelength check.
  double omega_max_rad_s = 0.0;
  double g_m_s2 = 9.80665;
  double min_panels_per_wavelength = 6.0;  // fewer is a warning
  // For the panel method (warnings): a panel whose longest edge exceeds its shortest this many
  // times; two panels sharing an edge whose areas differ this many times; two panels facing each
  // other (normals more than 120 deg apart, no vertex shared) closer than the panel's size, as the
  // two skins of a thin plate are (gap under a quarter of the panel size), which constant panels
  // cannot resolve.
  double max_aspect_ratio = 20.0;
  double max_neighbour_area_ratio = 16.0;
  bool check_facing_surfaces = true;
  std::size_t max_listed = 20;
};

struct MeshStatistics {
  std::size_t panels = 0, triangles = 0, quads = 0, vertices = 0;
  double area = 0.0;
  double volume = 0.0;                    // signed; negative means inward normals
  double panel_area_min = 0.0, panel_area_max = 0.0, panel_area_mean = 0.0;
  double panel_size_max = 0.0;            // largest panel diameter, m
  double aspect_ratio_max = 0.0, aspect_ratio_mean = 0.0;  // longest / shortest edge of a panel
  std::size_t boundary_edges = 0, boundary_loops = 0;
  bool open_at_waterline = false;         // boundary lies in one horizontal plane
  double waterline_z = 0.0;
  double panels_per_wavelength = 0.0;     // at omega_max (0 when not asked)
  double neighbour_area_ratio_max = 0.0;  // largest area ratio of two panels sharing an edge
  std::size_t facing_panels = 0;          // panels with an opposite surface closer than their size
  std::size_t components = 0;
};

struct CheckReport {
  MeshStatistics stats;
  std::vector<Finding> findings;
  bool passed() const;  // no finding of severity error
};

CheckReport CheckMesh(const core::Mesh& mesh, const CheckOptions& options = {});

struct RepairOptions {
  double merge_tolerance_rel = 1e-6;  // of the bounding-box diagonal
  bool drop_degenerate = true;
  bool orient = true;                  // consistent and outward orientation
};

struct RepairReport {
  std::size_t merged_vertices = 0;
  std::size_t dropped_degenerate = 0;
  std::size_t flipped_for_consistency = 0;
  std::size_t flipped_outward = 0;      // panels flipped to make the normals point out
  std::size_t unresolved_components = 0;  // components whose orientation could not be made consistent
  std::vector<std::string> actions;    // human-readable list of what changed
};

RepairReport RepairMesh(core::Mesh& mesh, const RepairOptions& options = {});

// Connected components over shared edges (vertex-sharing alone does not connect).
std::vector<std::int32_t> PanelComponents(const core::Mesh& mesh, std::size_t* count);

}  // namespace breach::meshtool
