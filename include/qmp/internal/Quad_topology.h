// A compact, index-based copy of the connectivity of a quad mesh.
//
// Tracing visits every traced edge once and the partition stages flood faces many times; reading
// the connectivity through the `FaceGraph` interface (descriptors, property maps, circulators)
// costs several times more than reading contiguous arrays, and the cost matters on meshes of
// millions of quads. So every stage works on this structure, built once from any `FaceGraph`, and
// results are written back through the caller's property maps with the descriptor tables kept here.
//
// Halfedges are numbered 2e and 2e+1 for the edge numbered e: the opposite of h is h ^ 1 and its
// edge is h / 2.
#ifndef QMP_INTERNAL_QUAD_TOPOLOGY_H
#define QMP_INTERNAL_QUAD_TOPOLOGY_H

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <boost/graph/graph_traits.hpp>

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
template <typename P>
class Surface_mesh;
}  // namespace CGAL

namespace qmp {
namespace internal {

struct Quad_topology {
  static constexpr int null = -1;

  // halfedges
  std::vector<int> next;    // next halfedge in the same face (or along the border)
  std::vector<int> target;  // vertex the halfedge points to
  std::vector<int> face;    // incident face, `null` on the border
  // vertices
  std::vector<int> out;         // one outgoing halfedge, `null` for an isolated vertex
  std::vector<int> valence;     // number of incident edges
  std::vector<char> on_border;  // incident to a border halfedge
  // faces
  std::vector<int> face_halfedge;

  int number_of_vertices() const { return static_cast<int>(out.size()); }
  int number_of_faces() const { return static_cast<int>(face_halfedge.size()); }
  int number_of_halfedges() const { return static_cast<int>(next.size()); }
  int number_of_edges() const { return number_of_halfedges() / 2; }

  static int opposite(int h) { return h ^ 1; }
  static int edge(int h) { return h >> 1; }
  int source(int h) const { return target[h ^ 1]; }
  bool is_border_halfedge(int h) const { return face[h] == null; }
  bool is_border_edge(int e) const { return face[2 * e] == null || face[2 * e + 1] == null; }

  /// The outgoing halfedge that follows the outgoing halfedge `h` around its source.
  int next_around_source(int h) const { return next[h ^ 1]; }

  /// Interior vertex of valence 4: the only vertices a straight path passes through.
  bool is_regular_interior(int v) const { return valence[v] == 4 && !on_border[v]; }

  /// Extraordinary vertex: interior of valence != 4, or border vertex of valence >= 4.
  bool is_extraordinary(int v) const {
    if (out[v] == null) return false;  // isolated vertices are no part of the quad mesh
    return on_border[v] ? valence[v] >= 4 : valence[v] != 4;
  }

  /// The straight continuation of a path arriving along `h` at a regular interior vertex: the
  /// outgoing halfedge that shares no face with `h`.
  /// Around the vertex the outgoing halfedges are opposite(h), next(h), next(opposite(next(h))),
  /// ...: the straight one is two steps from opposite(h).
  int straight(int h) const { return next[next[h] ^ 1]; }

