// Watertight fitting: one bicubic B-spline surface per patch such that neighbouring surfaces share
// their boundary curves exactly, T-junctions included, interpolating every mesh vertex, with
// tangent-plane continuity at the boundary vertices of smooth boundaries; and the measure of the
// gaps and normal jumps across boundaries. Beyond section 5 of Gunpinar et al., Feature-aware
// partitions from motorcycle graph (CAD 2014), which fits each patch alone (fit_patches.h): those
// surfaces meet only at the grid points (doc/bspline.md has the derivation and the figures).
//
// Construction.
//  1. The layout (qmp/partition_layout.h): boundary chains between junctions (patch corners).
//  2. One tangent per chain end: a central difference where the chain continues straight through
//     the junction (the other edge of a regular vertex, valence 4 inside or 3 on the border, is a
//     boundary edge too), so that the chains of one patch side meet with C1 continuity; a one-sided
//     difference otherwise. At a junction inside the mesh where only smooth chains meet, all its
//     chain tangents are projected into one plane (normal to the straight line's tangents, else the
//     vertex normal), so that every patch there has the same tangent plane.
//  3. One curve per chain: the complete cubic spline through its vertices with those end tangents
//     (Bspline_surface.h).
//  4. Per patch, the knots along u are the grid parameters with triple knots at the junctions of
//     its bottom and top sides, along v those of its left and right sides. Rows of the grid are
//     interpolated along u (two-stage tensor-product interpolation, as the paper's): the bottom and
//     top rows with the sides' own conditions (breaks at their junctions, the chain tangents), so
//     that they are the chain curves; inner rows with cross-boundary tangents of the left and right
//     sides as end conditions. Then the columns of those control points along v, with the left and
//     right sides' conditions for the first and last columns (so that they are the chain curves)
//     and, for inner columns, the control points of the interpolated cross-boundary tangents of
//     the bottom and top sides. Result: S(i, j) = P(i, j) at every grid point, the boundary over
//     each chain is that chain's curve (the same data and the same linear solve on both sides, so
//     the same curve up to rounding), and the cross-boundary derivative at every side grid vertex
//     is the prescribed one.
//  5. Cross-boundary tangents: a one-sided difference of the grid, projected, on smooth chains,
//     into the plane normal to n - (n.t)t (n the mesh's vertex normal, t the chain's tangent):
//     both patches then have the tangent plane of that normal at every boundary vertex (G1 at the
//     vertices exactly, between them approximately, measured by `measure_continuity()`). On
//     feature chains and the border nothing is projected: a feature stays sharp.
//  6. No folds (issue 12). The surface's normal S_u x S_v along a side is that of the side's
//     tangent and the interpolated cross tangent; where a mesh quad is sheared (its cross edge
//     nearly along the side, 175 degrees between the grid edges on part_qf) or degenerate, the
//     one-sided difference of step 5 is nearly parallel to the side or tiny, and the interpolant
//     between two vertices turns over: a 150-180 degree normal jump within one boundary edge,
//     while the jump at the vertices is zero. So every cross tangent is limited (`limit_shear()`):
//     at least 30 degrees from the side (its curve's tangent there, which a turned end tangent may
//     bend away from the chord: limited against the chord, a tangent could end up on the wrong side
//     of the curve, a 180-degree jump at the vertex itself), on the patch's side of it (oriented by the prescribed
//     plane, else by the normal of the patch's quads at the vertex), and a component across the
//     side of at least a quarter of the side's mean grid spacing; in the prescribed plane it stays
//     there, so G1 at the vertices is kept, and a tangent that satisfies this is left alone. The
//     same fold comes from a patch corner whose corner quad is reflex or flat (a T-junction on a
//     valence 3 vertex): its two side tangents, the chains' one-sided differences, then turn the
//     wrong way. At such a junction the chain end tangents are turned about the normal so that
//     every corner there turns by 30 to 150 degrees (one common shift of the corner angles between
//     the tangents that stay: feature and border chains; a patch whose side runs through a
//     T-junction may bend there by up to 15 degrees), unless a tangent would turn by over 90
//     degrees (its curve would hook within its end edge). A corner already inverted (its turn over
//     180 degrees where the turns around the junction add up to more than one turn) is counted as
//     the negative turn it is, so that the bounds turn it back; and between two fixed ends (a
//     feature curve through the junction) the corners turn in the plane of their own corner quads,
//     not in the junction's mean plane, which lies between the two sides of the feature and left
//     such corners inverted. Where even that would turn a tangent by over 90 degrees, the corners
//     may get thinner (down to 5 degrees). The chain curves are built after that, so both patches
//     of a chain still share its curve.
//  7. No folds within a cell of a side (`unfold_sides()`). The normal along a side depends only on
//     the chain's curve (S_u, for a bottom side) and on the cross derivative there (S_v, the spline
//     through the side's cross tangents, with the adjacent chains' tangents at its ends): no inner
//     control point enters it. Where the corner quad is flat (its angle at the side's second vertex
//     near 180 degrees: 13, 179, 25, 144 on spool_qf), the side's first edge runs a few degrees
//     from the adjacent side, S_v stays near that side over the edge, and the curve's component
//     across it, at least 30 degrees' worth at both ends (step 6), must average the chord's few
//     degrees: it changes sign inside the edge, and the surface folds there. Such a cell gets five
//     knots, and five across in the cell next to the side (the surface does not change; the change
//     below then stays in a strip a sixth of a quad wide, and so does the deviation), and the poles of the cross row
//     that belong to the basis functions living in that cell alone are set by least squares so that S_v follows the
//     curve: the interpolation, in the frame that turns with the curve, of its values at the cell's two vertices. Those
//     basis functions vanish at the grid parameters, and the side rows and the columns next to the other sides are not
//     touched: the grid points, the chain curves, the cross tangents at every vertex (G1 there) and the adjacent sides'
//     cross derivatives stay. Left: folds at a junction itself (a corner whose chains leave in nearly the same
//     direction, or between feature chains a few degrees apart) and at the mesh's own inverted quads, which any
//     interpolant folds over (recorded in benchmark/README.md).
#ifndef QMP_BSPLINE_FIT_WATERTIGHT_H
#define QMP_BSPLINE_FIT_WATERTIGHT_H

#include <qmp/bspline/Bspline_surface.h>
#include <qmp/bspline/Watertight_model.h>
#include <qmp/bspline/parameters.h>
#include <qmp/partition_layout.h>
#include <boost/math/constants/constants.hpp>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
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

// The vertex w0 that continues the edge (w1, v) straight through v, if the mesh is regular there.
template <typename FaceGraph>
bool straight_continuation(const FaceGraph& g, typename boost::graph_traits<FaceGraph>::vertex_descriptor v,
                           typename boost::graph_traits<FaceGraph>::vertex_descriptor w1,
                           typename boost::graph_traits<FaceGraph>::vertex_descriptor& w0) {
  const auto found = halfedge(w1, v, g);
  if (!found.second) return false;
  const auto h = found.first;  // w1 -> v
  if (CGAL::is_border(v, g)) {
    if (degree(v, g) != 3 || !CGAL::is_border_edge(h, g)) return false;
    for (auto k : CGAL::halfedges_around_target(v, g))
      if (source(k, g) != w1 && CGAL::is_border_edge(k, g)) {
        w0 = source(k, g);
        return true;
      }
    return false;
  }
  if (degree(v, g) != 4) return false;
  const auto h2 = opposite(next(h, g), g);
  w0 = source(opposite(next(h2, g), g), g);
  return true;
}

