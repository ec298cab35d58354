/// \file path_cost.h
/// The cost of a path and of a set of paths (paper, section 3.4).
///
/// For a path W with edges e_j: C(W) = sum of theta(e_j), the dihedral angles along it; D(W) = the
/// number of its edges with theta <= epsilon (flat edges); F(W) = -C(W) + alpha D(W). Low cost means
/// a path along sharp edges; alpha > 0 penalises long flat paths. The global cost is
/// G_W = sum over the paths of F(W). Path flipping lowers G_W; flat path removal removes the paths
/// of high F(W). Both, and `Motorcycle_graph::path_cost()` / `cost()`, evaluate `internal::Path_cost`
/// below, which `path_cost()` also is.
#ifndef QMP_PATH_COST_H
#define QMP_PATH_COST_H

#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/parameters.h>

#include <CGAL/Named_function_parameters.h>

#include <vector>

namespace qmp {
namespace internal {

/// F(W) = -C(W) + alpha D(W), with the parameters read from named parameters.
struct Path_cost {
  double alpha = 0.4;    // weight of the flat edges (the paper uses 0.4 for every model)
  double epsilon = 1.0;  // an edge with theta <= epsilon is flat (1.0 for CAD models, 0.2 for smooth ones)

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

/// F(W) of a path whose edges have the dihedral angles `[first, last)` (radians).
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{alpha} the weight of flat edges, `double`, default 0.4 \cgalParamNEnd
///   \cgalParamNBegin{epsilon} an edge with theta <= epsilon is flat, `double` (radians), default 1.0 \cgalParamNEnd
/// \cgalNamedParamsEnd
template <typename AngleIterator, typename NamedParameters = parameters::Default_named_parameters>
double path_cost(AngleIterator first, AngleIterator last, const NamedParameters& np = parameters::default_values()) {
  const std::vector<double> angles(first, last);
  return internal::Path_cost::from(np).of_edges(angles.size(), [&](std::size_t k) { return angles[k]; });
}

}  // namespace qmp

#endif  // QMP_PATH_COST_H
