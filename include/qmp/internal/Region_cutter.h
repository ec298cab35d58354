// The greedy cutter of the regions that tracing leaves as non-disks (cut_non_disk_regions.h says
// what and why).
#ifndef QMP_INTERNAL_REGION_CUTTER_H
#define QMP_INTERNAL_REGION_CUTTER_H

#include <qmp/exceptions.h>
#include <qmp/internal/Patch_grid.h>
#include <qmp/internal/Tracing_engine.h>
#include <qmp/internal/Tracing_state.h>

#include <CGAL/enum.h>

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

  // The line that halves a region touching itself along a seam: a path with the region on both
  // sides, which the first line across an annulus leaves. Tried before the greedy candidates: from
  // the seam, a straight line runs round the region, and the line parallel to the seam through its
  // vertex farthest from the seam makes two disks of about the same size. The greedy order would
  // find, after trying the lines through every seam vertex (each leaves two regions touching
  // themselves, so about twice the seam's length of floods of the whole region), a line one quad
  // beside the seam: a strip of width one at every resolution. The seam vertex is the first by
  // `vertex_less` among those where the seam goes straight through a regular vertex; the farthest
  // vertex is by `farther(origin, a, b)` (distance to origin, ties by `vertex_less`). Both are
  // vertices of the coarse mesh on a midpoint refinement (a refinement adds points on the edges,
  // and neither the smallest point of a polyline nor the farthest one lies inside a segment), so
  // the cut is at the same place. False if there is no such seam.
  template <typename VertexLess, typename VertexFarther>
  bool seam_halving_cut(const std::vector<int>& faces, const VertexLess& vertex_less, const VertexFarther& farther,
                        std::pair<int, int>& cut) {
    Analysis_scratch& scratch = checker.scratch();
    scratch.reset(m);
    for (int f : faces) scratch.face_stamp[f] = scratch.stamp;
    auto seam_edge = [&](int h) {  // separates two faces of the region
      const int o = h ^ 1;
      return separates_edge(h >> 1) && m.face[h] != Quad_topology::null && m.face[o] != Quad_topology::null &&
             scratch.face_stamp[m.face[h]] == scratch.stamp && scratch.face_stamp[m.face[o]] == scratch.stamp;
    };
    int seam_vertex = Quad_topology::null, into_region = Quad_topology::null;
    for (int f : faces) {
      int h = m.face_halfedge[f];
      for (int k = 0; k < 4; ++k, h = m.next[h]) {
        const int v = m.target[h];
        if (!seam_edge(h) || !m.is_regular_interior(v)) continue;
        if (seam_vertex != Quad_topology::null && !vertex_less(v, seam_vertex)) continue;
        const int ahead = m.straight(h), side = m.next_around_source(ahead), other = m.next_around_source(h ^ 1);
        if (!seam_edge(ahead) || separates_edge(side >> 1) || separates_edge(other >> 1)) continue;
        seam_vertex = v;
        into_region = vertex_less(m.target[side], m.target[other]) ? side : other;
      }
    }
    if (seam_vertex == Quad_topology::null) return false;
    // Straight on through untraced regular vertices (whose edges are all inside the region) until
    // the line meets a path or the border: across the seam's far side, or a boundary of the region.
    std::vector<int> walk;  // the halfedges that arrive at the untraced vertices
    for (int h = into_region;; h = m.straight(h)) {
      const int w = m.target[h];
      if (state.is_traced(w) || !m.is_regular_interior(w)) break;
      walk.push_back(h);
      if (walk.size() > 2 * faces.size()) return false;  // a closed line: not a region with a seam
    }
    if (walk.empty()) return false;
    int arrive = walk.front();
    for (int h : walk)
      if (farther(seam_vertex, m.target[h], m.target[arrive])) arrive = h;
    const int ahead = m.straight(arrive), left = m.next_around_source(ahead), right = m.next_around_source(arrive ^ 1);
    cut = {m.target[arrive], vertex_less(m.target[left], m.target[right]) ? left : right};
    return true;
  }

  // Traces the cut (v, h) and keeps it if it lowers the defect of the region `faces`; then `parts`
  // are the regions it leaves and `part_shapes` their shapes.
  template <typename SeedOrder>
  bool try_cut(int v, int h, const SeedOrder& prefer, long long defect, const std::vector<int>& faces,
               std::vector<std::vector<int>>& parts, std::vector<Region_shape>& part_shapes) {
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
    part_shapes.clear();
    long long new_defect = 0;
    for (const std::vector<int>& part : parts) {
      part_shapes.push_back(shape(part));
      new_defect += part_shapes.back().defect();
      if (new_defect >= defect) break;  // already no better: the other parts need no analysis
    }
    if (new_defect < defect) {
      state.commit_changes();
      return true;
    }
    state.undo_changes();
    return false;
  }
};

