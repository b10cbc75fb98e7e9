#include "breach/meshtool/io.h"

#include <algorithm>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "io_internal.h"

namespace breach::meshtool {

using core::InputError;
using core::Mesh;
using core::Panel;
using core::Vec3;


namespace {

// A binary STL is an 80-byte header, a 4-byte triangle count n and 50 bytes per triangle. We check
// that arithmetic before assimp sees the file, so a truncated file is reported with its byte offset.
void ValidateStl(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const auto size = static_cast<std::int64_t>(in.tellg());
  in.seekg(0);
  char head[84] = {};
  in.read(head, std::min<std::int64_t>(size, 84));
  const bool starts_solid = size >= 5 && std::strncmp(head, "solid", 5) == 0;
  if (size >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, head + 80, 4);
    const std::int64_t expected = 84 + 50 * static_cast<std::int64_t>(n);
    if (expected == size) {
      if (n == 0) throw InputError("binary STL announces 0 triangles: the file has no panels", {path, 0, 0, 80});
      return;
    }
    if (starts_solid) return;  // ASCII STL; assimp parses it
    if (size < expected)
      throw InputError("truncated binary STL: the header announces " + std::to_string(n) + " triangles (" +
                           std::to_string(expected) + " bytes), the file ends at byte " + std::to_string(size) +
                           " inside triangle " + std::to_string((size - 84) / 50 + 1),
                       {path, 0, 0, size});
    throw InputError("binary STL has " + std::to_string(size - expected) + " bytes after the " + std::to_string(n) +
                         " triangles its header announces (expected " + std::to_string(expected) + " bytes in all)",
                     {path, 0, 0, expected});
  }
  if (starts_solid) return;
  throw InputError("not an STL file: " + std::to_string(size) + " bytes is shorter than the 84-byte binary header and it does not start with 'solid'",
                   {path, 0, 0, size});
}

// assimp 5.2 loops forever on some malformed PLY headers, so we read the header ourselves first:
// it must be complete, well formed, and promise no more data than the file holds.
void ValidatePly(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const auto size = static_cast<std::int64_t>(in.tellg());
  in.seekg(0);
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) { throw InputError(what, {path, line_no, 0, -1}); };
  auto next = [&]() {
    if (!std::getline(in, line)) {
      ++line_no;
      fail("the PLY header ends before 'end_header'");
    }
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
  };
  next();
  if (line != "ply") fail("not a PLY file: the first line must be 'ply', found '" + line.substr(0, 40) + "'");
  bool ascii = false, have_format = false;
  std::int64_t min_body_bytes = 0, ascii_rows = 0, faces = -1;
  std::int64_t element_count = -1;
  std::string element;
  for (;;) {
    next();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "end_header") break;
    if (word.empty() || word == "comment" || word == "obj_info") continue;
    if (word == "format") {
      std::string kind, version;
      ls >> kind >> version;
      if (kind != "ascii" && kind != "binary_little_endian" && kind != "binary_big_endian")
        fail("unknown PLY format '" + kind + "': expected ascii, binary_little_endian or binary_big_endian");
      ascii = kind == "ascii";
      have_format = true;
    } else if (word == "element") {
      std::string count;
      ls >> element >> count;
      char* end = nullptr;
      element_count = std::strtoll(count.c_str(), &end, 10);
      if (element.empty() || count.empty() || *end != '\0' || element_count < 0)
        fail("expected 'element <name> <count>', found '" + line + "'");
      if (element == "face") faces = element_count;
      ascii_rows += element_count;
    } else if (word == "property") {
      if (element_count < 0) fail("'property' before any 'element'");
      std::string type;
      ls >> type;
      static const std::pair<const char*, int> kSizes[] = {{"char", 1}, {"uchar", 1}, {"int8", 1}, {"uint8", 1},
                                                            {"short", 2}, {"ushort", 2}, {"int16", 2}, {"uint16", 2},
                                                            {"int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4},
                                                            {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
      auto size_of = [&](const std::string& t) {
        for (const auto& [n, sz] : kSizes)
          if (t == n) return sz;
        fail("unknown PLY property type '" + t + "' in '" + line + "'");
        return 0;
      };
      if (type == "list") {
        std::string count_type, item_type, name;
        ls >> count_type >> item_type >> name;
        if (name.empty()) fail("expected 'property list <count type> <item type> <name>', found '" + line + "'");
        min_body_bytes += element_count * size_of(count_type);
      } else {
        std::string name;
        ls >> name;
        if (name.empty()) fail("expected 'property <type> <name>', found '" + line + "'");
        min_body_bytes += element_count * size_of(type);
      }
    } else {
      fail("unexpected line in the PLY header: '" + line.substr(0, 60) + "'");
    }
  }
  if (!have_format) fail("the PLY header has no 'format' line");
  if (faces <= 0) fail("the PLY file holds no faces (panels): a point cloud is not a hull");
  const auto body_start = static_cast<std::int64_t>(in.tellg());
  if (!ascii && size - body_start < min_body_bytes)
    throw InputError("truncated binary PLY: the header promises at least " + std::to_string(min_body_bytes) +
                         " bytes of data, the file has " + std::to_string(size - body_start) + " after its header",
                     {path, 0, 0, size});
  if (ascii) {
    std::int64_t rows = 0;
    while (std::getline(in, line))
      if (line.find_first_not_of(" \t\r") != std::string::npos) ++rows;
    if (rows < ascii_rows)
      throw InputError("truncated ASCII PLY: the header announces " + std::to_string(ascii_rows) + " rows of data, the file has " +
                           std::to_string(rows),
                       {path, line_no + static_cast<int>(rows) + 1, 0, -1});
  }
}

}  // namespace

Mesh ReadWithAssimp(const std::string& path, MeshFileInfo* info) {
  const std::string ext = core::FileExtension(path);
  if (!std::filesystem::exists(path)) throw InputError("cannot open mesh file (it does not exist)", {path, 0, 0, -1});
  if (ext == "stl") ValidateStl(path);
  if (ext == "ply") ValidatePly(path);
  Assimp::Importer importer;
  // No post-processing: we keep quads and merge coincident vertices ourselves (faster than
  // aiProcess_JoinIdenticalVertices on large STL files).
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene) throw InputError(std::string("cannot read mesh: ") + importer.GetErrorString(), {path, 0, 0, -1});
  Mesh m;
  std::size_t total_vertices = 0, total_faces = 0;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    total_vertices += scene->mMeshes[mi]->mNumVertices;
    total_faces += scene->mMeshes[mi]->mNumFaces;
  }
  m.vertices.reserve(total_vertices);
  m.panels.reserve(total_faces);
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* am = scene->mMeshes[mi];
    const auto base = static_cast<std::int64_t>(m.vertices.size());
    for (unsigned i = 0; i < am->mNumVertices; ++i)
      m.vertices.emplace_back(am->mVertices[i].x, am->mVertices[i].y, am->mVertices[i].z);
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices < 3) continue;  // points and lines are not panels
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= am->mNumVertices)
          throw InputError("face " + std::to_string(f) + " refers to vertex " + std::to_string(face.mIndices[k]) +
                               " but the mesh has " + std::to_string(am->mNumVertices) + " vertices",
                           {path, 0, 0, -1});
      auto idx = [&](unsigned k) { return static_cast<std::int32_t>(base + face.mIndices[k]); };
      if (face.mNumIndices == 3) {
        m.panels.push_back(Panel::Triangle(idx(0), idx(1), idx(2)));
      } else if (face.mNumIndices == 4) {
        m.panels.push_back(Panel::Quad(idx(0), idx(1), idx(2), idx(3)));
      } else {
        for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) m.panels.push_back(Panel::Triangle(idx(0), idx(k), idx(k + 1)));
      }
    }
  }
  if (m.panels.empty()) throw InputError("the file holds no faces (panels): a point cloud or an empty mesh is not a hull", {path, 0, 0, -1});
  if (info) {
    *info = {};
    info->format = ext;
    info->panels_in_file = m.panels.size();
  }
  core::MergeVertices(m, 0.0);
  return m;
}

