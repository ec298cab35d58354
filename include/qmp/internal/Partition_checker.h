// The partition checker on the compact connectivity (is_structured_partition.h says what and why).
#ifndef QMP_INTERNAL_PARTITION_CHECKER_H
#define QMP_INTERNAL_PARTITION_CHECKER_H

#include <qmp/internal/Patch_grid.h>
#include <qmp/internal/Quad_topology.h>
#include <qmp/partition_types.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace qmp {

namespace internal {

inline Partition_check fail(const std::string& message) {
  Partition_check c;
  c.valid = false;
  c.message = message;
  return c;
}

/// Checks the partition `face_patch` (any integer labels, by face index) of `m`, and the paths
/// (vertex index sequences) if `paths` is not null.
template <typename Label>
Partition_check check_partition(const Quad_topology& m, const std::vector<Label>& face_patch,
                                const std::vector<std::vector<int>>* paths) {
  const int nf = m.number_of_faces();
  // Whether each edge separates two patches (or is a border edge), decided once: the flood and the
  // two tests of each region ask it a dozen times per face, each time four reads far apart.
  std::vector<char> separating(static_cast<std::size_t>(m.number_of_edges()));
  for (int e = 0; e < m.number_of_edges(); ++e)
    separating[e] = m.is_border_edge(e) || face_patch[m.face[2 * e]] != face_patch[m.face[2 * e + 1]];
  auto differs = [&](int e) { return separating[e] != 0; };
  if (paths != nullptr) {
    std::vector<int> edge_path(m.number_of_edges(), -1);
    for (std::size_t p = 0; p < paths->size(); ++p) {
      const std::vector<int>& vs = (*paths)[p];
      if (vs.size() < 2) {
        std::ostringstream out;
        out << "path " << p << " has no edge";
        return fail(out.str());
      }
      int previous = -1;
      for (std::size_t k = 1; k < vs.size(); ++k) {
        int h = m.out[vs[k - 1]], found = -1;
        if (h != Quad_topology::null)
          for (int i = 0; i < m.valence[vs[k - 1]]; ++i, h = m.next_around_source(h))
            if (m.target[h] == vs[k]) found = h;
        // the message is made only for a failure: a stream per edge was a good part of the check
        if (found == -1) {
          std::ostringstream out;
          out << "path " << p << ": vertices " << vs[k - 1] << " and " << vs[k] << " are not joined by an edge";
          return fail(out.str());
        }
        if (previous != -1 && (!m.is_regular_interior(vs[k - 1]) || m.straight(previous) != found)) {
          std::ostringstream out;
          out << "path " << p << " is not straight at vertex " << vs[k - 1];
          return fail(out.str());
        }
        const int e = found >> 1;
        if (edge_path[e] != -1) {
          std::ostringstream out;
          out << "edge (" << vs[k - 1] << ", " << vs[k] << ") is on paths " << edge_path[e] << " and " << p;
          return fail(out.str());
        }
        edge_path[e] = static_cast<int>(p);
        previous = found;
      }
    }
    for (int e = 0; e < m.number_of_edges(); ++e) {
      if (m.is_border_edge(e)) continue;
      const bool on_path = edge_path[e] != -1, between = differs(e);
      if (on_path == between) continue;
      std::ostringstream out;
      out << "edge (" << m.target[2 * e] << ", " << m.target[2 * e + 1] << ") ";
      if (on_path)
        out << "of path " << edge_path[e] << " lies inside patch " << face_patch[m.face[2 * e]] << ": a dangling path";
      else
        out << "separates patches " << face_patch[m.face[2 * e]] << " and " << face_patch[m.face[2 * e + 1]]
            << " but is on no path";
      return fail(out.str());
    }
  }
  // The faces of each region, in increasing order, one region after the other: region r is
  // faces_by_region[start[r]] to faces_by_region[start[r + 1] - 1] (one array for all regions, where
  // a vector per region would hold up to twice its faces in capacity).
  std::vector<int> faces_by_region(nf), start;
  {
    std::vector<int> region;
    const int n = label_regions(m, differs, region);
    start.assign(static_cast<std::size_t>(n) + 1, 0);
    for (int f = 0; f < nf; ++f) ++start[region[f] + 1];
    for (int r = 0; r < n; ++r) start[r + 1] += start[r];
    std::vector<int> placed(start.begin(), start.end() - 1);  // where the next face of each region goes
    for (int f = 0; f < nf; ++f) faces_by_region[placed[region[f]]++] = f;
  }
  const int n = static_cast<int>(start.size()) - 1;
  auto first_face = [&](int r) { return faces_by_region[start[r]]; };
  std::map<long long, int> region_of_patch;
  for (int r = 0; r < n; ++r) {
    const long long id = static_cast<long long>(face_patch[first_face(r)]);
    if (!region_of_patch.emplace(id, r).second) {
      std::ostringstream out;
      out << "patch " << id << " is not connected (faces " << first_face(region_of_patch[id]) << " and "
          << first_face(r) << ")";
      return fail(out.str());
    }
  }
  Analysis_scratch scratch;
  auto separates = [&](int h) { return differs(h >> 1); };
  std::vector<int> faces;
  Grid grid;
  std::string why;
  auto patch_named = [&] {
    std::ostringstream out;
    out << "patch " << face_patch[faces.front()] << " (face " << faces.front() << ", " << faces.size() << " faces) ";
    return out.str();
  };
  for (int r = 0; r < n; ++r) {
    faces.assign(faces_by_region.begin() + start[r], faces_by_region.begin() + start[r + 1]);
    // both tests, each on its own: the checker does not lean on what `build_grid()` says of them
    const Region_shape shape = analyse_region(m, faces, separates, scratch);
    if (!shape.is_grid_disk()) return fail(patch_named() + shape.describe());
    if (!build_grid(m, faces, separates, scratch, grid, &why)) return fail(patch_named() + why);
  }
  Partition_check ok;
  ok.patches = static_cast<std::size_t>(n);
  return ok;
}

}  // namespace internal

}  // namespace qmp

#endif  // QMP_INTERNAL_PARTITION_CHECKER_H
