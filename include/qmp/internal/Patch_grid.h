// The grid of a region (its faces and vertices in rows and columns, built by walking the rows from
// a corner), the labels of the regions of a set of separators, and the grid check of the stages that
// edit paths (`Region_checker`). The shape of a region, which this builds on, is Patch_analysis.h.
#ifndef QMP_INTERNAL_PATCH_GRID_H
#define QMP_INTERNAL_PATCH_GRID_H

#include <qmp/internal/Patch_analysis.h>
#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Tracing_state.h>

#include <CGAL/assertions.h>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace qmp {
namespace internal {

/// An m x n grid of faces: face (i, j), 0 <= i < cols, 0 <= j < rows, has bottom halfedge
/// `bottom[j * cols + i]` going from vertex (i, j) to vertex (i + 1, j); vertex (i, j),
/// 0 <= i <= cols, 0 <= j <= rows, is `vertices[j * (cols + 1) + i]`. Rows and columns follow the
/// region's orientation: (i, j) -> (i + 1, j) -> (i + 1, j + 1) is counter-clockwise.
struct Grid {
  int cols = 0, rows = 0;
  std::vector<int> bottom;
  std::vector<int> vertices;

  int face_bottom(int i, int j) const { return bottom[static_cast<std::size_t>(j) * cols + i]; }
  int vertex(int i, int j) const { return vertices[static_cast<std::size_t>(j) * (cols + 1) + i]; }
};

namespace grid_walk {

inline int previous(const Quad_topology& m, int h) { return m.next[m.next[m.next[h]]]; }
inline int opposite_side(const Quad_topology& m, int h) { return m.next[m.next[h]]; }

/// Walks the rows of the region from `corner` (a halfedge whose edge and the previous one bound the
/// region), one row after the other across the faces' top edges, recording each face's bottom
/// halfedge; sets the grid's size. False with a reason if a row leaves the region, rows overlap or
/// differ in length (the reason in `*why`, unless `why` is null). The faces of the region hold
/// `s.stamp` in `s.face_stamp` on entry.
template <typename Separates>
bool walk_rows(const Quad_topology& m, std::size_t faces, const Separates& separates, Analysis_scratch& s, int corner,
               Grid& grid, std::string* why) {
  int row_start = corner;
  for (int j = 0;; ++j) {
    int h = row_start, i = 0;
    for (;;) {
      const int f = m.face[h];
      if (f == Quad_topology::null || s.face_stamp[f] != s.stamp) {
        if (why) *why = "is not a grid: a row leaves the patch";
        return false;
      }
      s.face_stamp[f] = s.stamp - 1;  // visited (stamps only grow, so this is never current)
      grid.bottom.push_back(h);
      ++i;
      if (grid.bottom.size() > faces) {
        if (why) *why = "is not a grid: its rows overlap";
        return false;
      }
      const int right = m.next[h];
      if (separates(right)) break;
      h = m.next[right ^ 1];
    }
    if (j == 0) {
      grid.cols = i;
    } else if (i != grid.cols) {
      if (why) {
        std::ostringstream out;
        out << "is not a grid: row " << j << " has " << i << " faces, row 0 has " << grid.cols;
        *why = out.str();
      }
      return false;
    }
    const int up = opposite_side(m, row_start);
    if (separates(up)) {
      grid.rows = j + 1;
      return true;
    }
    row_start = up ^ 1;
  }
}

/// Whether every face of the walked grid has the neighbours its position says: region boundary
/// exactly on the grid's border, and each row on top of the one before.
template <typename Separates>
bool has_consistent_neighbours(const Quad_topology& m, const Separates& separates, const Grid& grid, std::string* why) {
  const int M = grid.cols, N = grid.rows;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < M; ++i) {
      const int h = grid.face_bottom(i, j);
      if (separates(h) != (j == 0) || separates(opposite_side(m, h)) != (j == N - 1) ||
          separates(previous(m, h)) != (i == 0) || separates(m.next[h]) != (i == M - 1) ||
          (j > 0 && h != (opposite_side(m, grid.face_bottom(i, j - 1)) ^ 1))) {
        if (why) {
          std::ostringstream out;
          out << "is not a grid: face " << m.face[h] << " at (" << i << ", " << j << ") of the " << M << " x " << N
              << " grid has inconsistent neighbours";
          *why = out.str();
        }
        return false;
      }
    }
  return true;
}

/// Fills the grid's vertices from its faces; false with a reason if a vertex appears twice (the
/// region touches itself) or an inner vertex is extraordinary.
inline bool collect_vertices(const Quad_topology& m, Analysis_scratch& s, Grid& grid, std::string* why) {
  const int M = grid.cols, N = grid.rows;
  grid.vertices.assign(static_cast<std::size_t>(M + 1) * (N + 1), -1);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < M; ++i) {
      const int h = grid.face_bottom(i, j);
      grid.vertices[static_cast<std::size_t>(j) * (M + 1) + i] = m.source(h);
      if (i == M - 1) grid.vertices[static_cast<std::size_t>(j) * (M + 1) + M] = m.target[h];
      if (j == N - 1) {
        grid.vertices[static_cast<std::size_t>(N) * (M + 1) + i] = m.target[opposite_side(m, h)];
        if (i == M - 1) grid.vertices[static_cast<std::size_t>(N) * (M + 1) + M] = m.source(opposite_side(m, h));
      }
    }
  for (int j = 0; j <= N; ++j)
    for (int i = 0; i <= M; ++i) {
      const int v = grid.vertex(i, j);
      if (s.vertex_stamp[v] == s.stamp) {
        if (why) *why = "touches itself at vertex " + std::to_string(v);
        return false;
      }
      s.vertex_stamp[v] = s.stamp;
      if (i > 0 && i < M && j > 0 && j < N && !m.is_regular_interior(v)) {
        if (why) *why = "contains the extraordinary vertex " + std::to_string(v);
        return false;
      }
    }
  return true;
}

}  // namespace grid_walk

