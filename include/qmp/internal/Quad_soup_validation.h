// The checks of `qmp::validate_quad_soup()` (validate_quad_mesh.h says what a valid input is), in
// the order it runs them: faces, coordinates, edges, orientation, vertex fans. Each throws
// `Invalid_mesh_error` naming the first offending element, the soup's indices being the file's
// order. They run in linear time on the side table of Soup_edges.h, which is kept for building
// the mesh.
#ifndef QMP_INTERNAL_QUAD_SOUP_VALIDATION_H
#define QMP_INTERNAL_QUAD_SOUP_VALIDATION_H

#include <qmp/exceptions.h>
#include <qmp/internal/Soup_edges.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace qmp {
namespace internal {

// An edge in a message: its vertices, the lower index first, as the user finds it in either face.
inline std::string edge_name(std::size_t a, std::size_t b) {
  std::ostringstream out;
  out << "edge (" << std::min(a, b) << ", " << std::max(a, b) << ")";
  return out.str();
}

// Also the check of `validate_quad_mesh()`: a NaN or an infinity would make every later predicate
// meaningless.
template <typename Point>
bool has_finite_coordinates(const Point& p) {
  return std::isfinite(CGAL::to_double(p.x())) && std::isfinite(CGAL::to_double(p.y())) &&
         std::isfinite(CGAL::to_double(p.z()));
}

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
}  // namespace qmp

#endif  // QMP_INTERNAL_QUAD_SOUP_VALIDATION_H
