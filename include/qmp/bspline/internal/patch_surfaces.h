// Step 4 of the watertight fitting (qmp/bspline/fit_watertight.h): one patch's surface, the
// two-stage tensor-product interpolation of its grid with the chain curves as its sides and the
// cross-boundary tangents (limited against shear, `limit_shear()`) as end conditions, then
// unfolded within the cells of its sides (internal/unfold_sides.h).
#ifndef QMP_BSPLINE_INTERNAL_PATCH_SURFACES_H
#define QMP_BSPLINE_INTERNAL_PATCH_SURFACES_H

#include <qmp/bspline/Bspline_surface.h>
#include <qmp/bspline/Watertight_model.h>
#include <qmp/bspline/internal/chain_tangents.h>
#include <qmp/bspline/internal/unfold_sides.h>
#include <qmp/bspline/internal/watertight_frame.h>
#include <qmp/partition_layout.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <iterator>
#include <vector>

namespace qmp {
namespace bspline {
namespace internal {

// The surface of one patch over its grid: the cross-boundary tangents at its side vertices, then
// the interpolation along u of the grid rows and of the bottom and top cross-tangent rows, then
// along v of every column of those control points (Bspline_surface.h, `Spline_system`).
template <typename FaceGraph, typename VIM>
class Patch_surface_fit {
 public:
  Patch_surface_fit(Model_patch& mp, const Patch_grid<FaceGraph>& grid, VIM vim, const Watertight_model& model,
                    const Chain_tangents& tangents, const Watertight_frame& frame)
      : mp(mp),
        grid(grid),
        vim(vim),
        model(model),
        frame(frame),
        P(frame.points),
        d0(tangents.start),
        d1(tangents.end),
        m(grid.cols),
        n(grid.rows) {
    for (int s = 0; s < 4; ++s)
      for (std::size_t k = 1; k < mp.sides[s].size(); ++k) own[s].push_back(mp.sides[s][k].first);
    ju = merged(own[0], own[2]), jv = merged(own[1], own[3]);
    for (int side = 0; side < 4; ++side) spacing[side] = side_spacing(side);
  }

  // Sets `mp.surface`.
  void run() {
    // Along u, the bottom and top rows break at their own junctions (so that they are the chain
    // curves), the inner rows are smooth across them; the same along v.
    const Spline_system sys_bottom(m, ju, flags(ju, own[0])), sys_top(m, ju, flags(ju, own[2])),
        sys_u(m, ju, std::vector<bool>(ju.size(), false));
    const Spline_system sys_right(n, jv, flags(jv, own[1])), sys_left(n, jv, flags(jv, own[3])),
        sys_v(n, jv, std::vector<bool>(jv.size(), false));
    // The cross-boundary tangents along each side: at the corners the adjacent sides' tangents.
    std::vector<Point_3> tb(m + 1), tt(m + 1), tl(n + 1), tr(n + 1);
    for (int i = 0; i <= m; ++i) {
      tb[i] = i == 0 ? side_start(3) : i == m ? side_start(1) : cross(0, i);
      tt[i] = i == 0 ? side_end(3) : i == m ? side_end(1) : cross(2, i);
    }
    for (int j = 0; j <= n; ++j) {
      tl[j] = j == 0 ? side_start(0) : j == n ? side_start(2) : cross(3, j);
      tr[j] = j == 0 ? side_end(0) : j == n ? side_end(2) : cross(1, j);
    }
    const Eigen::MatrixXd rows_c = grid_rows(sys_u, sys_bottom, sys_top, tl, tr);
    const Eigen::MatrixXd tangent_c = cross_tangent_rows(sys_u, tb, tt);
    std::vector<Point_3> poles = column_poles(sys_v, sys_left, sys_right, rows_c, tangent_c);
    mp.surface = unfold_sides(Bspline_surface(sys_u.knots(), sys_v.knots(), std::move(poles)));
  }

 private:
  const Point_3& at(int i, int j) const { return P[get(vim, grid.vertex(i, j))]; }

  std::size_t side_vertex(int side, int t) const {
    switch (side) {
      case 0:
        return get(vim, grid.vertex(t, 0));
      case 1:
        return get(vim, grid.vertex(m, t));
      case 2:
        return get(vim, grid.vertex(t, n));
      default:
        return get(vim, grid.vertex(0, t));
    }
  }

  // Tangents of a piece at its start and end, along the side.
  Point_3 piece_start(const Model_side_piece& p) const { return p.reversed ? Point_3(-d1[p.chain]) : d0[p.chain]; }
  Point_3 piece_end(const Model_side_piece& p) const { return p.reversed ? Point_3(-d0[p.chain]) : d1[p.chain]; }
  Point_3 side_start(int s) const { return piece_start(mp.sides[s].front()); }
  Point_3 side_end(int s) const { return piece_end(mp.sides[s].back()); }

