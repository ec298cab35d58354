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

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_PATCH_ANALYSIS_H
