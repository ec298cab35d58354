// A mesh from a validated quad soup, with vertices and faces in the soup's order.
#ifndef QMP_IO_INTERNAL_BUILD_QUAD_MESH_H
#define QMP_IO_INTERNAL_BUILD_QUAD_MESH_H

#include <qmp/internal/Soup_edges.h>

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace qmp {
namespace IO {
namespace internal {

// The mesh of a validated soup: `polygon_soup_to_polygon_mesh()` for any mesh type, ...
template <typename Point, typename PolygonMesh>
void build_quad_mesh(const std::vector<Point>& points, const std::vector<std::array<std::uint32_t, 4>>& faces,
                     std::vector<std::uint32_t>&, PolygonMesh& mesh) {
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, mesh);
}

// ... and directly for a `Surface_mesh`, from the opposite sides the validation paired, with the
// indices `polygon_soup_to_polygon_mesh()` (that is, `CGAL::Euler::add_face()` face after face)
// gives: the edges numbered as the faces first meet them, the even halfedge of an edge in the face
// that met it first, a face's halfedge its side from corner 3 to corner 0, a vertex's halfedge its
// incoming border halfedge on a border and otherwise the incoming side in the last face around it,
// the border halfedges linked around each hole (one fan per vertex: the link is unique).
// `opposite` is overwritten (with the mesh's halfedge of each side).
template <typename Point>
void build_quad_mesh(const std::vector<Point>& points, const std::vector<std::array<std::uint32_t, 4>>& faces,
                     std::vector<std::uint32_t>& opposite, CGAL::Surface_mesh<Point>& mesh) {
  using SM = CGAL::Surface_mesh<Point>;
  using V = typename SM::Vertex_index;
  using H = typename SM::Halfedge_index;
  using F = typename SM::Face_index;
  using size_type = typename SM::size_type;
  constexpr std::uint32_t border = qmp::internal::Soup_edges::border;
  const std::size_t nv = points.size(), nf = faces.size(), ns = 4 * nf;
  if (mesh.number_of_vertices() != 0 || mesh.number_of_removed_vertices() != 0 || mesh.number_of_halfedges() != 0 ||
      mesh.number_of_removed_halfedges() != 0 || mesh.number_of_faces() != 0 || mesh.number_of_removed_faces() != 0) {
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, mesh);
    return;
  }
  std::vector<bool> on_border(ns);
  std::vector<std::uint32_t>& he = opposite;  // the mesh's halfedge of each side, in place
  std::size_t ne = 0;
  for (std::size_t h = 0; h < ns; ++h) {
    const std::uint32_t o = opposite[h];
    on_border[h] = o == border;
    he[h] = o != border && o < h ? he[o] ^ 1u : static_cast<std::uint32_t>(2 * ne++);
  }
  // What add_vertex(), add_edge() and add_face() would append one at a time: default elements.
  mesh.resize(static_cast<size_type>(nv), static_cast<size_type>(ne), static_cast<size_type>(nf));
  for (std::size_t v = 0; v < nv; ++v) mesh.point(V(static_cast<size_type>(v))) = points[v];
  std::vector<std::uint32_t> vertex_halfedge(nv, border), border_out(nv, border);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::array<std::uint32_t, 4>& q = faces[f];
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t h = 4 * f + i;
      const H hh(static_cast<size_type>(he[h]));
      mesh.set_target(hh, V(static_cast<size_type>(q[(i + 1) & 3])));
      mesh.set_face(hh, F(static_cast<size_type>(f)));
      mesh.set_next(hh, H(static_cast<size_type>(he[4 * f + ((i + 1) & 3)])));
      vertex_halfedge[q[(i + 1) & 3]] = he[h];
      if (on_border[h]) {
        const H b(static_cast<size_type>(he[h] ^ 1u));  // q[i+1] -> q[i]
        mesh.set_target(b, V(static_cast<size_type>(q[i])));
        border_out[q[(i + 1) & 3]] = he[h] ^ 1u;
      }
    }
    mesh.set_halfedge(F(static_cast<size_type>(f)), H(static_cast<size_type>(he[4 * f + 3])));
  }
  for (std::size_t h = 0; h < ns; ++h) {
    if (!on_border[h]) continue;
    const std::uint32_t v = faces[h >> 2][h & 3];  // the target of the border halfedge
    mesh.set_next(H(static_cast<size_type>(he[h] ^ 1u)), H(static_cast<size_type>(border_out[v])));
    vertex_halfedge[v] = he[h] ^ 1u;
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (vertex_halfedge[v] != border)
      mesh.set_halfedge(V(static_cast<size_type>(v)), H(static_cast<size_type>(vertex_halfedge[v])));
}

}  // namespace internal
}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_INTERNAL_BUILD_QUAD_MESH_H