/// Builds the grid of the region made of `faces` (a region as in `analyse_region()`), starting at
/// its corner of smallest vertex index. Returns false, with the reason in `*why` unless `why` is
/// null, if the region is not an m x n grid of distinct faces and vertices with regular interior
/// vertices.
///
/// A grid built is a disk without pinch, concave corner or irregular interior vertex, so that
/// `analyse_region()` finds no defect there either; and the reverse holds for every region seen
/// (`Region_checker::shape()` keeps a defect where it would not). So this alone tells a grid disk,
/// at a fraction of the cost of both.
template <typename Separates>
bool build_grid(const Quad_topology& m, const std::vector<int>& faces, const Separates& separates, Analysis_scratch& s,
                Grid& grid, std::string* why) {
  s.reset(m);
  // in one pass: the region's faces stamped, and its corner, a halfedge whose edge and the previous
  // one both bound the region
  int corner = -1;
  for (int f : faces) {
    s.face_stamp[f] = s.stamp;
    int h = m.face_halfedge[f];
    for (int k = 0; k < 4; ++k, h = m.next[h])
      if (separates(h) && separates(grid_walk::previous(m, h)) && (corner == -1 || m.source(h) < m.source(corner)))
        corner = h;
  }
  if (corner == -1) {
    if (why) *why = "has no corner";
    return false;
  }
  grid.cols = grid.rows = 0;
  grid.bottom.clear();  // the arrays are kept: the checks of the editing stages reuse one grid
  grid.vertices.clear();
  if (!grid_walk::walk_rows(m, faces.size(), separates, s, corner, grid, why)) return false;
  if (grid.bottom.size() != faces.size()) {
    if (why) {
      std::ostringstream out;
      out << "is not a grid: its " << grid.cols << " x " << grid.rows << " grid covers " << grid.bottom.size()
          << " of its " << faces.size() << " faces";
      *why = out.str();
    }
    return false;
  }
  return grid_walk::has_consistent_neighbours(m, separates, grid, why) && grid_walk::collect_vertices(m, s, grid, why);
}

/// Labels the faces of `m` into regions: maximal sets of faces connected across edges that do not
/// separate. `separates_edge(e)` is called for non-border edges. Regions are numbered in the order
/// of their smallest face. Returns the number of regions.
template <typename SeparatesEdge>
int label_regions(const Quad_topology& m, const SeparatesEdge& separates_edge, std::vector<int>& region) {
  region.assign(m.number_of_faces(), -1);
  std::vector<int> faces, stack;
  int count = 0;
  for (int f0 = 0; f0 < m.number_of_faces(); ++f0) {
    if (region[f0] != -1) continue;
    faces.clear();
    // a fresh label is a stamp that no face holds yet
    flood_region(m, f0, separates_edge, region, count, faces, stack);
    ++count;
  }
  return count;
}

/// The grid check of the stages that edit paths (cuts, path flipping, flat path removal): the
/// regions that the current paths of `state` delimit, and whether they are m x n grid disks.
class Region_checker {
 public:
  Region_checker(const Quad_topology& mesh, const Tracing_state& state) : m_(mesh), state_(state) {}

