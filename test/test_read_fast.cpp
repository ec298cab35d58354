// The fast reader builds the very mesh CGAL's soup conversion builds (every halfedge, edge, vertex
// and face index), reads PLY (ASCII and binary, either byte order) as CGAL does, and keeps its
// located messages.
#include "random_meshes.h"
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/generators.h>
#include <qmp/validate_quad_mesh.h>

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <algorithm>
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

// `value`'s bytes appended to `s`; `reversed`: in the other byte order (big-endian here)
template <typename T>
void put(std::string& s, T value, bool reversed = false) {
  std::string bytes(reinterpret_cast<const char*>(&value), sizeof value);
  if (reversed) std::reverse(bytes.begin(), bytes.end());
  s += bytes;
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

  // A binary file that ends early: the record where it ends.
  const std::string truncated = temporary("truncated_binary.ply");
  std::ofstream(truncated, std::ios::binary) << text.substr(0, text.size() - 10);
  EXPECT_EQ(read_error(truncated), truncated + ": PLY face " + std::to_string(num_faces(m) - 1) +
                                       ": the file ends in the middle of it (the header announces " +
                                       std::to_string(num_faces(m)) + " of them); it is truncated or malformed");
}

// The other layouts, read as CGAL's reader reads them: ASCII as CGAL writes it, and binary with the
// face first and extra elements and lists (before and after the mesh's); then the layouts CGAL's
// reader does not take, 1- and 2-byte indices and big-endian data, compared with that one.
TEST(ReadFast, EveryPlyLayoutIsReadAsCgalReadsIt) {
  Mesh m;
  qmp::make_polycube(m, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, 2);
  auto expect_as_cgal = [](const std::string& file, std::size_t faces) {
    std::vector<Point> fast_points, cgal_points;
    std::vector<std::vector<std::size_t>> fast_polygons, cgal_polygons;
    qmp::IO::read_polygon_soup(file, fast_points, fast_polygons);
    std::ifstream in(file, std::ios::binary);
    ASSERT_TRUE(CGAL::IO::read_PLY(in, cgal_points, cgal_polygons)) << file;
    EXPECT_EQ(fast_points, cgal_points) << file;
    EXPECT_EQ(fast_polygons, cgal_polygons) << file;
    EXPECT_EQ(fast_polygons.size(), faces) << file;
  };
  const std::string ascii = temporary("cube_ascii.ply");
  {
    std::ofstream out(ascii);
    CGAL::IO::set_ascii_mode(out);
    out.precision(17);
    ASSERT_TRUE(CGAL::IO::write_PLY(out, m));
  }
  expect_as_cgal(ascii, num_faces(m));
  expect_reader_matches_soup_conversion(ascii);

  // `reversed`: big-endian; `index_bytes`: 1, 2 or 4
  auto binary = [&m](bool reversed, int index_bytes) {
    auto add = [reversed](std::string& s, auto value) { put(s, value, reversed); };
    const char* index_type = index_bytes == 1 ? "uchar" : index_bytes == 2 ? "ushort" : "int";
    std::string text = std::string("ply\nformat ") + (reversed ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\nelement material 2\nproperty list uchar int ids\nproperty float shininess\n"
                       "element face " +
                       std::to_string(num_faces(m)) + "\nproperty list ushort " + index_type +
                       " vertex_indices\nproperty list uchar float texcoord\nelement vertex " +
                       std::to_string(num_vertices(m)) +
                       "\nproperty double x\nproperty float y\nproperty double z\nproperty list uchar float n\n"
                       "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    for (int i = 0; i < 2; ++i) {
      add(text, std::uint8_t(i));
      for (int k = 0; k < i; ++k) add(text, std::int32_t(k));
      add(text, 0.5f);
    }
    for (Mesh::Face_index f : m.faces()) {
      add(text, std::uint16_t(4));
      for (Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) {
        if (index_bytes == 1) add(text, static_cast<std::uint8_t>(v));
        if (index_bytes == 2) add(text, static_cast<std::uint16_t>(v));
        if (index_bytes == 4) add(text, static_cast<std::int32_t>(v));
      }
      add(text, std::uint8_t(2));
      add(text, 0.25f);
      add(text, 0.75f);
    }
    for (Mesh::Vertex_index v : m.vertices()) {
      add(text, m.point(v).x());
      add(text, static_cast<float>(m.point(v).y()));
      add(text, m.point(v).z());
      add(text, std::uint8_t(1));
      add(text, 1.0f);
    }
    add(text, std::int32_t(0));
    add(text, std::int32_t(1));
    return text;
  };
  ASSERT_LT(num_vertices(m), 256u);
  // CGAL's reader takes 4-byte indices only: the other layouts are compared with that one
  const std::string reference = temporary("layout_le_4.ply");
  std::ofstream(reference, std::ios::binary) << binary(false, 4);
  expect_as_cgal(reference, num_faces(m));
  std::vector<Point> reference_points;
  std::vector<std::vector<std::size_t>> reference_polygons;
  qmp::IO::read_polygon_soup(reference, reference_points, reference_polygons);
  for (Mesh::Vertex_index v : m.vertices())
    EXPECT_EQ(reference_points[v], Point(m.point(v).x(), static_cast<float>(m.point(v).y()), m.point(v).z()));
  for (bool big_endian : {false, true})
    for (int index_bytes : {1, 2, 4}) {
      const std::string file =
          temporary(std::string("layout_") + (big_endian ? "be_" : "le_") + std::to_string(index_bytes) + ".ply");
      std::ofstream(file, std::ios::binary) << binary(big_endian, index_bytes);
      std::vector<Point> points;
      std::vector<std::vector<std::size_t>> polygons;
      qmp::IO::read_polygon_soup(file, points, polygons);
      EXPECT_EQ(points, reference_points) << file;
      EXPECT_EQ(polygons, reference_polygons) << file;
      EXPECT_EQ(read_error(file), "(accepted)");
    }
}