// Knot insertion (Boehm) into a cubic with knots `knots` and control points `line`: the curve does
// not change; it gets one more control point.
inline void insert_knot(std::vector<double>& knots, std::vector<Point_3>& line, double t) {
  const int k = find_span(knots, t);  // knots[k] <= t < knots[k + 1]
  std::vector<Point_3> out;
  out.reserve(line.size() + 1);
  for (int i = 0; i <= k - 3; ++i) out.push_back(line[i]);
  for (int i = k - 2; i <= k; ++i) {
    const double alpha = (t - knots[i]) / (knots[i + 3] - knots[i]);
    out.push_back(alpha * line[i] + (1 - alpha) * line[i - 1]);
  }
  for (int i = k; i < static_cast<int>(line.size()); ++i) out.push_back(line[i]);
  line = std::move(out);
  knots.insert(knots.begin() + k + 1, t);
}

// The surface `s` with the knots `ts` inserted along u (`along_u`) or v: the same surface.
inline Bspline_surface refined(const Bspline_surface& s, const std::vector<double>& ts, bool along_u) {
  std::vector<double> ku = s.knots_u(), kv = s.knots_v();
  const int pu = s.poles_u(), pv = s.poles_v();
  std::vector<std::vector<Point_3>> lines(along_u ? pv : pu);
  for (std::size_t l = 0; l < lines.size(); ++l)
    for (int i = 0; i < (along_u ? pu : pv); ++i)
      lines[l].push_back(along_u ? s.pole(i, static_cast<int>(l)) : s.pole(static_cast<int>(l), i));
  std::vector<double>& k = along_u ? ku : kv;
  for (double t : ts) {
    for (auto& line : lines) {
      std::vector<double> copy = k;
      insert_knot(copy, line, t);
    }
    k.insert(k.begin() + find_span(k, t) + 1, t);
  }
  const int nu = static_cast<int>(ku.size()) - 4, nv = static_cast<int>(kv.size()) - 4;
  std::vector<Point_3> poles(static_cast<std::size_t>(nu) * nv);
  for (int b = 0; b < nv; ++b)
    for (int a = 0; a < nu; ++a) poles[static_cast<std::size_t>(b) * nu + a] = along_u ? lines[b][a] : lines[a][b];
  return Bspline_surface(std::move(ku), std::move(kv), std::move(poles));
}

// Knots added in a side cell that folds (`unfold_sides()`), evenly inside it: enough for basis
// functions that live inside the cell alone (zero at both its grid parameters), three in an
// inner cell.
constexpr int unfold_knots = 5;
// A side cell folds where the surface's normal leaves the normals at the cell's two grid vertices
// (interpolated) by more than this.
constexpr double unfold_angle = 0.5235987755982988;  // 30 degrees

// Side `side` of `s` at parameter t along it: the derivative along the side and the one across.
inline void side_derivatives(const Bspline_surface& s, int side, double t, Point_3& along, Point_3& across) {
  const double u = side % 2 == 0 ? t : side == 1 ? s.spans_u() : 0.0;
  const double v = side % 2 == 1 ? t : side == 2 ? s.spans_v() : 0.0;
  const auto d = s.evaluate(u, v, 1);
  along = side % 2 == 0 ? d.du : d.dv;
  across = side % 2 == 0 ? d.dv : d.du;
}

// The unit normal of the side cell at t, as the normal du x dv.
inline Point_3 side_normal(int side, const Point_3& along, const Point_3& across) {
  const Point_3 n = side % 2 == 0 ? along.cross(across) : across.cross(along);
  return n.norm() > 0 ? Point_3(n.normalized()) : n;
}

// Removes the folds between the grid vertices of the sides of `s`. The normal along a side is
// that of the side's curve and of the cross-boundary derivative there, which interpolates the
// cross tangents at the side's vertices; where the curve turns within a cell faster than that
// spline (a flat or reflex corner quad, whose first edge runs nearly along the adjacent side, or
// a curve turned at a junction), the two become parallel and the surface turns over. In such a
// cell, knots are inserted, along the side and across in the cell next to it (the surface does
// not change), and the control points of the cross row
// (the second row from the side) that belong to basis functions living inside the cell alone are
// set, by least squares, so that the cross derivative follows the interpolation of its values at
// the cell's ends in the frame that moves with the curve (along it, across it, along the normal
// interpolated between the ends). The grid vertices, the side curves and the cross tangents at
// every grid vertex stay as they were (those basis functions vanish there, and the rows and
// columns of the sides and their neighbours in the other direction are not touched).
inline Bspline_surface unfold_sides(const Bspline_surface& s0) {
  struct Cell {
    int side, cell;
  };
  const double cos_bound = std::cos(unfold_angle);
  const int samples = 16;
  std::vector<Cell> folded;
  std::vector<int> cells_u, cells_v;
  auto ends = [&](const Bspline_surface& s, int side, int k, Point_3 a[2], Point_3 c[2], Point_3 n[2]) {
    const double eps = 1e-9;
    side_derivatives(s, side, k, a[0], c[0]);
    side_derivatives(s, side, k + 1 - eps, a[1], c[1]);  // the left limit at a junction
    for (int e = 0; e < 2; ++e) n[e] = side_normal(side, a[e], c[e]);
    return n[0].norm() > 0 && n[1].norm() > 0 && n[0].dot(n[1]) > 0;
  };
  auto mean_normal = [](const Point_3 n[2], double lambda) {
    const Point_3 m = (1 - lambda) * n[0] + lambda * n[1];
    return Point_3(m.normalized());
  };
  for (int side = 0; side < 4; ++side) {
    const int length = side % 2 == 0 ? s0.spans_u() : s0.spans_v();
    for (int k = 0; k < length; ++k) {
      Point_3 a[2], c[2], n[2];
      if (!ends(s0, side, k, a, c, n)) continue;
      bool folds = false;
      for (int q = 1; q < samples && !folds; ++q) {
        const double lambda = static_cast<double>(q) / samples;
        Point_3 along, across;
        side_derivatives(s0, side, k + lambda, along, across);
        folds = !(side_normal(side, along, across).dot(mean_normal(n, lambda)) > cos_bound);
      }
      if (!folds) continue;
      folded.push_back({side, k});
      (side % 2 == 0 ? cells_u : cells_v).push_back(k);
      // Knots across too, in the cell next to the side: the cross row's basis function then
      // lives in a thin strip along the side, and the surface changes only there.
      if (side == 0 || side == 2) cells_v.push_back(side == 0 ? 0 : s0.spans_v() - 1);
      if (side == 1 || side == 3) cells_u.push_back(side == 3 ? 0 : s0.spans_u() - 1);
    }
  }
  if (folded.empty()) return s0;
  Bspline_surface s = s0;
  for (int dir = 0; dir < 2; ++dir) {
    std::vector<int>& cells = dir == 0 ? cells_u : cells_v;
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    std::vector<double> ts;
    for (int k : cells)
      for (int r = 1; r <= unfold_knots; ++r) ts.push_back(k + static_cast<double>(r) / (unfold_knots + 1));
    if (!ts.empty()) s = refined(s, ts, dir == 0);
  }
  std::vector<Point_3> poles = s.poles();
  const int pu = s.poles_u(), pv = s.poles_v();
  for (const Cell& f : folded) {
    const bool u_side = f.side % 2 == 0;
    const std::vector<double>& along_knots = u_side ? s.knots_u() : s.knots_v();
    const std::vector<double>& across_knots = u_side ? s.knots_v() : s.knots_u();
    const int along_poles = u_side ? pu : pv, across_poles = u_side ? pv : pu;
    // The basis functions along the side that live inside the cell, away from the columns that
    // carry the adjacent sides and their cross derivatives.
    std::vector<int> bumps;
    for (int i = 2; i + 2 < along_poles; ++i)
      if (along_knots[i] >= f.cell && along_knots[i + 4] <= f.cell + 1) bumps.push_back(i);
    if (bumps.empty()) continue;
    // The cross row and the derivative of its basis function at the side.
    const bool at_start = f.side == 0 || f.side == 3;
    const int row = at_start ? 1 : across_poles - 2;
    double d[3][4];
    const double at = at_start ? 0.0 : across_knots.back();
    const int span = find_span(across_knots, at, !at_start);
    basis_derivatives(across_knots, span, at, 1, d);
    const double factor = d[1][row - (span - 3)];
    Point_3 a[2], c[2], n[2];
    if (!ends(s, f.side, f.cell, a, c, n)) continue;
    // The cross derivative at the ends, in the frame (along, across, normal).
    auto frame = [&](const Point_3& along, const Point_3& normal, Point_3& t, Point_3& w, Point_3& nn) {
      t = along.normalized();
      nn = project_out(normal, t);
      if (!(nn.norm() > 0)) return false;
      nn.normalize();
      w = u_side ? nn.cross(t) : t.cross(nn);
      return true;
    };
    double coef[2][3];
    bool ok = a[0].norm() > 0 && a[1].norm() > 0;
    for (int e = 0; e < 2 && ok; ++e) {
      Point_3 t = Point_3::Zero(), w = Point_3::Zero(), nn = Point_3::Zero();
      ok = frame(a[e], n[e], t, w, nn);
      coef[e][0] = c[e].dot(t), coef[e][1] = c[e].dot(w), coef[e][2] = c[e].dot(nn);
      ok = ok && coef[e][1] > 0;
    }
    if (!ok) continue;
    const int nb = static_cast<int>(bumps.size());
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(samples - 1 + nb, nb);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(samples - 1 + nb, 3);
    for (int q = 1; q < samples && ok; ++q) {
      const double lambda = static_cast<double>(q) / samples, t_along = f.cell + lambda;
      Point_3 along, across, t = Point_3::Zero(), w = Point_3::Zero(), nn = Point_3::Zero();
      side_derivatives(s, f.side, t_along, along, across);
      ok = along.norm() > 0 && frame(along, mean_normal(n, lambda), t, w, nn);
      if (!ok) break;
      const Point_3 target = ((1 - lambda) * coef[0][0] + lambda * coef[1][0]) * t +
                             ((1 - lambda) * coef[0][1] + lambda * coef[1][1]) * w +
                             ((1 - lambda) * coef[0][2] + lambda * coef[1][2]) * nn;
      double e[3][4];
      const int sp = find_span(along_knots, t_along);
      basis_derivatives(along_knots, sp, t_along, 0, e);
      for (int j = 0; j < 4; ++j) {
        const auto it = std::find(bumps.begin(), bumps.end(), sp - 3 + j);
        if (it != bumps.end()) m(q - 1, it - bumps.begin()) = factor * e[0][j];
      }
      rhs.row(q - 1) = (target - across).transpose();
    }
    if (!ok) continue;
    // A little damping, for cells where the bumps are nearly dependent at the samples.
    const double damping = 1e-3 * m.norm() / std::sqrt(static_cast<double>(nb));
    for (int k = 0; k < nb; ++k) m(samples - 1 + k, k) = damping;
    const Eigen::MatrixXd delta = m.colPivHouseholderQr().solve(rhs);
    for (int k = 0; k < nb; ++k) {
      const int i = bumps[k];
      const std::size_t index =
          u_side ? static_cast<std::size_t>(row) * pu + i : static_cast<std::size_t>(i) * pu + row;
      poles[index] += delta.row(k).transpose();
    }
  }
  return Bspline_surface(s.knots_u(), s.knots_v(), std::move(poles));
}

}  // namespace internal

