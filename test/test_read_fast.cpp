// The fast reader builds the very mesh CGAL's soup conversion builds (every halfedge, edge, vertex
// and face index), reads binary PLY as CGAL does, and keeps its located messages.
#include "random_meshes.h"
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/generators.h>
#include <qmp/validate_quad_mesh.h>

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>

using namespace qmp_test;

namespace {

// Every connectivity index of two meshes, and every coordinate bit for bit.
void expect_identical(const Mesh& a, const Mesh& b, const std::string& what) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices()) << what;
  ASSERT_EQ(a.num_halfedges(), b.num_halfedges()) << what;
  ASSERT_EQ(a.num_faces(), b.num_faces()) << what;
  for (Mesh::Vertex_index v : a.vertices()) {
    ASSERT_EQ(a.halfedge(v), b.halfedge(v)) << what << ": vertex " << v;
    for (int c = 0; c < 3; ++c) {
      const double x = a.point(v)[c], y = b.point(v)[c];
      ASSERT_EQ(std::memcmp(&x, &y, sizeof x), 0) << what << ": vertex " << v;
    }
  }
  for (Mesh::Halfedge_index h : a.halfedges()) {
    ASSERT_EQ(a.target(h), b.target(h)) << what << ": halfedge " << h;
    ASSERT_EQ(a.next(h), b.next(h)) << what << ": halfedge " << h;
    ASSERT_EQ(a.prev(h), b.prev(h)) << what << ": halfedge " << h;
    ASSERT_EQ(a.face(h), b.face(h)) << what << ": halfedge " << h;
  }
  for (Mesh::Face_index f : a.faces()) ASSERT_EQ(a.halfedge(f), b.halfedge(f)) << what << ": face " << f;
}

// The file read by `read_quad_mesh()` and, its soup, by `polygon_soup_to_polygon_mesh()`.
void expect_reader_matches_soup_conversion(const std::string& file) {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  qmp::IO::read_polygon_soup(file, points, polygons);
  Mesh expected, read;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, expected);
  qmp::IO::read_quad_mesh(file, read);
  expect_identical(expected, read, file);
}

std::string temporary(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("qmp_test_read_fast_" + name)).string();
}

void write_off(const Soup& s, const std::string& file) {
  std::ofstream out(file);
  out.precision(17);
  out << "OFF\n" << s.points.size() << " " << s.faces.size() << " 0\n";
  for (const Point& p : s.points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& f : s.faces) {
    out << f.size();
    for (std::size_t v : f) out << " " << v;
    out << "\n";
  }
}

std::string read_error(const std::string& file) {
  Mesh m;
  try {
    qmp::IO::read_quad_mesh(file, m);
  } catch (const qmp::Invalid_mesh_error& e) {
    return e.what();
  }
  return "(accepted)";
}

template <typename T>
void put(std::string& s, T value) {
  s.append(reinterpret_cast<const char*>(&value), sizeof value);
}

}  // namespace

TEST(ReadFast, SharedMeshesAsTheSoupConversionBuildsThem) {
  const auto dir = shared_meshes();
  if (dir.empty()) GTEST_SKIP() << "../shared/meshes not present";
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (entry.path().parent_path().filename() == "bad" || (ext != ".off" && ext != ".obj" && ext != ".ply")) continue;
    expect_reader_matches_soup_conversion(entry.path().string());
  }
}

