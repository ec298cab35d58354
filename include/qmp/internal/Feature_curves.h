// Feature curve extraction, tagging and integration into the tracing, and the feature coverage
// (feature_curves.h says what and why).
#ifndef QMP_INTERNAL_FEATURE_CURVES_H
#define QMP_INTERNAL_FEATURE_CURVES_H

#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/parameters.h>
#include <qmp/partition_types.h>

#include <CGAL/Bbox_3.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace qmp {
namespace internal {

/// The parameters of feature curve extraction, read from named parameters.
struct Feature_curve_parameters {
  double rho = defaults::rho;  // flatness threshold: an edge is sharp if theta > rho (radians)
  // Lengths, as fractions of the bounding-box diagonal (the default): curves shorter than
  // `feature_length` are discarded; tagging looks up to `tagging_distance` beside a curve.
  double feature_length = defaults::feature_length;
  double tagging_distance = defaults::tagging_distance;
  // The paper's reading, when `tau` is given: curves of fewer than tau edges are discarded, tagging
  // looks one quad beside a curve. `count_edges` says which reading applies.
  bool count_edges = false;
  std::size_t tau = defaults::tau;
  bool tagging = defaults::tagging;  // drop the sharp edges running alongside a kept curve
  // Tagging by length drops a run of parallel sharp edges only if it is less sharp than this share
  // of the curve edges it faces: a shoulder of the same crease, not a character line of its own.
  static constexpr double shoulder_ratio = 0.75;

