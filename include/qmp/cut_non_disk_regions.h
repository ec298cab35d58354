// Cutting the regions that tracing leaves as non-disks.
//
// The motorcycle graph of a mesh with handles, or with a border loop that no extraordinary vertex
// touches, can leave regions that are annuli, closed tori (a mesh with no extraordinary vertex), or
// disks whose boundary touches itself at a vertex. Such a region has no grid structure and cannot
// carry a tensor-product surface. Each is cut by extra straight paths from regular seeds, traced in
// both directions by the rules of the motorcycle graph against the paths already there, until every
// region is an m x n grid disk.
//
// Greedy: for a bad region, candidate cuts are tried in a canonical order (first the lines through
// the vertices where the region touches itself or turns concave, then every interior vertex by
// lexicographic order of its point, along each of its two lines, then single lines into the region
// from its boundary); the first cut that lowers the region's defect
// (`internal::Region_shape::defect()`: topology first, then the vertices where the region touches
// itself) is kept, the others are undone. A cylinder needs two lines across (one leaves a patch
// touching itself along the line), a torus a loop and then lines across.
#ifndef QMP_CUT_NON_DISK_REGIONS_H
#define QMP_CUT_NON_DISK_REGIONS_H

#include <qmp/exceptions.h>
#include <qmp/internal/Patch_analysis.h>
#include <qmp/motorcycle_tracing.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace qmp {

namespace internal {

struct Region_cutter {
  const Quad_topology& m;
  Tracing_state& state;
  Analysis_scratch scratch;
  std::vector<int> face_mark;  // scratch label per face for splitting a region
  std::vector<unsigned> seen;  // faces of regions already checked in this round
  unsigned round = 0;

  Region_cutter(const Quad_topology& mesh, Tracing_state& s) : m(mesh), state(s), face_mark(mesh.number_of_faces(), -1) {}

  bool separates_edge(int e) const { return m.is_border_edge(e) || state.edge_path[e] != -1; }

  Region_shape shape(const std::vector<int>& faces) {
    auto sep = [this](int h) { return separates_edge(h >> 1); };
    Region_shape r = analyse_region(m, faces, sep, scratch);
    if (r.is_grid_disk()) {
      Grid grid;
      std::string why;
      if (!extract_grid(m, faces, sep, scratch, grid, why)) r.irregular += 1;  // never seen; keeps it "bad"
    }
    return r;
  }

  // The faces of the region of `f`.
  std::vector<int> region_of(int f) {
    std::vector<int> faces{f}, stack{f};
    face_mark[f] = -3;
    while (!stack.empty()) {
      const int g = stack.back();
      stack.pop_back();
      int h = m.face_halfedge[g];
      for (int k = 0; k < 4; ++k, h = m.next[h]) {
        const int n = m.face[h ^ 1];
        if (n != Quad_topology::null && face_mark[n] != -3 && !separates_edge(h >> 1)) {
          face_mark[n] = -3;
          faces.push_back(n);
          stack.push_back(n);
        }
      }
    }
    for (int g : faces) face_mark[g] = -1;
    return faces;
  }

  // Whether the regions containing the faces `seeds` are all m x n grid disks.
  bool regions_are_grids(const std::vector<int>& seeds) {
    if (seen.size() != face_mark.size()) seen.assign(face_mark.size(), 0);
    ++round;
    for (int f : seeds) {
      if (seen[f] == round) continue;
      const std::vector<int> faces = region_of(f);
      if (shape(faces).defect() != 0) return false;
      for (int g : faces) seen[g] = round;
    }
    return true;
  }

  // Splits `faces` into the regions the current paths delimit.
  std::vector<std::vector<int>> split(const std::vector<int>& faces) {
    for (int f : faces) face_mark[f] = -2;  // member, unlabelled
    std::vector<std::vector<int>> parts;
    std::vector<int> stack;
    for (int f0 : faces) {
      if (face_mark[f0] != -2) continue;
      const int label = static_cast<int>(parts.size());
      parts.emplace_back();
      face_mark[f0] = label;
      stack.push_back(f0);
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        parts[label].push_back(f);
        int h = m.face_halfedge[f];
        for (int k = 0; k < 4; ++k, h = m.next[h]) {
          const int g = m.face[h ^ 1];
          if (g != Quad_topology::null && face_mark[g] == -2 && !separates_edge(h >> 1)) {
            face_mark[g] = label;
            stack.push_back(g);
          }
        }
      }
    }
    for (int f : faces) face_mark[f] = -1;
    return parts;
  }

