// Input validation, used by every entry point of qmp.
//
// The algorithms of qmp need a non-empty, pure quad, edge- and vertex-manifold, consistently
// oriented mesh with finite coordinates. Meshes with borders, several connected components and
// isolated vertices are valid. A violation throws `qmp::Invalid_mesh_error`, whose message names
// the first offending element with its index (the file's order, 0-based, for polygon soups; the
// index maps' order for a `FaceGraph`).
//
// Two levels: `validate_quad_soup()` checks an indexed face set as read from a file; it is the
// only place where non-manifold edges and inconsistent orientation can be seen, since a halfedge
// data structure cannot represent them. `validate_quad_mesh()` checks a `FaceGraph`.
#ifndef QMP_VALIDATE_QUAD_MESH_H
#define QMP_VALIDATE_QUAD_MESH_H

#include <qmp/exceptions.h>
#include <qmp/parameters.h>

#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Union_find.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace qmp {

namespace internal {

inline std::string edge_name(std::size_t a, std::size_t b) {
  std::ostringstream out;
  out << "edge (" << std::min(a, b) << ", " << std::max(a, b) << ")";
  return out.str();
}

template <typename Point>
bool has_finite_coordinates(const Point& p) {
  return std::isfinite(CGAL::to_double(p.x())) && std::isfinite(CGAL::to_double(p.y())) &&
         std::isfinite(CGAL::to_double(p.z()));
}

// ----------------------------------------------------------------------------------------------
// The checks of `validate_quad_soup()`, in the order it runs them; each throws Invalid_mesh_error
// naming the first offending element.

// Every face a quad of four distinct vertices with indices in range; copied into `faces`.
template <typename PolygonRange>
void check_soup_faces(std::size_t nv, const PolygonRange& polygons, std::vector<std::array<std::uint32_t, 4>>& faces) {
  using E = Invalid_mesh_error::Element;
  faces.clear();
  faces.reserve(static_cast<std::size_t>(std::distance(std::begin(polygons), std::end(polygons))));
  std::size_t f = 0;
  for (const auto& polygon : polygons) {
    if (polygon.size() != 4) {
      std::ostringstream out;
      out << "face " << f << " has " << polygon.size() << " vertices; qmp needs a pure quad mesh";
      throw Invalid_mesh_error(out.str(), E::face, f);
    }
    const std::array<std::size_t, 4> q{static_cast<std::size_t>(polygon[0]), static_cast<std::size_t>(polygon[1]),
                                       static_cast<std::size_t>(polygon[2]), static_cast<std::size_t>(polygon[3])};
    for (std::size_t i = 0; i < 4; ++i) {
      if (q[i] >= nv) {
        std::ostringstream out;
        out << "face " << f << " refers to vertex " << q[i] << ", but there are only " << nv << " vertices (0 to "
            << (nv == 0 ? 0 : nv - 1) << ")";
        bool one_based = true;  // the usual cause: a file written with indices counted from 1
        for (const auto& p : polygons)
          for (std::size_t j = 0; j < p.size() && one_based; ++j)
            if (static_cast<std::size_t>(p[j]) == 0) one_based = false;
        if (one_based) out << "; the faces never use vertex 0, the file seems to count vertices from 1";
        throw Invalid_mesh_error(out.str(), E::face, f);
      }
      for (std::size_t j = 0; j < i; ++j)
        if (q[j] == q[i]) {
          std::ostringstream out;
          out << "face " << f << " uses vertex " << q[i] << " twice";
          throw Invalid_mesh_error(out.str(), E::face, f);
        }
    }
    faces.push_back({static_cast<std::uint32_t>(q[0]), static_cast<std::uint32_t>(q[1]),
                     static_cast<std::uint32_t>(q[2]), static_cast<std::uint32_t>(q[3])});
    ++f;
  }
}

// Every coordinate finite.
template <typename PointRange>
void check_soup_coordinates(const PointRange& points) {
  std::size_t v = 0;
  for (const auto& p : points) {
    if (!has_finite_coordinates(p)) {
      std::ostringstream out;
      out << "vertex " << v << " has a coordinate that is not a finite number (" << p << ")";
      throw Invalid_mesh_error(out.str(), Invalid_mesh_error::Element::vertex, v);
    }
    ++v;
  }
}

// The edges of a quad soup. Side i of face f, the halfedge h = 4f + i, goes faces[f][i] ->
// faces[f][i+1]; `opposite[h]` is the other side on that edge (`border` when there is none).
// Vertex indices are 32-bit (a soup has fewer than 2^32 vertices: each takes bytes of a file).
struct Soup_edges {
  static constexpr std::uint32_t border = 0xffffffffu;
  const std::vector<std::array<std::uint32_t, 4>>& faces;
  std::size_t nv = 0;
  // The sides grouped by edge: the sides of edge {a, b} (a < b) are adjacent in `sides`, in the
  // bucket of a (`bucket[a]` to `bucket[a+1]`), ordered by b, then face, then side.
  std::vector<std::uint32_t> sides;
  std::vector<std::uint32_t> bucket;
  std::vector<std::uint32_t> opposite;