  template <typename NamedParameters>
  static Feature_curve_parameters from(const NamedParameters& np) {
    using CGAL::parameters::choose_parameter;
    using CGAL::parameters::get_parameter;
    using CGAL::parameters::is_default_parameter;
    Feature_curve_parameters p;
    p.rho = choose_parameter(get_parameter(np, internal_np::rho), p.rho);
    p.feature_length = choose_parameter(get_parameter(np, internal_np::feature_length), p.feature_length);
    p.tagging_distance = choose_parameter(get_parameter(np, internal_np::tagging_distance), p.tagging_distance);
    constexpr bool tau_given = !is_default_parameter<NamedParameters, internal_np::tau_t>::value;
    constexpr bool count_given = !is_default_parameter<NamedParameters, internal_np::count_edges_t>::value;
    constexpr bool lengths_given = !is_default_parameter<NamedParameters, internal_np::feature_length_t>::value ||
                                   !is_default_parameter<NamedParameters, internal_np::tagging_distance_t>::value;
    static_assert(count_given || !(tau_given && lengths_given),
                  "qmp: tau (lengths in edges) excludes feature_length and tagging_distance (lengths relative to "
                  "the model), unless count_edges says which reading applies");
    p.count_edges = choose_parameter(get_parameter(np, internal_np::count_edges), tau_given);
    p.tau = choose_parameter(get_parameter(np, internal_np::tau), p.tau);
    p.tagging = choose_parameter(get_parameter(np, internal_np::tagging), p.tagging);
    if (!(p.feature_length >= 0 && p.feature_length <= 1))
      throw std::invalid_argument(
          "qmp: feature_length must be in [0, 1] (a fraction of the bounding-box diagonal), not " +
          std::to_string(p.feature_length));
    if (!(p.tagging_distance >= 0 && p.tagging_distance <= 1))
      throw std::invalid_argument(
          "qmp: tagging_distance must be in [0, 1] (a fraction of the bounding-box diagonal), not " +
          std::to_string(p.tagging_distance));
    return p;
  }
};

/// A feature curve over the vertex numbering of a `Quad_topology`. For type 2 the extraordinary end
/// comes first; a closed curve repeats its first vertex at the end.
struct Feature_curve_record {
  std::vector<int> vertices;
  Feature_curve_type type = Feature_curve_type::type3;
  bool free_first = false, free_last = false;  // the end stopped only because H ended there
};

/// Tagging by length, after the curve made of the halfedges `curve` (in order) is kept: drops from H
/// the shoulders of the curve among the sharp edges that run parallel to it within `reach`. Across
/// the strip of quads on each side of every curve edge, the edge opposite in each quad is parallel
/// to the curve and the rungs between them measure the distance. The decision is taken per run of
/// parallel sharp edges (beside consecutive curve edges, as many quads away, each touching the
/// next): a run is a shoulder if it is less sharp, in sum, than `shoulder_ratio` of the curve edges
/// it faces. Deciding edge by edge would break a parallel character line whose sharpness wavers
/// around that share into pieces, each then too short to be kept.
inline void tag_shoulders(const Quad_topology& m, const std::vector<int>& curve, const std::vector<double>& theta,
                          const std::vector<double>& length, double reach, std::vector<char>& in_h) {
  struct Parallel {
    int position;  // of the curve edge faced
    int edge;
  };
  std::vector<std::vector<Parallel>> rows;  // by the number of quads from the curve
  auto touch = [&m](int e, int f) {
    const int a = m.target[2 * e], b = m.target[2 * e + 1], c = m.target[2 * f], d = m.target[2 * f + 1];
    return a == c || a == d || b == c || b == d;
  };
  std::vector<int> tagged;
  for (const bool left : {true, false}) {
    for (std::vector<Parallel>& row : rows) row.clear();
    for (int i = 0; i < static_cast<int>(curve.size()); ++i) {
      const int g = curve[i], side = left ? g : g ^ 1;
      double distance = 0;
      std::size_t step = 0;
      for (int s = side; m.face[s] != Quad_topology::null; ++step) {
        distance += length[m.next[s] >> 1];
        if (distance > reach) break;
        const int parallel = m.next[m.next[s]];
        if (in_h[parallel >> 1]) {
          if (rows.size() <= step) rows.resize(step + 1);
          rows[step].push_back({i, parallel >> 1});
        }
        s = parallel ^ 1;
        if (s == side || s == g || s == (g ^ 1)) break;  // a strip closed on itself
      }
    }
    for (const std::vector<Parallel>& row : rows)
      for (std::size_t first = 0; first < row.size();) {
        std::size_t last = first + 1;
        while (last < row.size() && row[last].position == row[last - 1].position + 1 &&
               touch(row[last].edge, row[last - 1].edge))
          ++last;
        double run_sharpness = 0, faced_sharpness = 0;
        for (std::size_t k = first; k < last; ++k) {
          run_sharpness += theta[row[k].edge];
          faced_sharpness += theta[curve[row[k].position] >> 1];
        }
        if (run_sharpness < Feature_curve_parameters::shoulder_ratio * faced_sharpness)
          for (std::size_t k = first; k < last; ++k) tagged.push_back(row[k].edge);
        first = last;
      }
  }
  // after both sides: a run is judged on the edges of H before this curve's tagging
  for (int e : tagged) in_h[e] = 0;
}

/// Extracts the feature curves of `m`. `sharp[e]` says whether edge e is in H, `theta[e]` orders it;
/// `length[e]` is its length and `diagonal` the model's bounding-box diagonal (unused when counting
/// edges).
inline std::vector<Feature_curve_record> extract_feature_curves(const Quad_topology& m, const std::vector<char>& sharp,
                                                                const std::vector<double>& theta,
                                                                const std::vector<double>& length, double diagonal,
                                                                const Feature_curve_parameters& options) {
  const double min_length = options.feature_length * diagonal;
  const double tagging_reach = options.tagging_distance * diagonal;
  const int ne = m.number_of_edges();
  std::vector<char> in_h(sharp.begin(), sharp.end());
  std::vector<int> order;
  for (int e = 0; e < ne; ++e)
    if (in_h[e]) order.push_back(e);
  auto at_ev = [&](int e) { return m.is_extraordinary(m.target[2 * e]) || m.is_extraordinary(m.target[2 * e + 1]); };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const bool ea = at_ev(a), eb = at_ev(b);
    if (ea != eb) return ea;
    return theta[a] > theta[b];
  });
  std::vector<char> on_kept(m.number_of_vertices(), 0), on_this(m.number_of_vertices(), 0);
  std::vector<Feature_curve_record> curves;

  // Walks on from the target of `h` along H, appending the vertices reached. Returns whether it
  // stopped only because H ended (a free end); sets `closed` if it came back to `start`.
  auto walk = [&](int h, int start, std::vector<int>& out, bool& closed) {
    for (;;) {
      const int v = m.target[h];
      if (m.on_border[v] || m.is_extraordinary(v) || on_kept[v]) return false;
      const int next = m.straight(h);
      if (!in_h[next >> 1]) return true;
      const int w = m.target[next];
      if (w == start) {
        closed = true;
        return false;
      }
      if (on_this[w]) return false;  // it would touch itself
      out.push_back(w);
      on_this[w] = 1;
      h = next;
    }
  };

  for (int e0 : order) {
    if (!in_h[e0]) continue;
    const int a = m.target[2 * e0 + 1], b = m.target[2 * e0];  // halfedge 2 e0 goes a -> b
    std::vector<int> forward{b}, backward;
    on_this[a] = on_this[b] = 1;
    bool closed = false, unused = false;
    bool free_last = walk(2 * e0, a, forward, closed);
    bool free_first = false;
    if (!closed) free_first = walk(2 * e0 + 1, -1, backward, unused);
    Feature_curve_record c;
    c.vertices.assign(backward.rbegin(), backward.rend());
    c.vertices.push_back(a);
    c.vertices.insert(c.vertices.end(), forward.begin(), forward.end());
    if (closed) {
      c.vertices.push_back(a);
      free_first = free_last = false;
    }
    for (int v : c.vertices) on_this[v] = 0;
    // its edges leave H, kept or not
    std::vector<int> curve_halfedges;
    for (std::size_t k = 1; k < c.vertices.size(); ++k) {
      const int g = m.halfedge(c.vertices[k - 1], c.vertices[k]);
      curve_halfedges.push_back(g);
      in_h[g >> 1] = 0;
    }
    if (options.count_edges) {
      if (curve_halfedges.size() < options.tau) continue;
    } else {
      double curve_length = 0;
      for (int g : curve_halfedges) curve_length += length[g >> 1];
      if (curve_length < min_length) continue;
    }
    for (int v : c.vertices) on_kept[v] = 1;
    if (options.tagging && options.count_edges) {
      for (int g : curve_halfedges)
        for (int side : {g, g ^ 1})
          if (m.face[side] != Quad_topology::null) in_h[m.next[m.next[side]] >> 1] = 0;
    } else if (options.tagging) {
      tag_shoulders(m, curve_halfedges, theta, length, tagging_reach, in_h);
    }
    c.free_first = free_first;
    c.free_last = free_last;
    const bool ev_first = m.is_extraordinary(c.vertices.front()), ev_last = m.is_extraordinary(c.vertices.back());
    if (closed)
      c.type = Feature_curve_type::closed;
    else if (ev_first && ev_last)
      c.type = Feature_curve_type::type1;
    else if (ev_first || ev_last) {
      c.type = Feature_curve_type::type2;
      if (!ev_first) {
        std::reverse(c.vertices.begin(), c.vertices.end());
        std::swap(c.free_first, c.free_last);
      }
    } else {
      c.type = Feature_curve_type::type3;
    }
    curves.push_back(std::move(c));
  }
  return curves;
}