/// Fits the watertight model of the structured partition `face_patch` of the quad mesh `g`
/// (construction above).
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map} the points of `g` \cgalParamNEnd
///   \cgalParamNBegin{feature_angle} a chain whose dihedral angle exceeds this (radians) on most of
///     its edges is a feature curve: left sharp (default 0.4) \cgalParamNEnd
/// \cgalNamedParamsEnd
/// \throws Partition_failure if a patch is not an m x n grid of quads.
template <typename FaceGraph, typename FacePatchMap,
          typename NamedParameters = qmp::parameters::Default_named_parameters>
Watertight_model fit_watertight(const FaceGraph& g, FacePatchMap face_patch,
                                const NamedParameters& np = qmp::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using GT = boost::graph_traits<FaceGraph>;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  const double feature_angle = choose_parameter(get_parameter(np, qmp::internal_np::feature_angle), 0.4);
  const auto vim = CGAL::get_initialized_vertex_index_map(g);

  const Partition_layout<FaceGraph> layout = compute_partition_layout(g, face_patch);
  internal::Watertight_frame frame;
  Watertight_model model = internal::model_topology(g, layout, vpm, feature_angle, frame);
  const std::vector<Point_3>& P = frame.points;
  std::vector<typename GT::vertex_descriptor> vertex_of(num_vertices(g));
  for (auto v : vertices(g)) vertex_of[get(vim, v)] = v;

  // 2. Chain end tangents (with respect to the chain parameter, along the chain).
  const std::size_t nc = model.chains.size();
  std::vector<Point_3> d0(nc), d1(nc);
  std::vector<char> straight0(nc, 0), straight1(nc, 0);
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> boundary_edge;
  for (std::size_t c = 0; c < nc; ++c) {
    const auto& vs = model.chains[c].vertices;
    for (std::size_t k = 0; k + 1 < vs.size(); ++k) boundary_edge[std::minmax(vs[k], vs[k + 1])] = c;
  }
  auto end_tangent = [&](std::size_t v, std::size_t w1, std::size_t w2, bool has_w2, char& straight) -> Point_3 {
    // The tangent at v pointing towards w1.
    typename GT::vertex_descriptor w0;
    if (internal::straight_continuation(g, vertex_of[v], vertex_of[w1], w0) &&
        boundary_edge.count(std::minmax(v, static_cast<std::size_t>(get(vim, w0))))) {
      straight = 1;
      return 0.5 * (P[w1] - P[get(vim, w0)]);
    }
    return has_w2 ? Point_3(0.5 * (-3 * P[v] + 4 * P[w1] - P[w2])) : Point_3(P[w1] - P[v]);
  };
  for (std::size_t c = 0; c < nc; ++c) {
    const auto& vs = model.chains[c].vertices;
    const std::size_t k = vs.size() - 1;
    d0[c] = end_tangent(vs[0], vs[1], k >= 2 ? vs[2] : vs[1], k >= 2, straight0[c]);
    d1[c] = -end_tangent(vs[k], vs[k - 1], k >= 2 ? vs[k - 2] : vs[k - 1], k >= 2, straight1[c]);
  }
  // One tangent plane at each junction inside the mesh where only smooth chains meet.
  {
    struct End {
      std::size_t chain;
      bool last;
    };
    std::map<std::size_t, std::vector<std::pair<std::size_t, int>>> corners_at;  // (patch, corner)
    for (std::size_t p = 0; p < model.patches.size(); ++p)
      for (int k = 0; k < 4; ++k) corners_at[model.patches[p].corners[k]].push_back({p, k});
    std::map<std::size_t, std::vector<End>> ends;
    for (std::size_t c = 0; c < nc; ++c) {
      ends[model.chains[c].vertices.front()].push_back({c, false});
      ends[model.chains[c].vertices.back()].push_back({c, true});
    }
    for (const auto& entry : ends) {
      const std::size_t v = entry.first;
      bool smooth = frame.smooth[v] != 0;
      for (const End& e : entry.second)
        smooth = smooth && !model.chains[e.chain].feature && !model.chains[e.chain].on_border();
      if (!smooth) continue;
      std::vector<Point_3> lines;
      for (const End& e : entry.second)
        if (e.last ? straight1[e.chain] : straight0[e.chain]) lines.push_back((e.last ? d1 : d0)[e.chain]);
      Point_3 normal = frame.normals[v];
      if (!lines.empty() && lines[0].norm() > 0) normal = internal::project_out(normal, lines[0].normalized());
      if (normal.norm() < 0.5) continue;  // the line leaves the mesh's tangent plane by over 60 degrees
      for (std::size_t i = 1; i < lines.size(); ++i) {
        const Point_3 cross = lines[0].cross(lines[i]);
        if (cross.norm() > 1e-3 * lines[0].norm() * lines[i].norm()) {
          normal = cross.dot(frame.normals[v]) < 0 ? Point_3(-cross) : cross;
          break;
        }
      }
      if (!(normal.norm() > 0)) continue;
      normal.normalize();
      std::vector<Point_3> saved;
      for (const End& e : entry.second) {
        Point_3& d = (e.last ? d1 : d0)[e.chain];
        saved.push_back(d);
        d = internal::project_out(d, normal);
      }
      // Every patch with a corner here must keep a proper corner: its u and v side tangents in
      // the mesh's orientation, not (nearly) parallel. Otherwise keep the tangents as they were.
      bool proper = true;
      for (const auto& corner : corners_at[v]) {
        const Model_patch& mp = model.patches[corner.first];
        auto start = [&](int s) {
          const Model_side_piece& p = mp.sides[s].front();
          return p.reversed ? Point_3(-d1[p.chain]) : d0[p.chain];
        };
        auto end = [&](int s) {
          const Model_side_piece& p = mp.sides[s].back();
          return p.reversed ? Point_3(-d0[p.chain]) : d1[p.chain];
        };
        Point_3 tu, tv;
        switch (corner.second) {
          case 0:
            tu = start(0), tv = start(3);
            break;
          case 1:
            tu = end(0), tv = start(1);
            break;
          case 2:
            tu = end(2), tv = end(1);
            break;
          default:
            tu = start(2), tv = end(3);
            break;
        }
        if (!(tu.cross(tv).dot(normal) > 0.1 * tu.norm() * tv.norm())) proper = false;
      }
      if (!proper) {
        for (std::size_t i = 0; i < entry.second.size(); ++i)
          (entry.second[i].last ? d1 : d0)[entry.second[i].chain] = saved[i];
        continue;
      }
      frame.plane[v] = normal;
    }
  }
  // Proper patch corners. A patch's corner frame (its two side tangents there) must turn like the
  // mesh (u x v along the normal of the patch's corner quad, or the junction's prescribed plane)
  // by at least `min_cross_angle`: otherwise the surface folds over within the corner's edges
  // (a reflex or nearly flat corner quad, its one-sided differences running along the mesh
  // edges). Such a corner gets the tangent of one of its sides turned (within that normal's plane,
  // `limit_shear()`), a side on a smooth inner chain, when that leaves fewer improper corners at
  // the junction; the chain's curve follows, for both its patches.
  {
    struct Corner_ref {
      std::size_t patch;
      int corner;
    };
    std::map<std::size_t, std::vector<Corner_ref>> corners_at;
    for (std::size_t p = 0; p < model.patches.size(); ++p)
      for (int k = 0; k < 4; ++k) corners_at[model.patches[p].corners[k]].push_back({p, k});
    // The chain tangent ends of a corner (u side first), with the sign that makes them point
    // along +u and +v.
    struct End_ref {
      Point_3* d;
      double sign;
      std::size_t chain;
    };
    auto corner_ends = [&](const Corner_ref& c, End_ref& eu, End_ref& ev) {
      const Model_patch& mp = model.patches[c.patch];
      auto start = [&](int s) -> End_ref {
        const Model_side_piece& p = mp.sides[s].front();
        return p.reversed ? End_ref{&d1[p.chain], -1.0, p.chain} : End_ref{&d0[p.chain], 1.0, p.chain};
      };
      auto end = [&](int s) -> End_ref {
        const Model_side_piece& p = mp.sides[s].back();
        return p.reversed ? End_ref{&d0[p.chain], -1.0, p.chain} : End_ref{&d1[p.chain], 1.0, p.chain};
      };
      switch (c.corner) {
        case 0:
          eu = start(0), ev = start(3);
          break;
        case 1:
          eu = end(0), ev = start(1);
          break;
        case 2:
          eu = end(2), ev = end(1);
          break;
        default:
          eu = start(2), ev = end(3);
          break;
      }
    };
    auto corner_normal = [&](const Corner_ref& c, std::size_t v) -> Point_3 {
      if (frame.plane[v].squaredNorm() > 0) return frame.plane[v];
      const Patch_grid<FaceGraph>& grid = layout.grids[c.patch];
      const int i = c.corner == 0 || c.corner == 3 ? 0 : grid.cols - 1;
      const int j = c.corner < 2 ? 0 : grid.rows - 1;
      auto at = [&](int a, int b) -> const Point_3& { return P[get(vim, grid.vertex(a, b))]; };
      Point_3 nq = internal::quad_normal(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      if (!(nq.norm() > 0)) nq = frame.normals[v];
      return nq.norm() > 0 ? Point_3(nq.normalized()) : nq;
    };
    auto improper = [&](const Corner_ref& c, std::size_t v) {
      End_ref eu{}, ev{};
      corner_ends(c, eu, ev);
      const Point_3 tu = eu.sign * *eu.d, tv = ev.sign * *ev.d, nq = corner_normal(c, v);
      return !(tu.cross(tv).dot(nq) >= std::sin(internal::min_cross_angle) * 0.999 * tu.norm() * tv.norm());
    };
    const double lo = internal::min_cross_angle;
    const double max_corner_turn = boost::math::constants::pi<double>() / 2;
    for (const auto& entry : corners_at) {
      const std::size_t v = entry.first;
      const std::vector<Corner_ref>& cs = entry.second;
      bool any = false;
      for (const Corner_ref& c : cs) any = any || improper(c, v);
      if (!any) continue;
      Point_3 normal = frame.plane[v];
      if (!(normal.squaredNorm() > 0)) {
        normal = Point_3::Zero();
        for (const Corner_ref& c : cs) normal += corner_normal(c, v);
        if (!(normal.norm() > 0)) continue;
        normal.normalize();
      }
      // The corners in counter-clockwise order: the next corner's u end is this one's v end.
      // In directions away from v (signs `away`), counter-clockwise: corners 0 and 2 turn from
      // their u side to their v side, corners 1 and 3 from v to u.
      const std::size_t k = cs.size();
      std::vector<End_ref> eu(k), ev(k);
      for (std::size_t i = 0; i < k; ++i) {
        End_ref a{}, b{};
        corner_ends(cs[i], a, b);
        a.sign = a.d == &d0[a.chain] ? 1.0 : -1.0;
        b.sign = b.d == &d0[b.chain] ? 1.0 : -1.0;
        if (cs[i].corner % 2 == 0)
          eu[i] = a, ev[i] = b;
        else
          eu[i] = b, ev[i] = a;
      }
      std::vector<int> next(k, -1), previous(k, -1);
      for (std::size_t i = 0; i < k; ++i)
        for (std::size_t j = 0; j < k; ++j)
          if (i != j && ev[i].d == eu[j].d) next[i] = static_cast<int>(j), previous[j] = static_cast<int>(i);
      std::vector<char> done(k, 0);
      for (std::size_t first = 0; first < k; ++first) {
        if (done[first]) continue;
        // A run of corners: a closed cycle, or an open one (a T-junction, the border) from a
        // corner without a previous one.
        std::size_t s0 = first;
        for (std::size_t step = 0; step < k && previous[s0] >= 0 && static_cast<std::size_t>(previous[s0]) != first;
             ++step)
          s0 = previous[s0];
        std::vector<std::size_t> run;
        for (int c = static_cast<int>(s0); c >= 0 && !done[c]; c = next[c]) {
          done[c] = 1;
          run.push_back(c);
        }
        bool closed = next[run.back()] == static_cast<int>(run.front());
        // The run's ends: u end of each corner, then the v end of the last (open runs).
        std::vector<End_ref> ends;
        for (std::size_t c : run) ends.push_back(eu[c]);
        if (!closed) ends.push_back(ev[run.back()]);
        Point_3 e1 = internal::project_out(ends[0].sign * *ends[0].d, normal);
        if (!(e1.norm() > 0)) continue;
        e1.normalize();
        const Point_3 e2 = normal.cross(e1);
        const double two_pi = 2 * boost::math::constants::pi<double>();
        std::vector<double> phi;
        for (const End_ref& e : ends) {
          const Point_3 d = e.sign * *e.d;
          phi.push_back(std::atan2(d.dot(e2), d.dot(e1)));
        }
        std::vector<double> gap;
        double total = 0;
        for (std::size_t i = 0; i < run.size(); ++i) {
          const double to = closed && i + 1 == run.size() ? phi[0] : phi[i + 1];
          gap.push_back(std::fmod(to - phi[i] + 2 * two_pi, two_pi));
          total += gap.back();
        }
        auto free_end = [&](const End_ref& e) {
          return !model.chains[e.chain].feature && !model.chains[e.chain].on_border();
        };
        const bool t_junction = !closed && !CGAL::is_border(vertex_of[v], g) && ends.front().d != ends.back().d &&
                                (free_end(ends.front()) || free_end(ends.back()));
        {
          // An inverted corner (u x v against the normal, its side tangents swapped) shows as a
          // turn of over pi: taken as the negative turn that it is, largest first, until the
          // turns around v make at most one turn. The bounds then turn it back.
          std::vector<std::size_t> order(gap.size());
          for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
          std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gap[a] > gap[b]; });
          for (std::size_t i : order) {
            if (total < two_pi + (closed ? 1e-6 : 0.0) || gap[i] <= 0.5 * two_pi) break;
            gap[i] -= two_pi;
            total -= two_pi;
          }
        }
        if (t_junction && total < two_pi) {
          // A T-junction: the patch whose side runs through v closes the turn, its side may bend
          // there by half the angle limit.
          gap.push_back(two_pi - total);
          total = two_pi;
          closed = true;
        }
        if (closed && std::abs(total - two_pi) > 1e-6) continue;  // not one turn around v
        // Fixed directions: feature and border chains, the ends of an open run; between two
        // fixed ones, the gaps keep their sum and are brought into their bounds by one shift.
        std::vector<char> fixed(ends.size(), 0);
        for (std::size_t i = 0; i < ends.size(); ++i) fixed[i] = !free_end(ends[i]);
        if (!closed) fixed.front() = fixed.back() = 1;
        std::size_t start = 0;
        while (start < ends.size() && !fixed[start]) ++start;
        if (start == ends.size()) start = 0;  // all free: keep the first end's direction
        const std::size_t g_count = gap.size(), e_count = ends.size();
        std::size_t fixed_count = 0;
        for (char f : fixed) fixed_count += f ? 1 : 0;
        // Between two fixed ends (a feature curve through v, the border) the corners lie on one
        // side of it: they turn in the plane of their own corner quads, not in the junction's
        // mean plane, which is far from both sides of a sharp feature (their tangents turned in
        // it leave the corners inverted in their own planes).
        const bool local = fixed_count >= 2;
        for (std::size_t i0 = 0; i0 < g_count;) {
          // The gaps from fixed end (start + i0) to the next fixed end.
          std::size_t i1 = i0 + 1;
          while (i1 < g_count && !fixed[(start + i1) % e_count]) ++i1;
          if (!closed && start + i1 > g_count) break;
          const std::size_t first_gap = i0;
          i0 = i1;
          Point_3 plane = normal;
          if (local) {
            Point_3 sum_normal = Point_3::Zero();
            for (std::size_t i = first_gap; i < i1; ++i) {
              const std::size_t q = (start + i) % g_count;
              if (q < run.size()) sum_normal += corner_normal(cs[run[q]], v);
            }
            if (sum_normal.norm() > 0) plane = sum_normal.normalized();
          }
          Point_3 f1 = internal::project_out(
              ends[(start + first_gap) % e_count].sign * *ends[(start + first_gap) % e_count].d, plane);
          if (!(f1.norm() > 0)) continue;
          f1.normalize();
          const Point_3 f2 = plane.cross(f1);
          std::vector<double> seg_phi, seg_gap;
          for (std::size_t i = first_gap; i <= i1; ++i) {
            const End_ref& e = ends[(start + i) % e_count];
            const Point_3 d = e.sign * *e.d;
            seg_phi.push_back(std::atan2(d.dot(f2), d.dot(f1)));
          }
          double sum = 0, seg_sum = 0;
          for (std::size_t i = first_gap; i < i1; ++i) {
            const std::size_t q = (start + i) % g_count;
            sum += gap[q];
            const std::size_t k = i - first_gap;
            seg_gap.push_back(local ? std::fmod(seg_phi[k + 1] - seg_phi[k] + 2 * two_pi, two_pi) : gap[q]);
            seg_sum += seg_gap.back();
          }
          if (local) {
            // The segment turns as in the junction's plane, up to the inverted corners.
            while (seg_sum > sum + 0.5 * two_pi) {
              const auto largest = std::max_element(seg_gap.begin(), seg_gap.end());
              if (*largest <= 0.5 * two_pi) break;
              *largest -= two_pi;
              seg_sum -= two_pi;
            }
            sum = seg_sum;
          }
          // A tangent turned far from its chain's chord makes the curve hook within its end
          // edge: then the corners may get thinner (down to a sixth of the angle limit, the
          // surface's sides then unfold within their cells, `unfold_sides()`), else the segment
          // is left as it was.
          std::vector<double> new_phi(i1 - first_gap + 1, seg_phi[0]);
          bool moderate = false;
          for (double thinner : {1.0, 0.5, 1.0 / 6}) {
            const double lo_t = thinner * lo;
            auto bound_hi = [&](std::size_t q) {
              return q < run.size() ? boost::math::constants::pi<double>() - lo_t
                                    : boost::math::constants::pi<double>() + 0.5 * lo_t;
            };
            double b_lo = 0, b_hi = 0;
            for (std::size_t i = first_gap; i < i1; ++i) {
              const std::size_t q = (start + i) % g_count;
              b_lo += lo_t, b_hi += bound_hi(q);
            }
            auto shifted = [&](double lambda, std::size_t i) {
              const std::size_t q = (start + i) % g_count;
              return std::min(bound_hi(q), std::max(lo_t, seg_gap[i - first_gap] + lambda));
            };
            double lambda = 0;
            if (b_lo <= sum && sum <= b_hi) {
              double lo_l = -two_pi, hi_l = two_pi;
              for (int it = 0; it < 100; ++it) {
                double r = 0;
                for (std::size_t i = first_gap; i < i1; ++i) r += shifted(0.5 * (lo_l + hi_l), i);
                (r < sum ? lo_l : hi_l) = 0.5 * (lo_l + hi_l);
              }
              lambda = 0.5 * (lo_l + hi_l);
            }
            const double rest = sum < b_lo   ? (sum - b_lo) / (i1 - first_gap)
                                : sum > b_hi ? (sum - b_hi) / (i1 - first_gap)
                                             : 0;
            moderate = true;
            for (std::size_t i = first_gap; i < i1; ++i) {
              const std::size_t q = (start + i) % g_count, k = i - first_gap;
              const double g_new = sum < b_lo ? lo_t + rest : sum > b_hi ? bound_hi(q) + rest : shifted(lambda, i);
              new_phi[k + 1] = new_phi[k] + g_new;
              if ((i + 1 < i1 || !fixed[(start + i1) % e_count]) &&
                  std::abs(std::remainder(new_phi[k + 1] - seg_phi[k + 1], two_pi)) > max_corner_turn)
                moderate = false;
            }
            if (moderate) break;
          }
          if (!moderate) continue;
          for (std::size_t i = first_gap + 1; i <= i1; ++i) {
            const End_ref& e = ends[(start + i) % e_count];
            if (fixed[(start + i) % e_count]) continue;
            const double angle = new_phi[i - first_gap];
            const Point_3 d = e.sign * *e.d;
            const double along = d.dot(plane);
            const double r = internal::project_out(d, plane).norm();
            const Point_3 turned = r * (std::cos(angle) * f1 + std::sin(angle) * f2) + along * plane;
            *e.d = e.sign * turned;
          }
        }
      }
    }
  }
  // 3. The chain curves; the tangent planes at the inner vertices of smooth chains.
  for (std::size_t c = 0; c < nc; ++c) {
    Model_chain& mc = model.chains[c];
    std::vector<Point_3> pts;
    for (std::size_t v : mc.vertices) pts.push_back(P[v]);
    mc.curve = interpolate_curve(pts, d0[c], d1[c]);
    if (mc.feature || mc.on_border()) continue;
    for (std::size_t k = 1; k + 1 < mc.vertices.size(); ++k) {
      const std::size_t v = mc.vertices[k];
      if (!frame.smooth[v]) continue;
      const Point_3 t = mc.curve.evaluate(static_cast<double>(k), 1);
      Point_3 n = frame.normals[v];
      if (t.norm() > 0) n = internal::project_out(n, t.normalized());
      if (n.norm() >= 0.5) frame.plane[v] = n.normalized();  // else the curve leaves the tangent plane
    }
  }
  // No prescribed plane where it would fold a patch: at a side vertex, the patch's cross tangent
  // (pointing into the patch) must keep pointing into it, n x t with t along the side
  // counter-clockwise, once projected. Decided per vertex, for the patches on both sides.
  for (const Patch_grid<FaceGraph>& grid : layout.grids) {
    const int m = grid.cols, n = grid.rows;
    for (int side = 0; side < 4; ++side) {
      const int length = side % 2 == 0 ? m : n, far = side % 2 == 0 ? n : m;
      auto q = [&](int t, int k) -> const Point_3& {  // k-th grid point inward from side vertex t
        switch (side) {
          case 0:
            return P[get(vim, grid.vertex(t, k))];
          case 1:
            return P[get(vim, grid.vertex(m - k, t))];
          case 2:
            return P[get(vim, grid.vertex(t, n - k))];
          default:
            return P[get(vim, grid.vertex(k, t))];
        }
      };
      const double ccw = side < 2 ? 1.0 : -1.0;
      for (int t = 1; t < length; ++t) {
        const std::size_t v = get(vim, side == 0   ? grid.vertex(t, 0)
                                       : side == 1 ? grid.vertex(m, t)
                                       : side == 2 ? grid.vertex(t, n)
                                                   : grid.vertex(0, t));
        const Point_3 plane = frame.plane[v];
        if (plane.squaredNorm() == 0) continue;
        const Point_3 inward =
            far >= 2 ? Point_3(0.5 * (-3 * q(t, 0) + 4 * q(t, 1) - q(t, 2))) : Point_3(q(t, 1) - q(t, 0));
        const Point_3 along = ccw * (q(t + 1, 0) - q(t - 1, 0));
        const Point_3 w = plane.cross(along);
        const Point_3 projected = internal::project_out(inward, plane);
        if (!(projected.dot(w) > 0.1 * projected.norm() * w.norm())) frame.plane[v] = Point_3::Zero();
      }
    }
  }

  for (Model_chain& mc : model.chains)
    for (std::size_t v : mc.vertices) mc.tangent_plane.push_back(frame.plane[v].squaredNorm() > 0 ? 1 : 0);

  // 4. The surfaces.
  for (std::size_t pi = 0; pi < model.patches.size(); ++pi) {
    Model_patch& mp = model.patches[pi];
    const Patch_grid<FaceGraph>& grid = layout.grids[pi];
    const int m = grid.cols, n = grid.rows;
    auto at = [&](int i, int j) -> const Point_3& { return P[get(vim, grid.vertex(i, j))]; };
    auto side_vertex = [&](int side, int t) -> std::size_t {
      switch (side) {
        case 0:
          return get(vim, grid.vertex(t, 0));
        case 1:
          return get(vim, grid.vertex(m, t));
        case 2:
          return get(vim, grid.vertex(t, n));
        default:
          return get(vim, grid.vertex(0, t));
      }
    };
    // Tangents of a piece at its start and end, along the side.
    auto piece_start = [&](const Model_side_piece& p) { return p.reversed ? Point_3(-d1[p.chain]) : d0[p.chain]; };
    auto piece_end = [&](const Model_side_piece& p) { return p.reversed ? Point_3(-d0[p.chain]) : d1[p.chain]; };
    auto side_start = [&](int s) { return piece_start(mp.sides[s].front()); };
    auto side_end = [&](int s) { return piece_end(mp.sides[s].back()); };
    std::array<std::vector<int>, 4> own;  // the junction parameters of each side
    for (int s = 0; s < 4; ++s)
      for (std::size_t k = 1; k < mp.sides[s].size(); ++k) own[s].push_back(mp.sides[s][k].first);
    auto merged = [](const std::vector<int>& a, const std::vector<int>& b) {
      std::vector<int> r;
      std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(r));
      return r;
    };
    const std::vector<int> ju = merged(own[0], own[2]), jv = merged(own[1], own[3]);
    auto flags = [](const std::vector<int>& all, const std::vector<int>& breaks) {
      std::vector<bool> f;
      for (int t : all) f.push_back(std::binary_search(breaks.begin(), breaks.end(), t));
      return f;
    };
    const internal::Spline_system sys_bottom(m, ju, flags(ju, own[0])), sys_top(m, ju, flags(ju, own[2])),
        sys_u(m, ju, std::vector<bool>(ju.size(), false));
    const internal::Spline_system sys_right(n, jv, flags(jv, own[1])), sys_left(n, jv, flags(jv, own[3])),
        sys_v(n, jv, std::vector<bool>(jv.size(), false));

    // The mean length of the grid edges leaving each side into the patch.
    std::array<double, 4> spacing{};
    for (int side = 0; side < 4; ++side) {
      const int length = side % 2 == 0 ? m : n;
      for (int t = 0; t <= length; ++t)
        spacing[side] += (side == 0   ? at(t, 1) - at(t, 0)
                          : side == 1 ? at(m - 1, t) - at(m, t)
                          : side == 2 ? at(t, n - 1) - at(t, n)
                                      : at(1, t) - at(0, t))
                             .norm();
      spacing[side] /= length + 1;
    }
    // Cross-boundary tangents at the side vertices: corners from the adjacent side, the others
    // from the grid, projected into the prescribed tangent plane.
    auto cross = [&](int side, int t) -> Point_3 {
      const bool forward = side == 0 || side == 3;  // into the patch is +v (bottom) or +u (left)
      const int far = side % 2 == 0 ? n : m;
      auto q = [&](int k) -> const Point_3& {  // k-th grid point inward from the side
        switch (side) {
          case 0:
            return at(t, k);
          case 1:
            return at(m - k, t);
          case 2:
            return at(t, n - k);
          default:
            return at(k, t);
        }
      };
      Point_3 d = far >= 2 ? Point_3(0.5 * (-3 * q(0) + 4 * q(1) - q(2))) : Point_3(q(1) - q(0));
      if (!forward) d = -d;
      const std::size_t v = side_vertex(side, t);
      const bool planar = frame.plane[v].squaredNorm() > 0;
      if (planar) d = internal::project_out(d, frame.plane[v]);
      // The reference normal: the prescribed plane's, else that of the patch's two quads at v.
      Point_3 normal = frame.plane[v];
      if (!planar) {
        const int i0 = side == 0 || side == 2 ? t - 1 : side == 1 ? m - 1 : 0;
        const int j0 = side == 1 || side == 3 ? t - 1 : side == 2 ? n - 1 : 0;
        const int di = side % 2 == 0 ? 1 : 0, dj = 1 - di;
        normal = internal::quad_normal(at(i0, j0), at(i0 + 1, j0), at(i0 + 1, j0 + 1), at(i0, j0 + 1)) +
                 internal::quad_normal(at(i0 + di, j0 + dj), at(i0 + di + 1, j0 + dj), at(i0 + di + 1, j0 + dj + 1),
                                       at(i0 + di, j0 + dj + 1));
        if (!(normal.norm() > 0)) normal = frame.normals[v];
        if (!(normal.norm() > 0)) return d;
        normal.normalize();
      }
      // The side's direction: its curve's tangent inside a chain (the surface's own derivative
      // along the side there, which a turned end tangent may bend away from the chord), else
      // (a junction on the side) the chord.
      Point_3 along = side % 2 == 0 ? Point_3(at(t + 1, side == 0 ? 0 : n) - at(t - 1, side == 0 ? 0 : n))
                                    : Point_3(at(side == 3 ? 0 : m, t + 1) - at(side == 3 ? 0 : m, t - 1));
      for (const Model_side_piece& p : mp.sides[side]) {
        const int edges = static_cast<int>(model.chains[p.chain].vertices.size()) - 1;
        if (t <= p.first || t >= p.first + edges) continue;
        const double k = p.reversed ? p.first + edges - t : t - p.first;
        const Point_3 tangent = model.chains[p.chain].curve.evaluate(k, 1);
        if (tangent.norm() > 0) along = p.reversed ? Point_3(-tangent) : tangent;
      }
      return internal::limit_shear(d, along, normal, side % 2 == 0, spacing[side]);
    };
    std::vector<Point_3> tb(m + 1), tt(m + 1), tl(n + 1), tr(n + 1);
    for (int i = 0; i <= m; ++i) {
      tb[i] = i == 0 ? side_start(3) : i == m ? side_start(1) : cross(0, i);
      tt[i] = i == 0 ? side_end(3) : i == m ? side_end(1) : cross(2, i);
    }
    for (int j = 0; j <= n; ++j) {
      tl[j] = j == 0 ? side_start(0) : j == n ? side_start(2) : cross(3, j);
      tr[j] = j == 0 ? side_end(0) : j == n ? side_end(2) : cross(1, j);
    }
    // The junction rows of a side's right-hand side: the pieces' tangents on both sides of each.
    auto junction_rows = [&](Eigen::MatrixXd& rhs, int col, int spans, const std::vector<int>& all, int side) {
      const auto& pieces = mp.sides[side];
      for (std::size_t k = 0; k < all.size(); ++k)
        for (std::size_t q = 1; q < pieces.size(); ++q)
          if (pieces[q].first == all[k]) {
            rhs.block<1, 3>(spans + 3 + 2 * k, col) = piece_end(pieces[q - 1]).transpose();
            rhs.block<1, 3>(spans + 4 + 2 * k, col) = piece_start(pieces[q]).transpose();
          }
    };

    // Stage 1, along u: the grid rows (3 columns each) and the two cross-tangent rows.
    const int nu = sys_u.size();
    Eigen::MatrixXd rows_c(nu, 3 * (n + 1));
    {
      Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nu, 3 * (n + 1));
      for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= m; ++i) rhs.block<1, 3>(i, 3 * j) = at(i, j).transpose();
        rhs.block<1, 3>(m + 1, 3 * j) = tl[j].transpose();
        rhs.block<1, 3>(m + 2, 3 * j) = tr[j].transpose();
      }
      junction_rows(rhs, 0, m, ju, 0);
      junction_rows(rhs, 3 * n, m, ju, 2);
      rows_c = sys_u.solve(rhs);
      rows_c.block(0, 0, nu, 3) = sys_bottom.solve(rhs.block(0, 0, nu, 3));
      rows_c.block(0, 3 * n, nu, 3) = sys_top.solve(rhs.block(0, 3 * n, nu, 3));
    }
    Eigen::MatrixXd tangent_c;  // columns 0..2 bottom, 3..5 top
    {
      Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nu, 6);
      for (int i = 0; i <= m; ++i) {
        rhs.block<1, 3>(i, 0) = tb[i].transpose();
        rhs.block<1, 3>(i, 3) = tt[i].transpose();
      }
      rhs.block<1, 3>(m + 1, 0) = (tb[1] - tb[0]).transpose();
      rhs.block<1, 3>(m + 2, 0) = (tb[m] - tb[m - 1]).transpose();
      rhs.block<1, 3>(m + 1, 3) = (tt[1] - tt[0]).transpose();
      rhs.block<1, 3>(m + 2, 3) = (tt[m] - tt[m - 1]).transpose();
      tangent_c = sys_u.solve(rhs);
    }
    // Stage 2, along v: every column of stage-1 control points.
    const int nvp = sys_v.size();
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nvp, 3 * nu);
    for (int a = 0; a < nu; ++a) {
      for (int j = 0; j <= n; ++j)
        rhs.block<1, 3>(j, 3 * a) = a == 0        ? Eigen::RowVector3d(at(0, j).transpose())
                                    : a == nu - 1 ? Eigen::RowVector3d(at(m, j).transpose())
                                                  : Eigen::RowVector3d(rows_c.block<1, 3>(a, 3 * j));
      rhs.block<1, 3>(n + 1, 3 * a) = tangent_c.block<1, 3>(a, 0);
      rhs.block<1, 3>(n + 2, 3 * a) = tangent_c.block<1, 3>(a, 3);
    }
    junction_rows(rhs, 0, n, jv, 3);
    junction_rows(rhs, 3 * (nu - 1), n, jv, 1);
    Eigen::MatrixXd columns = sys_v.solve(rhs);
    columns.block(0, 0, nvp, 3) = sys_left.solve(rhs.block(0, 0, nvp, 3));
    columns.block(0, 3 * (nu - 1), nvp, 3) = sys_right.solve(rhs.block(0, 3 * (nu - 1), nvp, 3));
    std::vector<Point_3> poles(static_cast<std::size_t>(nu) * nvp);
    for (int b = 0; b < nvp; ++b)
      for (int a = 0; a < nu; ++a)
        poles[static_cast<std::size_t>(b) * nu + a] = columns.block<1, 3>(b, 3 * a).transpose();
    mp.surface = internal::unfold_sides(Bspline_surface(sys_u.knots(), sys_v.knots(), std::move(poles)));
  }
  return model;
}

