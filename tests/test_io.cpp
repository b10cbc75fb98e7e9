// Mesh import/export: round trips through our GDF and NEMOH readers and writers, assimp formats,
// and VTK output.
#include <catch2/catch.hpp>

#include "breach/core/error.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/io.h"
#include "test_util.h"

using namespace breach;
using breach::test::DataDir;

namespace {

// Largest distance between corresponding panel corners of two meshes with the same panels.
double MaxCornerDistance(const core::Mesh& a, const core::Mesh& b) {
  REQUIRE(a.num_panels() == b.num_panels());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.num_panels(); ++i) {
    REQUIRE(a.panels[i].size() == b.panels[i].size());
    for (int k = 0; k < a.panels[i].size(); ++k)
      worst = std::max(worst, (a.vertex(a.panels[i], k) - b.vertex(b.panels[i], k)).norm());
  }
  return worst;
}

}  // namespace

TEST_CASE("WAMIT test01 GDF expands its quarter symmetry to 1024 panels and round-trips to 1e-12", "[unit][io]") {
  meshtool::MeshFileInfo info;
  const auto mesh = meshtool::ReadGdf(DataDir() + "/wamit-test01/test01.gdf", &info);
  CHECK(info.panels_in_file == 256);
  CHECK(info.symmetric_x);
  CHECK(info.symmetric_y);
  CHECK(info.gravity == Approx(9.80665));
  CHECK(mesh.num_panels() == 1024);
  // WAMIT test01.out: "Volumes (VOLX,VOLY,VOLZ): 1.56827 1.56827 1.56827" on this mesh.
  const auto in = core::Integrate(mesh);
  for (int k = 0; k < 3; ++k) CHECK(in.volume[k] == Approx(1.56827).epsilon(5e-6));
  // The first 256 panels are the file's, in order: their first corner is the file's first vertex.
  CHECK(mesh.vertex(mesh.panels[0], 0).z() == -0.5);

  breach::test::TempDir tmp;
  meshtool::WriteOptions w;
  w.ulen = info.ulen;
  w.gravity = info.gravity;
  meshtool::WriteMesh(tmp.File("out.gdf"), mesh, w);
  meshtool::MeshFileInfo info2;
  const auto again = meshtool::ReadGdf(tmp.File("out.gdf"), &info2);
  CHECK(info2.panels_in_file == 1024);
  CHECK_FALSE(info2.symmetric_x);
  CHECK(MaxCornerDistance(mesh, again) <= 1e-12);
  CHECK(again.num_vertices() == mesh.num_vertices());
}

TEST_CASE("NEMOH meshes expand their xOz symmetry and round-trip to 1e-12", "[unit][io]") {
  struct Case {
    const char* file;
    bool symmetric;
  };
  for (const Case c : {Case{"/nemoh/Cylinder.dat", true}, Case{"/nemoh/NonSymmetrical.dat", false}}) {
    meshtool::MeshFileInfo info;
    const auto mesh = meshtool::ReadNemoh(DataDir() + c.file, &info);
    CHECK(info.symmetric_y == c.symmetric);
    CHECK(mesh.num_panels() == info.panels_in_file * (c.symmetric ? 2 : 1));
    // The full body of a symmetric mesh spans y from -R to R.
    core::Vec3 lo, hi;
    mesh.BoundingBox(&lo, &hi);
    if (c.symmetric) CHECK(lo.y() == Approx(-hi.y()));
    breach::test::TempDir tmp;
    meshtool::WriteMesh(tmp.File("out.dat"), mesh);
    const auto again = meshtool::ReadNemoh(tmp.File("out.dat"));
    CHECK(MaxCornerDistance(mesh, again) <= 1e-12);
  }
}

TEST_CASE("Quads stay quads and triangles stay triangles through GDF and NEMOH", "[unit][io]") {
  const auto sphere = meshtool::GenerateSphere(1.0, core::Vec3::Zero(), 8, 12);
  std::size_t tris = 0;
  for (const auto& p : sphere.panels) tris += p.is_triangle();
  REQUIRE(tris == 24);  // two polar caps of 12 triangles
  breach::test::TempDir tmp;
  for (const char* name : {"s.gdf", "s.dat"}) {
    meshtool::WriteMesh(tmp.File(name), sphere);
    const auto again = meshtool::ReadMesh(tmp.File(name));
    std::size_t t2 = 0;
    for (const auto& p : again.panels) t2 += p.is_triangle();
    CHECK(t2 == tris);
    CHECK(MaxCornerDistance(sphere, again) <= 1e-12);
  }
}