  static std::vector<int> merged(const std::vector<int>& a, const std::vector<int>& b) {
    std::vector<int> r;
    std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(r));
    return r;
  }
  // Which of the junction parameters `all` are breaks of one side.
  static std::vector<bool> flags(const std::vector<int>& all, const std::vector<int>& breaks) {
    std::vector<bool> f;
    for (int t : all) f.push_back(std::binary_search(breaks.begin(), breaks.end(), t));
    return f;
  }

  // The mean length of the grid edges leaving side `side` into the patch (the scale of the
  // shear limit's smallest component across the side).
  double side_spacing(int side) const {
    double sum = 0;
    const int length = side % 2 == 0 ? m : n;
    for (int t = 0; t <= length; ++t)
      sum += (side == 0   ? at(t, 1) - at(t, 0)
              : side == 1 ? at(m - 1, t) - at(m, t)
              : side == 2 ? at(t, n - 1) - at(t, n)
                          : at(1, t) - at(0, t))
                 .norm();
    return sum / (length + 1);
  }

  // The cross-boundary tangent at vertex t of side `side` (not a corner): a one-sided difference
  // of the grid, projected into the prescribed tangent plane, limited against shear.
  Point_3 cross(int side, int t) const {
    const bool forward = side == 0 || side == 3;  // into the patch is +v (bottom) or +u (left)
    const int far = side % 2 == 0 ? n : m;
    auto q = [&](int k) -> const Point_3& {  // k-th grid point inward from the side
      switch (side) {
        case 0:
          return at(t, k);
        case 1:
          return at(m - k, t);
        case 2:
          return at(t, n - k);
        default:
          return at(k, t);
      }
    };
    Point_3 d = far >= 2 ? Point_3(0.5 * (-3 * q(0) + 4 * q(1) - q(2))) : Point_3(q(1) - q(0));
    if (!forward) d = -d;
    const std::size_t v = side_vertex(side, t);
    const bool planar = frame.plane[v].squaredNorm() > 0;
    if (planar) d = internal::project_out(d, frame.plane[v]);
    // The reference normal: the prescribed plane's, else that of the patch's two quads at v.
    Point_3 normal = frame.plane[v];
    if (!planar) {
      const int i0 = side == 0 || side == 2 ? t - 1 : side == 1 ? m - 1 : 0;
      const int j0 = side == 1 || side == 3 ? t - 1 : side == 2 ? n - 1 : 0;
      const int di = side % 2 == 0 ? 1 : 0, dj = 1 - di;
      normal = internal::quad_normal(at(i0, j0), at(i0 + 1, j0), at(i0 + 1, j0 + 1), at(i0, j0 + 1)) +
               internal::quad_normal(at(i0 + di, j0 + dj), at(i0 + di + 1, j0 + dj), at(i0 + di + 1, j0 + dj + 1),
                                     at(i0 + di, j0 + dj + 1));
      if (!(normal.norm() > 0)) normal = frame.normals[v];
      if (!(normal.norm() > 0)) return d;
      normal.normalize();
    }
    // The side's direction: its curve's tangent inside a chain (the surface's own derivative
    // along the side there, which a turned end tangent may bend away from the chord), else
    // (a junction on the side) the chord.
    Point_3 along = side % 2 == 0 ? Point_3(at(t + 1, side == 0 ? 0 : n) - at(t - 1, side == 0 ? 0 : n))
                                  : Point_3(at(side == 3 ? 0 : m, t + 1) - at(side == 3 ? 0 : m, t - 1));
    for (const Model_side_piece& p : mp.sides[side]) {
      const int edges = static_cast<int>(model.chains[p.chain].vertices.size()) - 1;
      if (t <= p.first || t >= p.first + edges) continue;
      const double k = p.reversed ? p.first + edges - t : t - p.first;
      const Point_3 tangent = model.chains[p.chain].curve.evaluate(k, 1);
      if (tangent.norm() > 0) along = p.reversed ? Point_3(-tangent) : tangent;
    }
    return internal::limit_shear(d, along, normal, side % 2 == 0, spacing[side]);
  }

  // The junction rows of a side's right-hand side: the pieces' tangents on both sides of each.
  void junction_rows(Eigen::MatrixXd& rhs, int col, int spans, const std::vector<int>& all, int side) const {
    const auto& pieces = mp.sides[side];
    for (std::size_t k = 0; k < all.size(); ++k)
      for (std::size_t q = 1; q < pieces.size(); ++q)
        if (pieces[q].first == all[k]) {
          rhs.block<1, 3>(spans + 3 + 2 * k, col) = piece_end(pieces[q - 1]).transpose();
          rhs.block<1, 3>(spans + 4 + 2 * k, col) = piece_start(pieces[q]).transpose();
        }
  }

