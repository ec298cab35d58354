// The distance from a point to a quad mesh, for the deviation measure (qmp/bspline/deviation.h):
// exhaustively with CGAL's AABB tree, or from the quad the point is known to lie over, searching
// its neighbourhood and falling back to the tree only when the neighbourhood cannot certify the
// answer.
//
// The mesh is the same set of triangles either way: each face becomes one triangle per edge, to
// its centroid, rather than two along a diagonal, so that a non-planar quad's surface does not
// depend on an arbitrary choice of diagonal.
//
// Local search. A sample of the surface of a patch has parameters (u, v) and so a quad q of the
// patch's grid, and the fitted surface interpolates that grid: the sample is almost always closest
// to q or to a neighbour of q. Lower bounds of distances, found once per face, make that an exact
// answer rather than a guess:
//   - `own`: no triangle of another face comes closer to q's centroid c than `own`;
//   - `ring`: no triangle of a face outside the ring of q (q and the faces sharing a vertex with
//     it) comes closer than `ring[0]` to c, nor than `ring[i]` to q's corner i.
// If the nearest triangle of q is at distance d from the sample p and |p - c| + d <= own, the ball
// of radius d around p lies in the ball of radius `own` around c, which no other face enters: q's
// nearest triangle is the mesh's. Otherwise the ring's faces are searched (those whose bounding
// ball is farther than the best distance so far skipped), and the answer holds if the ball around
// p lies in one of the `ring` balls, around c or a corner (near a corner of a thin quad, the ball
// around the corner is the larger). Otherwise (a sample far from its quad: thin walls, folds, a
// large deviation) the AABB tree is asked, with the best local point as its starting bound. The
// `ring` bounds come from a traversal of the tree per face (the nearest triangle outside the
// ring, searched only up to 1.5 times the face's radius from c, and from the corners only where
// that finds one: no sample of a good fit needs more); `own` is
// then the smallest of `ring[0]` and the distances from c to the ring's other triangles.
//
// Distances in the local search come from `closest_point_on_triangle()`, the tree's from CGAL's
// projection: the two agree to rounding (a few units in the last place), not bit for bit.
#ifndef QMP_BSPLINE_INTERNAL_MESH_DISTANCE_H
#define QMP_BSPLINE_INTERNAL_MESH_DISTANCE_H

#include <qmp/bspline/Uniform_bicubic_surface.h>
#include <qmp/bspline/internal/parallel.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/number_utils.h>
#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace qmp {
namespace bspline {
namespace internal {

/// The point of the triangle a b c closest to p (Ericson, Real-Time Collision Detection, 2005,
/// section 5.1.5: the Voronoi region of p among the triangle's vertices, edges and face).
inline Point_3 closest_point_on_triangle(const Point_3& p, const Point_3& a, const Point_3& b, const Point_3& c) {
  const Point_3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Point_3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Point_3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denominator = 1 / (va + vb + vc);
  return a + (vb * denominator) * ab + (vc * denominator) * ac;
}

class Mesh_distance {
 public:
  using K = CGAL::Simple_cartesian<double>;
  using Triangle = K::Triangle_3;
  using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
  using Traits = CGAL::AABB_traits<K, Primitive>;
  using Tree = CGAL::AABB_tree<Traits>;

