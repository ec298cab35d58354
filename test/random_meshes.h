// Random quad meshes for the property tests and the fuzz seeds: coarse random polygon meshes made
// pure quad by one Catmull-Clark step, and quad grids with extraordinary vertices inserted, with
// and without border, in any number of components; and the transformations the properties are
// stated for (relabelling, rotation of face corners, scaling, translation).
//
// Everything is built as a polygon soup and checked with qmp's own validation before it becomes a
// mesh, so a generator that produced an invalid mesh would make the test that uses it fail.
#ifndef QMP_TEST_RANDOM_MESHES_H
#define QMP_TEST_RANDOM_MESHES_H

#include <qmp/generators.h>
#include <qmp/validate_quad_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace qmp_test {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

/// A polygon soup: points and faces (counter-clockwise vertex indices).
struct Soup {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> faces;

  void append(const Soup& other, double dx) {
    const std::size_t offset = points.size();
    for (const Point& p : other.points) points.emplace_back(p.x() + dx, p.y(), p.z());
    for (const auto& f : other.faces) {
      faces.emplace_back();
      for (std::size_t v : f) faces.back().push_back(v + offset);
    }
  }
};

inline Soup soup_of(const Mesh& m) {
  Soup s;
  for (Mesh::Vertex_index v : m.vertices()) s.points.push_back(m.point(v));
  for (Mesh::Face_index f : m.faces()) {
    s.faces.emplace_back();
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) s.faces.back().push_back(v);
  }
  return s;
}

/// The mesh of a soup that qmp's validation accepts (throws `std::logic_error` otherwise: a bug
/// of the generator, not of qmp).
inline void mesh_of(const Soup& s, Mesh& m, bool quads_only = true) {
  if (quads_only) {
    try {
      qmp::validate_quad_soup(s.points, s.faces);
    } catch (const std::exception& e) {
      throw std::logic_error(std::string("random mesh generator made an invalid mesh: ") + e.what());
    }
  }
  m.clear();
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(s.points, s.faces, m);
  if (num_faces(m) != s.faces.size()) throw std::logic_error("random mesh generator: a face was dropped");
}

