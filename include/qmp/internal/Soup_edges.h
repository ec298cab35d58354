// The sides of a quad soup grouped by edge and paired across each edge: the table that the checks
// of Quad_soup_validation.h walk, and from which IO/internal/build_quad_mesh.h builds a
// `CGAL::Surface_mesh` without searching for its edges again.
#ifndef QMP_INTERNAL_SOUP_EDGES_H
#define QMP_INTERNAL_SOUP_EDGES_H

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace qmp {
namespace internal {

// The edges of a quad soup. Side i of face f, the halfedge h = 4f + i, goes faces[f][i] ->
// faces[f][i+1]; `opposite[h]` is the other side on that edge (`border` when there is none).
// Vertex indices are 32-bit (a soup has fewer than 2^32 vertices: each takes bytes of a file).
struct Soup_edges {
  static constexpr std::uint32_t border = 0xffffffffu;
  const std::vector<std::array<std::uint32_t, 4>>& faces;
  std::size_t nv = 0;
  // The sides grouped by edge: the sides of edge {a, b} (a < b) are adjacent in `sides`, in the
  // bucket of a (`bucket[a]` to `bucket[a+1]`), ordered by b, then face, then side.
  std::vector<std::uint32_t> sides;
  std::vector<std::uint32_t> bucket;
  std::vector<std::uint32_t> opposite;

  std::size_t size() const { return faces.size(); }
  std::uint32_t source(std::uint32_t h) const { return faces[h >> 2][h & 3]; }
  std::uint32_t target(std::uint32_t h) const { return faces[h >> 2][(h + 1) & 3]; }
  std::uint32_t low(std::uint32_t h) const { return std::min(source(h), target(h)); }
  std::uint32_t high(std::uint32_t h) const { return std::max(source(h), target(h)); }
  /// The face across side i of face g, or size().
  std::size_t neighbour(std::size_t g, std::size_t i) const {
    const std::uint32_t o = opposite[4 * g + i];
    return o == border ? size() : static_cast<std::size_t>(o >> 2);
  }
};

// The sides of every face grouped by edge, in linear time: a counting sort on the edge's lower
// vertex (stable, so a bucket holds its sides in face order), then an insertion sort of each bucket
// on the higher vertex (a bucket holds a few sides: about half a vertex's degree, twice).
inline void sort_soup_sides(Soup_edges& e) {
  const std::size_t nf = e.size(), nv = e.nv;
  const std::size_t ns = 4 * nf;
  e.bucket.assign(nv + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::array<std::uint32_t, 4>& q = e.faces[f];
    for (std::size_t i = 0; i < 4; ++i) ++e.bucket[std::min(q[i], q[(i + 1) & 3]) + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) e.bucket[v + 1] += e.bucket[v];
  e.sides.resize(ns);
  {
    std::vector<std::uint32_t> fill(e.bucket.begin(), e.bucket.end() - 1);
    for (std::size_t f = 0; f < nf; ++f) {
      const std::array<std::uint32_t, 4>& q = e.faces[f];
      for (std::size_t i = 0; i < 4; ++i)
        e.sides[fill[std::min(q[i], q[(i + 1) & 3])]++] = static_cast<std::uint32_t>(4 * f + i);
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const std::size_t b = e.bucket[v], end = e.bucket[v + 1];
    for (std::size_t k = b + 1; k < end; ++k) {  // stable: equal higher vertices keep the face order
      const std::uint32_t h = e.sides[k], key = e.high(h);
      std::size_t j = k;
      while (j > b && e.high(e.sides[j - 1]) > key) {
        e.sides[j] = e.sides[j - 1];
        --j;
      }
      e.sides[j] = h;
    }
  }
}

// `opposite`, in one pass over the grouped sides of an edge-manifold soup; `sides` and `bucket`
// are released.
inline void pair_soup_sides(Soup_edges& e) {
  e.opposite.assign(4 * e.size(), Soup_edges::border);
  const std::vector<std::uint32_t>& sides = e.sides;
  for (std::size_t k = 0; k + 1 < sides.size(); ++k) {
    const std::uint32_t s = sides[k], t = sides[k + 1];
    if (e.low(s) != e.low(t) || e.high(s) != e.high(t)) continue;
    e.opposite[s] = t;
    e.opposite[t] = s;
    ++k;
  }
  std::vector<std::uint32_t>().swap(e.sides);
  std::vector<std::uint32_t>().swap(e.bucket);
}

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_SOUP_EDGES_H
