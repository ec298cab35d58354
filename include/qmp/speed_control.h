/// \file speed_control.h
/// \ingroup PkgQmpTracing
/// Speed control (paper, section 4.1): the same motorcycle tracing with variable speeds.
///
/// Particle i crosses its next edge e_i, of Euclidean length l_i, in time l_i / f_i. In the paper's
/// speed control f_i = theta(e_i), the dihedral angle of that edge, clamped below (0.01) so that a
/// flat edge takes a long but finite time: particles run fast along sharp edges and claim feature
/// curves before slower ones block them. The result is not canonical like the motorcycle graph's,
/// but depends on vertex and face order only through exactly equal arrival times, which the tracing
/// engine breaks as documented in `motorcycle_tracing.h` (simultaneous arrivals at a vertex follow
/// the motorcycle rules; head-on meetings inside an edge go to the particle that entered it first,
/// then to the lexicographically smaller seed point).
///
/// A speed policy for `Motorcycle_graph::trace()` is one of
///  - `Constant_speed` (motorcycle_tracing.h): one unit of integer time per edge, the motorcycle graph;
///  - `Dihedral_speed` (partition_types.h): the paper's speed control;
///  - `speed_from_map(m)`: a user speed per edge, read from a readable edge property map `m` with a
///    value type convertible to double (> 0); the time to cross an edge is its length over its speed.
#ifndef QMP_SPEED_CONTROL_H
#define QMP_SPEED_CONTROL_H

#include <qmp/internal/Speed_tables.h>
#include <qmp/motorcycle_tracing.h>

namespace qmp {

/// A speed per edge from a property map (see `speed_from_map()`).
template <typename EdgeSpeedMap>
struct Edge_speed_map {
  EdgeSpeedMap map;
};

/// Speed policy reading the speed of each edge from the readable edge property map `m`.
template <typename EdgeSpeedMap>
Edge_speed_map<EdgeSpeedMap> speed_from_map(EdgeSpeedMap m) {
  return Edge_speed_map<EdgeSpeedMap>{m};
}
}  // namespace qmp

#endif  // QMP_SPEED_CONTROL_H