/// The topology of the watertight model (chains with feature flags, patch sides) without curves
/// or surfaces: what `measure_continuity()` needs to measure other surfaces, e.g. those of
/// `fit_patches()`, on the same partition. Named parameters as `fit_watertight()`.
template <typename FaceGraph, typename FacePatchMap,
          typename NamedParameters = qmp::parameters::Default_named_parameters>
Watertight_model model_topology(const FaceGraph& g, FacePatchMap face_patch,
                                const NamedParameters& np = qmp::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  const double feature_angle = choose_parameter(get_parameter(np, qmp::internal_np::feature_angle), 0.4);
  internal::Watertight_frame frame;
  return internal::model_topology(g, compute_partition_layout(g, face_patch), vpm, feature_angle, frame);
}

/// Gaps and normal jumps across the patch boundaries.
struct Continuity_report {
  double bbox_diagonal = 0;
  double max_gap = 0, max_gap_relative = 0;  ///< between the two surfaces along each inner chain
  double max_curve_gap = 0;                  ///< between the chain curves and the surfaces (absolute)
  /// Angles between the two surfaces' normals (degrees), on chains that are smooth in the mesh and
  /// on feature chains. On smooth chains: the max over all samples; over the samples away from
  /// junctions where the mesh is not smooth (the end edges of a chain that ends on a feature curve
  /// or the border are left out: there the surfaces' tangent planes follow the feature); and at
  /// the vertices with a prescribed tangent plane (`Model_chain::tangent_plane`; for surfaces
  /// without that information, at every vertex).
  double max_normal_jump_smooth = 0, mean_normal_jump_smooth = 0, max_normal_jump_smooth_interior = 0,
         max_normal_jump_smooth_at_vertices = 0;
  /// The distribution of the smooth-chain samples: the 99th percentile (degrees) and the share of
  /// samples under 0.1 degree (what a reflection-line check sees as tangent-continuous).
  double p99_normal_jump_smooth = 0, share_smooth_under_tenth_degree = 0;
  double max_normal_jump_feature = 0, mean_normal_jump_feature = 0;
  /// Where the largest smooth-chain jump is: the chain (index into `model.chains`) and parameter.
  std::size_t worst_smooth_chain = 0;
  double worst_smooth_parameter = 0;
  std::size_t smooth_chains = 0, feature_chains = 0, border_chains = 0;
  std::size_t samples = 0;
  int samples_per_edge = 0;
};

