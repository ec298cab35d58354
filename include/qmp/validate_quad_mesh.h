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
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>
#include <CGAL/Union_find.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <iterator>
#include <limits>
#include <cmath>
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

}  // namespace internal

/// Checks the indexed face set `polygons` over `points` (indices into `points`).
/// \throws Invalid_mesh_error naming the first offending face, vertex or edge.
template <typename PointRange, typename PolygonRange>
void validate_quad_soup(const PointRange& points, const PolygonRange& polygons) {
  using E = Invalid_mesh_error::Element;
  const std::size_t nv = points.size(), nf = polygons.size();
  if (nf == 0) throw Invalid_mesh_error("the mesh is empty: it has no faces");

  // Faces: four distinct vertices, indices in range.
  std::size_t f = 0;
  for (const auto& polygon : polygons) {
    if (polygon.size() != 4) {
      std::ostringstream out;
      out << "face " << f << " has " << polygon.size() << " vertices; qmp needs a pure quad mesh";
      throw Invalid_mesh_error(out.str(), E::face, f);
    }
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t v = polygon[i];
      if (v >= nv) {
        std::ostringstream out;
        out << "face " << f << " refers to vertex " << v << ", but there are only " << nv
            << " vertices (0 to " << (nv == 0 ? 0 : nv - 1) << ")";
        bool one_based = true;  // the usual cause: a file written with indices counted from 1
        for (const auto& q : polygons)
          for (std::size_t j = 0; j < q.size() && one_based; ++j)
            if (q[j] == 0) one_based = false;
        if (one_based) out << "; the faces never use vertex 0, the file seems to count vertices from 1";
        throw Invalid_mesh_error(out.str(), E::face, f);
      }
      for (std::size_t j = 0; j < i; ++j)
        if (polygon[j] == v) {
          std::ostringstream out;
          out << "face " << f << " uses vertex " << v << " twice";
          throw Invalid_mesh_error(out.str(), E::face, f);
        }
    }
    ++f;
  }

  // Coordinates.
  std::size_t v = 0;
  for (const auto& p : points) {
    if (!internal::has_finite_coordinates(p)) {
      std::ostringstream out;
      out << "vertex " << v << " has a coordinate that is not a finite number (" << p << ")";
      throw Invalid_mesh_error(out.str(), E::vertex, v);
    }
    ++v;
  }

  // Edges: at most two faces, traversed in opposite directions. The four sides of every face,
  // sorted by edge (then face): the sides of one edge are adjacent. (A hash map of edges costs
  // eight times more on a million quads.)
  struct Side {
    std::uint64_t edge;
    std::uint32_t face, side;
    bool operator<(const Side& o) const { return edge != o.edge ? edge < o.edge : face != o.face ? face < o.face : side < o.side; }
  };
  auto key = [](std::size_t a, std::size_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
  };
  std::vector<std::array<std::size_t, 4>> faces;
  faces.reserve(nf);
  for (const auto& polygon : polygons) faces.push_back({polygon[0], polygon[1], polygon[2], polygon[3]});
  auto traverses = [&](std::size_t g, std::size_t a, std::size_t b) {  // does face g go a -> b?
    for (std::size_t j = 0; j < 4; ++j)
      if (faces[g][j] == a && faces[g][(j + 1) % 4] == b) return true;
    return false;
  };
  std::vector<Side> sides;
  sides.reserve(4 * nf);
  for (f = 0; f < nf; ++f)
    for (std::uint32_t i = 0; i < 4; ++i)
      sides.push_back({key(faces[f][i], faces[f][(i + 1) % 4]), static_cast<std::uint32_t>(f), i});
  std::sort(sides.begin(), sides.end());
  // Non-manifold edges: report the one whose third face comes first in the file, as a reader
  // going through the faces in order would meet it.
  const Side* third = nullptr;
  for (std::size_t k = 0; k + 2 < sides.size(); ++k)
    if (sides[k].edge == sides[k + 2].edge && (k == 0 || sides[k - 1].edge != sides[k].edge) &&
        (third == nullptr || sides[k + 2].face < third->face ||
         (sides[k + 2].face == third->face && sides[k + 2].side < third->side)))
      third = &sides[k + 2];
  if (third != nullptr) {
    const Side* first = third - 2;
    const std::size_t a = static_cast<std::size_t>(third->edge >> 32), b = static_cast<std::size_t>(third->edge & 0xffffffffu);
    std::ostringstream out;
    out << internal::edge_name(a, b) << " is shared by more than two faces (faces " << first[0].face << ", "
        << first[1].face << " and " << first[2].face << "): the mesh is not edge-manifold";
    throw Invalid_mesh_error(out.str(), E::edge, third->face);
  }
  auto neighbour = [&](std::size_t g, std::size_t a, std::size_t b) {  // the other face on edge (a, b)
    const std::uint64_t e = key(a, b);
    const auto it = std::lower_bound(sides.begin(), sides.end(), Side{e, 0, 0});
    if (it + 1 == sides.end() || (it + 1)->edge != e) return nf;
    return static_cast<std::size_t>(it->face == g ? (it + 1)->face : it->face);
  };

  // Orientation: propagate an orientation over each connected component of faces, starting at its
  // first face; the faces that would need flipping are the minority and are named.
  std::vector<int> flip(nf, -1);
  std::vector<std::size_t> stack;
  for (std::size_t root = 0; root < nf; ++root) {
    if (flip[root] != -1) continue;
    std::vector<std::size_t> component;
    flip[root] = 0;
    stack.push_back(root);
    bool orientable = true;
    std::size_t bad_a = 0, bad_b = 0;
    while (!stack.empty()) {
      const std::size_t g = stack.back();
      stack.pop_back();
      component.push_back(g);
      for (std::size_t i = 0; i < 4; ++i) {
        const std::size_t a = faces[g][i], b = faces[g][(i + 1) % 4];
        const std::size_t h = neighbour(g, a, b);
        if (h == nf) continue;
        // g traverses a -> b; h agrees with g if it traverses b -> a.
        const int wanted = flip[g] ^ (traverses(h, a, b) ? 1 : 0);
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
    if (!orientable) {
      std::ostringstream out;
      out << "the connected component of face " << root << " cannot be oriented consistently (conflict at "
          << internal::edge_name(bad_a, bad_b) << ")";
      throw Invalid_mesh_error(out.str(), E::face, root);
    }
    std::size_t flipped = 0;
    for (std::size_t g : component) flipped += flip[g];
    const int minority = 2 * flipped <= component.size() ? 1 : 0;
    std::size_t offender = nf;
    for (std::size_t g : component)
      if (flip[g] == minority) offender = std::min(offender, g);
    if (flipped != 0 && flipped != component.size()) {
      std::ostringstream out;
      out << "face " << offender << " is oriented inconsistently with its neighbours";
      for (std::size_t i = 0; i < 4; ++i) {
        const std::size_t a = faces[offender][i], b = faces[offender][(i + 1) % 4];
        const std::size_t other = neighbour(offender, a, b);
        if (other != nf && traverses(other, a, b)) {
          out << " (it traverses " << internal::edge_name(a, b) << " in the same direction as face " << other << ")";
          break;
        }
      }
      throw Invalid_mesh_error(out.str(), E::face, offender);
    }
  }

  // Vertices: the faces around each vertex form one fan (corners joined across shared edges).
  std::vector<std::size_t> parent(4 * nf);
  for (std::size_t c = 0; c < parent.size(); ++c) parent[c] = c;
  auto find = [&](std::size_t c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  // corner (f, i) sits at faces[f][i]; it is joined to the corner of the neighbour across the edge
  // faces[f][i] -> faces[f][i+1], at the same vertex.
  for (f = 0; f < nf; ++f)
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t a = faces[f][i], b = faces[f][(i + 1) % 4];
      const std::size_t g = neighbour(f, a, b);
      if (g == nf) continue;
      for (std::size_t j = 0; j < 4; ++j) {
        if (faces[g][j] == a) parent[find(4 * f + i)] = find(4 * g + j);
        if (faces[g][j] == b) parent[find(4 * f + (i + 1) % 4)] = find(4 * g + j);
      }
    }
  std::vector<std::size_t> fan_of_vertex(nv, parent.size());
  for (f = 0; f < nf; ++f)
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t vtx = faces[f][i], root = find(4 * f + i);
      if (fan_of_vertex[vtx] == parent.size()) {
        fan_of_vertex[vtx] = root;
      } else if (fan_of_vertex[vtx] != root) {
        std::ostringstream out;
        out << "vertex " << vtx << " is non-manifold: its faces form more than one fan (face " << f
            << " does not connect to the others across edges)";
        throw Invalid_mesh_error(out.str(), E::vertex, vtx);
      }
    }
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
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point), get_const_property_map(CGAL::vertex_point, g));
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
    for (typename GT::halfedge_descriptor h : umbrellas) first = (std::min)(first, static_cast<std::size_t>(get(vim, target(h, g))));
    std::ostringstream out;
    out << "vertex " << first << " is non-manifold: its faces form more than one fan";
    throw Invalid_mesh_error(out.str(), E::vertex, first);
  }
}

}  // namespace qmp

#endif  // QMP_VALIDATE_QUAD_MESH_H
