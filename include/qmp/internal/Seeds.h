// The seeds of the motorcycle graph and the order of seeds that breaks head-on ties
// (motorcycle_tracing.h says what and why).
#ifndef QMP_INTERNAL_SEEDS_H
#define QMP_INTERNAL_SEEDS_H

#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/partition_types.h>

#include <CGAL/enum.h>

#include <cstddef>
#include <vector>

namespace qmp {
namespace internal {

/// Places one particle on each non-border edge of every extraordinary vertex of `m` into
/// `pending`, the vertex traced at time 0. Returns the number of particles placed.
inline std::size_t place_extraordinary_seeds(const Quad_topology& m, Tracing_state& state,
                                             std::vector<Pending_particle>& pending) {
  std::size_t placed = 0;
  for (int v = 0; v < m.number_of_vertices(); ++v) {
    if (!m.is_extraordinary(v)) continue;
    state.set_vertex_time(v, 0.);
    int h = m.out[v];
    for (int k = 0; k < m.valence[v]; ++k, h = m.next_around_source(h)) {
      if (m.is_border_edge(h >> 1)) continue;
      const int p = state.new_path(v, Path_kind::extraordinary, 0.);
      pending.push_back({p, h});
      ++placed;
    }
  }
  return placed;
}

/// Which of two particles meeting head-on inside an edge, having entered it at the same time,
/// keeps the edge: the one whose seed comes first in lexicographic order of points (then of the
/// other end of the seed edge), so that the choice does not depend on the numbering. `points[v]`
/// is the point of vertex v.
template <typename VertexPoints, typename GeomTraits>
struct Seed_order {
  const Quad_topology* m;
  const Tracing_state* state;
  VertexPoints points;
  const GeomTraits* traits;

  bool operator()(int a, int b) const {
    const Path_record &pa = state->paths[a], &pb = state->paths[b];
    auto cmp = traits->compare_xyz_3_object();
    CGAL::Comparison_result c = cmp(points[pa.seed()], points[pb.seed()]);
    if (c == CGAL::EQUAL) c = cmp(points[m->target[pa.first_halfedge]], points[m->target[pb.first_halfedge]]);
    return c != CGAL::EQUAL ? c == CGAL::SMALLER : a < b;
  }
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_SEEDS_H