/// Measures `model`'s surfaces, or with `surface_of` (patch index -> a surface with `evaluate(u, v,
/// order)`, e.g. of `fit_patches()`) other surfaces on `model`'s topology, at `samples_per_edge`
/// samples per boundary edge. `bbox_diagonal` only scales `max_gap_relative`.
template <typename SurfaceOf>
Continuity_report measure_continuity(const Watertight_model& model, SurfaceOf surface_of, double bbox_diagonal,
                                     int samples_per_edge = 8) {
  if (samples_per_edge < 1)
    throw std::invalid_argument("qmp::bspline::measure_continuity: samples_per_edge must be at least 1");
  struct Occurrence {
    std::size_t patch;
    int side;
    Model_side_piece piece;
  };
  std::vector<std::vector<Occurrence>> where(model.chains.size());
  for (std::size_t p = 0; p < model.patches.size(); ++p)
    for (int s = 0; s < 4; ++s)
      for (const Model_side_piece& piece : model.patches[p].sides[s]) where[piece.chain].push_back({p, s, piece});
  Continuity_report r;
  r.bbox_diagonal = bbox_diagonal;
  r.samples_per_edge = samples_per_edge;
  const double degrees = 180 / boost::math::constants::pi<double>();
  double sum_smooth = 0, sum_feature = 0;
  std::size_t count_smooth = 0, count_feature = 0;
  std::vector<double> smooth_angles;
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    const Model_chain& mc = model.chains[c];
    const double edges = static_cast<double>(mc.vertices.size() - 1);
    const bool has_curve = !mc.curve.poles().empty();
    if (mc.on_border())
      ++r.border_chains;
    else if (mc.feature)
      ++r.feature_chains;
    else
      ++r.smooth_chains;
    const int count = samples_per_edge * static_cast<int>(edges);
    for (int k = 0; k <= count; ++k) {
      const double t = static_cast<double>(k) / samples_per_edge;
      Point_3 point[2], normal[2];
      std::size_t found = 0;
      for (const Occurrence& o : where[c]) {
        const auto& s = surface_of(o.patch);
        const double along = o.piece.reversed ? o.piece.first + edges - t : o.piece.first + t;
        const double u = o.side == 0 || o.side == 2 ? along : o.side == 1 ? s.spans_u() : 0.0;
        const double v = o.side == 1 || o.side == 3 ? along : o.side == 2 ? s.spans_v() : 0.0;
        const auto d = s.evaluate(u, v, 1);
        if (has_curve) r.max_curve_gap = std::max(r.max_curve_gap, (d.point - mc.curve.evaluate(t)).norm());
        if (found < 2) {
          point[found] = d.point;
          normal[found] = d.du.cross(d.dv);
        }
        ++found;
      }
      if (found != 2) continue;
      ++r.samples;
      r.max_gap = std::max(r.max_gap, (point[0] - point[1]).norm());
      const double n0 = normal[0].norm(), n1 = normal[1].norm();
      if (!(n0 > 0 && n1 > 0)) continue;  // a degenerate corner
      const double angle = std::atan2(normal[0].cross(normal[1]).norm(), normal[0].dot(normal[1])) * degrees;
      if (mc.feature) {
        r.max_normal_jump_feature = std::max(r.max_normal_jump_feature, angle);
        sum_feature += angle;
        ++count_feature;
      } else {
        if (angle > r.max_normal_jump_smooth) {
          r.max_normal_jump_smooth = angle;
          r.worst_smooth_chain = c;
          r.worst_smooth_parameter = t;
        }
        const std::size_t last = mc.vertices.size() - 1;
        const bool planes = mc.tangent_plane.size() == mc.vertices.size();
        if (k % samples_per_edge == 0 && (!planes || mc.tangent_plane[k / samples_per_edge]))
          r.max_normal_jump_smooth_at_vertices = std::max(r.max_normal_jump_smooth_at_vertices, angle);
        const bool near_corner =
            planes && ((t < 1 && !mc.tangent_plane[0]) || (t > last - 1 && !mc.tangent_plane[last]));
        if (!near_corner) r.max_normal_jump_smooth_interior = std::max(r.max_normal_jump_smooth_interior, angle);
        sum_smooth += angle;
        ++count_smooth;
        smooth_angles.push_back(angle);
      }
    }
  }
  if (count_smooth > 0) {
    r.mean_normal_jump_smooth = sum_smooth / count_smooth;
    const auto p99 = smooth_angles.begin() + static_cast<std::ptrdiff_t>(0.99 * (smooth_angles.size() - 1));
    std::nth_element(smooth_angles.begin(), p99, smooth_angles.end());
    r.p99_normal_jump_smooth = *p99;
    const auto under = std::count_if(smooth_angles.begin(), smooth_angles.end(), [](double a) { return a < 0.1; });
    r.share_smooth_under_tenth_degree = static_cast<double>(under) / smooth_angles.size();
  }
  if (count_feature > 0) r.mean_normal_jump_feature = sum_feature / count_feature;
  if (bbox_diagonal > 0) r.max_gap_relative = r.max_gap / bbox_diagonal;
  return r;
}

/// The continuity of the watertight model's own surfaces.
inline Continuity_report measure_continuity(const Watertight_model& model, double bbox_diagonal,
                                            int samples_per_edge = 8) {
  return measure_continuity(
      model, [&model](std::size_t p) -> const Bspline_surface& { return model.patches[p].surface; }, bbox_diagonal,
      samples_per_edge);
}

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_FIT_WATERTIGHT_H
