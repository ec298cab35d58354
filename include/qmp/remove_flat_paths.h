/// \file remove_flat_paths.h
/// Flat path removal (paper, section 5, "Removal of Flat Paths"), with the boundary smoothness
/// criterion.
///
/// Paths whose cost F(W) exceeds eta (default 0: paths that are mostly flat) are removed, the
/// costliest first. A removal is the PF operation at the first vertex after the path's feature-curve
/// part (the whole path for an ordinary one): the path loses its edges, and the paths that had
/// stopped on it are resumed by motorcycle tracing, so that none is left dangling. The removal is
/// refused, before it is applied, by the boundary smoothness criterion (default on, P = 25 degrees)
/// if at the first or at the last edge of the removed part the two boundary edges beside it, which
/// become one side of the merged patch, meet at an angle above P (a kink: geometry of the mesh
/// alone, so it is tested first). Applied, it is undone if
///  - G_W is then higher than before;
///  - a region next to the change is no longer an m x n grid disk. This covers the paper's rule
///    that no two consecutive edges at an extraordinary vertex be removed: that would leave three
///    faces of one patch around it, a concave corner.
/// Every path is tried once, in order of decreasing cost at the time it is tried. Feature-curve
/// edges are never removed, nor cut paths (they keep regions disks).
///
/// The remover is `internal::Flat_path_remover` (internal/Flat_path_remover.h), which applies and
/// undoes its removals with path flipping's PF operation; `Motorcycle_graph::remove_flat_paths()`
/// runs it. The kink test of the smoothness criterion is `internal::boundary_kink()` below.
#ifndef QMP_REMOVE_FLAT_PATHS_H
#define QMP_REMOVE_FLAT_PATHS_H

#include <qmp/dihedral_angles.h>
#include <qmp/internal/Quad_topology.h>
#include <qmp/parameters.h>
#include <qmp/path_cost.h>

#include <CGAL/Named_function_parameters.h>

#include <boost/math/constants/constants.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace qmp {

struct Removal_statistics {
  std::size_t removed = 0;             ///< paths removed
  std::size_t tried = 0;               ///< removals applied and measured
  std::size_t rejected_cost = 0;       ///< undone because G_W rose
  std::size_t rejected_kink = 0;       ///< undone by the smoothness criterion
  std::size_t rejected_structure = 0;  ///< undone because a region was no longer a grid disk
  double cost_before = 0, cost_after = 0;
};

namespace internal {

/// The parameters of flat path removal, read from named parameters.
struct Removal_parameters {
  Path_cost cost;
  double eta = 0;                                                         // remove paths with F(W) > eta
  bool smoothness = true;                                                 // the boundary smoothness criterion
  double smooth_angle = 25 * boost::math::constants::pi<double>() / 180;  // P, radians

  template <typename NamedParameters>
  static Removal_parameters from(const NamedParameters& np) {
    using CGAL::parameters::choose_parameter;
    using CGAL::parameters::get_parameter;
    Removal_parameters p;
    p.cost = Path_cost::from(np);
    p.eta = choose_parameter(get_parameter(np, internal_np::eta), p.eta);
    p.smoothness = choose_parameter(get_parameter(np, internal_np::smoothness), p.smoothness);
    p.smooth_angle = choose_parameter(get_parameter(np, internal_np::smooth_angle), p.smooth_angle);
    if (!(p.smooth_angle >= 0 && p.smooth_angle <= boost::math::constants::pi<double>()))
      throw std::invalid_argument("qmp: smooth_angle must be in [0, pi] radians, not " +
                                  std::to_string(p.smooth_angle));
    return p;
  }
};

/// The kink test of the smoothness criterion: whether the two edges beside the outgoing halfedge
/// `h` of `v` (the ones before and after it around `v`), which become one side of the merged patch
/// when `h`'s path is removed, meet at an angle above `smooth_angle`. `points[v]` is the point of
/// vertex v.
template <typename GeomTraits, typename VertexPoints>
bool boundary_kink(const Quad_topology& m, const VertexPoints& points, int v, int h, double smooth_angle,
                   const GeomTraits& traits) {
  int before = h;
  while (m.next_around_source(before) != h) before = m.next_around_source(before);
  const int after = m.next_around_source(h);
  auto vector = traits.construct_vector_3_object();
  const auto d1 = vector(points[m.target[before]], points[v]);
  const auto d2 = vector(points[v], points[m.target[after]]);
  return dihedral_angle_exceeds(d1, d2, smooth_angle, traits);
}

}  // namespace internal
}  // namespace qmp

#include <qmp/internal/Flat_path_remover.h>

#endif  // QMP_REMOVE_FLAT_PATHS_H
