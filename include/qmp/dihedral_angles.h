// Unsigned dihedral angles of the edges of a quad mesh (paper, section 3.4).
//
// theta(e), in [0, pi], is the angle between the normals of the two faces of e: 0 where the surface
// is flat across e, pi where it folds back. Border edges get 0. The normal of a quad is the cross
// product of its diagonals: twice its vector area, well defined for non-planar quads (where the
// normal of one corner triangle, as `CGAL::approximate_dihedral_angle` uses, depends on the corner).
// A face of zero area has no normal; its edges get 0 rather than NaN.
//
// The angle is evaluated as atan2(|n1 x n2|, n1 . n2), accurate near 0 and pi where acos is not.
// These values feed speeds and costs (doubles); decisions that compare an angle with a threshold
// use `dihedral_angle_exceeds()`, which compares squared cosines without square roots.
#ifndef QMP_DIHEDRAL_ANGLES_H
#define QMP_DIHEDRAL_ANGLES_H

#include <qmp/parameters.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <cmath>

namespace qmp {

/// The quad normal of `f`, unnormalised: the cross product of its diagonals. Null for a face of
/// zero vector area.
template <typename FaceGraph, typename VertexPointMap, typename GeomTraits>
typename GeomTraits::Vector_3 quad_normal(typename boost::graph_traits<FaceGraph>::face_descriptor f,
                                          const FaceGraph& g, VertexPointMap vpm, const GeomTraits& traits) {
  const auto h = halfedge(f, g);
  const auto& p0 = get(vpm, source(h, g));
  const auto& p1 = get(vpm, target(h, g));
  const auto& p2 = get(vpm, target(next(h, g), g));
  const auto& p3 = get(vpm, target(next(next(h, g), g), g));
  auto vector = traits.construct_vector_3_object();
  return traits.construct_cross_product_vector_3_object()(vector(p0, p2), vector(p1, p3));
}

/// Whether the angle between the (non-null) normals `n1` and `n2` exceeds `bound` (radians, in
/// [0, pi]), decided on the sign and the square of the cosine, without square root or arccosine.
template <typename GeomTraits>
bool dihedral_angle_exceeds(const typename GeomTraits::Vector_3& n1, const typename GeomTraits::Vector_3& n2,
                            double bound, const GeomTraits& traits) {
  using FT = typename GeomTraits::FT;
  const FT dot = traits.compute_scalar_product_3_object()(n1, n2);
  const FT sq = traits.compute_squared_length_3_object()(n1) * traits.compute_squared_length_3_object()(n2);
  const double c = std::cos(bound);
  // angle > bound  <=>  cos(angle) < c  <=>  dot < c |n1||n2|
  if (c >= 0) return dot < 0 || CGAL::compare(dot * dot, FT(c * c) * sq) == CGAL::SMALLER;
  return dot < 0 && CGAL::compare(dot * dot, FT(c * c) * sq) == CGAL::LARGER;
}

namespace internal {

/// The angle between two face normals in [0, pi]; 0 if either is null (a degenerate face).
template <typename GeomTraits>
double angle_between(const typename GeomTraits::Vector_3& n1, const typename GeomTraits::Vector_3& n2,
                     const GeomTraits& traits) {
  const double cross = std::sqrt(CGAL::to_double(
      traits.compute_squared_length_3_object()(traits.construct_cross_product_vector_3_object()(n1, n2))));
  const double dot = CGAL::to_double(traits.compute_scalar_product_3_object()(n1, n2));
  return std::atan2(cross, dot);  // atan2(0, 0) = 0: no NaN for a null normal
}

}  // namespace internal

/// Writes into `theta` (a writable edge property map with value type convertible from double) the
/// unsigned dihedral angle of every edge of `g`, in radians.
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
  for (typename GT::edge_descriptor e : edges(g)) {
    const typename GT::halfedge_descriptor h = halfedge(e, g);
    if (is_border_edge(h, g)) {
      put(theta, e, 0.);
      continue;
    }
    const auto n1 = quad_normal(face(h, g), g, vpm, traits);
    const auto n2 = quad_normal(face(opposite(h, g), g), g, vpm, traits);
    put(theta, e, internal::angle_between(n1, n2, traits));
  }
}

}  // namespace qmp

#endif  // QMP_DIHEDRAL_ANGLES_H
