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
void check_soup_faces(std::size_t nv, const PolygonRange& polygons, std::vector<std::array<std::size_t, 4>>& faces) {
  using E = Invalid_mesh_error::Element;
  faces.clear();
  faces.reserve(polygons.size());
  std::size_t f = 0;
  for (const auto& polygon : polygons) {
    if (polygon.size() != 4) {
      std::ostringstream out;
      out << "face " << f << " has " << polygon.size() << " vertices; qmp needs a pure quad mesh";
      throw Invalid_mesh_error(out.str(), E::face, f);
    }
    const std::array<std::size_t, 4> q{polygon[0], polygon[1], polygon[2], polygon[3]};
    for (std::size_t i = 0; i < 4; ++i) {
      if (q[i] >= nv) {
        std::ostringstream out;
        out << "face " << f << " refers to vertex " << q[i] << ", but there are only " << nv << " vertices (0 to "
            << (nv == 0 ? 0 : nv - 1) << ")";
        bool one_based = true;  // the usual cause: a file written with indices counted from 1
        for (const auto& p : polygons)
          for (std::size_t j = 0; j < p.size() && one_based; ++j)
            if (p[j] == 0) one_based = false;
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
    faces.push_back(q);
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

// The edges of a quad soup: side i of face f goes faces[f][i] -> faces[f][i+1]; `across[4f+i]` is
// the other face on that edge (nf on a border).
struct Soup_edges {
  struct Side {
    std::uint64_t edge;
    std::uint32_t face, side;
    bool operator<(const Side& o) const {
      return edge != o.edge ? edge < o.edge : face != o.face ? face < o.face : side < o.side;
    }
  };
  const std::vector<std::array<std::size_t, 4>>& faces;
  std::vector<Side> sides;  // sorted by edge, then face: the sides of one edge are adjacent
  std::vector<std::size_t> across;

  std::size_t size() const { return faces.size(); }
  static std::uint64_t key(std::size_t a, std::size_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
  }
  /// Does face g go a -> b?
  bool traverses(std::size_t g, std::size_t a, std::size_t b) const {
    for (std::size_t j = 0; j < 4; ++j)
      if (faces[g][j] == a && faces[g][(j + 1) % 4] == b) return true;
    return false;
  }
  /// The face across side i of face g, or size().
  std::size_t neighbour(std::size_t g, std::size_t i) const { return across[4 * g + i]; }
};

// The sorted sides of every face. (A hash map of edges costs eight times more on a million quads.)
inline void sort_soup_sides(Soup_edges& e) {
  const std::size_t nf = e.size();
  e.sides.clear();
  e.sides.reserve(4 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (std::uint32_t i = 0; i < 4; ++i)
      e.sides.push_back({Soup_edges::key(e.faces[f][i], e.faces[f][(i + 1) % 4]), static_cast<std::uint32_t>(f), i});
  std::sort(e.sides.begin(), e.sides.end());
}

// At most two faces on an edge: report the edge whose third face comes first in the file, as a
// reader going through the faces in order would meet it.
inline void check_soup_edge_manifold(const Soup_edges& e) {
  using Side = Soup_edges::Side;
  const std::vector<Side>& sides = e.sides;
  const Side* third = nullptr;
  for (std::size_t k = 0; k + 2 < sides.size(); ++k)
    if (sides[k].edge == sides[k + 2].edge && (k == 0 || sides[k - 1].edge != sides[k].edge) &&
        (third == nullptr || sides[k + 2].face < third->face ||
         (sides[k + 2].face == third->face && sides[k + 2].side < third->side)))
      third = &sides[k + 2];
  if (third == nullptr) return;
  const Side* first = third - 2;
  const std::size_t a = static_cast<std::size_t>(third->edge >> 32),
                    b = static_cast<std::size_t>(third->edge & 0xffffffffu);
  std::ostringstream out;
  out << edge_name(a, b) << " is shared by more than two faces (faces " << first[0].face << ", " << first[1].face
      << " and " << first[2].face << "): the mesh is not edge-manifold";
  throw Invalid_mesh_error(out.str(), Invalid_mesh_error::Element::edge, third->face);
}

// `across`, in one pass over the sorted sides of an edge-manifold soup.
inline void pair_soup_sides(Soup_edges& e) {
  const std::size_t nf = e.size();
  e.across.assign(4 * nf, nf);
  for (std::size_t k = 0; k + 1 < e.sides.size(); ++k) {
    const Soup_edges::Side &s = e.sides[k], &t = e.sides[k + 1];
    if (s.edge != t.edge) continue;
    e.across[4 * std::size_t(s.face) + s.side] = t.face;
    e.across[4 * std::size_t(t.face) + t.side] = s.face;
    ++k;
  }
}

// The faces of the component of `root` that `flip` (filled from -1) says to flip, or a conflict.
inline void orient_soup_component(const Soup_edges& e, std::size_t root, std::vector<int>& flip,
                                  std::vector<std::size_t>& component) {
  const std::size_t nf = e.size();
  std::vector<std::size_t> stack{root};
  component.clear();
  flip[root] = 0;
  bool orientable = true;
  std::size_t bad_a = 0, bad_b = 0;
  while (!stack.empty()) {
    const std::size_t g = stack.back();
    stack.pop_back();
    component.push_back(g);
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t a = e.faces[g][i], b = e.faces[g][(i + 1) % 4];
      const std::size_t h = e.neighbour(g, i);
      if (h == nf) continue;
      // g traverses a -> b; h agrees with g if it traverses b -> a.
      const int wanted = flip[g] ^ (e.traverses(h, a, b) ? 1 : 0);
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
  std::vector<int> flip(nf, -1);
  std::vector<std::size_t> component;
  for (std::size_t root = 0; root < nf; ++root) {
    if (flip[root] != -1) continue;
    orient_soup_component(e, root, flip, component);
    std::size_t flipped = 0;
    for (std::size_t g : component) flipped += flip[g];
    if (flipped == 0 || flipped == component.size()) continue;
    const int minority = 2 * flipped <= component.size() ? 1 : 0;
    std::size_t offender = nf;
    for (std::size_t g : component)
      if (flip[g] == minority) offender = std::min(offender, g);
    std::ostringstream out;
    out << "face " << offender << " is oriented inconsistently with its neighbours";
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t a = e.faces[offender][i], b = e.faces[offender][(i + 1) % 4];
      const std::size_t other = e.neighbour(offender, i);
      if (other != nf && e.traverses(other, a, b)) {
        out << " (it traverses " << edge_name(a, b) << " in the same direction as face " << other << ")";
        break;
      }
    }
    throw Invalid_mesh_error(out.str(), Invalid_mesh_error::Element::face, offender);
  }
}

// The faces around each vertex form one fan (corners joined across shared edges).
inline void check_soup_vertex_fans(const Soup_edges& e, std::size_t nv) {
  const std::size_t nf = e.size();
  const auto& faces = e.faces;
  std::vector<std::size_t> parent(4 * nf);
  for (std::size_t c = 0; c < parent.size(); ++c) parent[c] = c;
  auto find = [&](std::size_t c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  // corner (f, i) sits at faces[f][i]; it is joined to the corner of the neighbour across the edge
  // faces[f][i] -> faces[f][i+1], at the same vertex.
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t a = faces[f][i], b = faces[f][(i + 1) % 4];
      const std::size_t g = e.neighbour(f, i);
      if (g == nf) continue;
      for (std::size_t j = 0; j < 4; ++j) {
        if (faces[g][j] == a) parent[find(4 * f + i)] = find(4 * g + j);
        if (faces[g][j] == b) parent[find(4 * f + (i + 1) % 4)] = find(4 * g + j);
      }
    }
  std::vector<std::size_t> fan_of_vertex(nv, parent.size());
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t vtx = faces[f][i], root = find(4 * f + i);
      if (fan_of_vertex[vtx] == parent.size()) {
        fan_of_vertex[vtx] = root;
      } else if (fan_of_vertex[vtx] != root) {
        std::ostringstream out;
        out << "vertex " << vtx << " is non-manifold: its faces form more than one fan (face " << f
            << " does not connect to the others across edges)";
        throw Invalid_mesh_error(out.str(), Invalid_mesh_error::Element::vertex, vtx);
      }
    }
}

}  // namespace internal

/// Checks the indexed face set `polygons` over `points` (indices into `points`): faces, then
/// coordinates, edges, orientation and vertices, each a check of `internal` above.
/// \throws Invalid_mesh_error naming the first offending face, vertex or edge.
template <typename PointRange, typename PolygonRange>
void validate_quad_soup(const PointRange& points, const PolygonRange& polygons) {
  if (polygons.size() == 0) throw Invalid_mesh_error("the mesh is empty: it has no faces");
  std::vector<std::array<std::size_t, 4>> faces;
  internal::check_soup_faces(points.size(), polygons, faces);
  internal::check_soup_coordinates(points);
  internal::Soup_edges edges{faces, {}, {}};
  internal::sort_soup_sides(edges);
  internal::check_soup_edge_manifold(edges);
  internal::pair_soup_sides(edges);
  internal::check_soup_orientation(edges);
  internal::check_soup_vertex_fans(edges, points.size());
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
