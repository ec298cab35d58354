// Partition a quad mesh (a file, or the built-in bracket) and print the patch of a few faces.
#include <qmp/IO/read_quad_mesh.h>
#include <qmp/generators.h>
#include <qmp/is_structured_partition.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <iostream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

int main(int argc, char** argv) {
  Mesh mesh;
  try {
    if (argc > 1)
      qmp::IO::read_quad_mesh(argv[1], mesh);
    else
      qmp::make_bracket(mesh);
  } catch (const qmp::Invalid_mesh_error& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  auto patch = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:patch", 0).first;
  const qmp::Partition_statistics s = qmp::partition_quad_mesh(mesh, patch);
  std::cout << s.patches << " patches, " << s.t_junctions << " T-junctions, structured: " << std::boolalpha
            << qmp::is_structured_partition(mesh, patch) << "\n";
  return qmp::is_structured_partition(mesh, patch) ? 0 : 1;
}
