// Steps 2 of the watertight fitting (qmp/bspline/fit_watertight.h): one tangent per chain end, and
// one tangent plane at each junction inside the mesh where only smooth chains meet. The chain
// curves are built from these tangents only after the corner frames (internal/corner_frames.h)
// may have turned them, so that both patches of a chain share its curve.
#ifndef QMP_BSPLINE_INTERNAL_CHAIN_TANGENTS_H
#define QMP_BSPLINE_INTERNAL_CHAIN_TANGENTS_H

#include <qmp/bspline/Watertight_model.h>
#include <qmp/bspline/internal/watertight_frame.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <cstddef>
#include <map>
#include <utility>
#include <vector>

namespace qmp {
namespace bspline {
namespace internal {

// The end tangents of every chain (with respect to the chain parameter, along the chain), and
// whether each is a central difference through a junction the chain continues straight across.
struct Chain_tangents {
  std::vector<Point_3> start, end;
  std::vector<char> straight_start, straight_end;
};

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

// A central difference where the chain continues straight through the junction (the other edge of
// a regular vertex is a boundary edge too), so that the chains of one patch side meet with C1
// continuity; a one-sided difference otherwise.
template <typename FaceGraph, typename VIM>
Chain_tangents chain_end_tangents(
    const FaceGraph& g, VIM vim, const Watertight_model& model, const std::vector<Point_3>& P,
    const std::vector<typename boost::graph_traits<FaceGraph>::vertex_descriptor>& vertex_of) {
  using GT = boost::graph_traits<FaceGraph>;
  const std::size_t nc = model.chains.size();
  Chain_tangents tangents;
  std::vector<Point_3>&d0 = tangents.start, &d1 = tangents.end;
  std::vector<char>&straight0 = tangents.straight_start, &straight1 = tangents.straight_end;
  d0.resize(nc), d1.resize(nc);
  straight0.assign(nc, 0), straight1.assign(nc, 0);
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
  return tangents;
}

// One chain tangent end of a patch corner: the chain, which of its ends (`end`: the last), and the
// sign (+1 or -1) that makes the tangent point along the patch's +u or +v.
struct Corner_tangent {
  std::size_t chain;
  bool end;
  double sign;
};

// The chain tangent ends of corner `corner` (0..3, counter-clockwise from (0, 0)) of patch `mp`:
// its u side's, then its v side's.
inline void corner_tangents(const Model_patch& mp, int corner, Corner_tangent& eu, Corner_tangent& ev) {
  auto start = [&](int s) -> Corner_tangent {
    const Model_side_piece& p = mp.sides[s].front();
    return p.reversed ? Corner_tangent{p.chain, true, -1.0} : Corner_tangent{p.chain, false, 1.0};
  };
  auto end = [&](int s) -> Corner_tangent {
    const Model_side_piece& p = mp.sides[s].back();
    return p.reversed ? Corner_tangent{p.chain, false, -1.0} : Corner_tangent{p.chain, true, 1.0};
  };
  switch (corner) {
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
}

// Every patch with a corner at the junction must keep a proper corner once the tangents are
// projected into the plane normal to `normal`: its u and v side tangents in the mesh's
// orientation, not (nearly) parallel.
inline bool corners_stay_proper(const Watertight_model& model, const std::vector<std::pair<std::size_t, int>>& corners,
                                const Chain_tangents& tangents, const Point_3& normal) {
  bool proper = true;
  for (const auto& corner : corners) {
    Corner_tangent eu{}, ev{};
    corner_tangents(model.patches[corner.first], corner.second, eu, ev);
    const Point_3 tu = eu.sign * (eu.end ? tangents.end : tangents.start)[eu.chain];
    const Point_3 tv = ev.sign * (ev.end ? tangents.end : tangents.start)[ev.chain];
    if (!(tu.cross(tv).dot(normal) > 0.1 * tu.norm() * tv.norm())) proper = false;
  }
  return proper;
}

// One tangent plane at each junction inside the mesh where only smooth chains meet: all its chain
// tangents projected into one plane (normal to the straight lines' tangents, else the vertex
// normal), so that every patch there has the same tangent plane; recorded in `frame.plane`.
// Where that would leave a patch corner improper, the tangents stay as they were.
inline void junction_tangent_planes(const Watertight_model& model, Watertight_frame& frame, Chain_tangents& tangents) {
  std::vector<Point_3>&d0 = tangents.start, &d1 = tangents.end;
  const std::vector<char>&straight0 = tangents.straight_start, &straight1 = tangents.straight_end;
  const std::size_t nc = model.chains.size();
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
    // Every patch with a corner here must keep a proper corner, else keep the tangents as they were.
    if (!corners_stay_proper(model, corners_at[v], tangents, normal)) {
      for (std::size_t i = 0; i < entry.second.size(); ++i)
        (entry.second[i].last ? d1 : d0)[entry.second[i].chain] = saved[i];
      continue;
    }
    frame.plane[v] = normal;
  }
}

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_CHAIN_TANGENTS_H
