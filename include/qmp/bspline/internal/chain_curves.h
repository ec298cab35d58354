// Steps 3 and 5 of the watertight fitting (qmp/bspline/fit_watertight.h), along the chains: one
// curve per chain, the complete cubic spline through its vertices with the (turned) end tangents,
// shared by the patches on both sides; the tangent planes prescribed at the inner vertices of
// smooth chains, and dropped where they would fold a patch.
#ifndef QMP_BSPLINE_INTERNAL_CHAIN_CURVES_H
#define QMP_BSPLINE_INTERNAL_CHAIN_CURVES_H

#include <qmp/bspline/Bspline_surface.h>
#include <qmp/bspline/Watertight_model.h>
#include <qmp/bspline/internal/chain_tangents.h>
#include <qmp/bspline/internal/watertight_frame.h>
#include <qmp/partition_layout.h>

#include <cstddef>
#include <vector>

namespace qmp {
namespace bspline {
namespace internal {

// The chain curves; the tangent planes at the inner vertices of smooth chains (normal to the
// curve's tangent, so that both patches share the curve's tangent and the mesh's normal there).
inline void fit_chain_curves(Watertight_model& model, const Chain_tangents& tangents, Watertight_frame& frame) {
  const std::vector<Point_3>& P = frame.points;
  const std::vector<Point_3>&d0 = tangents.start, &d1 = tangents.end;
  const std::size_t nc = model.chains.size();
  for (std::size_t c = 0; c < nc; ++c) {
    Model_chain& mc = model.chains[c];
    std::vector<Point_3> pts;
    for (std::size_t v : mc.vertices) pts.push_back(P[v]);
    mc.curve = interpolate_curve(pts, d0[c], d1[c]);
    if (mc.feature || mc.on_border()) continue;
    for (std::size_t k = 1; k + 1 < mc.vertices.size(); ++k) {
      const std::size_t v = mc.vertices[k];
      if (!frame.smooth[v]) continue;
      const Point_3 t = mc.curve.evaluate(static_cast<double>(k), 1);
      Point_3 n = frame.normals[v];
      if (t.norm() > 0) n = internal::project_out(n, t.normalized());
      if (n.norm() >= 0.5) frame.plane[v] = n.normalized();  // else the curve leaves the tangent plane
    }
  }
}

// No prescribed plane where it would fold a patch: at a side vertex, the patch's cross tangent
// (pointing into the patch) must keep pointing into it, n x t with t along the side
// counter-clockwise, once projected. Decided per vertex, for the patches on both sides.
template <typename FaceGraph, typename VIM>
void drop_folding_planes(const Partition_layout<FaceGraph>& layout, VIM vim, Watertight_frame& frame) {
  const std::vector<Point_3>& P = frame.points;
  for (const Patch_grid<FaceGraph>& grid : layout.grids) {
    const int m = grid.cols, n = grid.rows;
    for (int side = 0; side < 4; ++side) {
      const int length = side % 2 == 0 ? m : n, far = side % 2 == 0 ? n : m;
      auto q = [&](int t, int k) -> const Point_3& {  // k-th grid point inward from side vertex t
        switch (side) {
          case 0:
            return P[get(vim, grid.vertex(t, k))];
          case 1:
            return P[get(vim, grid.vertex(m - k, t))];
          case 2:
            return P[get(vim, grid.vertex(t, n - k))];
          default:
            return P[get(vim, grid.vertex(k, t))];
        }
      };
      const double ccw = side < 2 ? 1.0 : -1.0;
      for (int t = 1; t < length; ++t) {
        const std::size_t v = get(vim, side == 0   ? grid.vertex(t, 0)
                                       : side == 1 ? grid.vertex(m, t)
                                       : side == 2 ? grid.vertex(t, n)
                                                   : grid.vertex(0, t));
        const Point_3 plane = frame.plane[v];
        if (plane.squaredNorm() == 0) continue;
        const Point_3 inward =
            far >= 2 ? Point_3(0.5 * (-3 * q(t, 0) + 4 * q(t, 1) - q(t, 2))) : Point_3(q(t, 1) - q(t, 0));
        const Point_3 along = ccw * (q(t + 1, 0) - q(t - 1, 0));
        const Point_3 w = plane.cross(along);
        const Point_3 projected = internal::project_out(inward, plane);
        if (!(projected.dot(w) > 0.1 * projected.norm() * w.norm())) frame.plane[v] = Point_3::Zero();
      }
    }
  }
}

// Records on each chain which of its vertices have a prescribed tangent plane.
inline void record_tangent_planes(Watertight_model& model, const Watertight_frame& frame) {
  for (Model_chain& mc : model.chains)
    for (std::size_t v : mc.vertices) mc.tangent_plane.push_back(frame.plane[v].squaredNorm() > 0 ? 1 : 0);
}

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_CHAIN_CURVES_H
