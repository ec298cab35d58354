// Bad input gets a clear error naming the offending element, never a crash or a wrong answer.
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/generators.h>
#include <qmp/validate_quad_mesh.h>

#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>

#include <cmath>
#include <fstream>
#include <limits>

using namespace qmp_test;

namespace {

using Soup = std::vector<std::vector<std::size_t>>;

// A 3 x 3 grid of quads over 16 points, the base of the broken soups below.
std::vector<Point> grid_points() {
  std::vector<Point> p;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) p.emplace_back(i, j, 0);
  return p;
}
Soup grid_quads() {
  Soup q;
  for (std::size_t j = 0; j < 3; ++j)
    for (std::size_t i = 0; i < 3; ++i) q.push_back({4 * j + i, 4 * j + i + 1, 4 * j + i + 5, 4 * j + i + 4});
  return q;
}

std::string soup_error(const std::vector<Point>& points, const Soup& polygons) {
  try {
    qmp::validate_quad_soup(points, polygons);
  } catch (const qmp::Invalid_mesh_error& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string file_error(const std::string& file) {
  Mesh m;
  try {
    qmp::IO::read_quad_mesh(file, m);
  } catch (const qmp::Invalid_mesh_error& e) {
    EXPECT_EQ(num_faces(m), 0u) << "nothing half-built is left";
    return e.what();
  }
  return "(accepted)";
}

std::string write_temporary(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("qmp_test_" + name)).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(InputValidation, GoodSoupIsAccepted) { EXPECT_EQ(soup_error(grid_points(), grid_quads()), "(accepted)"); }

TEST(InputValidation, SoupErrorsNameTheElement) {
  Soup q = grid_quads();
  q[4] = {5, 6, 10};
  EXPECT_EQ(soup_error(grid_points(), q), "face 4 has 3 vertices; qmp needs a pure quad mesh");

  q = grid_quads();
  q[7][2] = 99;
  EXPECT_EQ(soup_error(grid_points(), q), "face 7 refers to vertex 99, but there are only 16 vertices (0 to 15)");

  q = grid_quads();
  q[2][1] = q[2][3];
  EXPECT_NE(soup_error(grid_points(), q).find("face 2 uses vertex"), std::string::npos);

  std::vector<Point> p = grid_points();
  p[9] = Point(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  EXPECT_EQ(soup_error(p, grid_quads()).rfind("vertex 9 has a coordinate that is not a finite number", 0), 0u);
  p[9] = Point(0, std::numeric_limits<double>::infinity(), 0);
  EXPECT_EQ(soup_error(p, grid_quads()).rfind("vertex 9 has a coordinate", 0), 0u);

  EXPECT_EQ(soup_error({}, {}), "the mesh is empty: it has no faces");

  q = grid_quads();
  std::reverse(q[4].begin(), q[4].end());
  EXPECT_EQ(soup_error(grid_points(), q).rfind("face 4 is oriented inconsistently with its neighbours", 0), 0u);

  // a fourth quad on edge (5, 6): three faces on it
  p = grid_points();
  p.emplace_back(1, 1, 1);
  p.emplace_back(2, 1, 1);
  q = grid_quads();
  q.push_back({6, 5, 16, 17});
  EXPECT_NE(soup_error(p, q).find("edge (5, 6) is shared by more than two faces"), std::string::npos)
      << soup_error(p, q);

  // two grids sharing only vertex 15 (the corner of one is the corner of the other)
  p = grid_points();
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) p.emplace_back(3 + i, 3 + j, 0.5);
  q = grid_quads();
  for (const auto& quad : grid_quads()) {
    q.push_back({});
    for (std::size_t v : quad) q.back().push_back(v == 0 ? 15 : v + 16);
  }
  EXPECT_NE(soup_error(p, q).find("vertex 15 is non-manifold"), std::string::npos) << soup_error(p, q);

  // a Moebius strip cannot be oriented
  p.clear();
  q.clear();
  const int n = 8;
  for (int i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * i / n;
    p.emplace_back(std::cos(a) * (3 + std::cos(a / 2)), std::sin(a) * (3 + std::cos(a / 2)), std::sin(a / 2));
    p.emplace_back(std::cos(a) * (3 - std::cos(a / 2)), std::sin(a) * (3 - std::cos(a / 2)), -std::sin(a / 2));
  }
  for (std::size_t i = 0; i + 1 < static_cast<std::size_t>(n); ++i)
    q.push_back({2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1});
  q.push_back({2 * (n - 1), 1, 0, 2 * (n - 1) + 1});  // the twist
  EXPECT_NE(soup_error(p, q).find("cannot be oriented"), std::string::npos) << soup_error(p, q);
}

TEST(InputValidation, BordersComponentsAndIsolatedVerticesAreValid) {
  std::vector<Point> p = grid_points();
  Soup q = grid_quads();
  const std::size_t offset = p.size();
  for (const Point& x : grid_points()) p.emplace_back(x.x() + 10, x.y(), x.z());
  for (const auto& quad : grid_quads())
    q.push_back({quad[0] + offset, quad[1] + offset, quad[2] + offset, quad[3] + offset});
  p.emplace_back(100, 100, 100);  // isolated
  EXPECT_EQ(soup_error(p, q), "(accepted)");
  Mesh m;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(p, q, m);
  const qmp::Partition_statistics s = run_mcg(m);
  EXPECT_EQ(s.patches, 2u);
}

TEST(InputValidation, FaceGraphValidation) {
  using Polyhedron = CGAL::Polyhedron_3<Kernel>;
  Mesh m;
  EXPECT_THROW(qmp::validate_quad_mesh(m), qmp::Invalid_mesh_error);
  Polyhedron tetrahedron;
  tetrahedron.make_tetrahedron(Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0, 0, 1));
  try {
    qmp::Motorcycle_graph<Polyhedron> mg(tetrahedron);
    FAIL() << "a triangle mesh was accepted";
  } catch (const qmp::Invalid_mesh_error& e) {
    EXPECT_EQ(std::string(e.what()), "face 0 has 3 vertices; qmp needs a pure quad mesh");
    EXPECT_EQ(e.element(), qmp::Invalid_mesh_error::Element::face);
    EXPECT_EQ(e.index(), 0u);
  }
  qmp::make_polycube(m, {{0, 0, 0}}, 2);
  m.point(Mesh::Vertex_index(5)) = Point(0, std::nan(""), 0);
  try {
    qmp::validate_quad_mesh(m);
    FAIL() << "a NaN coordinate was accepted";
  } catch (const qmp::Invalid_mesh_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("vertex 5 has a coordinate that is not a finite number", 0), 0u) << e.what();
  }
}