// What the header gets wrong is an error of its line; a record that disagrees with the header, of
// the record (and in ASCII of its line).
TEST(ReadFast, PlyHeaderAndRecordErrors) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string records = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  auto error = [](const std::string& name, const std::string& text) {
    const std::string file = temporary(name);
    std::ofstream(file, std::ios::binary) << text;
    const std::string message = read_error(file);
    return message.rfind(file, 0) == 0 ? message.substr(file.size()) : message;
  };
  auto edited = [](std::string s, const std::string& from, const std::string& to) {
    return s.replace(s.find(from), from.size(), to);
  };
  EXPECT_EQ(error("h_good.ply", header + records), "(accepted)");
  std::string crlf;
  for (char c : header + records) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(error("h_crlf.ply", crlf), "(accepted)");
  EXPECT_EQ(error("h_wrapped.ply", header + edited(records, "4 0 1 2 3", "4 0 1\n2 3")), "(accepted)");
  EXPECT_EQ(error("h_magic.ply", "plx" + header.substr(3) + records),
            ":1: not a PLY file: its first line should be 'ply'");
  EXPECT_EQ(error("h_format.ply", edited(header, "ascii", "binary_middle_endian") + records),
            ":2: PLY header: unknown format 'binary_middle_endian'");
  EXPECT_EQ(error("h_no_format.ply", edited(header, "format ascii 1.0\n", "") + records),
            ":8: the PLY header has no 'format' line");
  EXPECT_EQ(error("h_type.ply", edited(header, "property float y", "property real y") + records),
            ":5: PLY header: unknown type 'real'");
  EXPECT_EQ(
      error("h_second_vertex.ply", edited(header, "element face 1", "element vertex 1\nelement face 1") + records),
      ":7: PLY header: a second element 'vertex'");
  EXPECT_EQ(error("h_second_x.ply", edited(header, "property float y", "property float x") + records),
            ":5: PLY header: a second property 'x' in element 'vertex'");
  EXPECT_EQ(error("h_no_y.ply", edited(header, "property float y\n", "") + edited(records, "1 1 0", "1 1")),
            ": the PLY element 'vertex' has no property 'y'");
  EXPECT_EQ(error("h_no_indices.ply", edited(header, "vertex_indices", "vertex_ids") + records),
            ": the PLY element 'face' has no list 'vertex_indices'");
  EXPECT_EQ(error("h_float_indices.ply", edited(header, "uchar int", "uchar float") + records),
            ":8: PLY header: face property 'vertex_indices' should be a list of integers, it is 'property list uchar "
            "float vertex_indices'");
  EXPECT_EQ(error("h_float_count.ply", edited(header, "uchar int", "float int") + records),
            ":8: PLY header: list count type 'float' is not an integer type");
  EXPECT_EQ(error("h_no_end.ply", edited(header, "end_header\n", "")), ":8: the PLY header has no 'end_header'");
  EXPECT_EQ(error("r_value.ply", header + edited(records, "1 1 0", "1 x 0")),
            ":12: PLY vertex 2: coordinate 'y' should be a number, it is 'x'");
  EXPECT_EQ(error("r_extra.ply", header + edited(records, "0 1 0", "0 1 0 7")),
            ":13: PLY vertex 3: the line holds more values than the header's 3 properties of 'vertex'");
  EXPECT_EQ(error("r_index.ply", header + edited(records, "4 0 1 2 3", "4 0 1 2 3.5")),
            ":14: PLY face 0: an index of 'vertex_indices' should be an integer, it is '3.5'");
  EXPECT_EQ(error("r_negative_index.ply", header + edited(records, "4 0 1 2 3", "4 0 1 2 -1")),
            ":14: PLY face 0: '-1' is not a vertex index");
  EXPECT_EQ(error("r_short.ply", header + edited(records, "4 0 1 2 3", "4 0 1 2")),
            ":14: PLY face 0: the file ends in the middle of it (the header announces 1 of them); it is truncated or "
            "malformed");
}

