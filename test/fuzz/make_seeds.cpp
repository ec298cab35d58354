// Writes the seed corpus of the fuzz target: small generated meshes, the kind the tests build, in
// OFF, OBJ and PLY (ASCII, binary as CGAL writes it, and big-endian with other elements, lists and
// 2-byte indices, the layouts the reader takes besides CGAL's).  qmp_fuzz_seeds OUTPUT_DIR
#include "../random_meshes.h"

#include <qmp/generators.h>

#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

using Mesh = qmp_test::Mesh;

namespace {

template <typename T>
void put_big_endian(std::string& s, T value) {
  std::string bytes(reinterpret_cast<const char*>(&value), sizeof value);
  std::reverse(bytes.begin(), bytes.end());  // the machines we run on are little-endian
  s += bytes;
}

// `mesh` as binary big-endian PLY: an element before the mesh's with a list, double coordinates
// with a colour after them, 2-byte counts and indices, a face property after the list.
std::string big_endian_ply(const Mesh& mesh) {
  std::string s =
      "ply\nformat binary_big_endian 1.0\nelement material 1\nproperty list uchar int ids\n"
      "element vertex " +
      std::to_string(mesh.number_of_vertices()) +
      "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
      "element face " +
      std::to_string(mesh.number_of_faces()) +
      "\nproperty list ushort ushort vertex_indices\nproperty int patch\nend_header\n";
  put_big_endian(s, std::uint8_t(2));
  put_big_endian(s, std::int32_t(7));
  put_big_endian(s, std::int32_t(8));
  for (Mesh::Vertex_index v : mesh.vertices()) {
    for (int c = 0; c < 3; ++c) put_big_endian(s, mesh.point(v)[c]);
    put_big_endian(s, std::uint8_t(200));
  }
  for (Mesh::Face_index f : mesh.faces()) {
    put_big_endian(s, static_cast<std::uint16_t>(mesh.degree(f)));
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      put_big_endian(s, static_cast<std::uint16_t>(v));
    put_big_endian(s, std::int32_t(f));
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: qmp_fuzz_seeds OUTPUT_DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  std::vector<std::pair<std::string, Mesh>> meshes;
  auto add = [&](const std::string& name) -> Mesh& {
    meshes.emplace_back(name, Mesh());
    return meshes.back().second;
  };
  qmp::make_bracket(add("bracket1"), 1);
  qmp::make_polycube(add("cube2"), {{0, 0, 0}}, 2);
  qmp::make_polycube(add("lcube1"), {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 1);
  qmp::make_torus(add("torus8x5"), 8, 5);
  qmp::make_cylinder(add("cylinder6x2"), 6, 2);
  qmp_test::make_grid_with_extraordinary_vertices(add("torus_ev"), 8, 8, 2, false, 10);
  qmp_test::make_catmull_clark_mesh(add("cc_closed"), 1, false, 7);
  qmp_test::make_catmull_clark_mesh(add("cc_border"), 2, true, 8);
  qmp_test::make_grid_with_extraordinary_vertices(add("grid_ev"), 4, 4, 2, true, 9);
  for (const auto& [name, mesh] : meshes) {
    CGAL::IO::write_OFF((dir / (name + ".off")).string(), mesh, CGAL::parameters::stream_precision(17));
    CGAL::IO::write_OBJ((dir / (name + ".obj")).string(), mesh, CGAL::parameters::stream_precision(17));
    std::ofstream ascii(dir / (name + ".ply"));
    CGAL::IO::write_PLY(ascii, mesh, CGAL::parameters::stream_precision(17).use_binary_mode(false));
    std::ofstream binary(dir / (name + "_binary.ply"), std::ios::binary);
    CGAL::IO::set_binary_mode(binary);
    CGAL::IO::write_PLY(binary, mesh);
    std::ofstream(dir / (name + "_big_endian.ply"), std::ios::binary) << big_endian_ply(mesh);
  }
  std::cout << 5 * meshes.size() << " seeds in " << dir << "\n";
}
