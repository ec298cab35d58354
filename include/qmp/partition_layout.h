/// \file partition_layout.h
/// \ingroup PkgQmpOutput
/// The coarse layout of a structured partition: per patch its grid size, its four corners and the
/// vertices on its sides where other patches have corners (T-junctions), and the boundary chains
/// (the runs of patch-boundary edges between such vertices) with the patches on either side.
///
/// This is what a user of a quad-layout tool edits or re-meshes (one polygon per patch, written by
/// qmp/IO/write_layout.h), and what watertight surface fitting needs (qmp/bspline/fit_watertight.h:
/// one curve per chain, shared by the patches on both sides).
///
/// Definitions. A *junction* is a vertex that is a corner of at least one patch, or where more than
/// two boundary edges meet. Every partition boundary edge (between two patches, or on the mesh
/// border) lies on a side of each patch it bounds, and each side runs from corner to corner, so the
/// boundary edges split into *chains*: the maximal runs of boundary edges along a side with no
/// junction inside. A chain is a side of each of its (one or two) patches or a part of it; a side of
/// several chains has T-junctions between them. Boundaries can branch where no patch has a corner:
/// at a mesh border vertex with four faces, two of one patch and two of another, the side of each
/// runs from their common edge onto the border, each on its own side of the vertex; likewise inside,
/// at a vertex of valence 6 with three patches of two faces each. Such a vertex ends its chains too,
/// so that every chain has the same one or two patches on all its edges.
#ifndef QMP_PARTITION_LAYOUT_H
#define QMP_PARTITION_LAYOUT_H

#include <qmp/patch_grids.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <array>
#include <cstddef>
#include <map>
#include <utility>
#include <vector>

