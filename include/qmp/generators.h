/// \file generators.h
/// \ingroup PkgQmpOutput
/// Quad meshes made from a few parameters: test cases with known partitions, and the built-in
/// example of the command-line tool, so that qmp builds, tests and demonstrates itself without any
/// external data.
#ifndef QMP_GENERATORS_H
#define QMP_GENERATORS_H

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Subdivision_method_3/subdivision_hosts_3.h>
#include <CGAL/Subdivision_method_3/subdivision_masks_3.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/helpers.h>

#include <boost/math/constants/constants.hpp>

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace qmp {

/// A closed polycube: the boundary of a union of unit cubes ("voxels", given by their integer
/// minimum corners), each square of the boundary split into `k` x `k` quads, scaled by `size`.
/// The voxels must not meet along an edge or at a vertex only (that would be non-manifold).
/// Extraordinary vertices sit at the corners of the polycube: valence 3 at convex corners, 5 or
/// 6 at saddle corners; the polycube's edges are sharp feature curves (dihedral angle pi/2).
template <typename PolygonMesh>
void make_polycube(PolygonMesh& mesh, const std::vector<std::array<int, 3>>& voxels, int k = 4, double size = 1.0) {
  using Point = typename boost::property_traits<
      typename boost::property_map<PolygonMesh, CGAL::vertex_point_t>::type>::value_type;
  const std::set<std::array<int, 3>> occupied(voxels.begin(), voxels.end());
  std::map<std::array<int, 3>, std::size_t> index;  // lattice point (in units of 1/k) -> vertex
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 4>> quads;
  auto vertex = [&](const std::array<int, 3>& p) {
    auto it = index.find(p);
    if (it != index.end()) return it->second;
    index.emplace(p, points.size());
    points.emplace_back(size * p[0] / k, size * p[1] / k, size * p[2] / k);
    return points.size() - 1;
  };
  for (const std::array<int, 3>& c : occupied)
    for (int a = 0; a < 3; ++a)
      for (int s : {-1, 1}) {
        std::array<int, 3> n = c;
        n[a] += s;
        if (occupied.count(n)) continue;
        // The square lies in the plane x_a = c_a (+1 if s > 0) and spans axes b, c with
        // e_b x e_c = e_a: (0,0), (1,0), (1,1), (0,1) in (b, c) faces +a; reversed for -a.
        const int b = (a + 1) % 3, cc = (a + 2) % 3;
        for (int i = 0; i < k; ++i)
          for (int j = 0; j < k; ++j) {
            std::array<std::size_t, 4> q;
            const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
            for (int corner = 0; corner < 4; ++corner) {
              std::array<int, 3> p;
              p[a] = (c[a] + (s > 0 ? 1 : 0)) * k;
              p[b] = c[b] * k + i + di[corner];
              p[cc] = c[cc] * k + j + dj[corner];
              q[corner] = vertex(p);
            }
            if (s < 0) std::swap(q[1], q[3]);
            quads.push_back(q);
          }
      }
  clear(mesh);
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, quads, mesh);
}

/// The built-in example: an L-shaped bracket with a square hole through its base plate and a rib,
/// split into `k` x `k` quads per unit square. Genus 1, 1312 quads for k = 4, 28 extraordinary
/// vertices of valence 3 and 5 at its corners, sharp edges (dihedral angle pi/2) along every edge.
template <typename PolygonMesh>
void make_bracket(PolygonMesh& mesh, int k = 4) {
  std::vector<std::array<int, 3>> voxels;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 3; ++y)
      if (!(x == 3 && y == 1)) voxels.push_back({x, y, 0});  // base plate with a hole
  for (int y = 0; y < 3; ++y)
    for (int z = 1; z < 4; ++z) voxels.push_back({0, y, z});  // upright wall
  voxels.push_back({1, 1, 1});                                // a rib joining wall and plate
  make_polycube(mesh, voxels, k);
}