Mesh ReadMesh(const std::string& path, MeshFileInfo* info) {
  const std::string ext = core::FileExtension(path);
  if (ext == "gdf") return ReadGdf(path, info);
  if (ext == "dat") return ReadNemoh(path, info);
  if (ext == "pnl") return ReadHamsPnl(path, info);
  if (ext == "stl" || ext == "obj" || ext == "ply") return ReadWithAssimp(path, info);
  throw InputError("unknown mesh format '." + ext + "': expected .gdf, .dat (NEMOH), .pnl (HAMS), .stl, .obj or .ply", {path, 0, 0, -1});
}

void WriteMesh(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  const std::string ext = core::FileExtension(path);
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
    if (!mesh.vertices[v].allFinite())
      throw InputError("vertex " + std::to_string(v) + " has non-finite coordinates (NaN or infinity): nothing written",
                       {path, 0, 0, -1});
  for (const auto& f : options.fields)
    if (f.values.size() != mesh.num_panels())
      throw InputError("field '" + f.name + "' has " + std::to_string(f.values.size()) + " values for " +
                           std::to_string(mesh.num_panels()) + " panels",
                       {path, 0, 0, -1});
  if (ext == "gdf") {
    core::WriteFileAtomically(path, [&](std::ostream& o) { detail::WriteGdf(o, mesh, options); });
  } else if (ext == "dat") {
    core::WriteFileAtomically(path, [&](std::ostream& o) { detail::WriteNemoh(o, mesh); });
  } else if (ext == "stl") {
    core::WriteFileAtomically(path, [&](std::ostream& o) { detail::WriteStlBinary(o, mesh); }, true);
  } else if (ext == "vtk") {
    core::WriteFileAtomically(path, [&](std::ostream& o) { detail::WriteVtkLegacy(o, mesh, options); });
  } else if (ext == "vtp") {
    core::WriteFileAtomically(path, [&](std::ostream& o) { detail::WriteVtp(o, mesh, options); });
  } else {
    throw InputError("cannot write format '." + ext + "': expected .gdf, .dat, .stl, .vtk or .vtp", {path, 0, 0, -1});
  }
}

