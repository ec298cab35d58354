// The distance from a point to a quad mesh, for the deviation measure (qmp/bspline/deviation.h):
// exhaustively with CGAL's AABB tree, or from the quad the point is known to lie over, searching
// its neighbourhood and falling back to the tree only when the neighbourhood cannot certify the
// answer.
//
// The mesh is the same set of triangles either way: each face becomes one triangle per edge, to
// its centroid, rather than two along a diagonal, so that a non-planar quad's surface does not
// depend on an arbitrary choice of diagonal.
//
// Storage. The triangles are not stored: a triangle is two vertex indices, its third vertex its
// face's centroid, and the tree's primitives are the faces (one box each, a quarter of the nodes a
// tree of triangles has), searched by visitors of this file that open a face into its triangles.
// At a million quads that is about a quarter of the memory of stored `Triangle_3`s and a tree
// over them, which made the deviation most of `qmp fit`'s peak memory and much of its time.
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
// that finds one: no sample of a good fit needs more); `own` is then the smallest of `ring[0]` and
// the distances from c to the ring's other triangles. The corners' traversals are made by the first
// sample that needs them, not for every face: most faces are certified by `own` or `ring[0]`.
//
// Distances in the local search come from `closest_point_on_triangle()`, the tree's from CGAL's
// projection: the two agree to rounding (a few units in the last place), not bit for bit.
#ifndef QMP_BSPLINE_INTERNAL_MESH_DISTANCE_H
#define QMP_BSPLINE_INTERNAL_MESH_DISTANCE_H

