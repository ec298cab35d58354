// The per-vertex data of the watertight fitting (qmp/bspline/fit_watertight.h): the mesh's points,
// vertex normals, smooth flags and the prescribed tangent planes, found with the model's topology;
// and the small geometric rules the later steps share (projection into a plane, a quad's normal,
// the shear limit of a cross-boundary tangent).
#ifndef QMP_BSPLINE_INTERNAL_WATERTIGHT_FRAME_H
#define QMP_BSPLINE_INTERNAL_WATERTIGHT_FRAME_H

#include <qmp/bspline/Watertight_model.h>
#include <qmp/exceptions.h>
#include <qmp/partition_layout.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace qmp {
namespace bspline {
namespace internal {

// The per-vertex data of the construction, by vertex index.
struct Watertight_frame {
  std::vector<Point_3> points, normals;
  std::vector<Point_3> plane;  // unit normal of the prescribed tangent plane, or zero
  std::vector<char> smooth;    // no sharp edge at the vertex, and not on the border
};

// Points, area-weighted vertex normals and the chains' feature flags; the model's topology.
template <typename FaceGraph, typename VPM>
Watertight_model model_topology(const FaceGraph& g, const Partition_layout<FaceGraph>& layout, VPM vpm,
                                double feature_angle, Watertight_frame& frame) {
  using GT = boost::graph_traits<FaceGraph>;
  const auto vim = CGAL::get_initialized_vertex_index_map(g);
  const auto fim = CGAL::get_initialized_face_index_map(g);
  const std::size_t nv = num_vertices(g);
  frame.points.assign(nv, Point_3::Zero());
  frame.normals.assign(nv, Point_3::Zero());
  frame.plane.assign(nv, Point_3::Zero());
  std::vector<typename GT::vertex_descriptor> vertex_of(nv);
  for (auto v : vertices(g)) {
    const auto& p = get(vpm, v);
    const std::size_t i = get(vim, v);
    vertex_of[i] = v;
    frame.points[i] = Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  std::vector<Point_3> face_normal(num_faces(g), Point_3::Zero());  // Newell: |n| = area
  for (auto f : faces(g)) {
    Point_3 n = Point_3::Zero();
    for (auto h : CGAL::halfedges_around_face(halfedge(f, g), g))
      n += 0.5 * frame.points[get(vim, source(h, g))].cross(frame.points[get(vim, target(h, g))]);
    face_normal[get(fim, f)] = n;
    for (auto v : CGAL::vertices_around_face(halfedge(f, g), g)) frame.normals[get(vim, v)] += n;
  }
  for (Point_3& n : frame.normals)
    if (n.norm() > 0) n.normalize();
  const double cos_bound = std::cos(feature_angle);
  frame.smooth.assign(nv, 1);
  for (auto e : edges(g)) {
    const auto h = halfedge(e, g);
    const std::size_t a = get(vim, source(h, g)), b = get(vim, target(h, g));
    if (CGAL::is_border(e, g)) {
      frame.smooth[a] = frame.smooth[b] = 0;
      continue;
    }
    const Point_3& n1 = face_normal[get(fim, face(h, g))];
    const Point_3& n2 = face_normal[get(fim, face(opposite(h, g), g))];
    if (n1.dot(n2) < cos_bound * n1.norm() * n2.norm()) frame.smooth[a] = frame.smooth[b] = 0;
  }

  Watertight_model model;
  for (const Layout_chain& c : layout.chains) {
    Model_chain mc;
    mc.vertices = c.vertices;
    mc.left_patch = c.left_patch;
    mc.right_patch = c.right_patch;
    std::size_t sharp = 0;
    for (std::size_t k = 0; k + 1 < c.vertices.size(); ++k) {
      const auto found = halfedge(vertex_of[c.vertices[k]], vertex_of[c.vertices[k + 1]], g);
      // The layout's chains run along mesh edges, with the same patches on all of them.
      if (!found.second || CGAL::is_border(edge(found.first, g), g) != c.on_border()) {
        std::ostringstream out;
        out << "the boundary chain between patches " << c.left_patch << " and " << c.right_patch
            << (found.second ? " changes its patches at vertex " : " leaves the mesh edges at vertex ")
            << c.vertices[k];
        throw Partition_failure(out.str());
      }
      if (!c.on_border()) {
        const auto h = found.first;
        const Point_3& n1 = face_normal[get(fim, face(h, g))];
        const Point_3& n2 = face_normal[get(fim, face(opposite(h, g), g))];
        if (n1.dot(n2) < cos_bound * n1.norm() * n2.norm()) ++sharp;
      }
    }
    mc.feature = 2 * sharp > c.edges();
    model.chains.push_back(std::move(mc));
  }
  for (const Layout_patch& lp : layout.patches) {
    Model_patch mp;
    mp.patch = lp.patch;
    mp.corners = lp.corners;
    for (int s = 0; s < 4; ++s)
      for (const Layout_side_piece& p : lp.sides[s]) mp.sides[s].push_back({p.chain, p.reversed, p.first});
    model.patches.push_back(std::move(mp));
  }
  return model;
}

inline Point_3 project_out(const Point_3& d, const Point_3& unit_normal) {
  return d - d.dot(unit_normal) * unit_normal;
}

// The area vector of the quad a b c d (the cross product of its diagonals, halved).
inline Point_3 quad_normal(const Point_3& a, const Point_3& b, const Point_3& c, const Point_3& d) {
  return 0.5 * (c - a).cross(d - b);
}

// The smallest angle between a cross-boundary tangent and the side (tangential shear limit), and
// the smallest component into the patch, relative to the mean grid spacing across the side.
constexpr double min_cross_angle = 0.5235987755982988;  // 30 degrees
constexpr double min_cross_length = 0.25;

// The cross-boundary tangent `d` at a side vertex, made to point into the patch's side of the
// side with an angle of at least `min_cross_angle` to the side's tangent `along` and a component
// across the side of at least `min_cross_length * spacing`: the frame (along, d), oriented by
// `unit_normal` (u x v for `u_along`, else v x u reversed), is then a proper one. Its components
// along `unit_normal` are kept; nothing changes if `d` is already so.
inline Point_3 limit_shear(const Point_3& d, const Point_3& along, const Point_3& unit_normal, bool u_along,
                           double spacing) {
  Point_3 a = project_out(along, unit_normal);
  if (!(a.norm() > 0)) return d;
  a.normalize();
  const Point_3 w = u_along ? unit_normal.cross(a) : a.cross(unit_normal);  // across, into the patch
  const double alpha = d.dot(a), beta = d.dot(w), gamma = d.dot(unit_normal);
  const double in_plane = std::sqrt(alpha * alpha + beta * beta);
  const double beta_min = std::max(std::sin(min_cross_angle) * in_plane, min_cross_length * spacing);
  if (beta >= beta_min) return d;
  // Keep the magnitude in the plane (at least the one across), the side of the shear, and turn it.
  const double length = std::max(in_plane, beta_min);
  const double new_beta = std::max(beta_min, std::sin(min_cross_angle) * length);
  const double new_alpha = std::copysign(std::sqrt(std::max(0.0, length * length - new_beta * new_beta)), alpha);
  return new_alpha * a + new_beta * w + gamma * unit_normal;
}

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_WATERTIGHT_FRAME_H