TEST(ReadFast, RandomMeshesAsTheSoupConversionBuildsThem) {
  // Borders, several components, extraordinary vertices, faces in a shuffled order (so that the
  // faces around a vertex are met in any order), isolated vertices.
  for (unsigned seed = 0; seed < 12; ++seed) {
    Mesh m;
    if (seed % 3 == 0)
      make_catmull_clark_mesh(m, 1 + static_cast<int>(seed % 4), seed % 2 == 0, seed);
    else
      make_grid_with_extraordinary_vertices(m, 6 + static_cast<int>(seed), 5, 3, seed % 2 == 1, seed);
    Soup s = soup_of(m);
    std::mt19937 rng(seed);
    std::shuffle(s.faces.begin(), s.faces.end(), rng);
    for (auto& f : s.faces) std::rotate(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(rng() % 4), f.end());
    s.points.emplace_back(100, 100, 100);  // isolated
    const std::string file = temporary("random_" + std::to_string(seed) + ".off");
    write_off(s, file);
    expect_reader_matches_soup_conversion(file);
  }
}

TEST(ReadFast, BinaryPlyIsReadAsCgalReadsIt) {
  Mesh m;
  qmp::make_polycube(m, {{0, 0, 0}, {1, 0, 0}}, 2);
  const std::string binary = temporary("cube_binary.ply");
  {
    std::ofstream out(binary, std::ios::binary);
    CGAL::IO::set_binary_mode(out);
    ASSERT_TRUE(CGAL::IO::write_PLY(out, m));
  }
  expect_reader_matches_soup_conversion(binary);
  Mesh b;
  qmp::IO::read_quad_mesh(binary, b);
  ASSERT_EQ(num_vertices(b), num_vertices(m));
  for (Mesh::Vertex_index v : m.vertices()) EXPECT_EQ(b.point(v), m.point(v));

  // float coordinates, extra vertex and face properties, uint indices, a uchar count
  std::string text = "ply\nformat binary_little_endian 1.0\ncomment a test\nelement vertex " +
                     std::to_string(num_vertices(m)) +
                     "\nproperty uchar red\nproperty float x\nproperty float y\nproperty float z\nproperty double w\n"
                     "element face " +
                     std::to_string(num_faces(m)) +
                     "\nproperty short before\nproperty list uchar uint vertex_index\n"
                     "property int patch\nend_header\n";
  for (Mesh::Vertex_index v : m.vertices()) {
    put<std::uint8_t>(text, 7);
    for (int c = 0; c < 3; ++c) put<float>(text, static_cast<float>(m.point(v)[c]));
    put<double>(text, 0.5);
  }
  for (Mesh::Face_index f : m.faces()) {
    put<std::int16_t>(text, -3);
    put<std::uint8_t>(text, 4);
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) put<std::uint32_t>(text, v);
    put<std::int32_t>(text, 42);
  }
  const std::string variant = temporary("variant.ply");
  std::ofstream(variant, std::ios::binary) << text;
  std::vector<Point> fast_points, cgal_points;
  std::vector<std::vector<std::size_t>> fast_polygons, cgal_polygons;
  qmp::IO::read_polygon_soup(variant, fast_points, fast_polygons);
  std::ifstream in(variant, std::ios::binary);
  ASSERT_TRUE(CGAL::IO::read_PLY(in, cgal_points, cgal_polygons));
  EXPECT_EQ(fast_points, cgal_points);
  EXPECT_EQ(fast_polygons, cgal_polygons);
  EXPECT_EQ(fast_polygons.size(), num_faces(m));

  // A binary file that ends early: CGAL's reader says so, as before.
  const std::string truncated = temporary("truncated_binary.ply");
  std::ofstream(truncated, std::ios::binary) << text.substr(0, text.size() - 10);
  const std::string message = read_error(truncated);
  EXPECT_NE(message.find(truncated + ": cannot read the PLY elements (vertex "), std::string::npos) << message;
}

