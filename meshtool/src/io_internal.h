// Pieces shared by the mesh readers and writers (not part of the public interface).
#pragma once

#include <ostream>

#include "breach/core/mesh.h"
#include "breach/meshtool/io.h"

namespace breach::meshtool::detail {

// Append the mirror images in x = 0 and/or y = 0 (in that order), as WAMIT and NEMOH define them.
void ExpandSymmetry(core::Mesh& m, bool about_x, bool about_y);
void WriteGdf(std::ostream& out, const core::Mesh& mesh, const WriteOptions& o);
void WriteNemoh(std::ostream& out, const core::Mesh& mesh);
void WriteStlBinary(std::ostream& out, const core::Mesh& mesh);
void WriteVtkLegacy(std::ostream& out, const core::Mesh& mesh, const WriteOptions& o);
void WriteVtp(std::ostream& out, const core::Mesh& mesh, const WriteOptions& o);

}  // namespace breach::meshtool::detail