  // Stage 1, along u: the grid rows (3 columns each), with the left and right cross tangents as
  // end conditions; the bottom and top rows with their own breaks, so that they are the chain
  // curves.
  Eigen::MatrixXd grid_rows(const Spline_system& sys_u, const Spline_system& sys_bottom, const Spline_system& sys_top,
                            const std::vector<Point_3>& tl, const std::vector<Point_3>& tr) const {
    const int nu = sys_u.size();
    Eigen::MatrixXd rows_c(nu, 3 * (n + 1));
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nu, 3 * (n + 1));
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= m; ++i) rhs.block<1, 3>(i, 3 * j) = at(i, j).transpose();
      rhs.block<1, 3>(m + 1, 3 * j) = tl[j].transpose();
      rhs.block<1, 3>(m + 2, 3 * j) = tr[j].transpose();
    }
    junction_rows(rhs, 0, m, ju, 0);
    junction_rows(rhs, 3 * n, m, ju, 2);
    rows_c = sys_u.solve(rhs);
    rows_c.block(0, 0, nu, 3) = sys_bottom.solve(rhs.block(0, 0, nu, 3));
    rows_c.block(0, 3 * n, nu, 3) = sys_top.solve(rhs.block(0, 3 * n, nu, 3));
    return rows_c;
  }

  // Stage 1, along u: the bottom and top cross-tangent rows (columns 0..2 bottom, 3..5 top), whose
  // control points are the inner columns' end conditions along v.
  Eigen::MatrixXd cross_tangent_rows(const Spline_system& sys_u, const std::vector<Point_3>& tb,
                                     const std::vector<Point_3>& tt) const {
    const int nu = sys_u.size();
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nu, 6);
    for (int i = 0; i <= m; ++i) {
      rhs.block<1, 3>(i, 0) = tb[i].transpose();
      rhs.block<1, 3>(i, 3) = tt[i].transpose();
    }
    rhs.block<1, 3>(m + 1, 0) = (tb[1] - tb[0]).transpose();
    rhs.block<1, 3>(m + 2, 0) = (tb[m] - tb[m - 1]).transpose();
    rhs.block<1, 3>(m + 1, 3) = (tt[1] - tt[0]).transpose();
    rhs.block<1, 3>(m + 2, 3) = (tt[m] - tt[m - 1]).transpose();
    return sys_u.solve(rhs);
  }

  // Stage 2, along v: every column of stage-1 control points, the first and last with the left
  // and right sides' breaks (so that they are the chain curves): the surface's control net.
  std::vector<Point_3> column_poles(const Spline_system& sys_v, const Spline_system& sys_left,
                                    const Spline_system& sys_right, const Eigen::MatrixXd& rows_c,
                                    const Eigen::MatrixXd& tangent_c) const {
    const int nu = static_cast<int>(rows_c.rows());
    const int nvp = sys_v.size();
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nvp, 3 * nu);
    for (int a = 0; a < nu; ++a) {
      for (int j = 0; j <= n; ++j)
        rhs.block<1, 3>(j, 3 * a) = a == 0        ? Eigen::RowVector3d(at(0, j).transpose())
                                    : a == nu - 1 ? Eigen::RowVector3d(at(m, j).transpose())
                                                  : Eigen::RowVector3d(rows_c.block<1, 3>(a, 3 * j));
      rhs.block<1, 3>(n + 1, 3 * a) = tangent_c.block<1, 3>(a, 0);
      rhs.block<1, 3>(n + 2, 3 * a) = tangent_c.block<1, 3>(a, 3);
    }
    junction_rows(rhs, 0, n, jv, 3);
    junction_rows(rhs, 3 * (nu - 1), n, jv, 1);
    Eigen::MatrixXd columns = sys_v.solve(rhs);
    columns.block(0, 0, nvp, 3) = sys_left.solve(rhs.block(0, 0, nvp, 3));
    columns.block(0, 3 * (nu - 1), nvp, 3) = sys_right.solve(rhs.block(0, 3 * (nu - 1), nvp, 3));
    std::vector<Point_3> poles(static_cast<std::size_t>(nu) * nvp);
    for (int b = 0; b < nvp; ++b)
      for (int a = 0; a < nu; ++a)
        poles[static_cast<std::size_t>(b) * nu + a] = columns.block<1, 3>(b, 3 * a).transpose();
    return poles;
  }

  Model_patch& mp;
  const Patch_grid<FaceGraph>& grid;
  VIM vim;
  const Watertight_model& model;
  const Watertight_frame& frame;
  const std::vector<Point_3>& P;
  const std::vector<Point_3>&d0, &d1;
  const int m, n;
  std::array<std::vector<int>, 4> own;  // the junction parameters of each side
  std::vector<int> ju, jv;              // those of the bottom and top sides; of the left and right sides
  std::array<double, 4> spacing{};      // `side_spacing()` of each side
};

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_PATCH_SURFACES_H
