/// \file dihedral_angles.h
/// \ingroup PkgQmpDihedral
/// Unsigned dihedral angles of the edges of a quad mesh (paper, section 3.4).
///
/// theta(e), in [0, pi], is the angle between the normals of the two faces of e: 0 where the surface
/// is flat across e, pi where it folds back. Border edges get 0. The normal of a quad is the cross
/// product of its diagonals: twice its vector area, well defined for non-planar quads (where the
/// normal of one corner triangle, as `CGAL::approximate_dihedral_angle` uses, depends on the corner).
///
/// Degenerate faces are decided explicitly, not by the sign of a rounded zero: a face whose vector
/// area is zero (all four vertices at one point, two opposite vertices at one point, a quad folded
/// onto a line, a "bow tie" whose diagonals are parallel) has no normal, and its edges get theta = 0:
/// they are neither feature edges nor fast edges for speed control, and a path along them costs
/// what a path along flat edges costs. Each diagonal is scaled by a power of two (exactly) before
/// the cross product, so that quads of any size, 1e-300 or 1e300, get the same normal as the same
/// quad at unit size: without it the cross product of tiny quads underflows to zero and that of
/// huge ones overflows.
///
/// The angle is evaluated as atan2(|n1 x n2|, n1 . n2), accurate near 0 and pi where acos is not.
/// These values feed speeds and costs (doubles); decisions that compare an angle with a threshold
/// (feature edges, the smoothness criterion) use `dihedral_angle_exceeds()`, which compares squared
/// cosines without square roots. `compute_dihedral_angles()` writes the same values that the stages
/// of `Motorcycle_graph` use.
#ifndef QMP_DIHEDRAL_ANGLES_H
#define QMP_DIHEDRAL_ANGLES_H

#include <qmp/internal/Dihedral_angles.h>
#include <qmp/parameters.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <cmath>

namespace qmp {

/// Whether the angle between the (non-null) vectors `n1` and `n2` exceeds `bound` (radians, in
/// [0, pi]), decided on the sign and the square of the cosine, without square root or arccosine.
template <typename GeomTraits>
bool dihedral_angle_exceeds(const typename GeomTraits::Vector_3& n1, const typename GeomTraits::Vector_3& n2,
                            double bound, const GeomTraits& traits) {
  return internal::angle_cosine_below(n1, n2, std::cos(bound), traits);
}

/// Writes into `theta` (a writable edge property map with value type convertible from double) the
/// unsigned dihedral angle of every edge of `g`, in radians: the values the stages of
/// `Motorcycle_graph` use (see the top of this file for border edges and degenerate faces).
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map} the points of `g` (default: `get(CGAL::vertex_point, g)`) \cgalParamNEnd
///   \cgalParamNBegin{geom_traits} a model of `Kernel` (default: deduced from the point type) \cgalParamNEnd
/// \cgalNamedParamsEnd
template <typename FaceGraph, typename EdgeAngleMap, typename NamedParameters = parameters::Default_named_parameters>
void compute_dihedral_angles(const FaceGraph& g, EdgeAngleMap theta,
                             const NamedParameters& np = parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using GT = boost::graph_traits<FaceGraph>;
  using Traits = typename CGAL::GetGeomTraits<FaceGraph, NamedParameters>::type;
  const Traits traits = choose_parameter<Traits>(get_parameter(np, CGAL::internal_np::geom_traits));
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  auto normal = [&](typename GT::face_descriptor f) {
    const typename GT::halfedge_descriptor h = halfedge(f, g);
    return internal::quad_normal(get(vpm, source(h, g)), get(vpm, target(h, g)), get(vpm, target(next(h, g), g)),
                                 get(vpm, target(next(next(h, g), g), g)), traits);
  };
  for (typename GT::edge_descriptor e : edges(g)) {
    const typename GT::halfedge_descriptor h = halfedge(e, g);
    put(theta, e,
        is_border_edge(h, g) ? 0.
                             : internal::angle_between(normal(face(h, g)), normal(face(opposite(h, g), g)), traits));
  }
}

}  // namespace qmp

#endif  // QMP_DIHEDRAL_ANGLES_H
