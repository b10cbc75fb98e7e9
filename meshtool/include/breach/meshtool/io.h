// Mesh import and export.
//
// Formats (chosen by the file extension, case-insensitive):
//   .gdf          WAMIT low-order geometric data file (our reader/writer). ISX/ISY symmetry planes
//                 are expanded to the full body on import.
//   .dat          NEMOH mesh (our reader/writer); its xOz symmetry flag is expanded on import.
//   .pnl          HAMS hull or waterplane mesh (our reader; import only); its X- and Y-symmetry
//                 flags (planes x = 0 and y = 0) are expanded on import.
//   .stl .obj .ply  through assimp (STL header/size validated by us first). Polygons with more
//                 than four corners are fan-triangulated; quads stay quads.
//   .vtp .vtk     export only (ParaView), with per-panel fields.
// Readers merge exactly coincident vertices (so that STL triangles and GDF panels share corners)
// and turn quads with a repeated corner into triangles. Every failure throws core::InputError
// naming the file and the line, byte offset or panel.
#pragma once

#include <string>
#include <vector>

#include "breach/core/mesh.h"

namespace breach::meshtool {

struct MeshFileInfo {
  std::string format;           // "gdf", "nemoh", "pnl", "stl", "obj", "ply"
  std::size_t panels_in_file = 0;  // before symmetry expansion
  bool symmetric_x = false;     // GDF ISX = 1 or HAMS X-symmetry 1 (mirror in the plane x = 0)
  bool symmetric_y = false;     // GDF ISY = 1, NEMOH isym = 1 or HAMS Y-symmetry 1 (mirror in y = 0)
  double ulen = 1.0;            // GDF length scale
  double gravity = 9.80665;     // GDF gravity
  std::string title;            // GDF first line
  core::Mesh lid;               // GDF interior free-surface panels after the body (WAMIT ILOWGDF), if any
};

core::Mesh ReadMesh(const std::string& path, MeshFileInfo* info = nullptr);
core::Mesh ReadGdf(const std::string& path, MeshFileInfo* info = nullptr);
core::Mesh ReadNemoh(const std::string& path, MeshFileInfo* info = nullptr);
core::Mesh ReadHamsPnl(const std::string& path, MeshFileInfo* info = nullptr);
core::Mesh ReadWithAssimp(const std::string& path, MeshFileInfo* info = nullptr);

// A scalar per panel, written to VTK files as cell data.
struct PanelField {
  std::string name;
  std::vector<double> values;  // one per panel
};

struct WriteOptions {
  std::vector<PanelField> fields;  // VTK only
  double ulen = 1.0;               // GDF header
  double gravity = 9.80665;        // GDF header
  std::string title = "written by breach";
};

// Writes atomically (temporary file, then rename). Throws InputError for an unknown extension or an
// unwritable path, and for fields whose length is not the panel count.
void WriteMesh(const std::string& path, const core::Mesh& mesh, const WriteOptions& options = {});

}  // namespace breach::meshtool