/// The regions of the current paths that may not be m x n grid disks, found without visiting the
/// faces of the others: what it costs is the separator halfedges (paths and border), one pass over
/// the vertices, and the faces of the regions it returns. False if it cannot tell (then every region
/// must be analysed): some faces are in no region it accounts for (a closed component that no path
/// or border separates).
///
/// Each boundary loop is walked as in `analyse_region()`. A region without irregular interior
/// vertex satisfies, by the discrete Gauss-Bonnet theorem, 4 chi = sum over its boundary loops of
/// (convex - concave), and chi <= 1 when it has a boundary. So a loop with 4 convex corners, no
/// concave fan and no vertex met twice, whose region has no irregular interior vertex, is the only
/// loop of a disk with four corners: an m x n grid of sides read on the loop (the m x n faces are
/// counted). Every other loop, and every irregular vertex with no separating edge around it, marks
/// its region as one to analyse; those regions are flooded (and the loops found in them not counted).
/// When the counted grids and the flooded regions make up every face, the flooded regions are all
/// the regions that can have a defect. They are returned in the order they were flooded, and
/// `grid_disks` gets the number of the other regions, the grid disks counted on their loops.
inline bool find_regions_to_analyse(const Quad_topology& m, const Tracing_state& state, Region_checker& checker,
                                    std::vector<std::vector<int>>& result, std::size_t& grid_disks) {
  auto separates = [&](int h) { return checker.separates_edge(Quad_topology::edge(h)); };
  std::vector<int> starts, seeds;  // a halfedge of each loop (with repetitions), faces of suspect regions
  for (int v = 0; v < m.number_of_vertices(); ++v) {
    if (m.out[v] == Quad_topology::null) continue;
    if (m.on_border[v]) {  // the region side of each border edge, from the source of its border halfedge
      int h = m.out[v];
      for (int k = 0; k < m.valence[v]; ++k, h = m.next_around_source(h))
        if (m.face[h] == Quad_topology::null) starts.push_back(h ^ 1);
    } else if (m.valence[v] != 4) {
      bool separated = false;
      int h = m.out[v];
      for (int k = 0; k < m.valence[v]; ++k, h = m.next_around_source(h)) separated |= state.edge_path[h >> 1] != -1;
      if (!separated) seeds.push_back(m.face[m.out[v]]);
    }
  }
  for (const Path_record& p : state.paths)
    for (std::size_t k = 1; k < p.vertices.size(); ++k) {
      const int h = m.halfedge(p.vertices[k - 1], p.vertices[k]);
      for (int g : {h, h ^ 1})
        if (m.face[g] != Quad_topology::null) starts.push_back(g);
    }
  std::vector<bool> visited(m.number_of_halfedges(), false);  // the halfedges of the loops walked
  std::vector<std::pair<int, long long>> grids;               // a face of each loop counted as a grid, its faces
  std::vector<int> loop_vertices, corners;
  for (int start : starts) {
    if (visited[start]) continue;
    loop_vertices.clear();
    corners.clear();
    int concave = 0, n = 0, h = start;
    do {
      visited[h] = true;
      loop_vertices.push_back(m.target[h]);
      int g = m.next[h], fan = 1;
      while (!separates(g)) {
        g = m.next[g ^ 1];
        ++fan;
      }
      if (fan == 1) corners.push_back(n);
      if (fan >= 3) ++concave;
      ++n;
      h = g;
    } while (h != start);
    bool grid = concave == 0 && corners.size() == 4;
    long long faces = 0;
    if (grid) {
      const int a = corners[1] - corners[0], b = corners[2] - corners[1], c = corners[3] - corners[2],
                d = n - corners[3] + corners[0];
      grid = a == c && b == d;
      faces = static_cast<long long>(a) * b;
    }
    if (grid) {
      std::sort(loop_vertices.begin(), loop_vertices.end());
      grid = std::adjacent_find(loop_vertices.begin(), loop_vertices.end()) == loop_vertices.end();
    }
    if (grid)
      grids.emplace_back(m.face[start], faces);
    else
      seeds.push_back(m.face[start]);
  }
  long long covered = 0;
  std::size_t counted = 0;
  result.clear();
  if (!seeds.empty()) {
    result = checker.regions_of(seeds);
    for (const std::vector<int>& r : result) covered += static_cast<long long>(r.size());
  }
  for (const std::pair<int, long long>& g : grids)
    if (seeds.empty() || !checker.in_last_regions(g.first)) {
      covered += g.second;
      ++counted;
    }
  if (covered != m.number_of_faces()) return false;
  grid_disks = counted;
  return true;
}

