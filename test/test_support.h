// Shared helpers of the test suite: mesh types, loading, and running the checker on every result.
#ifndef QMP_TEST_SUPPORT_H
#define QMP_TEST_SUPPORT_H

#include "test_paths.h"

#include <qmp/Motorcycle_graph.h>
#include <qmp/is_structured_partition.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <gtest/gtest.h>
#include <boost/property_map/function_property_map.hpp>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace qmp_test {

/// The contents of the file `p` ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A scratch folder of this test process, `name` distinguishing the suites.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("qmp_" + name + "_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

/// What a command printed and its exit status (-1 if it did not exit).
struct Command_run {
  int status;
  std::string out, err;
};

/// Runs `command` through the shell, its outputs captured in files of `scratch`.
inline Command_run run_command(const std::string& command, const std::filesystem::path& scratch) {
  const std::string line = command + " >" + (scratch / "stdout").string() + " 2>" + (scratch / "stderr").string();
  const int raw = std::system(line.c_str());
  return Command_run{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(scratch / "stdout"), slurp(scratch / "stderr")};
}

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

/// A planar quad mesh (z = 0, normal +z) made of unit cells (given by their integer lower-left
/// corners), each split into k x k quads. Cells must meet along edges, not at corners only.
inline void make_planar_cells(Mesh& mesh, const std::vector<std::array<int, 2>>& cells, int k) {
  std::map<std::array<int, 2>, Mesh::Vertex_index> index;
  mesh.clear();
  auto vertex = [&](int x, int y) {
    auto it = index.find({x, y});
    if (it != index.end()) return it->second;
    const Mesh::Vertex_index v = mesh.add_vertex(Point(double(x) / k, double(y) / k, 0));
    index.emplace(std::array<int, 2>{x, y}, v);
    return v;
  };
  std::vector<std::array<Mesh::Vertex_index, 4>> quads;
  for (const auto& c : cells)
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        const int x = c[0] * k + i, y = c[1] * k + j;
        quads.push_back({vertex(x, y), vertex(x + 1, y), vertex(x + 1, y + 1), vertex(x, y + 1)});
      }
  for (const auto& q : quads) {
    const Mesh::Face_index f = mesh.add_face(q[0], q[1], q[2], q[3]);
    if (f == Mesh::null_face()) throw std::logic_error("make_planar_cells: non-manifold cells");
  }
}

/// The set of traced edges, as pairs of points: what canonicity compares.
template <typename MG>
std::set<std::pair<Point, Point>> traced_edges(const MG& mg) {
  std::set<std::pair<Point, Point>> result;
  for (const auto& p : mg.tracing_state().paths)
    for (std::size_t k = 1; k < p.vertices.size(); ++k) {
      Point a = mg.point(p.vertices[k - 1]), b = mg.point(p.vertices[k]);
      if (b < a) std::swap(a, b);
      result.emplace(a, b);
    }
  return result;
}

}  // namespace qmp_test

#endif  // QMP_TEST_SUPPORT_H