  // Candidate cuts of a region: (seed vertex, halfedge from it), in the order they are tried.
  template <typename VertexLess>
  std::vector<std::pair<int, int>> candidates(const std::vector<int>& faces, const VertexLess& vertex_less) {
    std::vector<std::pair<int, int>> result;
    auto sep = [this](int h) { return separates_edge(h >> 1); };
    // 1. Lines ending at a boundary vertex met twice (a pinch) or with a concave fan: they split it.
    scratch.reset(m);
    for (int f : faces) {  // boundary occurrences of each vertex
      int h = m.face_halfedge[f];
      for (int k = 0; k < 4; ++k, h = m.next[h]) {
        if (!sep(h)) continue;
        const int v = m.target[h];
        if (scratch.vertex_stamp[v] != scratch.stamp) {
          scratch.vertex_stamp[v] = scratch.stamp;
          scratch.vertex_count[v] = 0;
        }
        ++scratch.vertex_count[v];
      }
    }
    for (int f : faces) {
      int h = m.face_halfedge[f];
      for (int k = 0; k < 4; ++k, h = m.next[h]) {
        if (!sep(h)) continue;
        std::vector<int> inner;  // interior edges of this fan, as halfedges leaving the vertex
        int g = m.next[h];
        while (!sep(g)) {
          inner.push_back(g);
          g = m.next[g ^ 1];
        }
        const bool pinched = scratch.vertex_count[m.target[h]] > 1, concave = inner.size() >= 2;
        if (!pinched && !concave) continue;
        for (int out : inner) {
          const int w = m.target[out];
          if (!state.is_traced(w) && m.is_regular_interior(w)) result.emplace_back(w, out ^ 1);
        }
      }
    }
    // 2. Every interior vertex, in lexicographic order of points, along both its lines.
    std::vector<int> interior;
    scratch.reset(m);
    for (int f : faces) {
      int h = m.face_halfedge[f];
      for (int k = 0; k < 4; ++k, h = m.next[h]) {
        const int v = m.target[h];
        if (scratch.vertex_stamp[v] != scratch.stamp && !state.is_traced(v) && m.is_regular_interior(v)) {
          scratch.vertex_stamp[v] = scratch.stamp;
          interior.push_back(v);
        }
      }
    }
    std::sort(interior.begin(), interior.end(), vertex_less);
    for (int v : interior) {
      // the two lines through v, the one towards the smallest neighbour first
      int best = m.out[v];
      for (int k = 0, h = m.out[v]; k < 4; ++k, h = m.next_around_source(h))
        if (vertex_less(m.target[h], m.target[best])) best = h;
      result.emplace_back(v, best);
      result.emplace_back(v, m.next_around_source(best));
    }
    // 3. Lines from the boundary of the region, one way: in a strip one face wide there is no
    //    interior vertex, and the only cut is a single edge across.
    for (int f : faces) {
      int h = m.face_halfedge[f];
      for (int k = 0; k < 4; ++k, h = m.next[h]) {
        if (!sep(h)) continue;
        for (int g = m.next[h]; !sep(g); g = m.next[g ^ 1]) result.emplace_back(m.target[h], g);
      }
    }
    return result;
  }

  template <typename SeedOrder>
  bool try_cut(int v, int h, const SeedOrder& prefer, long long defect, const std::vector<int>& faces,
               std::vector<std::vector<int>>& parts) {
    const std::size_t first_new = state.paths.size();
    Tracing_engine<Constant_speed, SeedOrder> engine(m, state, Constant_speed(), prefer);
    const bool from_boundary = state.is_traced(v) || m.on_border[v];
    if (from_boundary) {  // one particle, into the region
      engine.launch(state.new_path(v, Path_kind::cut, 0.), h, 0);
    } else {  // both ways from an interior seed
      const int a = state.new_path(v, Path_kind::cut, 0.), b = state.new_path(v, Path_kind::cut, 0.);
      state.vertex_time[v] = 0.;
      engine.launch(a, h, 0);
      engine.launch(b, m.straight(h ^ 1), 0);
    }
    engine.run();
    parts = split(faces);
    long long new_defect = 0;
    for (const std::vector<int>& part : parts) new_defect += shape(part).defect();
    if (new_defect < defect) return true;
    // undo
    for (int e : engine.claimed_edges()) state.edge_path[e] = -1;
    state.paths.resize(first_new);
    if (!from_boundary) state.vertex_time[v] = Tracing_state::untraced;
    for (int w : engine.traced_vertices()) state.vertex_time[w] = Tracing_state::untraced;
    return false;
  }
};

/// Cuts every region of the current paths that is not an m x n grid disk. `prefer` orders paths
/// for head-on meetings (see `Tracing_engine`), `vertex_less` orders vertices canonically.
/// Returns the number of cut paths added. \throws Partition_failure if a region cannot be cut.
template <typename SeedOrder, typename VertexLess>
std::size_t cut_non_disk_regions(const Quad_topology& m, Tracing_state& state, const SeedOrder& prefer,
                                 const VertexLess& vertex_less) {
  Region_cutter cutter(m, state);
  const std::size_t paths_before = state.paths.size();
  std::vector<int> label;
  const int n = label_regions(m, [&](int e) { return cutter.separates_edge(e); }, label);
  std::vector<std::vector<int>> regions(n);
  for (int f = 0; f < m.number_of_faces(); ++f) regions[label[f]].push_back(f);
  std::vector<std::vector<int>> work;
  for (std::vector<int>& r : regions)
    if (cutter.shape(r).defect() > 0) work.push_back(std::move(r));
  while (!work.empty()) {
    std::vector<int> faces = std::move(work.back());
    work.pop_back();
    const Region_shape before = cutter.shape(faces);
    bool done = false;
    std::vector<std::vector<int>> parts;
    for (const std::pair<int, int>& c : cutter.candidates(faces, vertex_less)) {
      if (cutter.try_cut(c.first, c.second, prefer, before.defect(), faces, parts)) {
        done = true;
        break;
      }
    }
    if (!done) {
      std::ostringstream out;
      out << "cannot cut the region of face " << faces.front() << " (" << faces.size() << " faces) into grid disks: it "
          << before.describe();
      throw Partition_failure(out.str());
    }
    for (std::vector<int>& part : parts)
      if (cutter.shape(part).defect() > 0) work.push_back(std::move(part));
  }
  return state.paths.size() - paths_before;
}

}  // namespace internal
}  // namespace qmp

#endif  // QMP_CUT_NON_DISK_REGIONS_H
