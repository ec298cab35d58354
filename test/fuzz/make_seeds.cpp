// Writes the seed corpus of the fuzz target: small generated meshes, the kind the tests build, in
// OFF, OBJ and PLY (ASCII and binary).  qmp_fuzz_seeds OUTPUT_DIR
#include "../random_meshes.h"

#include <qmp/generators.h>

#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/Surface_mesh.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

using Mesh = qmp_test::Mesh;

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
  }
  std::cout << 4 * meshes.size() << " seeds in " << dir << "\n";
}
