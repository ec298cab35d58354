// Shared helpers of the test suite: mesh types, loading, and running the checker on every result.
#ifndef QMP_TEST_SUPPORT_H
#define QMP_TEST_SUPPORT_H

#include <qmp/Motorcycle_graph.h>
#include <qmp/is_structured_partition.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <boost/property_map/function_property_map.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace qmp_test {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

/// `../shared/meshes` beside the source tree, or an empty path when it is not there.
inline std::filesystem::path shared_meshes() {
  const std::filesystem::path p = std::filesystem::path(QMP_SOURCE_DIR) / ".." / "shared" / "meshes";
  return std::filesystem::is_directory(p) ? p : std::filesystem::path();
}

/// The partition of a motorcycle graph, checked with the library's checker (paths included).
template <typename MG, typename FaceGraph>
::testing::AssertionResult is_valid(const MG& mg, const FaceGraph& g) {
  std::vector<int> labels_by_index;
  mg.patch_labels(labels_by_index);
  auto fim = CGAL::get_initialized_face_index_map(g);
  std::vector<int> labels(num_faces(g));
  auto patch = boost::make_function_property_map<typename boost::graph_traits<FaceGraph>::face_descriptor>(
      [&](typename boost::graph_traits<FaceGraph>::face_descriptor f) { return labels_by_index[get(fim, f)]; });
  const qmp::Partition_check c = qmp::check_structured_partition(g, patch, mg.paths());
  if (c.valid) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << c.message;
}

/// Runs the motorcycle graph stages (seeds, tracing, cuts) and checks the result.
template <typename FaceGraph>
qmp::Partition_statistics run_mcg(const FaceGraph& g, bool cut = true) {
  qmp::Motorcycle_graph<FaceGraph> mg(g);
  mg.add_extraordinary_seeds();
  mg.trace();
  if (cut) {
    mg.cut_non_disk_regions();
    EXPECT_TRUE(is_valid(mg, g));
  }
  return mg.statistics();
}

}  // namespace qmp_test

#endif  // QMP_TEST_SUPPORT_H
