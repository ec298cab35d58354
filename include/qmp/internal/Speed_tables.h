// The crossing times of speed control and of user speeds, and the speed policy that reads them
// (speed_control.h says what and why).
#ifndef QMP_INTERNAL_SPEED_TABLES_H
#define QMP_INTERNAL_SPEED_TABLES_H

#include <qmp/internal/Quad_topology.h>
#include <qmp/partition_types.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace qmp {
namespace internal {

/// Engine speed policy from a table of crossing times per edge (seconds-like doubles). The table
/// is owned by the caller (`Motorcycle_graph` keeps the one of its last trace).
struct Time_table_speed {
  using Time = double;
  const std::vector<double>* time;
  Time travel_time(int h) const { return (*time)[h >> 1]; }
};

/// The Euclidean length of every edge of `m`, by edge index; `points[v]` is the point of vertex v.
/// Computed on the edge vector scaled by a power of two (exact), so that it neither underflows nor
/// overflows at any scale.
template <typename VertexPoints>
std::vector<double> edge_lengths(const Quad_topology& m, const VertexPoints& points) {
  std::vector<double> length(m.number_of_edges());
  for (int e = 0; e < m.number_of_edges(); ++e) {
    const auto& p = points[m.target[2 * e + 1]];
    const auto& q = points[m.target[2 * e]];
    double d[3] = {CGAL::to_double(q.x()) - CGAL::to_double(p.x()), CGAL::to_double(q.y()) - CGAL::to_double(p.y()),
                   CGAL::to_double(q.z()) - CGAL::to_double(p.z())};
    const double largest = std::max({std::fabs(d[0]), std::fabs(d[1]), std::fabs(d[2])});
    if (!(largest > 0) || !std::isfinite(largest)) {
      length[e] = largest > 0 ? largest : 0.;
      continue;
    }
    const int k = std::ilogb(largest);
    for (double& c : d) c = std::ldexp(c, -k);
    length[e] = std::ldexp(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), k);
  }
  return length;
}

/// The crossing time of every edge under the paper's speed control: length / max(theta, min_speed).
/// The lengths are taken by value and turned into the times in place: the two arrays are never
/// held at once (a caller done with its lengths moves them in).
inline std::vector<double> dihedral_travel_times(std::vector<double> length, const std::vector<double>& theta,
                                                 const Dihedral_speed& speed) {
  if (!(speed.min_speed > 0)) throw std::invalid_argument("qmp: the minimum speed of speed control must be positive");
  for (std::size_t e = 0; e < length.size(); ++e) length[e] = length[e] / std::max(theta[e], speed.min_speed);
  return length;
}

/// The crossing time of every edge under a user speed: length / speed(e); `speed(e)` for the edge
/// index e. The lengths are turned into the times in place, as by `dihedral_travel_times()`.
/// \throws std::invalid_argument if a speed is not positive.
template <typename Speed>
std::vector<double> mapped_travel_times(std::vector<double> length, const Speed& speed) {
  for (std::size_t e = 0; e < length.size(); ++e) {
    const double f = speed(static_cast<int>(e));
    if (!(f > 0)) throw std::invalid_argument("qmp: the speed of every edge must be positive");
    length[e] = length[e] / f;
  }
  return length;
}

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_SPEED_TABLES_H