namespace detail {

void WriteStlBinary(std::ostream& out, const Mesh& mesh) {
  char header[80] = {};
  std::snprintf(header, sizeof header, "binary STL written by breach");
  out.write(header, 80);
  std::uint32_t n = 0;
  for (const auto& p : mesh.panels) n += p.is_triangle() ? 1 : 2;
  out.write(reinterpret_cast<const char*>(&n), 4);
  auto tri = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    Vec3 nrm = (b - a).cross(c - a);
    if (nrm.norm() > 0) nrm.normalize();
    float rec[12];
    for (int k = 0; k < 3; ++k) {
      rec[k] = static_cast<float>(nrm[k]);
      rec[3 + k] = static_cast<float>(a[k]);
      rec[6 + k] = static_cast<float>(b[k]);
      rec[9 + k] = static_cast<float>(c[k]);
    }
    out.write(reinterpret_cast<const char*>(rec), sizeof rec);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  };
  for (const auto& p : mesh.panels) {
    tri(mesh.vertex(p, 0), mesh.vertex(p, 1), mesh.vertex(p, 2));
    if (!p.is_triangle()) tri(mesh.vertex(p, 0), mesh.vertex(p, 2), mesh.vertex(p, 3));
  }
}

namespace {
void WriteDoubles(std::ostream& out, const std::vector<double>& v) {
  char buf[40];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.10g", v[i]);
    out << buf << ((i + 1) % 6 == 0 ? "\n" : " ");
  }
  out << "\n";
}
std::vector<double> PanelNormalsFlat(const Mesh& mesh) {
  std::vector<double> n;
  n.reserve(3 * mesh.num_panels());
  for (std::size_t i = 0; i < mesh.num_panels(); ++i) {
    const auto g = mesh.Geometry(i);
    for (int k = 0; k < 3; ++k) n.push_back(g.normal[k]);
  }
  return n;
}
}  // namespace

void WriteVtkLegacy(std::ostream& out, const Mesh& mesh, const WriteOptions& o) {
  out << "# vtk DataFile Version 3.0\n" << o.title << "\nASCII\nDATASET POLYDATA\n";
  out << "POINTS " << mesh.num_vertices() << " double\n";
  char buf[128];
  for (const auto& x : mesh.vertices) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", x[0], x[1], x[2]);
    out << buf;
  }
  std::size_t total = 0;
  for (const auto& p : mesh.panels) total += 1 + static_cast<std::size_t>(p.size());
  out << "POLYGONS " << mesh.num_panels() << " " << total << "\n";
  for (const auto& p : mesh.panels) {
    out << p.size();
    for (int k = 0; k < p.size(); ++k) out << " " << p.v[k];
    out << "\n";
  }
  out << "CELL_DATA " << mesh.num_panels() << "\n";
  out << "NORMALS panel_normal double\n";
  WriteDoubles(out, PanelNormalsFlat(mesh));
  if (!mesh.tags.empty()) {
    out << "SCALARS tag int 1\nLOOKUP_TABLE default\n";
    for (auto t : mesh.tags) out << t << "\n";
  }
  for (const auto& f : o.fields) {
    out << "SCALARS " << f.name << " double 1\nLOOKUP_TABLE default\n";
    WriteDoubles(out, f.values);
  }
}

void WriteVtp(std::ostream& out, const Mesh& mesh, const WriteOptions& o) {
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  out << "<Piece NumberOfPoints=\"" << mesh.num_vertices() << "\" NumberOfPolys=\"" << mesh.num_panels() << "\">\n";
  out << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  char buf[128];
  for (const auto& x : mesh.vertices) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", x[0], x[1], x[2]);
    out << buf;
  }
  out << "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& p : mesh.panels) {
    for (int k = 0; k < p.size(); ++k) out << p.v[k] << " ";
    out << "\n";
  }
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  std::size_t off = 0;
  for (const auto& p : mesh.panels) {
    off += static_cast<std::size_t>(p.size());
    out << off << "\n";
  }
  out << "</DataArray>\n</Polys>\n<CellData Normals=\"panel_normal\">\n";
  out << "<DataArray type=\"Float64\" Name=\"panel_normal\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  WriteDoubles(out, PanelNormalsFlat(mesh));
  out << "</DataArray>\n";
  if (!mesh.tags.empty()) {
    out << "<DataArray type=\"Int32\" Name=\"tag\" format=\"ascii\">\n";
    for (auto t : mesh.tags) out << t << "\n";
    out << "</DataArray>\n";
  }
  for (const auto& f : o.fields) {
    out << "<DataArray type=\"Float64\" Name=\"" << f.name << "\" format=\"ascii\">\n";
    WriteDoubles(out, f.values);
    out << "</DataArray>\n";
  }
  out << "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
}

}  // namespace detail
}  // namespace breach::meshtool