  /// `fim`: the face index map of `g`, by which `from_face()` names faces. With `local` false only
  /// the exhaustive `operator()` may be used.
  template <typename FaceGraph, typename VPM, typename FIM>
  Mesh_distance(const FaceGraph& g, VPM vpm, FIM fim, bool local) {
    auto point = [&](typename boost::graph_traits<FaceGraph>::vertex_descriptor v) {
      const auto& p = get(vpm, v);
      return K::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    };
    bool first = true;
    for (auto v : vertices(g)) {
      const CGAL::Bbox_3 b = point(v).bbox();
      bbox_ = first ? b : bbox_ + b;
      first = false;
    }
    const std::size_t face_count = num_faces(g);
    std::vector<typename boost::graph_traits<FaceGraph>::face_descriptor> face_of(face_count);
    for (auto f : faces(g)) face_of[get(fim, f)] = f;
    if (local) {
      first_triangle_.assign(face_count + 1, 0);
      centre_.assign(face_count, Point_3::Zero());
    }
    std::size_t triangle_count = 0;  // at most: reserved, so that no copy doubles the peak memory
    for (auto f : faces(g)) {
      const auto around = CGAL::halfedges_around_face(halfedge(f, g), g);
      triangle_count += static_cast<std::size_t>(std::distance(around.begin(), around.end()));
    }
    triangles_.reserve(triangle_count);
    if (local) triangle_face_.reserve(triangle_count);
    std::vector<K::Point_3> corners;
    for (std::size_t i = 0; i < face_count; ++i) {
      if (local) first_triangle_[i] = static_cast<std::uint32_t>(triangles_.size());
      corners.clear();
      for (auto v : CGAL::vertices_around_face(halfedge(face_of[i], g), g)) corners.push_back(point(v));
      if (corners.size() < 3) continue;
      double c[3] = {0, 0, 0};
      for (const K::Point_3& p : corners)
        for (int d = 0; d < 3; ++d) c[d] += p[d] / corners.size();
      const K::Point_3 centre(c[0], c[1], c[2]);
      if (local) centre_[i] = Point_3(c[0], c[1], c[2]);
      for (std::size_t j = 0; j < corners.size(); ++j) {
        const Triangle t(corners[j], corners[(j + 1) % corners.size()], centre);
        if (t.is_degenerate()) continue;  // zero-length edges occur in real meshes
        triangles_.push_back(t);
        if (local) triangle_face_.push_back(static_cast<std::uint32_t>(i));
      }
    }
    if (triangles_.empty()) throw std::invalid_argument("qmp::bspline: the mesh has no non-degenerate face");
    tree_.insert(triangles_.begin(), triangles_.end());
    tree_.build();
    if (!local) {
      tree_.accelerate_distance_queries();
      return;
    }
    tree_.do_not_accelerate_distance_queries();  // every query starts from a local bound
    first_triangle_[face_count] = static_cast<std::uint32_t>(triangles_.size());
    tolerance_ =
        1e-12 * std::max({std::abs(bbox_.xmin()), std::abs(bbox_.xmax()), std::abs(bbox_.ymin()),
                          std::abs(bbox_.ymax()), std::abs(bbox_.zmin()), std::abs(bbox_.zmax()), bbox_diagonal()});

    // The ring of each face: the faces sharing a vertex with it.
    ring_first_.assign(face_count + 1, 0);
    for (std::size_t i = 0; i < face_count; ++i) {
      ring_first_[i] = static_cast<std::uint32_t>(ring_.size());
      const std::size_t begin = ring_.size();
      for (auto h : CGAL::halfedges_around_face(halfedge(face_of[i], g), g))
        for (auto around : CGAL::halfedges_around_target(h, g)) {
          const auto f = face(around, g);
          if (f == boost::graph_traits<FaceGraph>::null_face()) continue;
          const auto j = static_cast<std::uint32_t>(get(fim, f));
          if (j != i && std::find(ring_.begin() + begin, ring_.end(), j) == ring_.end()) ring_.push_back(j);
        }
    }
    ring_first_[face_count] = static_cast<std::uint32_t>(ring_.size());

    radius_.assign(face_count, 0);
    clearances_.assign(face_count, Clearances());
    internal::parallel_for(tbb::blocked_range<std::size_t>(0, face_count, 256),
                           [&](const tbb::blocked_range<std::size_t>& r) {
                             for (std::size_t i = r.begin(); i != r.end(); ++i) find_clearances(i);
                           });
  }
  Mesh_distance(const Mesh_distance&) = delete;
  Mesh_distance& operator=(const Mesh_distance&) = delete;

  /// The distance from p to the mesh, searched over the whole mesh.
  double operator()(const Point_3& p) const {
    return std::sqrt(tree_.squared_distance(K::Point_3(p.x(), p.y(), p.z())));
  }