inline Path_kind path_kind(Feature_curve_type t) {
  switch (t) {
    case Feature_curve_type::type1:
      return Path_kind::feature_type1;
    case Feature_curve_type::type2:
      return Path_kind::feature_type2;
    case Feature_curve_type::type3:
      return Path_kind::feature_type3;
    case Feature_curve_type::closed:
      break;
  }
  return Path_kind::feature_closed;
}

/// Adds the curves to the tracing as paths traced from the start (their vertices traced at time 0,
/// their edges fixed) and places a particle at each free end into `pending`.
inline void add_feature_curve_paths(const Quad_topology& m, Tracing_state& state,
                                    const std::vector<Feature_curve_record>& curves,
                                    std::vector<Pending_particle>& pending) {
  for (const Feature_curve_record& c : curves) {
    const Path_kind kind = path_kind(c.type);
    const int p = state.new_path(c.vertices.front(), kind, 0.);
    for (std::size_t k = 1; k < c.vertices.size(); ++k) {
      const int h = m.halfedge(c.vertices[k - 1], c.vertices[k]);
      Path_record& r = state.path_to_change(p);
      if (k == 1) r.first_halfedge = h;
      r.vertices.push_back(c.vertices[k]);
      r.times.push_back(0.);
      state.set_edge_path(Quad_topology::edge(h), p);
    }
    Path_record& r = state.path_to_change(p);
    r.fixed_edges = r.number_of_edges();
    r.end = c.type == Feature_curve_type::closed ? Path_end::t_junction
            : m.on_border[r.last()]              ? Path_end::boundary
            : m.is_extraordinary(r.last())       ? Path_end::extraordinary
                                                 : Path_end::t_junction;
    for (int v : c.vertices) state.set_vertex_time(v, 0.);
    const std::size_t n = c.vertices.size();
    if (c.free_last) {
      r.free_end = true;
      pending.push_back({p, m.straight(m.halfedge(c.vertices[n - 2], c.vertices[n - 1]))});
    }
    if (c.free_first) {
      const int q = state.new_path(c.vertices.front(), kind, 0.);
      pending.push_back({q, m.straight(m.halfedge(c.vertices[1], c.vertices[0]))});
    }
  }
}

