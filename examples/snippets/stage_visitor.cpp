// examples/snippets/stage_visitor.cpp (doc/user_manual.md; compiled and run by test/test_docs.cpp)
#include <qmp/Partition_visitor.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <functional>
#include <utility>
#include <vector>

using Mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3>;

// A visitor of one's own: the patches after the trace and after path flipping, read from the
// results each stage hands it (the other calls are Default_partition_visitor's, which do nothing).
struct Patch_counter : qmp::Default_partition_visitor {
  std::vector<std::pair<qmp::Partition_stage, std::size_t>> patches;
  void end_stage(qmp::Partition_stage s, const qmp::Stage_results& results) {
    if (s == qmp::Partition_stage::trace || s == qmp::Partition_stage::flip)
      patches.emplace_back(s, results.statistics().patches);
  }
};

std::vector<std::pair<qmp::Partition_stage, std::size_t>> patches_per_stage(const Mesh& mesh) {
  Patch_counter counter;
  std::vector<int> patch(num_faces(mesh));
  qmp::partition_quad_mesh(mesh, boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, mesh)),
                           qmp::parameters::method(qmp::Method::pf).visitor(std::ref(counter)));
  return counter.patches;
}