  /// The distance from p to the mesh, searched from face `f` (see the top of this file): the same
  /// as `operator()` up to rounding, whatever f, only faster when p lies over or near f.
  double from_face(const Point_3& p, std::size_t f) const {
    double best = std::numeric_limits<double>::infinity();
    Point_3 closest = Point_3::Zero();
    std::size_t closest_triangle = triangles_.size();
    auto search = [&](std::size_t face) {
      for (std::uint32_t t = first_triangle_[face]; t != first_triangle_[face + 1]; ++t) {
        const Point_3 x = closest_point_on_triangle(p, point(t, 0), point(t, 1), point(t, 2));
        const double d = (p - x).squaredNorm();
        if (d < best) best = d, closest = x, closest_triangle = t;
      }
    };
    search(f);
    const Clearances& c = clearances_[f];
    if (!(best < std::numeric_limits<double>::infinity())) return tree_distance(p, closest, closest_triangle);
    if ((p - centre_[f]).norm() + std::sqrt(best) + tolerance_ <= c.own) return std::sqrt(best);
    for (std::uint32_t k = ring_first_[f]; k != ring_first_[f + 1]; ++k) {
      const std::uint32_t g = ring_[k];
      // A face whose bounding ball is farther than the best so far cannot hold a closer point.
      const double gap = (p - centre_[g]).norm() - radius_[g];
      if (gap > 0 && gap * gap >= best) continue;
      search(g);
    }
    const double d = std::sqrt(best) + tolerance_;
    if ((p - centre_[f]).norm() + d <= c.ring[0]) return std::sqrt(best);
    std::size_t corner = 0;
    for (std::uint32_t t = first_triangle_[f]; t != first_triangle_[f + 1]; ++t, ++corner)
      if (corner < 4 && (p - point(t, 0)).norm() + d <= c.ring[corner + 1]) return std::sqrt(best);
    return tree_distance(p, closest, closest_triangle);
  }

  double bbox_diagonal() const {
    const double dx = bbox_.xmax() - bbox_.xmin(), dy = bbox_.ymax() - bbox_.ymin(), dz = bbox_.zmax() - bbox_.zmin();
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  }

 private:
  // Lower bounds of distances from points of a face to the triangles of others, as floats rounded
  // down: `own` from its centroid to every other face; `ring[0]` from its centroid and `ring[1 + i]`
  // from the first corner of its triangle i (i < 4) to every face outside its ring.
  struct Clearances {
    float own = 0;
    std::array<float, 5> ring{};
  };
  static float down(double x) {
    const float f = static_cast<float>(x);
    return f > x ? std::nextafter(f, 0.0f) : f;
  }
  static float up(double x) {
    const float f = static_cast<float>(x);
    return f < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
  }

  double tree_distance(const Point_3& p, const Point_3& closest, std::size_t closest_triangle) const {
    const K::Point_3 q(p.x(), p.y(), p.z());
    if (closest_triangle == triangles_.size()) return std::sqrt(tree_.squared_distance(q));
    const auto hint = std::make_pair(K::Point_3(closest.x(), closest.y(), closest.z()),
                                     triangles_.cbegin() + static_cast<std::ptrdiff_t>(closest_triangle));
    return std::sqrt(CGAL::squared_distance(q, tree_.closest_point_and_primitive(q, hint).first));
  }

  Point_3 point(std::uint32_t t, int k) const {
    const K::Point_3& p = triangles_[t].vertex(k);
    return Point_3(p.x(), p.y(), p.z());
  }

