// The path cost F(W) and the global cost G_W (path_cost.h says what and why).
#ifndef QMP_INTERNAL_PATH_COST_H
#define QMP_INTERNAL_PATH_COST_H

#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/parameters.h>

#include <CGAL/Named_function_parameters.h>

#include <vector>

namespace qmp {
namespace internal {

/// F(W) = -C(W) + alpha D(W), with the parameters read from named parameters.
struct Path_cost {
  double alpha = defaults::alpha;      // weight of the flat edges
  double epsilon = defaults::epsilon;  // an edge with theta <= epsilon is flat

  template <typename NamedParameters>
  static Path_cost from(const NamedParameters& np) {
    using CGAL::parameters::choose_parameter;
    using CGAL::parameters::get_parameter;
    Path_cost c;
    c.alpha = choose_parameter(get_parameter(np, internal_np::alpha), c.alpha);
    c.epsilon = choose_parameter(get_parameter(np, internal_np::epsilon), c.epsilon);
    return c;
  }

  /// C(W) and D(W) of the edges added so far, in the order of the path. F of a path and F of a
  /// prefix of it extended edge by edge are then the same sums in the same order: the same values.
  struct Sums {
    double angle = 0;
    int flat = 0;
  };
  void add(Sums& s, double theta) const {
    s.angle += theta;
    s.flat += theta <= epsilon;
  }
  double value(const Sums& s) const { return -s.angle + alpha * s.flat; }

  /// F(W) of the path whose edge angles `angle(0)`, ..., `angle(n - 1)` gives.
  template <typename Angle>
  double of_edges(std::size_t n, const Angle& angle) const {
    Sums s;
    for (std::size_t k = 0; k < n; ++k) add(s, angle(k));
    return value(s);
  }

  /// Adds to `s` the edges `first` to `last - 1` of path `p` of `m`, with the dihedral angle of
  /// each edge in `theta` (by edge index).
  void add_edges(Sums& s, const Quad_topology& m, const Path_record& p, std::size_t first, std::size_t last,
                 const std::vector<double>& theta) const {
    for (std::size_t k = first; k < last; ++k)
      add(s, theta[Quad_topology::edge(m.halfedge(p.vertices[k], p.vertices[k + 1]))]);
  }

  /// F(W) of path `p` of `m`, and in `prefix` the sums of its first `split` edges (at most all).
  double with_prefix(const Quad_topology& m, const Path_record& p, std::size_t split, const std::vector<double>& theta,
                     Sums& prefix) const {
    Sums s;
    add_edges(s, m, p, 0, split, theta);
    prefix = s;
    add_edges(s, m, p, split, p.number_of_edges(), theta);
    return value(s);
  }

  /// F(W) of path `p` of `m`, with the dihedral angle of each edge in `theta` (by edge index).
  double operator()(const Quad_topology& m, const Path_record& p, const std::vector<double>& theta) const {
    Sums s;
    add_edges(s, m, p, 0, p.number_of_edges(), theta);
    return value(s);
  }

  /// G_W of `paths`.
  double operator()(const Quad_topology& m, const std::vector<Path_record>& paths,
                    const std::vector<double>& theta) const {
    double g = 0;
    for (const Path_record& p : paths) g += (*this)(m, p, theta);
    return g;
  }
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_PATH_COST_H