/// The regions of `find_regions_to_analyse()` as `label_regions()` would number them: by smallest
/// face, each region's faces in increasing order.
inline bool regions_to_analyse(const Quad_topology& m, const Tracing_state& state, Region_checker& checker,
                               std::vector<std::vector<int>>& result) {
  std::size_t grid_disks = 0;
  if (!find_regions_to_analyse(m, state, checker, result, grid_disks)) return false;
  for (std::vector<int>& r : result) std::sort(r.begin(), r.end());
  std::sort(result.begin(), result.end(),
            [](const std::vector<int>& a, const std::vector<int>& b) { return a.front() < b.front(); });
  return true;
}

/// The number of regions of the current paths, from `find_regions_to_analyse()`: the grid disks counted on
/// their loops and the regions it floods, without a flood of the whole mesh. -1 when they do not
/// account for every face (a closed component without paths, say): then only `label_regions()` can
/// tell.
inline int count_regions(const Quad_topology& m, const Tracing_state& state) {
  Region_checker checker(m, state);
  std::vector<std::vector<int>> flooded;
  std::size_t grid_disks = 0;
  if (!find_regions_to_analyse(m, state, checker, flooded, grid_disks)) return -1;
  return static_cast<int>(flooded.size() + grid_disks);
}

/// Cuts every region of the current paths that is not an m x n grid disk. `prefer` orders paths
/// for head-on meetings (see `Tracing_engine`), `vertex_less` orders vertices canonically.
/// Returns the number of cut paths added. \throws Partition_failure if a region cannot be cut.
template <typename SeedOrder, typename VertexLess, typename VertexFarther>
std::size_t cut_non_disk_regions(const Quad_topology& m, Tracing_state& state, const SeedOrder& prefer,
                                 const VertexLess& vertex_less, const VertexFarther& farther) {
  Region_cutter cutter(m, state);
  const std::size_t paths_before = state.paths.size();
  std::vector<std::vector<int>> regions;
  if (!regions_to_analyse(m, state, cutter.checker, regions)) {
    std::vector<int> label;
    const int n = label_regions(
        m, [&](int e) { return cutter.separates_edge(e); }, label);
    regions.assign(n, std::vector<int>());
    for (int f = 0; f < m.number_of_faces(); ++f) regions[label[f]].push_back(f);
  }
  // The regions still to cut, with their defects (each region is analysed once).
  std::vector<std::pair<std::vector<int>, Region_shape>> work;
  for (std::vector<int>& r : regions) {
    const Region_shape shape = cutter.shape(r);
    if (shape.defect() > 0) work.emplace_back(std::move(r), shape);
  }
  std::vector<std::vector<int>> parts;
  std::vector<Region_shape> part_shapes;
  while (!work.empty()) {
    const std::vector<int> faces = std::move(work.back().first);
    const Region_shape before = work.back().second;
    work.pop_back();
    auto cut = [&](const std::pair<int, int>& c) {
      return cutter.try_cut(c.first, c.second, prefer, before.defect(), faces, parts, part_shapes);
    };
    std::pair<int, int> halving;
    bool done = before.pinches > 0 && before.topological_defect() == 0 && before.irregular == 0 &&
                cutter.seam_halving_cut(faces, vertex_less, farther, halving) && cut(halving);
    if (!done)
      for (const std::pair<int, int>& c : cutter.candidates(faces, vertex_less))
        if (cut(c)) {
          done = true;
          break;
        }
    if (!done) {
      std::ostringstream out;
      out << "cannot cut the region of face " << faces.front() << " (" << faces.size() << " faces) into grid disks: it "
          << before.describe();
      throw Partition_failure(out.str());
    }
    for (std::size_t i = 0; i < parts.size(); ++i)
      if (part_shapes[i].defect() > 0) work.emplace_back(std::move(parts[i]), part_shapes[i]);
  }
  return state.paths.size() - paths_before;
}

/// `cut_non_disk_regions()` with the canonical orders of the mesh's points (`points[v]` the point
/// of vertex v): vertices in lexicographic order of their points, "farther" by the distance of
/// points, both with ties to the smaller index and then to the lexicographic order.
template <typename SeedOrder, typename VertexPoints, typename GeomTraits>
std::size_t cut_non_disk_regions_in_point_order(const Quad_topology& m, Tracing_state& state, const SeedOrder& prefer,
                                                const VertexPoints& points, const GeomTraits& traits) {
  const GeomTraits* t = &traits;
  auto vertex_less = [t, points](int a, int b) {
    const CGAL::Comparison_result c = t->compare_xyz_3_object()(points[a], points[b]);
    return c != CGAL::EQUAL ? c == CGAL::SMALLER : a < b;
  };
  auto farther = [t, points, &vertex_less](int origin, int a, int b) {  // a farther from origin than b
    const CGAL::Comparison_result c = t->compare_distance_3_object()(points[origin], points[a], points[b]);
    return c != CGAL::EQUAL ? c == CGAL::LARGER : vertex_less(a, b);
  };
  return cut_non_disk_regions(m, state, prefer, vertex_less, farther);
}

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_REGION_CUTTER_H
