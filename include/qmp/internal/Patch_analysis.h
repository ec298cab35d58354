// Shape of a region of faces: is it an m x n grid disk, and if not, how far from one.
//
// A region is a set of faces bounded by separator halfedges (border, path or patch change). Its
// shape is read on the region cut open along its separators (the "unpinched" surface: a vertex
// where the region touches itself counts once per fan of region faces):
//   chi     Euler characteristic V - E + F of that surface,
//   loops   number of boundary loops,
//   fans    for each boundary vertex occurrence, the number of region faces in its fan:
//           1 convex corner, 2 straight, 3 or more concave (a dangling path's tip has 4),
//   pinches vertices met more than once by the boundary loops (where the region touches itself, at
//           a vertex or along a seam of path edges with the region on both sides),
//   irregular interior vertices of valence != 4.
// By the discrete Gauss-Bonnet theorem a disk without irregular interior vertex has
// convex - concave = 4, so a disk with no concave corner, no pinch and no irregular interior vertex
// has exactly four corners and is an m x n grid; `build_grid()` then builds it.
#ifndef QMP_INTERNAL_PATCH_ANALYSIS_H
#define QMP_INTERNAL_PATCH_ANALYSIS_H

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

/// Stamped marks over vertices and faces, reused across regions without clearing, and the
/// buffers of the boundary walk. There is no mark per halfedge: of the four halfedges per quad only
/// the few on a region's boundary are ever marked, and an array for all would be the largest of the
/// scratch (4 bytes per halfedge, 16 per quad).
struct Analysis_scratch {
  std::vector<unsigned> vertex_stamp, face_stamp;
  std::vector<int> vertex_count;
  std::vector<int> boundary;         // the boundary halfedges of the region analysed
  std::vector<int> region_vertices;  // its vertices, in the order the faces meet them
  std::vector<int> sorted_boundary;  // its boundary halfedges, sorted
  std::vector<char> walked;          // by position in sorted_boundary: met by the boundary walk
  unsigned stamp = 0;

  void reset(const Quad_topology& m) {
    if (vertex_stamp.size() != static_cast<std::size_t>(m.number_of_vertices()) ||
        face_stamp.size() != static_cast<std::size_t>(m.number_of_faces())) {
      vertex_stamp.assign(m.number_of_vertices(), 0);
      vertex_count.assign(m.number_of_vertices(), 0);
      face_stamp.assign(m.number_of_faces(), 0);
      stamp = 0;
    }
    if (++stamp == 0) {  // wrapped around: clear once every 2^32 regions
      std::fill(vertex_stamp.begin(), vertex_stamp.end(), 0);
      std::fill(face_stamp.begin(), face_stamp.end(), 0);
      stamp = 1;
    }
  }
};

struct Region_shape {
  int faces = 0;
  int chi = 0;
  int loops = 0;
  int convex = 0;
  int concave = 0;  // sum over concave fans of (faces in the fan - 2)
  int pinches = 0;  // vertices met more than once by the boundary loops: where the region touches itself
  int irregular = 0;
  int first_pinch = -1, first_concave = -1, first_irregular = -1;

  /// Cuts still needed, topologically: 0 for a disk, 1 for an annulus, 2 for a torus...
  int topological_defect() const {
    if (loops == 0) return std::max(1, 2 - chi);
    return std::max(0, 1 - chi);
  }
  /// A measure that every useful cut lowers; 0 exactly for a disk that is a grid. Topology comes
  /// first: cutting an annulus across leaves a disk that touches itself along the cut (a seam),
  /// which further cuts then separate, one touching vertex fewer at a time.
  long long defect() const {
    return (static_cast<long long>(topological_defect() + irregular) << 32) + pinches + concave;
  }
  bool is_grid_disk() const { return defect() == 0; }