namespace internal {

// A grid of `around` x `along` quads whose rows close around (a tube); with `closed` its columns
// close too (a torus). `point_of(i, j)` places vertex (i, j).
template <typename PolygonMesh, typename PointOf>
void make_tube(PolygonMesh& mesh, int around, int along, bool closed, const PointOf& point_of) {
  using Point = typename boost::property_traits<
      typename boost::property_map<PolygonMesh, CGAL::vertex_point_t>::type>::value_type;
  const int rows = closed ? along : along + 1;
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 4>> quads;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < rows; ++j) points.push_back(point_of(i, j));
  auto id = [&](int i, int j) { return static_cast<std::size_t>(((i + around) % around) * rows + (j + rows) % rows); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < along; ++j) quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  clear(mesh);
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, quads, mesh);
}

}  // namespace internal

/// A closed torus of `around` x `along` quads, radii `R` > `r`: no extraordinary vertex at all.
template <typename PolygonMesh>
void make_torus(PolygonMesh& mesh, int around, int along, double R = 3.0, double r = 1.0) {
  using Point = typename boost::property_traits<
      typename boost::property_map<PolygonMesh, CGAL::vertex_point_t>::type>::value_type;
  const double two_pi = 2 * boost::math::constants::pi<double>();
  internal::make_tube(mesh, around, along, true, [&](int i, int j) {
    const double u = two_pi * i / around, v = two_pi * j / along;
    return Point((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
  });
}

/// An open cylinder of `around` x `along` quads: two border loops, no extraordinary vertex.
template <typename PolygonMesh>
void make_cylinder(PolygonMesh& mesh, int around, int along, double radius = 1.0, double height = 2.0) {
  using Point = typename boost::property_traits<
      typename boost::property_map<PolygonMesh, CGAL::vertex_point_t>::type>::value_type;
  const double two_pi = 2 * boost::math::constants::pi<double>();
  internal::make_tube(mesh, around, along, false, [&](int i, int j) {
    return Point(radius * std::cos(two_pi * i / around), radius * std::sin(two_pi * i / around), height * j / along);
  });
}

namespace internal {

// CGAL's Linear_mask_3 leaves the new point of a border vertex unset (its border_node() writes the
// edge point only, and PQQ does not call vertex_node() for border vertices): the vertex keeps its
// place, as inside.
template <typename PolygonMesh>
struct Midpoint_mask : CGAL::Linear_mask_3<PolygonMesh> {
  using Base = CGAL::Linear_mask_3<PolygonMesh>;
  using Base::Base;
  void border_node(typename Base::halfedge_descriptor h, typename Base::Point& edge_point,
                   typename Base::Point& vertex_point) {
    Base::edge_node(h, edge_point);
    vertex_point = get(this->vpmap, target(h, *(this->pmesh)));
  }
};

}  // namespace internal

/// Splits every quad of `mesh` into four (linear subdivision: new vertices at edge midpoints and
/// face centroids), `steps` times.
template <typename PolygonMesh>
void refine_quad_mesh(PolygonMesh& mesh, int steps = 1) {
  CGAL::Subdivision_method_3::PQQ(mesh, internal::Midpoint_mask<PolygonMesh>(&mesh, get(CGAL::vertex_point, mesh)),
                                  CGAL::parameters::number_of_iterations(steps));
}

/// The built-in examples of the tool and the benchmark, by name: `bracket` (`make_bracket()`),
/// `torus` (48 x 16), `cylinder` (32 x 12). Returns false, leaving `mesh` unchanged, for another name.
template <typename PolygonMesh>
bool make_example(const std::string& name, PolygonMesh& mesh) {
  if (name == "bracket")
    make_bracket(mesh);
  else if (name == "torus")
    make_torus(mesh, 48, 16);
  else if (name == "cylinder")
    make_cylinder(mesh, 32, 12);
  else
    return false;
  return true;
}

}  // namespace qmp

#endif  // QMP_GENERATORS_H
