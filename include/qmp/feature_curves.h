/// \file feature_curves.h
/// \ingroup PkgQmpFeatures
/// Feature curves (paper, section 4.3): straight chains of sharp edges, extracted and added to the
/// tracing as seeds, so that every long feature curve lies on the partition boundaries.
///
/// Extraction. H is the set of edges with theta > rho (decided with `dihedral_angle_exceeds()` on
/// the quad normals), ordered with the edges incident to an extraordinary vertex first, then by
/// theta descending. The first edge of H is traced straight in both directions by the motorcycle
/// rules restricted to H: a half stops at a border vertex, at an extraordinary vertex, at a vertex of
/// a curve already kept (or of its own curve, which closes it or makes it touch itself), or where the
/// straight next edge is not in H. The two halves form one curve; a curve that is too short is
/// discarded. With tagging (on by default), the edges of H that run parallel to a kept curve close
/// beside it are dropped: they would make a second curve alongside. The curve's edges and the tagged
/// ones leave H; repeat until H is empty.
///
/// Lengths. By default both tests measure lengths, as fractions of the bounding-box diagonal, so that
/// a mesh and its refinements give the same curves: a curve is kept if it is at least
/// `feature_length` long (default 0.1), and tagging looks across the quads beside a curve up to
/// `tagging_distance` (default 0.02) away. There tagging drops only the *shoulders* of the curve:
/// parallel sharp edges less than 3/4 as sharp as the curve edges they face, which a remesher leaves
/// beside one crease. A parallel line about as sharp as the curve is a character line of its own
/// (the other border of a fillet one quad wide, say) and is kept. The share is judged per run of
/// parallel sharp edges, on the run's total sharpness (`tag_shoulders()`), so that a line whose
/// sharpness wavers around 3/4 of the curve's is kept or dropped whole. The paper counts edges instead:
/// with `tau(n)` a curve is kept if it has at least n edges (the paper uses 8 to 15 by resolution),
/// and tagging drops every sharp edge opposite a curve edge in a quad next to it, as there. Counting
/// edges makes the layout depend on the resolution: a mesh split into four quads per quad keeps the
/// curves of half the length.
///
/// Types, by their ends: type 1, both ends extraordinary; type 2, one; type 3, none; closed, a loop.
/// Integration (`internal::add_feature_curve_paths()` in internal/Feature_curves.h, called by
/// `Motorcycle_graph::add_feature_curves()`): every curve becomes a path traced from the start (its vertices are traced
/// at time 0, like extraordinary vertices); a particle continues straight from each end that stopped only because H
/// ended there (type 2: from the ordinary end; type 3: from both ends, the second as a path of its own seeded at the
/// first vertex). No new extraordinary seed is introduced, so the result is still a structured partition.
#ifndef QMP_FEATURE_CURVES_H
#define QMP_FEATURE_CURVES_H

#include <qmp/internal/Feature_curves.h>
#include <qmp/partition_types.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace qmp {

/// \ingroup PkgQmpFeatures
/// The share of the feature edges' dihedral weight (edges with theta > `rho`, as
/// `Motorcycle_graph::feature_coverage()` counts them) that lies on maximal straight chains of at
/// least `min_edges` feature edges of the mesh of `mg` (a `Motorcycle_graph`): chains that pass only
/// through regular interior vertices, straight on, as a path does. What a partition into straight
/// paths can reasonably cover (a chain that bends or stops at an extraordinary vertex cannot be one
/// path); it does not depend on the paths.
template <typename MotorcycleGraph>
double straight_chain_coverage(const MotorcycleGraph& mg, double rho, std::size_t min_edges) {
  const std::vector<double>& theta = mg.dihedral_angles();
  return internal::straight_chain_share(
      mg.topology(), [&](int e) { return mg.is_feature_edge(e, rho); }, theta, min_edges);
}

/// \ingroup PkgQmpFeatures
/// The feature edges (theta > `rho`) of the mesh of `mg` (a `Motorcycle_graph`) on no maximal
/// straight chain of at least `min_edges` feature edges: the weight `straight_chain_coverage()`
/// leaves out, each edge as the indices of its two vertices. No straight path can follow them; on a
/// remesh whose quads are not aligned with the sharp edges, they are the creases zigzagging across
/// the quads.
template <typename MotorcycleGraph>
std::vector<std::pair<int, int>> feature_edges_off_straight_chains(const MotorcycleGraph& mg, double rho,
                                                                   std::size_t min_edges) {
  return internal::edge_vertex_pairs(
      mg.topology(), internal::edges_off_straight_chains(mg.topology(), mg.feature_edges(rho), min_edges));
}

}  // namespace qmp

#endif  // QMP_FEATURE_CURVES_H