// A list count no file can hold is an error that names the face, before anything is sized by it;
// before, a negative count made CGAL's reader throw std::length_error and a huge one allocate that
// much (fuzz findings, test/fuzz/regressions).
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
  // a 4-byte count and index too (a signed 4-byte value was once read as unsigned)
  const std::string negative_int = temporary("count_negative_int.ply");
  std::ofstream(negative_int, std::ios::binary) << binary("int", std::int32_t(-3));
  EXPECT_EQ(read_error(negative_int),
            negative_int + ": PLY face 0: its list 'vertex_indices' has a negative count (-3)");
  std::string negative_index_text = binary("int16", std::int16_t(4));
  negative_index_text.replace(negative_index_text.size() - 4, 4, std::string(4, '\xff'));  // the last index: -1
  const std::string negative_index = temporary("index_negative.ply");
  std::ofstream(negative_index, std::ios::binary) << negative_index_text;
  EXPECT_EQ(read_error(negative_index), negative_index + ": PLY face 0: '-1' is not a vertex index");
  const std::string huge = temporary("count_huge.ply");
  std::ofstream(huge, std::ios::binary) << binary("uint", std::uint32_t(4000000000u));
  EXPECT_NE(read_error(huge).find(huge + ": PLY face 0: its list 'vertex_indices' announces 4000000000 indices, more "
                                         "than the file's"),
            std::string::npos)
      << read_error(huge);
  // The same counts in a file with a third element (empty), a layout that once went to CGAL's
  // reader, which a negative count made throw std::length_error
  const std::string extra = "element material 0\nproperty float shininess\n";
  const std::string good_extra = temporary("count_good_extra.ply");
  std::ofstream(good_extra, std::ios::binary) << binary("int16", std::int16_t(4), extra);
  EXPECT_EQ(read_error(good_extra), "(accepted)");
  const std::string negative_extra = temporary("count_negative_extra.ply");
  std::ofstream(negative_extra, std::ios::binary) << binary("int16", std::int16_t(-3), extra);
  EXPECT_EQ(read_error(negative_extra),
            negative_extra + ": PLY face 0: its list 'vertex_indices' has a negative count (-3)");
  // ASCII, where CGAL's reader allocated a huge count (16 GB for this one): the file ends first
  const std::string ascii_huge = temporary("count_huge_ascii.ply");
  std::ofstream(ascii_huge) << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                               "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n"
                               "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4000000000 0 1 2 3\n";
  EXPECT_EQ(read_error(ascii_huge), ascii_huge +
                                        ":14: PLY face 0: the file ends in the middle of it (the header "
                                        "announces 1 of them); it is truncated or malformed");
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