  std::string describe() const {
    std::ostringstream out;
    if (loops == 0) {
      out << "is a closed surface (Euler characteristic " << chi << ")";
    } else if (topological_defect() > 0) {
      out << "is not a disk (Euler characteristic " << chi << ", " << loops << " boundary loops)";
    } else if (irregular > 0) {
      out << "contains the extraordinary vertex " << first_irregular;
    } else if (pinches > 0) {
      out << "touches itself at vertex " << first_pinch;
    } else if (concave > 0) {
      out << "has a concave corner or a dangling path end at vertex " << first_concave;
    } else {
      out << "is a grid disk";
    }
    return out.str();
  }
};

/// The shape of the region made of `faces`; `separates(h)` tells, for a halfedge h of a region
/// face, whether its edge bounds the region.
template <typename Separates>
Region_shape analyse_region(const Quad_topology& m, const std::vector<int>& faces, const Separates& separates,
                            Analysis_scratch& s) {
  s.reset(m);
  Region_shape r;
  r.faces = static_cast<int>(faces.size());
  int interior_halfedges = 0;
  // the arrays are the scratch's, kept from region to region
  std::vector<int>& boundary = s.boundary;
  boundary.clear();
  s.region_vertices.clear();
  for (int f : faces) {
    const int h0 = m.face_halfedge[f];
    int h = h0;
    do {
      const int v = m.target[h];
      if (s.vertex_stamp[v] != s.stamp) {
        s.vertex_stamp[v] = s.stamp;
        s.vertex_count[v] = 0;
        s.region_vertices.push_back(v);
      }
      if (separates(h)) {
        boundary.push_back(h);
        ++s.vertex_count[v];  // one boundary halfedge arrives at each fan of a boundary vertex
      } else {
        ++interior_halfedges;
      }
      h = m.next[h];
    } while (h != h0);
  }
  int boundary_vertices = 0;
  for (int h : boundary) {
    const int v = m.target[h];
    if (s.vertex_count[v] > 0) {
      ++boundary_vertices;
      if (s.vertex_count[v] > 1) {
        ++r.pinches;
        if (r.first_pinch == -1) r.first_pinch = v;
      }
      s.vertex_count[v] = -s.vertex_count[v];  // count each vertex once
    }
  }
  // chi of the unpinched surface: each boundary halfedge is one edge and ends at one fan-vertex, so
  // they cancel; what remains are the interior vertices and interior edges.
  const int interior_vertices = static_cast<int>(s.region_vertices.size()) - boundary_vertices;
  r.chi = interior_vertices - interior_halfedges / 2 + r.faces;
  // the interior vertices (no boundary halfedge arrives there), in the order the faces meet them
  for (int v : s.region_vertices)
    if (s.vertex_count[v] == 0 && !m.is_regular_interior(v)) {
      ++r.irregular;
      if (r.first_irregular == -1) r.first_irregular = v;
    }
  // Boundary loops and fans. Every halfedge the walk stops at is a boundary halfedge of a region
  // face (the region is closed across the edges that do not separate); its place in the sorted
  // boundary marks it walked.
  s.sorted_boundary.assign(boundary.begin(), boundary.end());
  std::sort(s.sorted_boundary.begin(), s.sorted_boundary.end());
  s.walked.assign(boundary.size(), 0);
  auto position = [&s](int h) {
    return std::lower_bound(s.sorted_boundary.begin(), s.sorted_boundary.end(), h) - s.sorted_boundary.begin();
  };
  for (int start : boundary) {
    if (s.walked[position(start)]) continue;
    ++r.loops;
    int h = start;
    do {
      const auto at = position(h);
      if (at < static_cast<std::ptrdiff_t>(s.sorted_boundary.size()) && s.sorted_boundary[at] == h) s.walked[at] = 1;
      int g = m.next[h], fan = 1;
      while (!separates(g)) {
        g = m.next[g ^ 1];
        ++fan;
      }
      if (fan == 1) ++r.convex;
      if (fan >= 3) {
        r.concave += fan - 2;
        if (r.first_concave == -1) r.first_concave = m.target[h];
      }
      h = g;
    } while (h != start);
  }
  return r;
}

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

#endif  // QMP_INTERNAL_PATCH_ANALYSIS_H