/// The length of the diagonal of the bounding box of the points `points[0]` to `points[n - 1]`:
/// the model's scale, to which the feature-curve tests measure lengths.
template <typename VertexPoints, typename GeomTraits>
double bounding_box_diagonal(int n, const VertexPoints& points, const GeomTraits& traits) {
  if (n == 0) return 0;
  auto bbox = traits.construct_bbox_3_object();
  CGAL::Bbox_3 b = bbox(points[0]);
  for (int v = 0; v < n; ++v) b += bbox(points[v]);
  return std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                   CGAL::square(b.zmax() - b.zmin()));
}

/// The share of the feature weight on paths: `sharp[e]` says whether edge e is a feature edge,
/// `theta[e]` is its weight and `edge_path[e]` its path (-1 for none).
inline Feature_coverage feature_coverage(const Quad_topology& m, const std::vector<char>& sharp,
                                         const std::vector<double>& theta, const std::vector<int>& edge_path) {
  Feature_coverage c;
  double total = 0, on_paths = 0;
  for (int e = 0; e < m.number_of_edges(); ++e) {
    if (!sharp[e]) continue;
    ++c.feature_edges;
    total += theta[e];
    if (edge_path[e] != -1) {
      ++c.covered_edges;
      on_paths += theta[e];
    }
  }
  c.covered = total > 0 ? on_paths / total : 1.0;
  return c;
}

/// Calls `f(chain)` with each maximal straight chain of feature edges (`feature[e]` for a feature
/// edge), its edge indices from one end: chains that pass only through regular interior vertices,
/// straight on, as a path does. Every feature edge is on exactly one chain.
template <typename F>
void for_each_straight_chain(const Quad_topology& t, const std::vector<char>& feature, F&& f) {
  const int ne = t.number_of_edges();
  std::vector<char> seen(static_cast<std::size_t>(ne), 0);
  std::vector<int> chain;
  for (int e = 0; e < ne; ++e) {
    if (!feature[e] || seen[e]) continue;
    chain.assign(1, e);
    seen[e] = 1;
    for (int h0 : {2 * e, 2 * e + 1})
      for (int h = h0; t.is_regular_interior(t.target[h]);) {
        h = t.straight(h);
        const int next_edge = Quad_topology::edge(h);
        if (!feature[next_edge] || seen[next_edge]) break;
        seen[next_edge] = 1;
        chain.push_back(next_edge);
      }
    f(static_cast<const std::vector<int>&>(chain));
  }
}

/// The feature edges (`feature[e]`) on no straight chain of at least `min_edges` of them
/// (`for_each_straight_chain()`): by edge index, 1 for such an edge.
inline std::vector<char> edges_off_straight_chains(const Quad_topology& t, const std::vector<char>& feature,
                                                   std::size_t min_edges) {
  std::vector<char> off(feature.size(), 0);
  for_each_straight_chain(t, feature, [&](const std::vector<int>& chain) {
    if (chain.size() < min_edges)
      for (int c : chain) off[c] = 1;
  });
  return off;
}

/// The share of the feature edges' weight (`feature(e)` for a feature edge, of weight `theta[e]`)
/// that lies on maximal straight chains of at least `min_edges` feature edges
/// (`for_each_straight_chain()`); 1 without feature edges.
template <typename IsFeature>
double straight_chain_share(const Quad_topology& t, const IsFeature& is_feature, const std::vector<double>& theta,
                            std::size_t min_edges) {
  const int ne = t.number_of_edges();
  std::vector<char> feature(static_cast<std::size_t>(ne));
  double total = 0, on_chains = 0;
  for (int e = 0; e < ne; ++e)
    if ((feature[e] = is_feature(e))) total += theta[e];
  for_each_straight_chain(t, feature, [&](const std::vector<int>& chain) {
    if (chain.size() >= min_edges)
      for (int c : chain) on_chains += theta[c];
  });
  return total > 0 ? on_chains / total : 1.0;
}

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_FEATURE_CURVES_H
