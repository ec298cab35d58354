/// \file feature_curves.h
/// Feature curves (paper, section 4.3): straight chains of sharp edges, extracted and added to the
/// tracing as seeds, so that every long feature curve lies on the partition boundaries.
///
/// Extraction. H is the set of edges with theta > rho (decided with `dihedral_angle_exceeds()` on
/// the quad normals), ordered with the edges incident to an extraordinary vertex first, then by
/// theta descending. The first edge of H is traced straight in both directions by the motorcycle
/// rules restricted to H: a half stops at a border vertex, at an extraordinary vertex, at a vertex of
/// a curve already kept (or of its own curve, which closes it or makes it touch itself), or where the
/// straight next edge is not in H. The two halves form one curve; a curve of fewer than tau edges is
/// discarded. With tagging (on by default), the edges of H parallel to a kept curve across one of
/// its quads (the edge opposite a curve edge in a quad next to it) are dropped: they would make a
/// second curve alongside, one quad away. The curve's edges and the tagged ones leave H; repeat
/// until H is empty. (The edges of a quad that touch the curve at one vertex only are not tagged:
/// they begin the curves that meet this one.)
///
/// Types, by their ends: type 1, both ends extraordinary; type 2, one; type 3, none; closed, a loop.
/// Integration (`internal::add_feature_curve_paths()`, called by
/// `Motorcycle_graph::add_feature_curves()`): every curve becomes a path traced from the start (its vertices are traced
/// at time 0, like extraordinary vertices); a particle continues straight from each end that stopped only because H
/// ended there (type 2: from the ordinary end; type 3: from both ends, the second as a path of its own seeded at the
/// first vertex). No new extraordinary seed is introduced, so the result is still a structured partition.
#ifndef QMP_FEATURE_CURVES_H
#define QMP_FEATURE_CURVES_H

#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/parameters.h>

#include <CGAL/Named_function_parameters.h>

#include <algorithm>
#include <numeric>
#include <vector>

namespace qmp {

enum class Feature_curve_type { type1, type2, type3, closed };

inline const char* to_string(Feature_curve_type t) {
  switch (t) {
    case Feature_curve_type::type1:
      return "type1";
    case Feature_curve_type::type2:
      return "type2";
    case Feature_curve_type::type3:
      return "type3";
    case Feature_curve_type::closed:
      return "closed";
  }
  return "?";
}

namespace internal {

/// The parameters of feature curve extraction, read from named parameters.
struct Feature_curve_parameters {
  double rho = 0.4;      // flatness threshold: an edge is sharp if theta > rho (radians)
  std::size_t tau = 15;  // shorter curves are discarded (the paper uses 8 to 15 by resolution)
  bool tagging = true;   // drop the sharp edges running alongside a kept curve, one quad away

  template <typename NamedParameters>
  static Feature_curve_parameters from(const NamedParameters& np) {
    using CGAL::parameters::choose_parameter;
    using CGAL::parameters::get_parameter;
    Feature_curve_parameters p;
    p.rho = choose_parameter(get_parameter(np, internal_np::rho), p.rho);
    p.tau = choose_parameter(get_parameter(np, internal_np::tau), p.tau);
    p.tagging = choose_parameter(get_parameter(np, internal_np::tagging), p.tagging);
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

/// Extracts the feature curves of `m`. `sharp[e]` says whether edge e is in H, `theta[e]` orders it.
inline std::vector<Feature_curve_record> extract_feature_curves(const Quad_topology& m, const std::vector<char>& sharp,
                                                                const std::vector<double>& theta,
                                                                const Feature_curve_parameters& options) {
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
    if (curve_halfedges.size() < options.tau) continue;
    for (int v : c.vertices) on_kept[v] = 1;
    if (options.tagging)
      for (int g : curve_halfedges)
        for (int side : {g, g ^ 1})
          if (m.face[side] != Quad_topology::null) in_h[m.next[m.next[side]] >> 1] = 0;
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

}  // namespace internal
}  // namespace qmp

#endif  // QMP_FEATURE_CURVES_H
