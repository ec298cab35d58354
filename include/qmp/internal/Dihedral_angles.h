// The dihedral angles and the feature-edge predicate on the compact connectivity
// (dihedral_angles.h says what and why).
#ifndef QMP_INTERNAL_DIHEDRAL_ANGLES_H
#define QMP_INTERNAL_DIHEDRAL_ANGLES_H

#include <qmp/internal/Quad_topology.h>

#include <CGAL/Origin.h>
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

/// theta of every edge of `m`, by edge index: the angle between the normals of its two faces
/// (0 for a border edge), from the normals of `face_normals()`.
template <typename GeomTraits>
std::vector<double> dihedral_angles(const Quad_topology& m, const std::vector<typename GeomTraits::Vector_3>& normals,
                                    const GeomTraits& traits) {
  std::vector<double> theta;  // filled in one pass, not zeroed first: the fresh pages cost a pass of their own
  theta.reserve(static_cast<std::size_t>(m.number_of_edges()));
  for (int e = 0; e < m.number_of_edges(); ++e)
    theta.push_back(m.is_border_edge(e) ? 0.
                                        : angle_between(normals[m.face[2 * e]], normals[m.face[2 * e + 1]], traits));
  return theta;
}

/// Whether edge `e` of `m` is a feature edge, theta(e) > `rho`, decided with
/// `qmp::dihedral_angle_exceeds()`. Border edges and edges of faces without normal are not.
template <typename GeomTraits, typename VertexPoints>
bool is_sharp_edge(const Quad_topology& m, const VertexPoints& points, int e, double rho, const GeomTraits& traits) {
  if (m.is_border_edge(e)) return false;
  const auto n1 = face_normal(m, points, m.face[2 * e], traits), n2 = face_normal(m, points, m.face[2 * e + 1], traits);
  if (is_null<GeomTraits>(n1) || is_null<GeomTraits>(n2)) return false;
  return angle_cosine_below(n1, n2, std::cos(rho), traits);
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

/// `sharp_edges()` and `dihedral_angles()` in one pass over the edges, which reads the two normals
/// of each edge once (the same values as the two functions).
template <typename GeomTraits>
void sharp_edges_and_angles(const Quad_topology& m, const std::vector<typename GeomTraits::Vector_3>& normals,
                            double rho, const GeomTraits& traits, std::vector<char>& sharp,
                            std::vector<double>& theta) {
  sharp.assign(static_cast<std::size_t>(m.number_of_edges()), 0);
  theta.clear();
  theta.reserve(static_cast<std::size_t>(m.number_of_edges()));
  const double cos_rho = std::cos(rho);
  for (int e = 0; e < m.number_of_edges(); ++e) {
    if (m.is_border_edge(e)) {
      theta.push_back(0.);
      continue;
    }
    const auto &n1 = normals[m.face[2 * e]], &n2 = normals[m.face[2 * e + 1]];
    theta.push_back(angle_between(n1, n2, traits));
    if (is_null<GeomTraits>(n1) || is_null<GeomTraits>(n2)) continue;
    sharp[e] = angle_cosine_below(n1, n2, cos_rho, traits) ? 1 : 0;
  }
}

/// The dihedral angles and the feature edges of a mesh, computed on first use and kept, with the
/// face normals they are computed from. The normals are released once used. When the feature
/// edges are asked for before the angles (the fc pipeline's first stage, the coverage), the angles
/// are computed in the same pass over the edges: every method reads them next.
template <typename GeomTraits>
class Edge_angles {
 public:
  using Vector_3 = typename GeomTraits::Vector_3;

  /// theta of every edge, by edge index.
  template <typename VertexPoints>
  const std::vector<double>& theta(const Quad_topology& m, const VertexPoints& points, const GeomTraits& traits) const {
    if (theta_.empty() && m.number_of_edges() > 0) {
      theta_ = dihedral_angles(m, normals(m, points, traits), traits);
      std::vector<Vector_3>().swap(normals_);
    }
    return theta_;
  }

  /// `is_sharp_edge()` of every edge for `rho`, kept until it is asked for another `rho`; the
  /// angles too if they are not computed yet.
  template <typename VertexPoints>
  const std::vector<char>& sharp(const Quad_topology& m, const VertexPoints& points, double rho,
                                 const GeomTraits& traits) const {
    if (sharp_rho_ != rho || sharp_.size() != static_cast<std::size_t>(m.number_of_edges())) {
      if (theta_.empty())
        sharp_edges_and_angles(m, normals(m, points, traits), rho, traits, sharp_, theta_);
      else
        sharp_ = sharp_edges(m, normals(m, points, traits), rho, traits);
      sharp_rho_ = rho;
    }
    if (!theta_.empty()) std::vector<Vector_3>().swap(normals_);
    return sharp_;
  }

 private:
  template <typename VertexPoints>
  const std::vector<Vector_3>& normals(const Quad_topology& m, const VertexPoints& points,
                                       const GeomTraits& traits) const {
    if (normals_.empty()) normals_ = face_normals(m, points, traits);
    return normals_;
  }

  mutable std::vector<double> theta_;
  mutable std::vector<char> sharp_;  // feature edges for sharp_rho_
  mutable std::vector<Vector_3> normals_;
  mutable double sharp_rho_ = -1;
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_DIHEDRAL_ANGLES_H
