/// \file is_structured_partition.h
/// \ingroup PkgQmpCheck
/// The partition checker: is every patch an m x n grid disk, and are the paths valid? Its verdict
/// is a `Partition_check` (partition_types.h).
///
/// Every partition qmp returns passes this check, and the tests run it on every result. It is
/// independent of how the partition was made: it reads a face -> patch map and, optionally, the
/// paths as vertex sequences.
///
/// A partition is structured when every patch
///  - is connected, and a topological disk whose boundary does not touch itself,
///  - is an m x n grid of quads: no extraordinary vertex inside, exactly four corners, opposite
///    sides of equal length (checked by walking the grid row by row from a corner).
/// Paths, when given, must each be a straight chain of mesh edges (through regular interior
/// vertices, leaving each on the edge opposite the one it came in), no edge may be on two paths, and
/// the path edges must be exactly the interior edges between different patches: a path edge inside
/// a patch is a dangling path.
#ifndef QMP_IS_STRUCTURED_PARTITION_H
#define QMP_IS_STRUCTURED_PARTITION_H

#include <qmp/internal/Partition_checker.h>
#include <qmp/internal/Quad_topology.h>
#include <qmp/parameters.h>
#include <qmp/partition_types.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace qmp {

namespace internal {

template <typename FaceGraph, typename FacePatchMap, typename PathRange>
Partition_check check_structured_partition(const FaceGraph& g, FacePatchMap face_patch, const PathRange* paths) {
  using GT = boost::graph_traits<FaceGraph>;
  const auto vim = CGAL::get_initialized_vertex_index_map(g);
  const auto fim = CGAL::get_initialized_face_index_map(g);
  const auto him = CGAL::get_initialized_halfedge_index_map(g);
  std::vector<typename GT::halfedge_descriptor> halfedges;
  const Quad_topology m = build_quad_topology(g, vim, fim, him, halfedges);
  std::vector<long long> labels(num_faces(g));
  for (typename GT::face_descriptor f : faces(g)) labels[get(fim, f)] = static_cast<long long>(get(face_patch, f));
  if (paths == nullptr) return check_partition(m, labels, nullptr);
  std::vector<std::vector<int>> indexed;
  for (const auto& path : *paths) {
    indexed.emplace_back();
    for (const auto& v : path) indexed.back().push_back(static_cast<int>(get(vim, v)));
  }
  return check_partition(m, labels, &indexed);
}

}  // namespace internal

/// Checks that `face_patch` (a readable face property map with integer values) partitions `g`
/// into structured patches, and that `paths` (a range of ranges of vertex descriptors, such as the
/// `paths()` of a `Motorcycle_graph`) are straight chains of edges, disjoint, and exactly the
/// boundaries between patches. `g` must be a valid quad mesh (see `validate_quad_mesh()`).
template <typename FaceGraph, typename FacePatchMap, typename PathRange>
Partition_check check_structured_partition(const FaceGraph& g, FacePatchMap face_patch, const PathRange& paths) {
  return internal::check_structured_partition(g, face_patch, &paths);
}

/// Checks that `face_patch` partitions `g` into structured patches (the paths are not looked at).
template <typename FaceGraph, typename FacePatchMap>
Partition_check check_structured_partition(const FaceGraph& g, FacePatchMap face_patch) {
  using Vertex = typename boost::graph_traits<FaceGraph>::vertex_descriptor;
  return internal::check_structured_partition(g, face_patch,
                                              static_cast<const std::vector<std::vector<Vertex>>*>(nullptr));
}

/// `check_structured_partition(g, face_patch).valid`.
template <typename FaceGraph, typename FacePatchMap>
bool is_structured_partition(const FaceGraph& g, FacePatchMap face_patch) {
  return check_structured_partition(g, face_patch).valid;
}

}  // namespace qmp

#endif  // QMP_IS_STRUCTURED_PARTITION_H