  std::size_t size() const { return faces.size(); }
  std::uint32_t source(std::uint32_t h) const { return faces[h >> 2][h & 3]; }
  std::uint32_t target(std::uint32_t h) const { return faces[h >> 2][(h + 1) & 3]; }
  std::uint32_t low(std::uint32_t h) const { return std::min(source(h), target(h)); }
  std::uint32_t high(std::uint32_t h) const { return std::max(source(h), target(h)); }
  /// The face across side i of face g, or size().
  std::size_t neighbour(std::size_t g, std::size_t i) const {
    const std::uint32_t o = opposite[4 * g + i];
    return o == border ? size() : static_cast<std::size_t>(o >> 2);
  }
};

// The sides of every face grouped by edge, in linear time: a counting sort on the edge's lower
// vertex (stable, so a bucket holds its sides in face order), then an insertion sort of each bucket
// on the higher vertex (a bucket holds a few sides: about half a vertex's degree, twice).
inline void sort_soup_sides(Soup_edges& e) {
  const std::size_t nf = e.size(), nv = e.nv;
  const std::size_t ns = 4 * nf;
  e.bucket.assign(nv + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::array<std::uint32_t, 4>& q = e.faces[f];
    for (std::size_t i = 0; i < 4; ++i) ++e.bucket[std::min(q[i], q[(i + 1) & 3]) + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) e.bucket[v + 1] += e.bucket[v];
  e.sides.resize(ns);
  {
    std::vector<std::uint32_t> fill(e.bucket.begin(), e.bucket.end() - 1);
    for (std::size_t f = 0; f < nf; ++f) {
      const std::array<std::uint32_t, 4>& q = e.faces[f];
      for (std::size_t i = 0; i < 4; ++i)
        e.sides[fill[std::min(q[i], q[(i + 1) & 3])]++] = static_cast<std::uint32_t>(4 * f + i);
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const std::size_t b = e.bucket[v], end = e.bucket[v + 1];
    for (std::size_t k = b + 1; k < end; ++k) {  // stable: equal higher vertices keep the face order
      const std::uint32_t h = e.sides[k], key = e.high(h);
      std::size_t j = k;
      while (j > b && e.high(e.sides[j - 1]) > key) {
        e.sides[j] = e.sides[j - 1];
        --j;
      }
      e.sides[j] = h;
    }
  }
}

// At most two faces on an edge: report the edge whose third face comes first in the file, as a
// reader going through the faces in order would meet it.
inline void check_soup_edge_manifold(const Soup_edges& e) {
  const std::vector<std::uint32_t>& sides = e.sides;
  std::size_t third = sides.size();
  for (std::size_t k = 0; k + 2 < sides.size();) {
    std::size_t end = k + 1;
    const std::uint32_t a = e.low(sides[k]), b = e.high(sides[k]);
    while (end < sides.size() && e.low(sides[end]) == a && e.high(sides[end]) == b) ++end;
    if (end - k >= 3 && (third == sides.size() || sides[k + 2] < sides[third])) third = k + 2;
    k = end;
  }
  if (third == sides.size()) return;
  const std::uint32_t h = sides[third];
  std::ostringstream out;
  out << edge_name(e.low(h), e.high(h)) << " is shared by more than two faces (faces " << (sides[third - 2] >> 2)
      << ", " << (sides[third - 1] >> 2) << " and " << (h >> 2) << "): the mesh is not edge-manifold";
  throw Invalid_mesh_error(out.str(), Invalid_mesh_error::Element::edge, h >> 2);
}

// `opposite`, in one pass over the grouped sides of an edge-manifold soup; `sides` and `bucket`
// are released.
inline void pair_soup_sides(Soup_edges& e) {
  e.opposite.assign(4 * e.size(), Soup_edges::border);
  const std::vector<std::uint32_t>& sides = e.sides;
  for (std::size_t k = 0; k + 1 < sides.size(); ++k) {
    const std::uint32_t s = sides[k], t = sides[k + 1];
    if (e.low(s) != e.low(t) || e.high(s) != e.high(t)) continue;
    e.opposite[s] = t;
    e.opposite[t] = s;
    ++k;
  }
  std::vector<std::uint32_t>().swap(e.sides);
  std::vector<std::uint32_t>().swap(e.bucket);
}

// The faces of the component of `root` that `flip` (filled from -1) says to flip, or a conflict.
inline void orient_soup_component(const Soup_edges& e, std::size_t root, std::vector<signed char>& flip,
                                  std::vector<std::size_t>& stack, std::vector<std::size_t>& component) {
  stack.assign(1, root);
  component.clear();
  flip[root] = 0;
  bool orientable = true;
  std::size_t bad_a = 0, bad_b = 0;
  while (!stack.empty()) {
    const std::size_t g = stack.back();
    stack.pop_back();
    component.push_back(g);
    for (std::size_t i = 0; i < 4; ++i) {
      const std::uint32_t o = e.opposite[4 * g + i];
      if (o == Soup_edges::border) continue;
      const std::size_t a = e.faces[g][i], b = e.faces[g][(i + 1) & 3];
      const std::size_t h = o >> 2;
      // g traverses a -> b; h agrees with g if it traverses b -> a (its side on the edge starts at b).
      const signed char wanted = static_cast<signed char>(flip[g] ^ (e.source(o) == a ? 1 : 0));
      if (flip[h] == -1) {
        flip[h] = wanted;
        stack.push_back(h);
      } else if (flip[h] != wanted && orientable) {
        orientable = false;
        bad_a = a;
        bad_b = b;
      }
    }
  }
  if (orientable) return;
  std::ostringstream out;
  out << "the connected component of face " << root << " cannot be oriented consistently (conflict at "
      << edge_name(bad_a, bad_b) << ")";
  throw Invalid_mesh_error(out.str(), Invalid_mesh_error::Element::face, root);
}

// Orientation: propagate an orientation over each connected component of faces, starting at its
// first face; the faces that would need flipping are the minority and are named.
inline void check_soup_orientation(const Soup_edges& e) {
  const std::size_t nf = e.size();
  std::vector<signed char> flip(nf, -1);
  std::vector<std::size_t> stack, component;
  for (std::size_t root = 0; root < nf; ++root) {
    if (flip[root] != -1) continue;
    orient_soup_component(e, root, flip, stack, component);
    std::size_t flipped = 0;
    for (std::size_t g : component) flipped += static_cast<std::size_t>(flip[g]);
    if (flipped == 0 || flipped == component.size()) continue;
    const int minority = 2 * flipped <= component.size() ? 1 : 0;
    std::size_t offender = nf;
    for (std::size_t g : component)
      if (flip[g] == minority) offender = std::min(offender, g);
    std::ostringstream out;
    out << "face " << offender << " is oriented inconsistently with its neighbours";
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t a = e.faces[offender][i], b = e.faces[offender][(i + 1) & 3];
      const std::uint32_t o = e.opposite[4 * offender + i];
      if (o != Soup_edges::border && e.source(o) == a) {
        out << " (it traverses " << edge_name(a, b) << " in the same direction as face " << (o >> 2) << ")";
        break;
      }
    }
    throw Invalid_mesh_error(out.str(), Invalid_mesh_error::Element::face, offender);
  }
}

// The faces around each vertex form one fan (corners joined across shared edges). Run on a
// consistently oriented soup: corner (f, i) at v = faces[f][i] is joined across its outgoing side
// 4f + i to the corner after the opposite side, and across its incoming side to the corner of the
// opposite side. The fans are walked in the order of their first corners; the first corner at
// which a vertex meets a second fan is the one named (the first corner, in the file's order, whose
// fan is not the fan of its vertex's first corner).
inline void check_soup_vertex_fans(const Soup_edges& e, std::size_t nv) {
  const std::size_t nc = 4 * e.size();
  constexpr std::uint32_t none = Soup_edges::border;
  std::vector<bool> walked(nc, false), has_fan(nv, false);
  for (std::size_t c0 = 0; c0 < nc; ++c0) {
    if (walked[c0]) continue;
    const std::size_t vtx = e.faces[c0 >> 2][c0 & 3];
    if (has_fan[vtx]) {
      std::ostringstream out;
      out << "vertex " << vtx << " is non-manifold: its faces form more than one fan (face " << (c0 >> 2)
          << " does not connect to the others across edges)";
      throw Invalid_mesh_error(out.str(), Invalid_mesh_error::Element::vertex, vtx);
    }
    has_fan[vtx] = true;
    walked[c0] = true;
    const std::uint32_t id = static_cast<std::uint32_t>(c0);
    std::uint32_t c = id;
    bool closed = false;
    for (;;) {  // across the outgoing side
      const std::uint32_t o = e.opposite[c];
      if (o == none) break;
      c = (o & ~3u) | ((o + 1) & 3u);
      if (c == id) {
        closed = true;
        break;
      }
      walked[c] = true;
    }
    if (closed) continue;
    c = id;
    for (;;) {  // across the incoming side
      const std::uint32_t o = e.opposite[(c & ~3u) | ((c + 3) & 3u)];
      if (o == none) break;
      c = o;
      walked[c] = true;
    }
  }
}

// `validate_quad_soup()`, keeping what it found: the quads and the opposite of each side, from
// which a halfedge mesh can be built without searching for its edges again.
template <typename PointRange, typename PolygonRange>
void validate_quad_soup(const PointRange& points, const PolygonRange& polygons,
                        std::vector<std::array<std::uint32_t, 4>>& faces, std::vector<std::uint32_t>& opposite) {
  if (std::begin(polygons) == std::end(polygons)) throw Invalid_mesh_error("the mesh is empty: it has no faces");
  const std::size_t nv = static_cast<std::size_t>(std::distance(std::begin(points), std::end(points)));
  const std::size_t nf = static_cast<std::size_t>(std::distance(std::begin(polygons), std::end(polygons)));
  if (nv >= Soup_edges::border || nf >= Soup_edges::border / 4)
    throw Invalid_mesh_error("the mesh has 2^32 vertices or 2^30 faces or more; qmp reads fewer");
  check_soup_faces(nv, polygons, faces);
  check_soup_coordinates(points);
  Soup_edges edges{faces, nv, {}, {}, {}};
  sort_soup_sides(edges);
  check_soup_edge_manifold(edges);
  pair_soup_sides(edges);
  check_soup_orientation(edges);
  check_soup_vertex_fans(edges, nv);
  opposite.swap(edges.opposite);
}

}  // namespace internal

/// Checks the indexed face set `polygons` over `points` (indices into `points`): faces, then
/// coordinates, edges, orientation and vertices, each a check of `internal` above.
/// \throws Invalid_mesh_error naming the first offending face, vertex or edge.
template <typename PointRange, typename PolygonRange>
void validate_quad_soup(const PointRange& points, const PolygonRange& polygons) {
  std::vector<std::array<std::uint32_t, 4>> faces;
  std::vector<std::uint32_t> opposite;
  internal::validate_quad_soup(points, polygons, faces, opposite);
}

/// Checks that `g` is a valid input of qmp: non-empty, every face a quad with four distinct
/// vertices, every vertex manifold, every coordinate finite.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map} the points of `g` (default: `get(CGAL::vertex_point, g)`) \cgalParamNEnd
///   \cgalParamNBegin{vertex_index_map} numbering used in messages (default: an initialised index map) \cgalParamNEnd
///   \cgalParamNBegin{face_index_map} numbering used in messages (default: an initialised index map) \cgalParamNEnd
/// \cgalNamedParamsEnd
/// \throws Invalid_mesh_error naming the first offending element.
template <typename FaceGraph, typename NamedParameters = parameters::Default_named_parameters>
void validate_quad_mesh(const FaceGraph& g, const NamedParameters& np = parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using GT = boost::graph_traits<FaceGraph>;
  using E = Invalid_mesh_error::Element;

  if (faces(g).empty()) throw Invalid_mesh_error("the mesh is empty: it has no faces");
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  const auto vim = CGAL::get_initialized_vertex_index_map(g, np);
  const auto fim = CGAL::get_initialized_face_index_map(g, np);

  for (typename GT::face_descriptor f : faces(g)) {
    std::vector<typename GT::vertex_descriptor> corners;
    for (typename GT::halfedge_descriptor h : CGAL::halfedges_around_face(halfedge(f, g), g)) {
      const typename GT::vertex_descriptor v = target(h, g);
      if (std::find(corners.begin(), corners.end(), v) != corners.end()) {
        std::ostringstream out;
        out << "face " << get(fim, f) << " uses vertex " << get(vim, v) << " twice";
        throw Invalid_mesh_error(out.str(), E::face, get(fim, f));
      }
      corners.push_back(v);
    }
    if (corners.size() != 4) {
      std::ostringstream out;
      out << "face " << get(fim, f) << " has " << corners.size() << " vertices; qmp needs a pure quad mesh";
      throw Invalid_mesh_error(out.str(), E::face, get(fim, f));
    }
  }
  for (typename GT::vertex_descriptor v : vertices(g)) {
    if (!internal::has_finite_coordinates(get(vpm, v))) {
      std::ostringstream out;
      out << "vertex " << get(vim, v) << " has a coordinate that is not a finite number (" << get(vpm, v) << ")";
      throw Invalid_mesh_error(out.str(), E::vertex, get(vim, v));
    }
  }
  // Non-manifold vertices, all at once (the per-vertex test of CGAL is linear in the mesh size).
  std::vector<typename GT::halfedge_descriptor> umbrellas;  // one halfedge per extra fan
  CGAL::Polygon_mesh_processing::non_manifold_vertices(g, std::back_inserter(umbrellas));
  if (!umbrellas.empty()) {
    std::size_t first = std::numeric_limits<std::size_t>::max();
    for (typename GT::halfedge_descriptor h : umbrellas)
      first = (std::min)(first, static_cast<std::size_t>(get(vim, target(h, g))));
    std::ostringstream out;
    out << "vertex " << first << " is non-manifold: its faces form more than one fan";
    throw Invalid_mesh_error(out.str(), E::vertex, first);
  }
}

}  // namespace qmp

#endif  // QMP_VALIDATE_QUAD_MESH_H
