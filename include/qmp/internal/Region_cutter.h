// The greedy cutter of the regions that tracing leaves as non-disks (cut_non_disk_regions.h says
// what and why).
#ifndef QMP_INTERNAL_REGION_CUTTER_H
#define QMP_INTERNAL_REGION_CUTTER_H

#include <qmp/exceptions.h>
#include <qmp/internal/Patch_analysis.h>
#include <qmp/internal/Tracing_engine.h>
#include <qmp/internal/Tracing_state.h>

#include <algorithm>
#include <sstream>
#include <utility>
#include <vector>

namespace qmp {
namespace internal {

/// The greedy cutter: candidate cuts of a region, each tried with the state's change log and kept
/// only if it lowers the region's defect.
struct Region_cutter {
  const Quad_topology& m;
  Tracing_state& state;
  Region_checker checker;

  Region_cutter(const Quad_topology& mesh, Tracing_state& s) : m(mesh), state(s), checker(mesh, s) {}

  bool separates_edge(int e) const { return checker.separates_edge(e); }
  Region_shape shape(const std::vector<int>& faces) { return checker.shape(faces); }

  // Candidate cuts of a region: (seed vertex, halfedge from it), in the order they are tried.
  template <typename VertexLess>
  std::vector<std::pair<int, int>> candidates(const std::vector<int>& faces, const VertexLess& vertex_less) {
    std::vector<std::pair<int, int>> result;
    auto sep = [this](int h) { return separates_edge(h >> 1); };
    Analysis_scratch& scratch = checker.scratch();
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

  // Traces the cut (v, h) and keeps it if it lowers the defect of the region `faces`.
  template <typename SeedOrder>
  bool try_cut(int v, int h, const SeedOrder& prefer, long long defect, const std::vector<int>& faces,
               std::vector<std::vector<int>>& parts) {
    state.begin_changes();
    {
      Tracing_engine<Constant_speed, SeedOrder> engine(m, state, Constant_speed(), prefer);
      if (state.is_traced(v) || m.on_border[v]) {  // one particle, into the region
        engine.launch(state.new_path(v, Path_kind::cut, 0.), h, 0);
      } else {  // both ways from an interior seed
        const int a = state.new_path(v, Path_kind::cut, 0.), b = state.new_path(v, Path_kind::cut, 0.);
        state.set_vertex_time(v, 0.);
        engine.launch(a, h, 0);
        engine.launch(b, m.straight(h ^ 1), 0);
      }
      engine.run();
    }
    parts = checker.split(faces);
    long long new_defect = 0;
    for (const std::vector<int>& part : parts) new_defect += shape(part).defect();
    if (new_defect < defect) {
      state.commit_changes();
      return true;
    }
    state.undo_changes();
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
  const int n = label_regions(
      m, [&](int e) { return cutter.separates_edge(e); }, label);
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

#endif  // QMP_INTERNAL_REGION_CUTTER_H
