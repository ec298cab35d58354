/// \file dihedral_angles.h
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

#include <qmp/internal/Quad_topology.h>
#include <qmp/parameters.h>

#include <CGAL/Origin.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace qmp {

namespace internal {

// `dihedral_angle_exceeds()` with the cosine of its bound given: the loops over every edge take the
// cosine once.
template <typename GeomTraits>
bool angle_cosine_below(const typename GeomTraits::Vector_3& n1, const typename GeomTraits::Vector_3& n2,
                        double cos_bound, const GeomTraits& traits) {
  using FT = typename GeomTraits::FT;
  const FT dot = traits.compute_scalar_product_3_object()(n1, n2);
  const FT sq = traits.compute_squared_length_3_object()(n1) * traits.compute_squared_length_3_object()(n2);
  const double c = cos_bound;
  // angle > bound  <=>  cos(angle) < c  <=>  dot < c |n1||n2|
  if (c >= 0) return dot < 0 || CGAL::compare(dot * dot, FT(c * c) * sq) == CGAL::SMALLER;
  return dot < 0 && CGAL::compare(dot * dot, FT(c * c) * sq) == CGAL::LARGER;
}

}  // namespace internal

/// Whether the angle between the (non-null) vectors `n1` and `n2` exceeds `bound` (radians, in
/// [0, pi]), decided on the sign and the square of the cosine, without square root or arccosine.
template <typename GeomTraits>
bool dihedral_angle_exceeds(const typename GeomTraits::Vector_3& n1, const typename GeomTraits::Vector_3& n2,
                            double bound, const GeomTraits& traits) {
  return internal::angle_cosine_below(n1, n2, std::cos(bound), traits);
}

