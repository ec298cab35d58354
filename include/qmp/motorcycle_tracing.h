/// \file motorcycle_tracing.h
/// Motorcycle tracing: particles moving straight along the edges of a quad mesh (paper, section
/// 3.1 and 3.3; Eppstein, Goodrich, Kim, Tamstorf, "Motorcycle graphs: canonical quad mesh
/// partitioning", SGP 2008).
///
/// One engine, driven by an event queue, traces every variant: the time a particle takes to cross an
/// edge comes from a speed policy. `Constant_speed` crosses every edge in one unit of integer time
/// and gives the canonical motorcycle graph; the speed-controlled variant of the paper is the same
/// engine with another policy. The queue is a `boost::heap::d_ary_heap`; under `Constant_speed`,
/// where every particle that goes on arrives one step later, the events of each time step are
/// gathered in one array and sorted, and the launches sorted once, which takes them in the heap's
/// order at a fraction of its cost.
///
/// Rules, for a particle arriving at vertex v at time T along edge e:
///  - if a particle left v along e before and is still on e (they meet inside e), both stop; e joins
///    the path of the one that entered it first (ties: `Seed_order`), the other path ends before e;
///  - otherwise e joins the particle's path, and the particle stops if v is on the border, or was
///    traced before (extraordinary vertices and path vertices, the particle's own included);
///  - particles reaching an untraced vertex at the same time: two from opposite directions both
///    stop; two from perpendicular directions follow the right-hand rule (below); three or more
///    all stop;
///  - a particle alone at an untraced interior vertex of valence 4 goes on along the straight edge.
/// Right-hand rule, exact on the mesh orientation: of the two incoming edges, let f be the face that
/// contains both, with its vertices in its own counter-clockwise order (..., x, v, y, ...). The
/// particle coming from x goes on, the one coming from y stops.
///
/// Events at the same time and vertex are processed together, which makes the result independent of
/// the order of vertices, faces and seeds (the queue breaks time ties by vertex index, but groups at
/// different vertices do not interact at equal times).
///
/// This header holds the public types of tracing; the engine is `internal::Tracing_engine`
/// (internal/Tracing_engine.h), run by the stages of `Motorcycle_graph`.
#ifndef QMP_MOTORCYCLE_TRACING_H
#define QMP_MOTORCYCLE_TRACING_H

#include <cstdint>

namespace qmp {

/// What a path traces: the motorcycle graph proper (from an extraordinary vertex), a feature curve
/// of one of the paper's types (section 4.3) with the tracing that continues it, or a cut added to
/// make every patch a disk.
enum class Path_kind { extraordinary, cut, feature_type1, feature_type2, feature_type3, feature_closed };

/// How a path ended.
enum class Path_end {
  running,       ///< not traced yet
  boundary,      ///< reached the border of the mesh
  t_junction,    ///< reached a vertex already on a path (its own included)
  collision,     ///< met another particle head-on (inside an edge or at a vertex), or three or more met
  extraordinary  ///< reached an extraordinary vertex
};

inline const char* to_string(Path_kind k) {
  switch (k) {
    case Path_kind::extraordinary:
      return "extraordinary";
    case Path_kind::cut:
      return "cut";
    case Path_kind::feature_type1:
      return "feature_type1";
    case Path_kind::feature_type2:
      return "feature_type2";
    case Path_kind::feature_type3:
      return "feature_type3";
    case Path_kind::feature_closed:
      return "feature_closed";
  }
  return "?";
}

inline const char* to_string(Path_end e) {
  switch (e) {
    case Path_end::running:
      return "running";
    case Path_end::boundary:
      return "boundary";
    case Path_end::t_junction:
      return "t_junction";
    case Path_end::collision:
      return "collision";
    case Path_end::extraordinary:
      return "extraordinary";
  }
  return "?";
}

/// Speed policy of the motorcycle graph: every edge takes one unit of exact integer time.
/// A speed policy provides `Time` (an ordered arithmetic type) and `Time travel_time(int h) const`,
/// the time to cross halfedge `h` of the mesh's `internal::Quad_topology` numbering, >= 0.
struct Constant_speed {
  using Time = std::int64_t;
  Time travel_time(int /*halfedge*/) const { return 1; }
};

}  // namespace qmp

#endif  // QMP_MOTORCYCLE_TRACING_H
