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
//     at least 30 degrees from the side, on the patch's side of it (oriented by the prescribed
//     plane, else by the normal of the patch's quads at the vertex), and a component across the
//     side of at least a quarter of the side's mean grid spacing; in the prescribed plane it stays
//     there, so G1 at the vertices is kept, and a tangent that satisfies this is left alone. The
//     same fold comes from a patch corner whose corner quad is reflex or flat (a T-junction on a
//     valence 3 vertex): its two side tangents, the chains' one-sided differences, then turn the
//     wrong way. At such a junction the chain end tangents are turned about the normal so that
//     every corner there turns by 30 to 150 degrees (one common shift of the corner angles between
//     the tangents that stay: feature and border chains; a patch whose side runs through a
//     T-junction may bend there by up to 15 degrees), unless a tangent would turn by over 90
//     degrees (its curve would hook within its end edge). The chain curves are built after that, so
//     both patches of a chain still share its curve. Not all folds go away: a reflex corner quad
//     still folds the surface that interpolates its fourth vertex (recorded in benchmark/README.md).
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
    const double lo = internal::min_cross_angle, hi = boost::math::constants::pi<double>() - lo;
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
        std::vector<double> gap, gap_lo, gap_hi;
        double total = 0;
        for (std::size_t i = 0; i < run.size(); ++i) {
          const double to = closed && i + 1 == run.size() ? phi[0] : phi[i + 1];
          gap.push_back(std::fmod(to - phi[i] + 2 * two_pi, two_pi));
          gap_lo.push_back(lo), gap_hi.push_back(hi);
          total += gap.back();
        }
        auto free_end = [&](const End_ref& e) {
          return !model.chains[e.chain].feature && !model.chains[e.chain].on_border();
        };
        if (!closed && !CGAL::is_border(vertex_of[v], g) && free_end(ends.front()) && free_end(ends.back()) &&
            ends.front().d != ends.back().d && total < two_pi) {
          // A T-junction: the patch whose side runs through v closes the turn, its side may bend
          // there by half the angle limit.
          gap.push_back(two_pi - total);
          gap_lo.push_back(lo), gap_hi.push_back(0.5 * two_pi + 0.5 * lo);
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
        const std::size_t g_count = gap.size();
        std::vector<double> new_gap = gap;
        for (std::size_t i0 = 0; i0 < g_count;) {
          // The gaps from fixed end (start + i0) to the next fixed end.
          std::size_t i1 = i0 + 1;
          while (i1 < g_count && !fixed[(start + i1) % ends.size()]) ++i1;
          if (!closed && start + i1 > g_count) break;
          double sum = 0, sum_lo = 0, sum_hi = 0;
          for (std::size_t i = i0; i < i1; ++i) {
            const std::size_t q = (start + i) % g_count;
            sum += gap[q], sum_lo += gap_lo[q], sum_hi += gap_hi[q];
          }
          auto shifted = [&](double lambda, std::size_t q) {
            return std::min(gap_hi[q], std::max(gap_lo[q], gap[q] + lambda));
          };
          double lambda = 0;
          if (sum_lo <= sum && sum <= sum_hi) {
            double a = -two_pi, b = two_pi;
            for (int it = 0; it < 100; ++it) {
              double r = 0;
              for (std::size_t i = i0; i < i1; ++i) r += shifted(0.5 * (a + b), (start + i) % g_count);
              (r < sum ? a : b) = 0.5 * (a + b);
            }
            lambda = 0.5 * (a + b);
          }
          const double rest = sum < sum_lo ? (sum - sum_lo) / (i1 - i0) : sum > sum_hi ? (sum - sum_hi) / (i1 - i0) : 0;
          for (std::size_t i = i0; i < i1; ++i) {
            const std::size_t q = (start + i) % g_count;
            new_gap[q] = sum < sum_lo ? gap_lo[q] + rest : sum > sum_hi ? gap_hi[q] + rest : shifted(lambda, q);
          }
          i0 = i1;
        }
        // A tangent turned far from its chain's chord makes the curve hook within its end edge:
        // then the junction is left as it was.
        std::vector<double> new_phi(ends.size(), phi[start]);
        bool moderate = true;
        for (std::size_t i = 1; i < ends.size(); ++i) {
          const std::size_t e = (start + i) % ends.size();
          new_phi[e] = new_phi[(start + i - 1) % ends.size()] + new_gap[(start + i - 1) % g_count];
          const double turn = std::remainder(new_phi[e] - phi[e], two_pi);
          if (!fixed[e] && std::abs(turn) > max_corner_turn) moderate = false;
        }
        if (!moderate) continue;
        double angle = phi[start];
        for (std::size_t i = 1; i < ends.size(); ++i) {
          const std::size_t e = (start + i) % ends.size();
          angle += new_gap[(start + i - 1) % g_count];
          if (fixed[e]) continue;
          const Point_3 d = ends[e].sign * *ends[e].d;
          const double along = d.dot(normal);
          const double r = internal::project_out(d, normal).norm();
          const Point_3 turned = r * (std::cos(angle) * e1 + std::sin(angle) * e2) + along * normal;
          *ends[e].d = ends[e].sign * turned;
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
      const Point_3 along = side % 2 == 0 ? Point_3(at(t + 1, side == 0 ? 0 : n) - at(t - 1, side == 0 ? 0 : n))
                                          : Point_3(at(side == 3 ? 0 : m, t + 1) - at(side == 3 ? 0 : m, t - 1));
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
    mp.surface = Bspline_surface(sys_u.knots(), sys_v.knots(), std::move(poles));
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
      }
    }
  }
  if (count_smooth > 0) r.mean_normal_jump_smooth = sum_smooth / count_smooth;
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