#include <qmp/bspline/Uniform_bicubic_surface.h>
#include <qmp/bspline/internal/parallel.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>
#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>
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

  /// `fim`: the face index map of `g`, by which `from_face()` names faces. With `local` false only
  /// the exhaustive `operator()` may be used.
  template <typename FaceGraph, typename VPM, typename FIM>
  Mesh_distance(const FaceGraph& g, VPM vpm, FIM fim, bool local) {
    using Traits = boost::graph_traits<FaceGraph>;
    const auto vim = CGAL::get_initialized_vertex_index_map(g);
    std::size_t vertex_count = 0;  // beyond num_vertices(g) where a mesh has removed vertices
    for (auto v : vertices(g)) vertex_count = std::max(vertex_count, static_cast<std::size_t>(get(vim, v)) + 1);
    point_.assign(vertex_count, Point_3::Zero());
    bool first = true;
    for (auto v : vertices(g)) {
      const auto& p = get(vpm, v);
      const Point_3 x(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
      point_[get(vim, v)] = x;
      const CGAL::Bbox_3 b(x.x(), x.y(), x.z(), x.x(), x.y(), x.z());
      bbox_ = first ? b : bbox_ + b;
      first = false;
    }
    const std::size_t face_count = num_faces(g);
    std::vector<typename Traits::face_descriptor> face_of(face_count);
    for (auto f : faces(g)) face_of[get(fim, f)] = f;

    // The fan of each face: the corner pairs of its non-degenerate triangles.
    centre_.assign(face_count, Point_3::Zero());
    concatenate(face_count, 2, first_triangle_, fan_, [&](std::size_t i, std::vector<std::uint32_t>& fan) {
      std::vector<std::uint32_t> corners;
      for (auto v : CGAL::vertices_around_face(halfedge(face_of[i], g), g))
        corners.push_back(static_cast<std::uint32_t>(get(vim, v)));
      if (corners.size() < 3) return;
      Point_3 centre = Point_3::Zero();
      for (std::uint32_t v : corners)
        for (int d = 0; d < 3; ++d) centre[d] += point_[v][d] / corners.size();
      centre_[i] = centre;
      for (std::size_t j = 0; j < corners.size(); ++j) {
        const std::uint32_t a = corners[j], b = corners[(j + 1) % corners.size()];
        // Zero-length edges occur in real meshes.
        if (!K::Triangle_3(k_point(point_[a]), k_point(point_[b]), k_point(centre)).is_degenerate())
          fan.insert(fan.end(), {a, b});
      }
    });
    std::vector<std::uint32_t> ids;  // the faces with a triangle
    for (std::size_t i = 0; i < face_count; ++i)
      if (first_triangle_[i] != first_triangle_[i + 1]) ids.push_back(static_cast<std::uint32_t>(i));
    if (ids.empty()) throw std::invalid_argument("qmp::bspline: the mesh has no non-degenerate face");
    tree_.insert(ids.begin(), ids.end(), this);
    tree_.build();
    if (!local) return;
    tolerance_ =
        1e-12 * std::max({std::abs(bbox_.xmin()), std::abs(bbox_.xmax()), std::abs(bbox_.ymin()),
                          std::abs(bbox_.ymax()), std::abs(bbox_.zmin()), std::abs(bbox_.zmax()), bbox_diagonal()});

    // The ring of each face: the faces sharing a vertex with it.
    concatenate(face_count, 1, ring_first_, ring_, [&](std::size_t i, std::vector<std::uint32_t>& ring) {
      for (auto h : CGAL::halfedges_around_face(halfedge(face_of[i], g), g))
        for (auto around : CGAL::halfedges_around_target(h, g)) {
          const auto f = face(around, g);
          if (f == Traits::null_face()) continue;
          const auto j = static_cast<std::uint32_t>(get(fim, f));
          if (j != i && std::find(ring.begin(), ring.end(), j) == ring.end()) ring.push_back(j);
        }
    });
    radius_.assign(face_count, 0);
    clearances_.assign(face_count, Clearances());
    corners_.reset(new std::atomic<std::uint8_t>[face_count]());
    internal::parallel_for(tbb::blocked_range<std::size_t>(0, face_count, 256),
                           [&](const tbb::blocked_range<std::size_t>& r) {
                             for (std::size_t i = r.begin(); i != r.end(); ++i) find_clearances(i);
                           });
  }
  Mesh_distance(const Mesh_distance&) = delete;
  Mesh_distance& operator=(const Mesh_distance&) = delete;

  /// The distance from p to the mesh, searched over the whole mesh.
  double operator()(const Point_3& p) const { return tree_distance(p, p, std::numeric_limits<double>::infinity()); }

  /// The distance from p to the mesh, searched from face `f` (see the top of this file): the same
  /// as `operator()` up to rounding, whatever f, only faster when p lies over or near f.
  double from_face(const Point_3& p, std::size_t f) const {
    double best = std::numeric_limits<double>::infinity();
    Point_3 closest = p;
    auto search = [&](std::size_t face) {
      for (std::uint32_t t = first_triangle_[face]; t != first_triangle_[face + 1]; ++t) {
        const Point_3 x = closest_point_on_triangle(p, corner(t, 0), corner(t, 1), centre_[face]);
        const double d = (p - x).squaredNorm();
        if (d < best) best = d, closest = x;
      }
    };
    search(f);
    const Clearances& c = clearances_[f];
    if (!(best < std::numeric_limits<double>::infinity())) return tree_distance(p, closest, best);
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
    const std::array<float, 4> around_corners = corner_clearances(f);
    std::size_t i = 0;
    for (std::uint32_t t = first_triangle_[f]; t != first_triangle_[f + 1] && i < 4; ++t, ++i)
      if ((p - corner(t, 0)).norm() + d <= around_corners[i]) return std::sqrt(best);
    return tree_distance(p, closest, best);
  }

  double bbox_diagonal() const {
    const double dx = bbox_.xmax() - bbox_.xmin(), dy = bbox_.ymax() - bbox_.ymin(), dz = bbox_.zmax() - bbox_.zmin();
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  }

 private:
  // The lists `list(i, out)` (appending to an empty `out`) of i = 0 .. n - 1 one after the other in
  // `all`, i's from `width * first[i]` to `width * first[i + 1]`: counted, then written, both in
  // parallel (the lists are independent), in the order of i whatever the threads.
  template <typename List>
  static void concatenate(std::size_t n, std::size_t width, std::vector<std::uint32_t>& first,
                          std::vector<std::uint32_t>& all, const List& list) {
    first.assign(n + 1, 0);
    auto each = [&](auto&& use) {
      internal::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024),
                             [&](const tbb::blocked_range<std::size_t>& r) {
                               std::vector<std::uint32_t> out;
                               for (std::size_t i = r.begin(); i != r.end(); ++i)
                                 out.clear(), list(i, out), use(i, out);
                             });
    };
    each([&](std::size_t i, const std::vector<std::uint32_t>& out) { first[i + 1] = out.size() / width; });
    for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
    all.resize(width * first[n]);
    each([&](std::size_t i, const std::vector<std::uint32_t>& out) {
      std::copy(out.begin(), out.end(), all.begin() + width * first[i]);
    });
  }

  // A primitive of the tree: a face, whose box is that of its fan (CGAL's AABBPrimitive with
  // shared data, the mesh).
  struct Face_primitive {
    using Id = std::uint32_t;
    using Point = K::Point_3;
    struct Datum {
      CGAL::Bbox_3 box;
      const CGAL::Bbox_3& bbox() const { return box; }
    };
    using Shared_data = const Mesh_distance*;
    template <typename Iterator>
    Face_primitive(Iterator it, const Mesh_distance*) : face(*it) {}
    static Shared_data construct_shared_data(const Mesh_distance* mesh) { return mesh; }
    Id id() const { return face; }
    Datum datum(Shared_data mesh) const { return {mesh->face_box(face)}; }
    Point reference_point(Shared_data mesh) const { return k_point(mesh->centre_[face]); }
    Id face;
  };
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Face_primitive>>;

  // Lower bounds of distances from points of a face to the triangles of others, as floats rounded
  // down: `own` from its centroid to every other face; `ring[0]` from its centroid and `ring[1 + i]`
  // from the first corner of its triangle i (i < 4) to every face outside its ring, the corners'
  // found by the first sample that needs them (`corners` below).
  struct Clearances {
    float own = 0;
    std::array<float, 5> ring{};
  };
  enum Corners : std::uint8_t { corners_to_find, corners_being_found, corners_found };
  static float down(double x) {
    const float f = static_cast<float>(x);
    return f > x ? std::nextafter(f, 0.0f) : f;
  }
  static float up(double x) {
    const float f = static_cast<float>(x);
    return f < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
  }
  static K::Point_3 k_point(const Point_3& p) { return K::Point_3(p.x(), p.y(), p.z()); }
  static double squared_box_distance(const Point_3& p, const Point_3& low, const Point_3& high) {
    return (low - p).cwiseMax(p - high).cwiseMax(0.0).squaredNorm();
  }
  static double squared_box_distance(const Point_3& p, const CGAL::Bbox_3& b) {
    return squared_box_distance(p, Point_3(b.xmin(), b.ymin(), b.zmin()), Point_3(b.xmax(), b.ymax(), b.zmax()));
  }

  // Corner k (0 or 1) of triangle t; its third vertex is its face's centroid.
  const Point_3& corner(std::uint32_t t, int k) const { return point_[fan_[2 * static_cast<std::size_t>(t) + k]]; }
  CGAL::Bbox_3 face_box(std::uint32_t f) const {
    Point_3 low = centre_[f], high = low;
    for (std::uint32_t t = first_triangle_[f]; t != first_triangle_[f + 1]; ++t)
      for (int k = 0; k < 2; ++k) low = low.cwiseMin(corner(t, k)), high = high.cwiseMax(corner(t, k));
    return CGAL::Bbox_3(low.x(), low.y(), low.z(), high.x(), high.y(), high.z());
  }

  // The nearest point of the mesh to `origin`, if nearer than the initial `best`, by CGAL's
  // projection (the tree's own search, visiting the nearer child first).
  struct Nearest {
    const Mesh_distance& mesh;
    Point_3 origin;
    double best;  // squared
    K::Point_3 closest;
    using Priority = double;
    bool go_further() const { return true; }
    void intersection(const K::Point_3& query, const Face_primitive& primitive) {
      const std::uint32_t f = primitive.id();
      if (squared_box_distance(origin, mesh.face_box(f)) >= best) return;
      const Point_3& c = mesh.centre_[f];
      for (std::uint32_t t = mesh.first_triangle_[f]; t != mesh.first_triangle_[f + 1]; ++t) {
        const Point_3 &a = mesh.corner(t, 0), &b = mesh.corner(t, 1);
        if (squared_box_distance(origin, a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c)) >= best) continue;
        const K::Point_3 x =
            K().construct_projected_point_3_object()(K::Triangle_3(k_point(a), k_point(b), k_point(c)), query);
        const double d = CGAL::squared_distance(query, x);
        if (d < best) best = d, closest = x;
      }
    }
    template <typename Node>
    bool do_intersect(const K::Point_3&, const Node& node) const {
      return squared_box_distance(origin, node.bbox()) < best;
    }
    template <typename Node>
    std::pair<bool, double> do_intersect_with_priority(const K::Point_3&, const Node& node) const {
      const double d = squared_box_distance(origin, node.bbox());
      return {d < best, -d};
    }
  };
  // From `closest`, at squared distance `best` from p (or infinity), the nearest point of the mesh.
  double tree_distance(const Point_3& p, const Point_3& closest, double best) const {
    const K::Point_3 query = k_point(p);
    Nearest nearest{*this, p, best, k_point(closest)};
    if (best < std::numeric_limits<double>::infinity()) nearest.best = CGAL::squared_distance(query, nearest.closest);
    tree_.traversal_with_priority(query, nearest);
    return std::sqrt(CGAL::squared_distance(query, nearest.closest));
  }

  // The nearest triangle outside the ring of face `self`, from each of `count` origins, each up
  // to its initial `best`.
  struct Outside_ring {
    const Mesh_distance& mesh;
    std::size_t self;
    int count;
    std::array<Point_3, 5> origin;
    std::array<double, 5> best;  // squared
    using Priority = double;
    bool go_further() const { return true; }
    void intersection(const K::Point_3&, const Face_primitive& primitive) {
      const std::uint32_t f = primitive.id();
      if (f == self || !reach(mesh.face_box(f)).first) return;
      const auto ring_begin = mesh.ring_.begin() + mesh.ring_first_[self];
      const auto ring_end = mesh.ring_.begin() + mesh.ring_first_[self + 1];
      if (std::find(ring_begin, ring_end, f) != ring_end) return;
      const Point_3& c = mesh.centre_[f];
      for (std::uint32_t t = mesh.first_triangle_[f]; t != mesh.first_triangle_[f + 1]; ++t) {
        const Point_3 &a = mesh.corner(t, 0), &b = mesh.corner(t, 1);
        const Point_3 low = a.cwiseMin(b).cwiseMin(c), high = a.cwiseMax(b).cwiseMax(c);
        for (int i = 0; i < count; ++i) {
          // The triangle's box first: most triangles reached are beyond most origins' bounds.
          if (squared_box_distance(origin[i], low, high) >= best[i]) continue;
          best[i] = std::min(best[i], (origin[i] - closest_point_on_triangle(origin[i], a, b, c)).squaredNorm());
        }
      }
    }
    template <typename Node>
    bool do_intersect(const K::Point_3&, const Node& node) const {
      return reach(node.bbox()).first;
    }
    template <typename Node>
    std::pair<bool, double> do_intersect_with_priority(const K::Point_3&, const Node& node) const {
      return reach(node.bbox());
    }
    // Whether a box comes nearer than an origin's bound, and minus its distance to the nearest.
    std::pair<bool, double> reach(const CGAL::Bbox_3& b) const {
      bool reached = false;
      double nearest = std::numeric_limits<double>::infinity();
      for (int i = 0; i < count; ++i) {
        const double d = squared_box_distance(origin[i], b);
        reached = reached || d < best[i];
        nearest = std::min(nearest, d);
      }
      return {reached, -nearest};
    }
  };

  double squared_radius(std::size_t f) const {
    double radius = 0;
    for (std::uint32_t t = first_triangle_[f]; t != first_triangle_[f + 1]; ++t)
      for (int k = 0; k < 2; ++k) radius = std::max(radius, (corner(t, k) - centre_[f]).squaredNorm());
    return radius;
  }

  void find_clearances(std::size_t f) {
    const std::uint32_t first = first_triangle_[f], end = first_triangle_[f + 1];
    const Point_3& c = centre_[f];
    const double radius = squared_radius(f);
    radius_[f] = up(std::sqrt(radius));
    if (first == end) return;  // no triangle: always the tree
    // Around c first, up to 1.5 radii: the face lies within one radius of c, so this clearance
    // certifies every sample of the face whose distance is under half a radius, and no sample of
    // a good fit needs more (a wider search costs as the square of its reach). Only where a face
    // outside the ring comes closer (thin quads, thin walls) are the corners searched too, each up
    // to one radius: every point of the face is within one radius of a corner.
    const double centre_reach = 2.25 * radius;
    Outside_ring around_centre{*this, f, 1, {c}, {centre_reach}};
    tree_.traversal_with_priority(k_point(c), around_centre);
    Clearances& result = clearances_[f];
    result.ring[0] = down(std::sqrt(around_centre.best[0]));
    // Else the corners' clearances stay 0: the centre's covers the face.
    if (around_centre.best[0] >= centre_reach) corners_[f].store(corners_found, std::memory_order_relaxed);
    double own = around_centre.best[0];
    for (std::uint32_t k = ring_first_[f]; k != ring_first_[f + 1]; ++k) {
      const std::uint32_t g = ring_[k];
      for (std::uint32_t t = first_triangle_[g]; t != first_triangle_[g + 1]; ++t)
        own = std::min(own, (c - closest_point_on_triangle(c, corner(t, 0), corner(t, 1), centre_[g])).squaredNorm());
    }
    result.own = down(std::sqrt(own));
  }

  // The clearances of face f's corners: found once, by the first thread that needs them; a thread
  // that needs them while another finds them finds them too (the same values) rather than wait.
  std::array<float, 4> corner_clearances(std::size_t f) const {
    const std::array<float, 5>& ring = clearances_[f].ring;
    std::uint8_t state = corners_[f].load(std::memory_order_acquire);
    if (state == corners_found) return {ring[1], ring[2], ring[3], ring[4]};
    const double radius = squared_radius(f);
    Outside_ring around_corners{*this, f, 0, {}, {}};
    for (std::uint32_t t = first_triangle_[f]; t != first_triangle_[f + 1] && around_corners.count < 4; ++t) {
      around_corners.origin[around_corners.count] = corner(t, 0);
      around_corners.best[around_corners.count++] = radius;
    }
    tree_.traversal_with_priority(k_point(centre_[f]), around_corners);  // the query point is unused
    std::array<float, 4> found{};
    for (int i = 0; i < around_corners.count; ++i) found[i] = down(std::sqrt(around_corners.best[i]));
    if (state == corners_to_find &&
        corners_[f].compare_exchange_strong(state, corners_being_found, std::memory_order_relaxed)) {
      std::copy(found.begin(), found.end(), clearances_[f].ring.begin() + 1);
      corners_[f].store(corners_found, std::memory_order_release);
    }
    return found;
  }

  std::vector<Point_3> point_;                 // of the vertices, by vertex index
  std::vector<std::uint32_t> first_triangle_;  // face i's triangles: [first_triangle_[i], first_triangle_[i + 1])
  std::vector<std::uint32_t> fan_;  // triangle t: point_[fan_[2 t]], point_[fan_[2 t + 1]], its face's centre
  std::vector<Point_3> centre_;
  Tree tree_;  // refers to the arrays above: declared after them
  CGAL::Bbox_3 bbox_;
  // local search only
  std::vector<std::uint32_t> ring_first_, ring_;  // face i's ring: ring_[ring_first_[i] .. ring_first_[i + 1])
  std::vector<float> radius_;                     // of the ball around the centroid holding the face, rounded up
  mutable std::vector<Clearances> clearances_;    // the corners' written once by corner_clearances()
  mutable std::unique_ptr<std::atomic<std::uint8_t>[]> corners_;  // a Corners for each face
  double tolerance_ = 0;  // rounding allowance of the certificates, far above the errors of the arithmetic
};

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_MESH_DISTANCE_H
