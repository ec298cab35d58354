// The grid check of the regions an edit of the paths touched, without flooding them: what path
// flipping and flat path removal ask after every operation they try (path_flipping.h says why).
//
// `Region_checker::regions_are_grids()` floods each region from a face beside a changed edge, then
// builds its grid from the corner of smallest vertex: a region of a million-quad mesh is flooded
// once per tried operation, and the flood was most of the time of path flipping on refined meshes.
// Here a region is reached from its face by crossing faces straight ahead to its boundary, a corner
// is found on that boundary loop, and the grid is walked row by row from it, as `build_grid()`
// does. The answer is the same: if the walk and its checks pass, every side of a walked face
// separates exactly where the grid's border is and leads to the next walked face elsewhere, so the
// walked faces are closed under crossing the edges that do not separate: they are the whole region,
// an m x n grid of distinct faces and vertices with regular interior vertices, which is what
// `build_grid()` says true of. A grid disk has one boundary loop, with its four corners, and its
// grid is walked from any of them; so a loop without corner, or a walk that fails, is a region that
// is not one. A straight crossing that comes back to its start without meeting a separator (a
// closed band of faces) cannot tell: then the flood decides.
#ifndef QMP_INTERNAL_TOUCHED_REGION_CHECK_H
#define QMP_INTERNAL_TOUCHED_REGION_CHECK_H

#include <qmp/internal/Patch_analysis.h>
#include <qmp/internal/Patch_grid.h>
#include <qmp/internal/Quad_topology.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace qmp {
namespace internal {

/// What `region_is_grid()` found: the region is an m x n grid disk, it is not, or the walk could
/// not tell.
enum class Region_answer { grid, not_grid, unknown };

/// A separating side of the region of face `f`, reached by crossing faces straight ahead from the
/// side `face_halfedge[f]`; -1 if the crossing comes back to it (a closed band without separator).
template <typename Separates>
int boundary_side_from(const Quad_topology& m, int f, const Separates& separates) {
  const int start = m.face_halfedge[f];
  int h = start;
  for (int steps = 0; steps <= m.number_of_faces(); ++steps) {
    if (separates(h)) return h;
    h = grid_walk::opposite_side(m, h ^ 1);  // the far side of the face across h
    if (h == start) break;
  }
  return -1;
}

/// A corner of the boundary loop through the separating halfedge `b` (a halfedge that separates
/// and whose previous one around the region's face separates too), -1 if the loop has none.
template <typename Separates>
int corner_on_loop(const Quad_topology& m, int b, const Separates& separates) {
  int h = b;
  do {
    int g = m.next[h];
    bool convex = true;  // a fan of one face: the next side of the same face separates
    while (!separates(g)) {
      g = m.next[g ^ 1];
      convex = false;
    }
    if (convex) return g;
    h = g;
  } while (h != b);
  return -1;
}

/// Walks the rows of the region from `corner` as `grid_walk::walk_rows()` does, marking the faces
/// walked with `s.stamp` (a face met twice is rows that overlap), then checks the grid's
/// neighbours and vertices. `s.reset()` must have given a fresh stamp.
template <typename Separates>
bool walk_grid_from(const Quad_topology& m, int corner, const Separates& separates, Analysis_scratch& s, Grid& grid) {
  grid.cols = grid.rows = 0;
  grid.bottom.clear();
  grid.vertices.clear();
  int row_start = corner;
  for (int j = 0;; ++j) {
    int h = row_start, i = 0;
    for (;;) {
      // never a border face: the walk crosses only edges that do not separate
      const int f = m.face[h];
      if (s.face_stamp[f] == s.stamp) return false;
      s.face_stamp[f] = s.stamp;
      grid.bottom.push_back(h);
      ++i;
      const int right = m.next[h];
      if (separates(right)) break;
      h = m.next[right ^ 1];
    }
    if (j == 0) {
      grid.cols = i;
    } else if (i != grid.cols) {
      return false;
    }
    const int up = grid_walk::opposite_side(m, row_start);
    if (separates(up)) {
      grid.rows = j + 1;
      break;
    }
    row_start = up ^ 1;
  }
  return grid_walk::has_consistent_neighbours(m, separates, grid, nullptr) &&
         grid_walk::collect_vertices(m, s, grid, nullptr);
}

/// Whether the regions of the faces `seeds` are all m x n grid disks, each walked once (see the
/// top of this file); `unknown` when a region could not be reached from its face.
template <typename Separates>
Region_answer regions_are_grids_by_walks(const Quad_topology& m, const std::vector<int>& seeds,
                                         const Separates& separates, Analysis_scratch& s, Grid& grid) {
  // The faces of the grids walked in this call hold the stamps from `first` on: a seed holding
  // one lies in a region checked already. The stamps must not wrap around within the call.
  s.reset(m);
  if (s.stamp > std::numeric_limits<unsigned>::max() - seeds.size() - 1) {
    std::fill(s.vertex_stamp.begin(), s.vertex_stamp.end(), 0u);
    std::fill(s.face_stamp.begin(), s.face_stamp.end(), 0u);
    s.stamp = 0;
  }
  const unsigned first = s.stamp + 1;
  for (int f : seeds) {
    if (s.face_stamp[f] >= first) continue;
    const int side = boundary_side_from(m, f, separates);
    if (side == -1) return Region_answer::unknown;
    const int corner = corner_on_loop(m, side, separates);
    if (corner == -1) return Region_answer::not_grid;
    s.reset(m);
    if (!walk_grid_from(m, corner, separates, s, grid)) return Region_answer::not_grid;
  }
  return Region_answer::grid;
}

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_TOUCHED_REGION_CHECK_H