// A list count no file can hold is an error that names the face, on the direct binary path and
// through CGAL's reader (which a header it does not know sends the file to); before, a negative
// count made CGAL's reader throw std::length_error (a fuzz finding, test/fuzz/regressions).
TEST(ReadFast, ImpossibleListCountsAreErrors) {
  // a unit square; `extra` goes before end_header
  auto binary = [](const char* count_type, auto count, const std::string& extra = "") {
    std::string text = std::string("ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n") +
                       "property float y\nproperty float z\nelement face 1\nproperty list " + count_type +
                       " int vertex_indices\n" + extra + "end_header\n";
    const float xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (const auto& p : xy) {
      put<float>(text, p[0]);
      put<float>(text, p[1]);
      put<float>(text, 0);
    }
    put(text, count);
    for (int v = 0; v < 4; ++v) put<std::int32_t>(text, v);
    return text;
  };
  const std::string good = temporary("count_good.ply");
  std::ofstream(good, std::ios::binary) << binary("int16", std::int16_t(4));
  EXPECT_EQ(read_error(good), "(accepted)");
  const std::string negative = temporary("count_negative.ply");
  std::ofstream(negative, std::ios::binary) << binary("int16", std::int16_t(-3));
  EXPECT_EQ(read_error(negative), negative + ": PLY face 0: its list 'vertex_indices' has a negative count (-3)");
  const std::string huge = temporary("count_huge.ply");
  std::ofstream(huge, std::ios::binary) << binary("uint", std::uint32_t(4000000000u));
  EXPECT_NE(read_error(huge).find(huge + ": PLY face 0: its list 'vertex_indices' announces 4000000000 indices, more "
                                         "than the file's"),
            std::string::npos)
      << read_error(huge);
  // The same negative count in a file that the direct path leaves to CGAL's reader (a third
  // element, empty)
  const std::string extra = "element material 0\nproperty float shininess\n";
  const std::string good_cgal = temporary("count_good_cgal.ply");
  std::ofstream(good_cgal, std::ios::binary) << binary("int16", std::int16_t(4), extra);
  EXPECT_EQ(read_error(good_cgal), "(accepted)");
  const std::string via_cgal = temporary("count_negative_cgal.ply");
  std::ofstream(via_cgal, std::ios::binary) << binary("int16", std::int16_t(-3), extra);
  const std::string message = read_error(via_cgal);
  EXPECT_NE(message.find(via_cgal + ": cannot read the PLY elements (vertex 4, face 1, material 0): a list has a "
                                    "negative count"),
            std::string::npos)
      << message;
  // A damaged header keyword, which CGAL's reader would skip (dropping the property, misreading the
  // records: a fuzz finding allocated gigabytes for a list so misread)
  std::string damaged = binary("int", std::int32_t(4));
  damaged.replace(damaged.find("property float y"), 8, "prope\x84ty");
  const std::string bad_keyword = temporary("damaged_keyword.ply");
  std::ofstream(bad_keyword, std::ios::binary) << damaged;
  EXPECT_EQ(read_error(bad_keyword), bad_keyword + ":5: PLY header: 'prope?ty' is not a header keyword");
}

TEST(ReadFast, LocatedMessagesAndLargeIndices) {
  const std::string off = temporary("large.off");
  std::ofstream(off) << "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 99999999999\n";
  EXPECT_EQ(read_error(off), off + ": face 0 refers to vertex 99999999999, but there are only 4 vertices (0 to 3)");
  const std::string obj = temporary("bad_face.obj");
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\r\nv 1 1 0\n\n# comment\nv 0 1 0\nf 1 2 3 x\n";
  EXPECT_EQ(read_error(obj), obj + ":7: face 0: 'x' is not a vertex reference");
  const std::string last = temporary("no_newline.off");
  std::ofstream(last) << "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3";
  EXPECT_EQ(read_error(last), "(accepted)");
  const std::string spread = temporary("spread.off");
  std::ofstream(spread) << "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1\n2 3\n";
  EXPECT_EQ(read_error(spread), spread + ":8: the file ends after 1 of the 2 faces it announces");
  // a line longer than the reader's block
  const std::string long_line = temporary("long_line.obj");
  std::ofstream(long_line) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n" << std::string(9 << 20, ' ') << "\nf 1 2 3 4\n";
  EXPECT_EQ(read_error(long_line), "(accepted)");
}
