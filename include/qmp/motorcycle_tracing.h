/// \file motorcycle_tracing.h
/// \ingroup PkgQmpTracing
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
/// Seeding: one particle on each non-border edge of every extraordinary vertex (interior vertex of
/// valence != 4, border vertex of valence >= 4), the vertex counted as traced from the start
/// (`internal::place_extraordinary_seeds()`). Head-on meetings inside an edge between particles
/// that entered it at the same time go to the seed first in lexicographic order of points
/// (`internal::Seed_order`), so that the choice does not depend on the numbering.
///
/// The public types of tracing (`Path_kind`, `Path_end`, `Constant_speed`) are in partition_types.h;
/// the engine is `internal::Tracing_engine` (internal/Tracing_engine.h), run by
/// `Motorcycle_graph::add_extraordinary_seeds()` and `Motorcycle_graph::trace()`.
#ifndef QMP_MOTORCYCLE_TRACING_H
#define QMP_MOTORCYCLE_TRACING_H

#include <qmp/internal/Seeds.h>
#include <qmp/internal/Tracing_engine.h>
#include <qmp/partition_types.h>

#endif  // QMP_MOTORCYCLE_TRACING_H
