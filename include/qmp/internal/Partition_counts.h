// What the results of a partition are counted and checked with: the patches of the current paths
// (flooded or counted on their loops, kept until the paths change), the junctions, the patches of
// a snapshot of paths and the check of the current partition.
#ifndef QMP_INTERNAL_PARTITION_COUNTS_H
#define QMP_INTERNAL_PARTITION_COUNTS_H

#include <qmp/internal/Partition_checker.h>
#include <qmp/internal/Patch_grid.h>
#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Region_cutter.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/partition_types.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace qmp {
namespace internal {

/// The patches of the current paths, flooded or counted once per change of the paths and kept:
/// `invalidate()` when the paths change.
class Patch_cache {
 public:
  void invalidate() { labels_valid_ = count_valid_ = false; }

  /// The patch of each face, flooded with the border and the path edges as separators.
  const std::vector<int>& labels(const Quad_topology& m, const Tracing_state& state) const {
    if (!labels_valid_) {
      count_ = static_cast<std::size_t>(label_regions(
          m, [&](int e) { return m.is_border_edge(e) || state.edge_path[e] != -1; }, labels_));
      labels_valid_ = count_valid_ = true;
    }
    return labels_;
  }

  /// The number of patches: from the labels when they are flooded already, else counted on the
  /// boundary loops of the paths (`count_regions()`), which visits the faces of the regions that may
  /// not be grid disks only; a flood of the whole mesh when the loops cannot tell.
  std::size_t count(const Quad_topology& m, const Tracing_state& state) const {
    if (!count_valid_) {
      const int n = count_regions(m, state);
      if (n >= 0) {
        count_ = static_cast<std::size_t>(n);
        count_valid_ = true;
      } else {
        labels(m, state);
      }
    }
    return count_;
  }

 private:
  mutable std::vector<int> labels_;  // valid while labels_valid_
  mutable std::size_t count_ = 0;    // valid while count_valid_
  mutable bool labels_valid_ = false, count_valid_ = false;
};

/// Adds to `s` the T-junctions and + junctions of the paths of `state`, and the paths, cut paths
/// and traced edges. A junction has three or four path edges, so it is an end of a path edge: the
/// path steps are walked instead of the mesh's vertices. Each vertex is counted at its smallest path
/// edge, which is a step of one path only (an edge is on at most one path).
inline void count_paths_and_junctions(const Quad_topology& m, const Tracing_state& state, Partition_statistics& s) {
  s.paths = state.paths.size();
  for (const Path_record& p : state.paths) {
    if (p.kind == Path_kind::cut) ++s.cut_paths;
    s.traced_edges += p.number_of_edges();
  }
  for (const Path_record& p : state.paths)
    for (std::size_t k = 1; k < p.vertices.size(); ++k)
      for (const int v : {p.vertices[k - 1], p.vertices[k]}) {
        if (!m.is_regular_interior(v)) continue;
        int traced = 0, smallest = m.number_of_edges(), h = m.out[v];
        for (int i = 0; i < 4; ++i, h = m.next_around_source(h))
          if (state.edge_path[h >> 1] != -1) {
            ++traced;
            smallest = std::min(smallest, h >> 1);
          }
        if (traced < 3 || smallest != (m.halfedge(p.vertices[k - 1], p.vertices[k]) >> 1)) continue;
        if (traced == 3) ++s.t_junctions;
        if (traced == 4) ++s.plus_junctions;
      }
}

/// The patch of each face of `m` for the paths `paths` (vertex indices, as a snapshot holds them),
/// flooded with their edges as separators.
inline std::vector<int> patch_labels_of(const Quad_topology& m, const std::vector<Path_snapshot>& paths) {
  std::vector<char> on_path(m.number_of_edges(), 0);
  for (const Path_snapshot& p : paths)
    for (std::size_t k = 1; k < p.vertices.size(); ++k)
      on_path[Quad_topology::edge(m.halfedge(static_cast<int>(p.vertices[k - 1]), static_cast<int>(p.vertices[k])))] =
          1;
  std::vector<int> label;
  label_regions(
      m, [&](int e) { return on_path[e] != 0; }, label);
  return label;
}

/// `check_partition()` of the patches `face_patch` with the paths of `state`.
inline Partition_check check_with_paths(const Quad_topology& m, const std::vector<int>& face_patch,
                                        const Tracing_state& state) {
  std::vector<std::vector<int>> paths;
  paths.reserve(state.paths.size());
  for (const Path_record& p : state.paths) paths.push_back(p.vertices);
  return check_partition(m, face_patch, &paths);
}

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_PARTITION_COUNTS_H