TEST(InputValidation, ReaderErrorsGiveFileAndLine) {
  EXPECT_EQ(file_error("/nonexistent/mesh.off"), "/nonexistent/mesh.off: no such file");
  EXPECT_NE(file_error("mesh.stl").find("unknown format 'stl'"), std::string::npos);
  const std::string truncated = write_temporary("truncated.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n");
  EXPECT_EQ(file_error(truncated), truncated + ":4: the file ends after 2 of the 4 vertices it announces");
  const std::string garbage = write_temporary("garbage.off", "this is not a mesh\n");
  EXPECT_NE(file_error(garbage).find(":1: not an OFF file"), std::string::npos);
  const std::string bad_vertex = write_temporary("bad_vertex.obj", "v 0 0 0\nv 1 x 0\n");
  EXPECT_EQ(file_error(bad_vertex), bad_vertex + ":2: vertex 1: expected 'v x y z', found 'v 1 x 0'");
  const std::string triangle = write_temporary("triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(file_error(triangle), triangle + ": face 0 has 3 vertices; qmp needs a pure quad mesh");
  // faces spread over several lines, comments, the "N OFF" header some tools write
  const std::string spread = write_temporary(
      "spread.off", "N OFF # comment\n4 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n4 0\n1 2\n3\n");
  EXPECT_EQ(file_error(spread), "(accepted)");
  // OBJ: relative indices, texture and normal references
  const std::string obj =
      write_temporary("relative.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf -4/1 -3/1 -2/1 -1/1\n");
  EXPECT_EQ(file_error(obj), "(accepted)");
}

TEST(InputValidation, FoldersAndImpossibleCountsAreInputErrors) {
  const auto folder = std::filesystem::temp_directory_path() / "qmp_test_folder.off";
  std::filesystem::create_directories(folder);
  EXPECT_EQ(file_error(folder.string()), folder.string() + ": is a directory, not a mesh file");
  // 10^12 vertices: refused from the header's line, nothing allocated
  const std::string huge = write_temporary("huge.off", "OFF\n1000000000000 1 0\n0 0 0\n");
  EXPECT_EQ(file_error(huge), huge +
                                  ":2: the header announces 1000000000000 vertices and 1 faces, more than a file of " +
                                  std::to_string(std::filesystem::file_size(huge)) + " bytes can hold");
  const std::string huge_faces =
      write_temporary("huge_faces.off", "OFF 4 1000000000000 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n");
  EXPECT_NE(file_error(huge_faces).find(huge_faces + ":1: the header announces 4 vertices and 1000000000000 faces"),
            std::string::npos);
}

// PLY errors are one line naming the element or the record, and nothing reaches the terminal.
TEST(InputValidation, PlyErrorsNameTheElement) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string good = write_temporary("good.ply", header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  EXPECT_EQ(file_error(good), "(accepted)");
  const std::string truncated = write_temporary("truncated.ply", header + "0 0 0\n1 0 0\n");
  testing::internal::CaptureStderr();
  const std::string message = file_error(truncated);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(message, truncated +
                         ":11: PLY vertex 2: the file ends in the middle of it (the header announces 4 of "
                         "them); it is truncated or malformed");
  std::string big = header;
  big.replace(big.find("vertex 4"), 8, "vertex 1000000000000");
  const std::string huge = write_temporary("huge.ply", big + "0 0 0\n");
  EXPECT_NE(file_error(huge).find(huge + ":3: PLY element 'vertex' announces 1000000000000 items"), std::string::npos)
      << file_error(huge);
  const std::string no_face = write_temporary("no_face.ply",
                                              "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                              "property float y\nproperty float z\nend_header\n0 0 0\n");
  EXPECT_EQ(file_error(no_face), no_face + ": the PLY header has no element 'face'");
}

// Every file of ../shared/meshes/bad gets its own error, and no mesh.
TEST(InputValidation, SharedBadMeshes) {
  const auto dir = shared_meshes();
  if (dir.empty()) GTEST_SKIP() << "../shared/meshes not present";
  const std::map<std::string, std::string> expected = {
      {"triangle_face.off", "face 8 has 3 vertices"},
      {"nonmanifold_edge.off", "is shared by more than two faces"},
      {"nonmanifold_vertex.off", "vertex 15 is non-manifold"},
      {"flipped_face.off", "face 4 is oriented inconsistently"},
      {"nan_coordinate.off", "vertex 5 has a coordinate that is not a finite number"},
      {"index_out_of_range.off", "face 8 refers to vertex 99"},
      {"empty.off", "the mesh is empty"},
      {"truncated.off", "the file ends after 2 of the 16 vertices"},
      {"not_a_mesh.off", "not an OFF file"},
      {"one_based_indices.off", "the file seems to count vertices from 1"},
  };
  for (const auto& [file, fragment] : expected) {
    const std::string message = file_error((dir / "bad" / file).string());
    EXPECT_NE(message.find(fragment), std::string::npos) << file << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << file << ": one line: " << message;
  }
  // "N OFF" is read as NOFF
  Mesh m;
  qmp::IO::read_quad_mesh((dir / "bad" / "botijo_header_N_OFF.off").string(), m);
  EXPECT_EQ(num_faces(m), 2150u);
}