  /// The halfedge from vertex `a` to its neighbour `b` (`b` must be a neighbour of `a`).
  int halfedge(int a, int b) const {
    int h = out[a];
    while (target[h] != b) h = next_around_source(h);
    return h;
  }
};

/// Floods the faces reachable from `seed` across edges for which `separates_edge(e)` is false (and
/// that are not border edges), appending each to `faces` once, in the order a depth-first search
/// takes them from its stack. `mark[f] == stamp` marks the faces reached; on entry no face of the
/// region may hold `stamp`. `stack` is scratch.
template <typename SeparatesEdge, typename Mark>
void flood_region(const Quad_topology& m, int seed, const SeparatesEdge& separates_edge, std::vector<Mark>& mark,
                  Mark stamp, std::vector<int>& faces, std::vector<int>& stack) {
  mark[seed] = stamp;
  stack.assign(1, seed);
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    faces.push_back(f);
    const int h0 = m.face_halfedge[f];
    int h = h0;
    do {
      const int g = m.face[h ^ 1];
      if (g != Quad_topology::null && mark[g] != stamp && !separates_edge(Quad_topology::edge(h))) {
        mark[g] = stamp;
        stack.push_back(g);
      }
      h = m.next[h];
    } while (h != h0);
  }
}

/// The extraordinary vertices of `m`, increasing.
inline std::vector<std::size_t> extraordinary_vertices(const Quad_topology& m) {
  std::vector<std::size_t> result;
  for (int v = 0; v < m.number_of_vertices(); ++v)
    if (m.is_extraordinary(v)) result.push_back(static_cast<std::size_t>(v));
  return result;
}

/// The edges `e` of `m` with `flag[e]`, each as the indices of its two vertices.
inline std::vector<std::pair<int, int>> edge_vertex_pairs(const Quad_topology& m, const std::vector<char>& flag) {
  std::vector<std::pair<int, int>> out;
  for (int e = 0; e < m.number_of_edges(); ++e)
    if (flag[e]) out.emplace_back(m.target[2 * e + 1], m.target[2 * e]);
  return out;
}

template <typename FaceGraph>
struct Is_surface_mesh : std::false_type {};
template <typename P>
struct Is_surface_mesh<CGAL::Surface_mesh<P>> : std::true_type {};

/// Whether `build_quad_topology(g, vertex_index, face_index, halfedge_index, ...)` numbers
/// everything by the mesh's own indices: `g` a `CGAL::Surface_mesh` without removed elements and
/// the maps its own index maps. There edge e has the halfedges 2e and 2e + 1 and `edges(g)` runs
/// through them in that order, so vertex, face and halfedge number i is the mesh's element of
/// index i and no table of descriptors is needed.
template <typename FaceGraph, typename VertexIndexMap, typename FaceIndexMap, typename HalfedgeIndexMap>
bool uses_own_indices(const FaceGraph& g, VertexIndexMap, FaceIndexMap, HalfedgeIndexMap) {
  if constexpr (Is_surface_mesh<FaceGraph>::value &&
                std::is_same_v<VertexIndexMap,
                               typename boost::property_map<FaceGraph, boost::vertex_index_t>::const_type> &&
                std::is_same_v<FaceIndexMap,
                               typename boost::property_map<FaceGraph, boost::face_index_t>::const_type> &&
                std::is_same_v<HalfedgeIndexMap,
                               typename boost::property_map<FaceGraph, boost::halfedge_index_t>::const_type>)
    return !g.has_garbage();
  else
    return false;
}

/// Completes a topology whose `next`, `target` and `face` are set: one outgoing halfedge per vertex
/// (the first by number) and the border flags.
inline void set_vertex_links(Quad_topology& t) {
  for (int h = 0; h < t.number_of_halfedges(); ++h) {
    const int s = t.target[h ^ 1];
    if (t.out[s] == Quad_topology::null) t.out[s] = h;
    if (t.face[h] == Quad_topology::null) {
      t.on_border[t.target[h]] = 1;
      t.on_border[s] = 1;
    }
  }
}

/// `build_quad_topology()` of a mesh for which `uses_own_indices()`, read from its arrays.
template <typename SurfaceMesh>
Quad_topology surface_mesh_topology(const SurfaceMesh& g) {
  using H = typename SurfaceMesh::Halfedge_index;
  using size_type = typename SurfaceMesh::size_type;
  Quad_topology t;
  const std::size_t nv = g.number_of_vertices(), nf = g.number_of_faces(), nh = g.number_of_halfedges();
  t.next.resize(nh);
  t.target.resize(nh);
  t.face.resize(nh);
  t.out.assign(nv, Quad_topology::null);
  t.valence.assign(nv, 0);
  t.on_border.assign(nv, 0);
  t.face_halfedge.assign(nf, Quad_topology::null);
  for (std::size_t h = 0; h < nh; ++h) {
    const H hd(static_cast<size_type>(h));
    t.next[h] = static_cast<int>(g.next(hd).idx());
    const int v = static_cast<int>(g.target(hd).idx());
    t.target[h] = v;
    const auto fd = g.face(hd);
    if (fd == SurfaceMesh::null_face()) {
      t.face[h] = Quad_topology::null;
    } else {
      const int f = static_cast<int>(fd.idx());
      t.face[h] = f;
      if (t.face_halfedge[f] == Quad_topology::null) t.face_halfedge[f] = static_cast<int>(h);
    }
    ++t.valence[v];
  }
  set_vertex_links(t);
  return t;
}

/// Copies the connectivity of `g`. `vertex_index` and `face_index` give the numbering of vertices
/// and faces (an index map initialised on `g`); edges are numbered in the order of `edges(g)`.
/// `halfedge_descriptors` receives, for each halfedge number, the descriptor in `g`; it is left
/// empty when `uses_own_indices()`: the numbers are then the mesh's own indices.
template <typename FaceGraph, typename VertexIndexMap, typename FaceIndexMap, typename HalfedgeIndexMap>
Quad_topology build_quad_topology(
    const FaceGraph& g, VertexIndexMap vertex_index, FaceIndexMap face_index, HalfedgeIndexMap halfedge_index,
    std::vector<typename boost::graph_traits<FaceGraph>::halfedge_descriptor>& halfedge_descriptors) {
  using GT = boost::graph_traits<FaceGraph>;
  if constexpr (Is_surface_mesh<FaceGraph>::value)
    if (uses_own_indices(g, vertex_index, face_index, halfedge_index)) {
      halfedge_descriptors.clear();
      return surface_mesh_topology(g);
    }
  Quad_topology t;
  const std::size_t nv = num_vertices(g), nf = num_faces(g), ne = num_edges(g);
  t.next.assign(2 * ne, Quad_topology::null);
  t.target.assign(2 * ne, Quad_topology::null);
  t.face.assign(2 * ne, Quad_topology::null);
  t.out.assign(nv, Quad_topology::null);
  t.valence.assign(nv, 0);
  t.on_border.assign(nv, 0);
  t.face_halfedge.assign(nf, Quad_topology::null);
  halfedge_descriptors.assign(2 * ne, typename GT::halfedge_descriptor());

  // our number of each halfedge, indexed by the graph's own halfedge index
  std::vector<int> number(num_halfedges(g), Quad_topology::null);
  int e = 0;
  for (typename GT::edge_descriptor ed : edges(g)) {
    const typename GT::halfedge_descriptor h = halfedge(ed, g), o = opposite(h, g);
    number[get(halfedge_index, h)] = 2 * e;
    number[get(halfedge_index, o)] = 2 * e + 1;
    halfedge_descriptors[2 * e] = h;
    halfedge_descriptors[2 * e + 1] = o;
    ++e;
  }
  for (int h = 0; h < 2 * static_cast<int>(ne); ++h) {
    const typename GT::halfedge_descriptor hd = halfedge_descriptors[h];
    t.next[h] = number[get(halfedge_index, next(hd, g))];
    const int v = static_cast<int>(get(vertex_index, target(hd, g)));
    t.target[h] = v;
    const typename GT::face_descriptor fd = face(hd, g);
    if (fd != GT::null_face()) {
      const int f = static_cast<int>(get(face_index, fd));
      t.face[h] = f;
      if (t.face_halfedge[f] == Quad_topology::null) t.face_halfedge[f] = h;
    }
    ++t.valence[v];  // each edge counted once at each end, through the halfedge pointing there
  }
  set_vertex_links(t);
  return t;
}

/// The compact topology of a mesh with the tables from its numbers back to its descriptors. With
/// the mesh's own indices (`uses_own_indices()`) number i is the element of index i: the tables are
/// then empty.
template <typename FaceGraph>
class Mesh_numbering {
 public:
  using GT = boost::graph_traits<FaceGraph>;
  using vertex_descriptor = typename GT::vertex_descriptor;
  using halfedge_descriptor = typename GT::halfedge_descriptor;
  using face_descriptor = typename GT::face_descriptor;