namespace qmp {

/// A run of boundary edges between two junctions. Vertices are indices of the mesh's vertex index
/// map; `vertices.size() >= 2`.
struct Layout_chain {
  std::vector<std::size_t> vertices;
  /// The patch on the left of the chain (its side runs along the chain, counter-clockwise around
  /// the patch) and the one on the right; -1 for the mesh border (a chain has at least one patch).
  long long left_patch = -1, right_patch = -1;
  bool on_border() const { return left_patch < 0 || right_patch < 0; }
  std::size_t edges() const { return vertices.size() - 1; }
};

/// A piece of a patch side: a chain, run forward (along its vertices) or reversed, covering the
/// side's grid parameters [first, first + edges].
struct Layout_side_piece {
  std::size_t chain = 0;
  bool reversed = false;
  int first = 0;
};

/// One patch of the layout. Sides follow the grid of `qmp::extract_patch_grids()`: 0 bottom
/// (v = 0, u increasing), 1 right (u = m, v increasing), 2 top (v = n, u increasing), 3 left
/// (u = 0, v increasing), each as its pieces in that direction.
struct Layout_patch {
  long long patch = 0;
  int cols = 0, rows = 0;                ///< m and n: the grid is m x n quads
  std::array<std::size_t, 4> corners{};  ///< grid vertices (0,0), (m,0), (m,n), (0,n)
  std::array<std::vector<Layout_side_piece>, 4> sides;
  /// The layout polygon, counter-clockwise as the mesh's faces: the corners and the junctions on
  /// the sides, starting at corner (0, 0).
  std::vector<std::size_t> polygon;
};

template <typename FaceGraph>
struct Partition_layout {
  std::vector<Patch_grid<FaceGraph>> grids;  ///< as `qmp::extract_patch_grids()` returns them
  std::vector<Layout_patch> patches;         ///< in the order of `grids`
  std::vector<Layout_chain> chains;
  std::vector<bool> is_junction;  ///< by vertex index
};

/// The layout of the structured partition `face_patch` (a readable face property map with integer
/// values) of the quad mesh `g`.
/// \throws Partition_failure if a patch is not an m x n grid disk.
template <typename FaceGraph, typename FacePatchMap>
Partition_layout<FaceGraph> compute_partition_layout(const FaceGraph& g, FacePatchMap face_patch) {
  const auto vim = CGAL::get_initialized_vertex_index_map(g);
  Partition_layout<FaceGraph> layout;
  layout.grids = extract_patch_grids(g, face_patch);
  layout.is_junction.assign(num_vertices(g), false);
  auto index = [&](typename boost::graph_traits<FaceGraph>::vertex_descriptor v) {
    return static_cast<std::size_t>(get(vim, v));
  };
  for (const Patch_grid<FaceGraph>& pg : layout.grids)
    for (auto v : {pg.vertex(0, 0), pg.vertex(pg.cols, 0), pg.vertex(pg.cols, pg.rows), pg.vertex(0, pg.rows)})
      layout.is_junction[index(v)] = true;
  // Branching boundaries without a corner.
  std::vector<int> boundary_edges(num_vertices(g), 0);
  for (auto e : edges(g)) {
    const auto h = halfedge(e, g);
    if (CGAL::is_border(e, g) || get(face_patch, face(h, g)) != get(face_patch, face(opposite(h, g), g))) {
      ++boundary_edges[index(source(h, g))];
      ++boundary_edges[index(target(h, g))];
    }
  }
  for (std::size_t i = 0; i < boundary_edges.size(); ++i)
    if (boundary_edges[i] > 2) layout.is_junction[i] = true;

  // A chain is found from either of its directed first edges.
  std::map<std::pair<std::size_t, std::size_t>, std::pair<std::size_t, bool>> chain_of;
  for (const Patch_grid<FaceGraph>& pg : layout.grids) {
    Layout_patch lp;
    lp.patch = pg.patch;
    lp.cols = pg.cols;
    lp.rows = pg.rows;
    const int m = pg.cols, n = pg.rows;
    lp.corners = {index(pg.vertex(0, 0)), index(pg.vertex(m, 0)), index(pg.vertex(m, n)), index(pg.vertex(0, n))};
    // vertex t of a side, from its start: bottom (0) and top (2) along u, right (1) and left (3) along v
    auto side_vertex = [&](int side, int t) {
      switch (side) {
        case 0:
          return index(pg.vertex(t, 0));
        case 1:
          return index(pg.vertex(m, t));
        case 2:
          return index(pg.vertex(t, n));
        default:
          return index(pg.vertex(0, t));
      }
    };
    for (int side = 0; side < 4; ++side) {
      const int length = side % 2 == 0 ? m : n;
      auto at = [&](int t) { return side_vertex(side, t); };
      // Counter-clockwise around the patch: bottom and right forward, top and left backward.
      const bool ccw = side < 2;
      int start = 0;
      for (int t = 1; t <= length; ++t) {
        if (t < length && !layout.is_junction[at(t)]) continue;
        std::vector<std::size_t> run;
        for (int s = start; s <= t; ++s) run.push_back(at(s));
        Layout_side_piece piece;
        piece.first = start;
        const auto found = chain_of.find({run[0], run[1]});
        if (found != chain_of.end()) {
          piece.chain = found->second.first;
          piece.reversed = found->second.second;
        } else {
          Layout_chain c;
          c.vertices = run;
          piece.chain = layout.chains.size();
          chain_of[{run[0], run[1]}] = {piece.chain, false};
          chain_of[{run[run.size() - 1], run[run.size() - 2]}] = {piece.chain, true};
          layout.chains.push_back(std::move(c));
        }
        // The patch is on the left of the chain where its counter-clockwise walk runs along it.
        Layout_chain& c = layout.chains[piece.chain];
        ((ccw != piece.reversed) ? c.left_patch : c.right_patch) = pg.patch;
        lp.sides[side].push_back(piece);
        start = t;
      }
    }
    // The polygon: bottom and right forward, then top and left backward, junctions only.
    for (int side = 0; side < 4; ++side) {
      const int length = side % 2 == 0 ? m : n;
      for (int k = 0; k < length; ++k) {
        const int t = side < 2 ? k : length - k;
        const std::size_t v = side_vertex(side, t);
        if (layout.is_junction[v]) lp.polygon.push_back(v);
      }
    }
    layout.patches.push_back(std::move(lp));
  }
  return layout;
}

}  // namespace qmp

#endif  // QMP_PARTITION_LAYOUT_H
