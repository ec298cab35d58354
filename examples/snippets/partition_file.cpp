// examples/snippets/partition_file.cpp (README.md, doc/user_manual.md; compiled and run by test/test_docs.cpp)
#include <qmp/IO/read_quad_mesh.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <string>

using Mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3>;

qmp::Partition_statistics partition_file(const std::string& file, Mesh& mesh) {
  qmp::IO::read_quad_mesh(file, mesh);  // throws qmp::Invalid_mesh_error naming the bad element
  auto patch = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:patch").first;
  // the tool's default: the feature-aware method with flat path removal; angles in radians
  return qmp::partition_quad_mesh(mesh, patch,
                                  qmp::parameters::method(qmp::Method::fc).remove_flat_paths(true).smooth_angle(0.436));
}
