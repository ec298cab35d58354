/// \file Watertight_model.h
/// \ingroup PkgQmpBspline
/// The result of watertight fitting (fit_watertight.h): one bicubic surface per patch and one cubic
/// curve per boundary chain, with the topology that says which chains bound which surface. Eigen
/// only (the OpenCASCADE exporter builds its B-rep from it).
#ifndef QMP_BSPLINE_WATERTIGHT_MODEL_H
#define QMP_BSPLINE_WATERTIGHT_MODEL_H

#include <qmp/bspline/Bspline_surface.h>

#include <array>
#include <cstddef>
#include <vector>

namespace qmp {
namespace bspline {

/// A boundary chain (qmp/partition_layout.h) and its curve: vertex i of the chain is the curve's
/// point at t = i, t in [0, #vertices - 1].
struct Model_chain {
  std::vector<std::size_t> vertices;            ///< mesh vertex indices; front and back are junctions
  long long left_patch = -1, right_patch = -1;  ///< -1: mesh border
  bool feature = false;  ///< on a feature curve (sharp): no tangent continuity is sought across it
  /// By chain vertex: whether both surfaces were given one tangent plane there (a vertex where the
  /// mesh is smooth, on a smooth chain, not on the border): G1 holds exactly at those vertices.
  std::vector<char> tangent_plane;
  Bspline_curve curve;
  bool on_border() const { return left_patch < 0 || right_patch < 0; }
};

/// A chain on a side of a patch: over the side's parameters [first, first + edges], run forward
/// (side parameter first + t is chain parameter t) or reversed (first + edges - t).
struct Model_side_piece {
  std::size_t chain = 0;
  bool reversed = false;
  int first = 0;
};

/// A patch: its surface over [0, m] x [0, n] and the chains on its sides, as in
/// `qmp::Layout_patch` (0 bottom v = 0, 1 right u = m, 2 top v = n, 3 left u = 0, each in the
/// direction of increasing u or v). The surface's boundary over a piece *is* the chain's curve
/// (same knots, same control points up to rounding): the surfaces of neighbouring patches meet
/// along it.
struct Model_patch {
  long long patch = 0;
  Bspline_surface surface;
  std::array<std::vector<Model_side_piece>, 4> sides;
  std::array<std::size_t, 4> corners{};  ///< mesh vertex indices of (0,0), (m,0), (m,n), (0,n)
};

struct Watertight_model {
  std::vector<Model_patch> patches;  ///< ordered by patch id
  std::vector<Model_chain> chains;
};

/// The (u, v) parameters of the surface of a patch at parameter t of the piece `p` on `side`.
inline std::array<double, 2> side_parameters(const Bspline_surface& s, int side, const Model_side_piece& p, double t,
                                             double edges) {
  const double along = p.reversed ? p.first + edges - t : p.first + t;
  switch (side) {
    case 0:
      return {along, 0.0};
    case 1:
      return {static_cast<double>(s.spans_u()), along};
    case 2:
      return {along, static_cast<double>(s.spans_v())};
    default:
      return {0.0, along};
  }
}

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_WATERTIGHT_MODEL_H
