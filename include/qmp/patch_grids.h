/// \file patch_grids.h
/// \ingroup PkgQmpOutput
/// The grid of each patch of a structured partition: its (m+1) x (n+1) vertices in rows and
/// columns, as surface fitting needs them.
#ifndef QMP_PATCH_GRIDS_H
#define QMP_PATCH_GRIDS_H

#include <qmp/exceptions.h>
#include <qmp/internal/Patch_grid.h>
#include <qmp/internal/Quad_topology.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace qmp {

/// The grid of one patch. Vertex (i, j), 0 <= i <= cols, 0 <= j <= rows, is
/// `vertices[j * (cols + 1) + i]`; face (i, j), 0 <= i < cols, 0 <= j < rows, is
/// `faces[j * cols + i]` and has corners (i, j), (i+1, j), (i+1, j+1), (i, j+1) in the mesh's
/// counter-clockwise order. Vertex (0, 0) is the patch corner of smallest vertex index.
template <typename FaceGraph>
struct Patch_grid {
  using vertex_descriptor = typename boost::graph_traits<FaceGraph>::vertex_descriptor;
  using face_descriptor = typename boost::graph_traits<FaceGraph>::face_descriptor;

  long long patch = 0;  ///< the patch id, as in the face -> patch map
  int cols = 0;         ///< faces along a row (m)
  int rows = 0;         ///< faces along a column (n)
  std::vector<vertex_descriptor> vertices;
  std::vector<face_descriptor> faces;

  vertex_descriptor vertex(int i, int j) const { return vertices[static_cast<std::size_t>(j) * (cols + 1) + i]; }
  face_descriptor face(int i, int j) const { return faces[static_cast<std::size_t>(j) * cols + i]; }
};

/// The grids of all patches of the partition `face_patch` of `g` (a readable face property map
/// with integer values), ordered by patch id.
/// \throws Partition_failure if a patch is not an m x n grid disk (`check_structured_partition()`
/// tells why in more detail).
template <typename FaceGraph, typename FacePatchMap>
std::vector<Patch_grid<FaceGraph>> extract_patch_grids(const FaceGraph& g, FacePatchMap face_patch) {
  using GT = boost::graph_traits<FaceGraph>;
  const auto vim = CGAL::get_initialized_vertex_index_map(g);
  const auto fim = CGAL::get_initialized_face_index_map(g);
  const auto him = CGAL::get_initialized_halfedge_index_map(g);
  std::vector<typename GT::halfedge_descriptor> halfedges;
  const internal::Quad_topology m = internal::build_quad_topology(g, vim, fim, him, halfedges);
  std::vector<typename GT::vertex_descriptor> vertex_of(num_vertices(g));
  std::vector<typename GT::face_descriptor> face_of(num_faces(g));
  std::vector<long long> label(num_faces(g));
  for (typename GT::vertex_descriptor v : vertices(g)) vertex_of[get(vim, v)] = v;
  for (typename GT::face_descriptor f : faces(g)) {
    face_of[get(fim, f)] = f;
    label[get(fim, f)] = static_cast<long long>(get(face_patch, f));
  }
  std::map<long long, std::vector<int>> patch_faces;
  {
    auto run = patch_faces.end();  // faces of one patch mostly come in runs: no search for each
    for (int f = 0; f < m.number_of_faces(); ++f) {
      if (run == patch_faces.end() || run->first != label[f]) run = patch_faces.try_emplace(label[f]).first;
      run->second.push_back(f);
    }
  }
  auto separates = [&](int h) {
    const int e = h >> 1;
    return m.is_border_edge(e) || label[m.face[2 * e]] != label[m.face[2 * e + 1]];
  };
  internal::Analysis_scratch scratch;
  std::vector<Patch_grid<FaceGraph>> result;
  result.reserve(patch_faces.size());
  for (const auto& entry : patch_faces) {
    internal::Grid grid;
    std::string why;
    if (!internal::build_grid(m, entry.second, separates, scratch, grid, &why)) {
      std::ostringstream out;
      out << "patch " << entry.first << " " << why;
      throw Partition_failure(out.str());
    }
    Patch_grid<FaceGraph> pg;
    pg.patch = entry.first;
    pg.cols = grid.cols;
    pg.rows = grid.rows;
    for (int v : grid.vertices) pg.vertices.push_back(vertex_of[v]);
    for (int h : grid.bottom) pg.faces.push_back(face_of[m.face[h]]);
    result.push_back(std::move(pg));
  }
  return result;
}

}  // namespace qmp

#endif  // QMP_PATCH_GRIDS_H