namespace internal {

using Rng = std::mt19937;

inline double uniform(Rng& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

// An nx x ny grid of quads, closed into a torus (`closed`) or an open sheet; points at grid
// positions, mapped to a torus or a random height field with a crease (so that the dihedral angles,
// and with them sc, pf and fc, have something to follow).
inline Soup grid(int nx, int ny, bool closed, Rng& rng, double jitter) {
  Soup s;
  const int px = closed ? nx : nx + 1, py = closed ? ny : ny + 1;
  const double crease = uniform(rng, 0.3, 0.7) * nx, slope = uniform(rng, 0.2, 0.8), wave = uniform(rng, 0.0, 0.4);
  const double two_pi = 6.283185307179586;
  for (int i = 0; i < px; ++i)
    for (int j = 0; j < py; ++j) {
      const double u = i + uniform(rng, -jitter, jitter), v = j + uniform(rng, -jitter, jitter);
      if (closed) {
        const double a = two_pi * u / nx, b = two_pi * v / ny, R = 3.0, r = 1.0 + wave * std::sin(3 * a);
        s.points.emplace_back((R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a),
                              r * std::sin(b));
      } else {
        s.points.emplace_back(u, v, slope * std::abs(u - crease) + wave * std::sin(v));
      }
    }
  auto id = [&](int i, int j) { return static_cast<std::size_t>((i % px) * py + (j % py)); };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) s.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return s;
}

// Random edits of a quad soup into a polygon soup: adjacent faces merged into one polygon (the
// shared edge removed), faces split into two along a diagonal. No vertex loses more than one edge
// and border vertices are not touched, so the result stays a manifold with the same border.
inline Soup randomize_polygons(const Soup& in, Rng& rng, double merge_rate, double split_rate) {
  Soup s = in;
  std::map<std::pair<std::size_t, std::size_t>, std::pair<int, int>>
      edge_faces;  // (a, b) -> face with a->b, face with b->a
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const auto& fv = s.faces[f];
    for (std::size_t k = 0; k < fv.size(); ++k) {
      const std::size_t a = fv[k], b = fv[(k + 1) % fv.size()];
      auto& e = edge_faces.emplace(std::minmax(a, b), std::make_pair(-1, -1)).first->second;
      (a < b ? e.first : e.second) = static_cast<int>(f);
    }
  }
  std::set<std::size_t> border_vertex;
  std::vector<int> valence(s.points.size(), 0);
  for (const auto& [e, f] : edge_faces) {
    if (f.first < 0 || f.second < 0) border_vertex.insert({e.first, e.second});
    ++valence[e.first];
    ++valence[e.second];
  }
  std::vector<char> face_used(s.faces.size(), 0), vertex_used(s.points.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  for (const auto& [e, f] : edge_faces)
    if (f.first >= 0 && f.second >= 0) edges.push_back(e);
  std::shuffle(edges.begin(), edges.end(), rng);
  std::vector<char> removed(s.faces.size(), 0);
  for (const auto& e : edges) {
    if (uniform(rng, 0, 1) >= merge_rate) continue;
    const auto [f, g] = edge_faces[e];
    if (face_used[f] || face_used[g] || vertex_used[e.first] || vertex_used[e.second] || border_vertex.count(e.first) ||
        border_vertex.count(e.second) || valence[e.first] < 4 || valence[e.second] < 4)
      continue;
    // f has e.first -> e.second; g has e.second -> e.first. The merged polygon: f from e.second
    // round to e.first, then g from e.first (exclusive) round to e.second (exclusive).
    std::vector<std::size_t> fv = s.faces[f], gv = s.faces[g];
    std::rotate(fv.begin(), std::find(fv.begin(), fv.end(), e.second), fv.end());  // e.second ... e.first
    std::rotate(gv.begin(), std::find(gv.begin(), gv.end(), e.first), gv.end());   // e.first ... e.second
    std::vector<std::size_t> merged = fv;
    merged.insert(merged.end(), gv.begin() + 1, gv.end() - 1);
    s.faces[f] = merged;
    removed[g] = 1;
    face_used[f] = face_used[g] = 1;
    vertex_used[e.first] = vertex_used[e.second] = 1;
  }
  Soup out;
  out.points = s.points;
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    if (removed[f]) continue;
    const auto& fv = s.faces[f];
    if (!face_used[f] && fv.size() == 4 && uniform(rng, 0, 1) < split_rate) {
      const std::size_t k = rng() % 2;  // the diagonal
      out.faces.push_back({fv[k], fv[k + 1], fv[k + 2]});
      out.faces.push_back({fv[k + 2], fv[(k + 3) % 4], fv[k]});
    } else {
      out.faces.push_back(fv);
    }
  }
  return out;
}

// One component of a random coarse polygon mesh: a polycube (closed, genus 0 or more), a torus or
// a sheet / open cylinder (with border), its faces merged and split at random.
inline Soup random_coarse_component(Rng& rng, bool border) {
  Soup base;
  const int kind = static_cast<int>(rng() % 2);
  if (!border && kind == 0) {
    Mesh cube;
    const std::vector<std::vector<std::array<int, 3>>> shapes = {
        {{0, 0, 0}},
        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
        {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {2, 1, 0}, {0, 2, 0}, {1, 2, 0}, {2, 2, 0}}};
    qmp::make_polycube(cube, shapes[rng() % shapes.size()], 2);
    base = soup_of(cube);
    for (Point& p : base.points)
      p = Point(p.x() + uniform(rng, -0.05, 0.05), p.y() + uniform(rng, -0.05, 0.05),
                p.z() + uniform(rng, -0.05, 0.05));
  } else {
    base = grid(4 + static_cast<int>(rng() % 4), 3 + static_cast<int>(rng() % 4), !border, rng, 0.15);
  }
  return randomize_polygons(base, rng, 0.3, 0.15);
}

}  // namespace internal

/// A random pure quad mesh: `components` random coarse polygon meshes (faces of 3 to 6 sides,
/// vertices of valence 3 to 6), side by side, made pure quad by one Catmull-Clark step. With
/// `border` every component is open (a sheet); without, closed (polycubes of genus 0 or 1, tori).
inline void make_catmull_clark_mesh(Mesh& m, int components, bool border, unsigned seed) {
  internal::Rng rng(seed);
  Soup all;
  for (int c = 0; c < components; ++c) all.append(internal::random_coarse_component(rng, border), 12.0 * c);
  mesh_of(all, m, false);
  CGAL::Subdivision_method_3::CatmullClark_subdivision(m, CGAL::parameters::number_of_iterations(1));
  // Back through a soup, so that the mesh is validated and its indices are compact.
  Soup s = soup_of(m);
  mesh_of(s, m);
}