  bool separates_edge(int e) const { return m_.is_border_edge(e) || state_.edge_path[e] != -1; }

  /// The shape of the region made of `faces`; a region that the analysis finds a grid disk but whose
  /// grid cannot be built keeps a defect (never seen).
  Region_shape shape(const std::vector<int>& faces) {
    Region_shape r = analyse_region(m_, faces, separates_halfedge(), scratch_);
    if (r.is_grid_disk() && !build_grid(m_, faces, separates_halfedge(), scratch_, grid_, nullptr)) r.irregular += 1;
    return r;
  }

  /// The regions of the faces `seeds`, each once, in the order of their first seed (faces in the
  /// order of `flood_region()`); `in_last_regions(f)` then tells whether face `f` is in one of them.
  std::vector<std::vector<int>> regions_of(const std::vector<int>& seeds) {
    const unsigned mark = next_stamp();
    std::vector<std::vector<int>> regions;
    for (int f : seeds) {
      if (face_stamp_[f] == mark) continue;
      regions.emplace_back();
      flood_region(
          m_, f, [this](int e) { return separates_edge(e); }, face_stamp_, mark, regions.back(), stack_);
    }
    return regions;
  }
  bool in_last_regions(int f) const { return !face_stamp_.empty() && face_stamp_[f] == stamp_; }

  /// Splits `faces` into the regions the current paths delimit.
  std::vector<std::vector<int>> split(const std::vector<int>& faces) {
    const unsigned member = next_stamp();
    for (int f : faces) face_stamp_[f] = member;
    const unsigned done = next_stamp();
    std::vector<std::vector<int>> parts;
    // the flood marks reached faces `done`; only member faces are reachable from member faces
    for (int f0 : faces) {
      if (face_stamp_[f0] != member) continue;
      parts.emplace_back();
      flood_region(
          m_, f0, [this](int e) { return separates_edge(e); }, face_stamp_, done, parts.back(), stack_);
    }
    return parts;
  }

  /// Whether the regions containing the faces `seeds` are all m x n grid disks.
  bool regions_are_grids(const std::vector<int>& seeds) {
    // The regions this call floods get the stamps from `first` on, and each is a grid (the call
    // returns at the first that is not): a seed stamped so lies in one already checked. The stamps
    // must not wrap around within the call, or they would lose their order.
    if (stamp_ > std::numeric_limits<unsigned>::max() - seeds.size() - 1) restart_stamps();
    const unsigned first = stamp_ + 1;
    for (int f : seeds) {
      if (!face_stamp_.empty() && face_stamp_[f] >= first) continue;
      region_faces_.clear();  // kept from call to call: flipping and removal check after every operation
      flood_region(
          m_, f, [this](int e) { return separates_edge(e); }, face_stamp_, next_stamp(), region_faces_, stack_);
      // the grid alone tells a grid disk (see `build_grid()`); the shape is what it replaces
      const bool grid = build_grid(m_, region_faces_, separates_halfedge(), scratch_, grid_, nullptr);
      CGAL_assertion(grid == (shape(region_faces_).defect() == 0));
      if (!grid) return false;
    }
    return true;
  }

  Analysis_scratch& scratch() { return scratch_; }

 private:
  struct Separates_halfedge {
    const Region_checker* checker;
    bool operator()(int h) const { return checker->separates_edge(Quad_topology::edge(h)); }
  };
  Separates_halfedge separates_halfedge() const { return Separates_halfedge{this}; }

  // The face marks are allocated on first use: a check that floods nothing costs nothing per face.
  unsigned next_stamp() {
    if (face_stamp_.size() != static_cast<std::size_t>(m_.number_of_faces())) {
      face_stamp_.assign(m_.number_of_faces(), 0u);
      stamp_ = 0;
    }
    if (stamp_ == std::numeric_limits<unsigned>::max()) restart_stamps();  // once every 2^32 floods
    return ++stamp_;
  }
  void restart_stamps() {
    std::fill(face_stamp_.begin(), face_stamp_.end(), 0u);
    stamp_ = 0;
  }

  const Quad_topology& m_;
  const Tracing_state& state_;
  Analysis_scratch scratch_;
  Grid grid_;  // the last grid built, its arrays kept from check to check
  std::vector<unsigned> face_stamp_;
  std::vector<int> stack_, region_faces_;
  unsigned stamp_ = 0;
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_PATCH_GRID_H
