// examples/snippets/stage_by_stage.cpp (README.md, doc/user_manual.md; compiled and run by test/test_docs.cpp)
#include <qmp/Motorcycle_graph.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

using Mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3>;

// Method fc with flat path removal, one stage at a time, as qmp::run_partition_stages() does it.
std::size_t partition_stage_by_stage(const Mesh& mesh, std::vector<int>& patch_of_face) {
  namespace np = qmp::parameters;
  qmp::Motorcycle_graph<Mesh> mg(mesh);            // validates
  mg.dihedral_angles();
  mg.add_extraordinary_seeds();
  mg.add_feature_curves(np::rho(0.4).feature_length(0.1));  // optional: feature curves as seeds (fc)
  mg.trace(qmp::Dihedral_speed{0.01});             // speed control; mg.trace() is the canonical MCG
  mg.cut_non_disk_regions();
  mg.flip_paths(np::flip_search(qmp::Flip_search::greedy).alpha(0.4).epsilon(1.0));
  mg.remove_flat_paths(np::eta(0).smoothness(true).smooth_angle(0.436));  // radians, in [0, pi]
  for (const auto& path : mg.paths()) { (void)path; /* path.vertices, path.kind, path.end_reason */ }
  patch_of_face.assign(num_faces(mesh), -1);
  return mg.output_partition(
      boost::make_iterator_property_map(patch_of_face.begin(), get(CGAL::face_index, mesh)));
}
