/// \file is_structured_partition.h
/// The partition checker: is every patch an m x n grid disk, and are the paths valid?
///
/// Every partition qmp returns passes this check, and the tests run it on every result. It is
/// independent of how the partition was made: it reads a face -> patch map and, optionally, the
/// paths as vertex sequences.
///
/// A partition is structured when every patch
///  - is connected, and a topological disk whose boundary does not touch itself,
///  - is an m x n grid of quads: no extraordinary vertex inside, exactly four corners, opposite
///    sides of equal length (checked by walking the grid row by row from a corner).
/// Paths, when given, must each be a straight chain of mesh edges (through regular interior
/// vertices, leaving each on the edge opposite the one it came in), no edge may be on two paths, and
/// the path edges must be exactly the interior edges between different patches: a path edge inside
/// a patch is a dangling path.
#ifndef QMP_IS_STRUCTURED_PARTITION_H
#define QMP_IS_STRUCTURED_PARTITION_H

#include <qmp/internal/Patch_analysis.h>
#include <qmp/internal/Quad_topology.h>
#include <qmp/parameters.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace qmp {

/// The verdict of `check_structured_partition()`.
struct Partition_check {
  bool valid = true;
  std::string message;  ///< why not, naming the first offending patch, path, vertex or face
  std::size_t patches = 0;
  explicit operator bool() const { return valid; }
};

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
  auto differs = [&](int e) {
    return m.is_border_edge(e) || face_patch[m.face[2 * e]] != face_patch[m.face[2 * e + 1]];
  };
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

namespace internal {

template <typename FaceGraph, typename FacePatchMap, typename PathRange>
Partition_check check_structured_partition(const FaceGraph& g, FacePatchMap face_patch, const PathRange* paths) {
  using GT = boost::graph_traits<FaceGraph>;
  const auto vim = CGAL::get_initialized_vertex_index_map(g);
  const auto fim = CGAL::get_initialized_face_index_map(g);
  const auto him = CGAL::get_initialized_halfedge_index_map(g);
  std::vector<typename GT::halfedge_descriptor> halfedges;
  const Quad_topology m = build_quad_topology(g, vim, fim, him, halfedges);
  std::vector<long long> labels(num_faces(g));
  for (typename GT::face_descriptor f : faces(g)) labels[get(fim, f)] = static_cast<long long>(get(face_patch, f));
  if (paths == nullptr) return check_partition(m, labels, nullptr);
  std::vector<std::vector<int>> indexed;
  for (const auto& path : *paths) {
    indexed.emplace_back();
    for (const auto& v : path) indexed.back().push_back(static_cast<int>(get(vim, v)));
  }
  return check_partition(m, labels, &indexed);
}

}  // namespace internal

/// Checks that `face_patch` (a readable face property map with integer values) partitions `g`
/// into structured patches, and that `paths` (a range of ranges of vertex descriptors, such as the
/// `paths()` of a `Motorcycle_graph`) are straight chains of edges, disjoint, and exactly the
/// boundaries between patches. `g` must be a valid quad mesh (see `validate_quad_mesh()`).
template <typename FaceGraph, typename FacePatchMap, typename PathRange>
Partition_check check_structured_partition(const FaceGraph& g, FacePatchMap face_patch, const PathRange& paths) {
  return internal::check_structured_partition(g, face_patch, &paths);
}

/// Checks that `face_patch` partitions `g` into structured patches (the paths are not looked at).
template <typename FaceGraph, typename FacePatchMap>
Partition_check check_structured_partition(const FaceGraph& g, FacePatchMap face_patch) {
  using Vertex = typename boost::graph_traits<FaceGraph>::vertex_descriptor;
  return internal::check_structured_partition(g, face_patch,
                                              static_cast<const std::vector<std::vector<Vertex>>*>(nullptr));
}

/// `check_structured_partition(g, face_patch).valid`.
template <typename FaceGraph, typename FacePatchMap>
bool is_structured_partition(const FaceGraph& g, FacePatchMap face_patch) {
  return check_structured_partition(g, face_patch).valid;
}

}  // namespace qmp

#endif  // QMP_IS_STRUCTURED_PARTITION_H