TEST_CASE("STL, OBJ and PLY import through assimp", "[unit][io]") {
  breach::test::TempDir tmp;
  const auto box = meshtool::GenerateBox({0, 0, 0}, {2, 1, 1}, 2, 1, 1);
  meshtool::WriteMesh(tmp.File("box.stl"), box);
  const auto stl = meshtool::ReadMesh(tmp.File("box.stl"));
  CHECK(stl.num_panels() == 2 * box.num_panels());  // STL holds triangles
  CHECK(stl.num_vertices() == box.num_vertices());  // coincident corners merged on import
  CHECK(core::Integrate(stl).volume[0] == Approx(2.0).epsilon(1e-6));

  breach::test::WriteText(tmp.File("ascii.stl"),
                          "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  CHECK(meshtool::ReadMesh(tmp.File("ascii.stl")).num_panels() == 1);

  // A unit square pyramid: one quad base and four triangles, kept as they are.
  breach::test::WriteText(tmp.File("p.obj"),
                          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\nf 1 4 3 2\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n");
  const auto obj = meshtool::ReadMesh(tmp.File("p.obj"));
  CHECK(obj.num_panels() == 5);
  CHECK(obj.panels[0].size() == 4);
  CHECK(core::Integrate(obj).volume[0] == Approx(1.0 / 3.0));

  breach::test::WriteText(tmp.File("p.ply"),
                          "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                          "element face 5\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 3 2 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n");
  const auto ply = meshtool::ReadMesh(tmp.File("p.ply"));
  CHECK(ply.num_panels() == 5);
  CHECK(core::Integrate(ply).volume[0] == Approx(1.0 / 3.0));
}

TEST_CASE("VTK exports carry per-panel fields", "[unit][io]") {
  breach::test::TempDir tmp;
  auto box = meshtool::GenerateBox({0, 0, 0}, {1, 1, 1}, 1, 1, 1);
  meshtool::WriteOptions w;
  w.fields.push_back({"pressure", std::vector<double>(box.num_panels(), 3.5)});
  meshtool::WriteMesh(tmp.File("b.vtp"), box, w);
  meshtool::WriteMesh(tmp.File("b.vtk"), box, w);
  const auto vtp = breach::test::ReadText(tmp.File("b.vtp"));
  CHECK(vtp.find("Name=\"pressure\"") != std::string::npos);
  CHECK(vtp.find("NumberOfPolys=\"6\"") != std::string::npos);
  const auto vtk = breach::test::ReadText(tmp.File("b.vtk"));
  CHECK(vtk.find("SCALARS pressure double 1") != std::string::npos);
  CHECK(vtk.find("POLYGONS 6 30") != std::string::npos);
  w.fields[0].values.pop_back();
  CHECK_THROWS_AS(meshtool::WriteMesh(tmp.File("c.vtp"), box, w), core::InputError);
  CHECK_FALSE(std::filesystem::exists(tmp.File("c.vtp")));
}

TEST_CASE("HAMS .pnl: the OC4 DeepCwind semi-submersible's half hull and waterplane", "[unit][io]") {
  // HAMS's benchmark mesh (tests/data/bem/hams-deepcwind): 1479 panels on the side y <= 0 with
  // Y-symmetry 1, quads and triangles by node id. The full body's volume against the displaced mass
  // of its Hydrostatic.in, which WAMIT_MeshTran computed from this mesh: 1.40179e7 kg / 1025 kg/m^3
  // = 13676 m^3 (ours 13672.6: 0.03 %, the mesh's own x/z volume integrals differ by 0.07 %).
  const std::string dir = DataDir() + "/bem/hams-deepcwind/";
  meshtool::MeshFileInfo info;
  const auto hull = meshtool::ReadMesh(dir + "HullMesh.pnl", &info);
  CHECK(info.format == "pnl");
  CHECK(info.panels_in_file == 1479);
  CHECK_FALSE(info.symmetric_x);
  CHECK(info.symmetric_y);
  REQUIRE(hull.num_panels() == 2958);
  std::size_t tris = 0;
  for (const auto& p : hull.panels) tris += p.is_triangle();
  CHECK(tris == 126);
  core::Vec3 lo, hi;
  hull.BoundingBox(&lo, &hi);
  CHECK(lo.y() == Approx(-hi.y()));
  CHECK(lo.z() == Approx(-20.0));
  CHECK(hi.z() == Approx(0.0).margin(1e-12));
  const auto in = core::Integrate(hull);
  CHECK(in.volume.x() == Approx(1.40179e7 / 1025.0).epsilon(5e-4));
  // The waterplane mesh fills the hull's waterline: the lid's area equals the area the wetted
  // surface's normals project on z (their sum is minus the waterplane area for a surface closed by
  // z = 0), within the 1 % of the gaps where the pontoons meet the columns.
  const auto lid = meshtool::ReadMesh(dir + "WaterplaneMesh.pnl", &info);
  CHECK(info.panels_in_file == 138);
  CHECK(lid.num_panels() == 276);
  double lid_area = 0.0, nz_area = 0.0;
  for (std::size_t i = 0; i < lid.num_panels(); ++i) lid_area += lid.Geometry(i).area;
  for (std::size_t i = 0; i < hull.num_panels(); ++i) nz_area += hull.Geometry(i).area * hull.Geometry(i).normal.z();
  CHECK(lid_area == Approx(-nz_area).epsilon(0.015));
}