/// An nx x ny quad grid (an open sheet with `border`, a torus without) with `count` extraordinary
/// vertex triples inserted at random by diagonal collapses: a quad abcd with a and c merged at its
/// centre gives one vertex of valence 6 and two of valence 3. Collapsed quads are at least 3 cells
/// apart and away from the border, so the result is manifold.
inline void make_grid_with_extraordinary_vertices(Mesh& m, int nx, int ny, int count, bool border, unsigned seed) {
  internal::Rng rng(seed);
  Soup s = internal::grid(nx, ny, !border, rng, 0.1);
  std::vector<std::array<int, 2>> chosen;
  for (int attempt = 0; attempt < 50 * count && static_cast<int>(chosen.size()) < count; ++attempt) {
    const int lo = border ? 2 : 0;
    if (nx - 2 * lo <= 0 || ny - 2 * lo <= 0) break;
    const std::array<int, 2> c = {lo + static_cast<int>(rng() % (nx - 2 * lo)),
                                  lo + static_cast<int>(rng() % (ny - 2 * lo))};
    bool far = true;
    for (const auto& o : chosen) {
      int dx = std::abs(o[0] - c[0]), dy = std::abs(o[1] - c[1]);
      if (!border) dx = std::min(dx, nx - dx), dy = std::min(dy, ny - dy);
      if (std::max(dx, dy) < 3) far = false;
    }
    if (far) chosen.push_back(c);
  }
  std::vector<std::size_t> target(s.points.size());
  std::iota(target.begin(), target.end(), 0);
  std::set<std::size_t> collapsed;
  for (const auto& c : chosen) {
    const std::size_t f = static_cast<std::size_t>(c[0] * ny + c[1]);
    const auto& q = s.faces[f];
    const std::size_t diagonal = rng() % 2;
    const std::size_t a = q[diagonal], b = q[diagonal + 2];
    const Point& pa = s.points[a];
    const Point& pb = s.points[b];
    s.points[a] = CGAL::midpoint(pa, pb);
    target[b] = a;
    collapsed.insert(f);
  }
  Soup out;
  std::vector<std::size_t> new_index(s.points.size(), static_cast<std::size_t>(-1));
  for (std::size_t v = 0; v < s.points.size(); ++v)
    if (target[v] == v) {
      new_index[v] = out.points.size();
      out.points.push_back(s.points[v]);
    }
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    if (collapsed.count(f)) continue;
    out.faces.emplace_back();
    for (std::size_t v : s.faces[f]) out.faces.back().push_back(new_index[target[v]]);
  }
  mesh_of(out, m);
}

/// `count` copies of `component` side by side, in one mesh.
inline void make_copies(Mesh& m, const Mesh& component, int count, double spacing) {
  const Soup one = soup_of(component);
  Soup all;
  for (int c = 0; c < count; ++c) all.append(one, spacing * c);
  mesh_of(all, m);
}

/// A copy of `m` with vertices and faces in a random order and each face starting at a random
/// corner. `vertex_of[i]` is the vertex of the copy that is vertex `i` of `m`.
inline Mesh relabelled(const Mesh& m, unsigned seed, std::vector<std::size_t>* vertex_of = nullptr) {
  std::mt19937 rng(seed);
  const Soup s = soup_of(m);
  std::vector<std::size_t> order(s.points.size()), position(s.points.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  Soup out;
  for (std::size_t i = 0; i < order.size(); ++i) {
    position[order[i]] = i;
    out.points.push_back(s.points[order[i]]);
  }
  for (const auto& f : s.faces) {
    out.faces.emplace_back();
    for (std::size_t v : f) out.faces.back().push_back(position[v]);
    std::rotate(out.faces.back().begin(), out.faces.back().begin() + static_cast<long>(rng() % f.size()),
                out.faces.back().end());
  }
  std::shuffle(out.faces.begin(), out.faces.end(), rng);
  Mesh result;
  mesh_of(out, result);
  if (vertex_of) *vertex_of = position;
  return result;
}

/// A copy of `m` (same vertex and face indices) with every point p mapped to scale * p + shift.
inline Mesh transformed(const Mesh& m, double scale, const Kernel::Vector_3& shift) {
  Mesh result = m;
  for (Mesh::Vertex_index v : result.vertices()) {
    const Point& p = result.point(v);
    result.point(v) = Point(scale * p.x() + shift.x(), scale * p.y() + shift.y(), scale * p.z() + shift.z());
  }
  return result;
}

}  // namespace qmp_test

#endif  // QMP_TEST_RANDOM_MESHES_H