  /// The topology of `g` numbered by the index maps; fills the tables.
  template <typename VertexIndexMap, typename FaceIndexMap, typename HalfedgeIndexMap>
  Quad_topology build(const FaceGraph& g, VertexIndexMap vim, FaceIndexMap fim, HalfedgeIndexMap him) {
    Quad_topology t = build_quad_topology(g, vim, fim, him, halfedges_);
    own_indices_ = uses_own_indices(g, vim, fim, him);
    if (!own_indices_) {
      vertices_.assign(num_vertices(g), vertex_descriptor());
      for (vertex_descriptor v : vertices(g)) vertices_[get(vim, v)] = v;
      faces_.assign(num_faces(g), face_descriptor());
      for (face_descriptor f : faces(g)) faces_[get(fim, f)] = f;
    }
    return t;
  }

  vertex_descriptor vertex(int i) const {
    if constexpr (Is_surface_mesh<FaceGraph>::value)
      if (own_indices_) return vertex_descriptor(static_cast<typename FaceGraph::size_type>(i));
    return vertices_[i];
  }
  face_descriptor face(int i) const {
    if constexpr (Is_surface_mesh<FaceGraph>::value)
      if (own_indices_) return face_descriptor(static_cast<typename FaceGraph::size_type>(i));
    return faces_[i];
  }
  halfedge_descriptor halfedge(int h) const {
    if constexpr (Is_surface_mesh<FaceGraph>::value)
      if (own_indices_) return halfedge_descriptor(static_cast<typename FaceGraph::size_type>(h));
    return halfedges_[h];
  }

 private:
  std::vector<halfedge_descriptor> halfedges_;  // by halfedge number, vertices_ and faces_ by index
  std::vector<vertex_descriptor> vertices_;
  std::vector<face_descriptor> faces_;
  bool own_indices_ = false;
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_QUAD_TOPOLOGY_H