  // The nearest triangle outside the ring of face `self`, from each of `count` origins, each up
  // to its initial `best`.
  struct Outside_ring {
    const Mesh_distance& mesh;
    std::size_t self;
    int count;
    std::array<Point_3, 5> origin;
    std::array<double, 5> best;  // squared
    bool go_further() const { return true; }
    void intersection(const K::Point_3&, const Primitive& primitive) {
      const auto t = static_cast<std::uint32_t>(primitive.id() - mesh.triangles_.cbegin());
      const std::uint32_t f = mesh.triangle_face_[t];
      if (f == self) return;
      const auto ring_begin = mesh.ring_.begin() + mesh.ring_first_[self];
      const auto ring_end = mesh.ring_.begin() + mesh.ring_first_[self + 1];
      if (std::find(ring_begin, ring_end, f) != ring_end) return;
      const Point_3 a = mesh.point(t, 0), b = mesh.point(t, 1), c = mesh.point(t, 2);
      const Point_3 low = a.cwiseMin(b).cwiseMin(c), high = a.cwiseMax(b).cwiseMax(c);
      for (int i = 0; i < count; ++i) {
        // The triangle's box first: most triangles reached are beyond most origins' bounds.
        const Point_3 outside = (low - origin[i]).cwiseMax(origin[i] - high).cwiseMax(0.0);
        if (outside.squaredNorm() >= best[i]) continue;
        best[i] = std::min(best[i], (origin[i] - closest_point_on_triangle(origin[i], a, b, c)).squaredNorm());
      }
    }
    template <typename Node>
    bool do_intersect(const K::Point_3&, const Node& node) const {
      const CGAL::Bbox_3& b = node.bbox();
      for (int i = 0; i < count; ++i) {
        double d = 0;
        for (int k = 0; k < 3; ++k) {
          const double below = b.min(k) - origin[i][k], above = origin[i][k] - b.max(k);
          if (below > 0) d += below * below;
          if (above > 0) d += above * above;
        }
        if (d < best[i]) return true;
      }
      return false;
    }
  };

  void find_clearances(std::size_t f) {
    const std::uint32_t first = first_triangle_[f], end = first_triangle_[f + 1];
    const Point_3& c = centre_[f];
    double radius = 0;
    for (std::uint32_t t = first; t != end; ++t)
      for (int k = 0; k < 2; ++k) radius = std::max(radius, (point(t, k) - c).squaredNorm());
    radius_[f] = up(std::sqrt(radius));
    if (first == end) return;  // no triangle: always the tree
    // Around c first, up to 1.5 radii: the face lies within one radius of c, so this clearance
    // certifies every sample of the face whose distance is under half a radius, and no sample of
    // a good fit needs more (a wider search costs as the square of its reach). Only where a face
    // outside the ring comes closer (thin quads, thin walls) are the corners searched too, each up
    // to one radius: every point of the face is within one radius of a corner.
    const double centre_reach = 2.25 * radius;
    Outside_ring around_centre{*this, f, 1, {c}, {centre_reach}};
    const K::Point_3 query(c.x(), c.y(), c.z());  // unused by the search, which has its origins
    tree_.traversal(query, around_centre);
    Clearances& result = clearances_[f];
    result.ring[0] = down(std::sqrt(around_centre.best[0]));
    if (around_centre.best[0] < centre_reach) {
      Outside_ring around_corners{*this, f, 0, {}, {}};
      for (std::uint32_t t = first; t != end && around_corners.count < 4; ++t) {
        around_corners.origin[around_corners.count] = point(t, 0);
        around_corners.best[around_corners.count++] = radius;
      }
      tree_.traversal(query, around_corners);
      for (int i = 0; i < around_corners.count; ++i) result.ring[1 + i] = down(std::sqrt(around_corners.best[i]));
    }  // else the corners' clearances stay 0: the centre's covers the face
    double own = around_centre.best[0];
    for (std::uint32_t k = ring_first_[f]; k != ring_first_[f + 1]; ++k)
      for (std::uint32_t t = first_triangle_[ring_[k]]; t != first_triangle_[ring_[k] + 1]; ++t)
        own = std::min(own, (c - closest_point_on_triangle(c, point(t, 0), point(t, 1), point(t, 2))).squaredNorm());
    result.own = down(std::sqrt(own));
  }

  std::vector<Triangle> triangles_;  // the tree refers to them: declared before it
  Tree tree_;
  CGAL::Bbox_3 bbox_;
  // local search only
  std::vector<std::uint32_t> first_triangle_;  // face i's triangles: [first_triangle_[i], first_triangle_[i + 1])
  std::vector<std::uint32_t> triangle_face_;
  std::vector<Point_3> centre_;
  std::vector<std::uint32_t> ring_first_, ring_;  // face i's ring: ring_[ring_first_[i] .. ring_first_[i + 1])
  std::vector<float> radius_;                     // of the ball around the centroid holding the face, rounded up
  std::vector<Clearances> clearances_;
  double tolerance_ = 0;  // rounding allowance of the certificates, far above the errors of the arithmetic
};

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_MESH_DISTANCE_H