namespace internal {

/// 2^k, for k in the exponent range of normal doubles read from the bits (what `std::ldexp(1.0, k)`
/// gives, without its call: the normals of a million quads take four of them each).
inline double power_of_two(int k) {
  if (k < -1022 || k > 1023) return std::ldexp(1.0, k);
  const std::uint64_t bits = static_cast<std::uint64_t>(k + 1023) << 52;
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

/// `std::ilogb(x)` for a finite x > 0, from the bits when x is normal.
inline int binary_exponent(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  return biased != 0 ? biased - 1023 : std::ilogb(x);
}

/// `v` times a power of two that brings its largest coordinate into [1, 2) (exact); `v` itself if
/// it is null or not finite.
template <typename GeomTraits>
typename GeomTraits::Vector_3 scaled_to_unit_size(const typename GeomTraits::Vector_3& v, const GeomTraits& traits) {
  const double largest = std::max(
      {std::fabs(CGAL::to_double(v.x())), std::fabs(CGAL::to_double(v.y())), std::fabs(CGAL::to_double(v.z()))});
  if (!(largest > 0) || !std::isfinite(largest)) return v;
  const int exponent = binary_exponent(largest);
  // two half steps: 2^-exponent alone overflows for subnormal coordinates
  const double half = power_of_two(-(exponent / 2)), rest = power_of_two(-(exponent - exponent / 2));
  auto scale = traits.construct_scaled_vector_3_object();
  return scale(scale(v, typename GeomTraits::FT(half)), typename GeomTraits::FT(rest));
}

/// The normal of the quad (p0, p1, p2, p3): the cross product of its diagonals, each scaled to unit
/// size first (see the top of this file). Null exactly when the quad has zero vector area.
template <typename GeomTraits>
typename GeomTraits::Vector_3 quad_normal(const typename GeomTraits::Point_3& p0,
                                          const typename GeomTraits::Point_3& p1,
                                          const typename GeomTraits::Point_3& p2,
                                          const typename GeomTraits::Point_3& p3, const GeomTraits& traits) {
  auto vector = traits.construct_vector_3_object();
  return traits.construct_cross_product_vector_3_object()(scaled_to_unit_size(vector(p0, p2), traits),
                                                          scaled_to_unit_size(vector(p1, p3), traits));
}

/// The normal of face `f` of `m`, whose vertex points are `points[v]` (by vertex index: a vector of
/// points, or an accessor that reads them from the mesh, as `Motorcycle_graph` passes).
template <typename GeomTraits, typename VertexPoints>
typename GeomTraits::Vector_3 face_normal(const Quad_topology& m, const VertexPoints& points, int f,
                                          const GeomTraits& traits) {
  const int h = m.face_halfedge[f];
  return quad_normal(points[m.source(h)], points[m.target[h]], points[m.target[m.next[h]]],
                     points[m.target[m.next[m.next[h]]]], traits);
}

template <typename GeomTraits>
bool is_null(const typename GeomTraits::Vector_3& n) {
  return n == typename GeomTraits::Vector_3(CGAL::NULL_VECTOR);
}

/// The angle between two face normals in [0, pi]; 0 if either is null (a face without normal).
template <typename GeomTraits>
double angle_between(const typename GeomTraits::Vector_3& n1, const typename GeomTraits::Vector_3& n2,
                     const GeomTraits& traits) {
  if (is_null<GeomTraits>(n1) || is_null<GeomTraits>(n2)) return 0.;
  const double cross = std::sqrt(CGAL::to_double(
      traits.compute_squared_length_3_object()(traits.construct_cross_product_vector_3_object()(n1, n2))));
  const double dot = CGAL::to_double(traits.compute_scalar_product_3_object()(n1, n2));
  return std::atan2(cross, dot);  // cross >= 0 and not both zero: the normals are not null
}

/// theta of edge `e` of `m`.
template <typename GeomTraits, typename VertexPoints>
double dihedral_angle(const Quad_topology& m, const VertexPoints& points, int e, const GeomTraits& traits) {
  if (m.is_border_edge(e)) return 0.;
  return angle_between(face_normal(m, points, m.face[2 * e], traits), face_normal(m, points, m.face[2 * e + 1], traits),
                       traits);
}

/// The normal of every face of `m` (`face_normal()`), by face index: computed once per face, where
/// a loop over the edges would compute each twice.
template <typename GeomTraits, typename VertexPoints>
std::vector<typename GeomTraits::Vector_3> face_normals(const Quad_topology& m, const VertexPoints& points,
                                                        const GeomTraits& traits) {
  std::vector<typename GeomTraits::Vector_3> normals;
  normals.reserve(static_cast<std::size_t>(m.number_of_faces()));
  for (int f = 0; f < m.number_of_faces(); ++f) normals.push_back(face_normal(m, points, f, traits));
  return normals;
}

/// theta of every edge of `m`, by edge index: `dihedral_angle()` of each, from the normals of
/// `face_normals()`.
template <typename GeomTraits>
std::vector<double> dihedral_angles(const Quad_topology& m, const std::vector<typename GeomTraits::Vector_3>& normals,
                                    const GeomTraits& traits) {
  std::vector<double> theta(m.number_of_edges());
  for (int e = 0; e < m.number_of_edges(); ++e)
    theta[e] = m.is_border_edge(e) ? 0. : angle_between(normals[m.face[2 * e]], normals[m.face[2 * e + 1]], traits);
  return theta;
}
template <typename GeomTraits>
std::vector<double> dihedral_angles(const Quad_topology& m, const std::vector<typename GeomTraits::Point_3>& points,
                                    const GeomTraits& traits) {
  return dihedral_angles(m, face_normals(m, points, traits), traits);
}

/// Whether edge `e` of `m` is a feature edge, theta(e) > `rho`, decided with
/// `dihedral_angle_exceeds()`. Border edges and edges of faces without normal are not.
template <typename GeomTraits, typename VertexPoints>
bool is_sharp_edge(const Quad_topology& m, const VertexPoints& points, int e, double rho, const GeomTraits& traits) {
  if (m.is_border_edge(e)) return false;
  const auto n1 = face_normal(m, points, m.face[2 * e], traits), n2 = face_normal(m, points, m.face[2 * e + 1], traits);
  if (is_null<GeomTraits>(n1) || is_null<GeomTraits>(n2)) return false;
  return dihedral_angle_exceeds(n1, n2, rho, traits);
}

/// `is_sharp_edge()` of every edge of `m` (1 for a feature edge), by edge index, from the normals
/// of `face_normals()`.
template <typename GeomTraits>
std::vector<char> sharp_edges(const Quad_topology& m, const std::vector<typename GeomTraits::Vector_3>& normals,
                              double rho, const GeomTraits& traits) {
  std::vector<char> sharp(m.number_of_edges(), 0);
  const double cos_rho = std::cos(rho);
  for (int e = 0; e < m.number_of_edges(); ++e) {
    if (m.is_border_edge(e)) continue;
    const auto &n1 = normals[m.face[2 * e]], &n2 = normals[m.face[2 * e + 1]];
    if (is_null<GeomTraits>(n1) || is_null<GeomTraits>(n2)) continue;
    sharp[e] = angle_cosine_below(n1, n2, cos_rho, traits) ? 1 : 0;
  }
  return sharp;
}

}  // namespace internal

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
