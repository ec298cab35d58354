// Step 7 of the watertight fitting (qmp/bspline/fit_watertight.h): no folds within a cell of a
// side. Knot insertion (the surface does not change) and the least-squares correction of the
// cross row's poles that live inside a folding cell alone.
#ifndef QMP_BSPLINE_INTERNAL_UNFOLD_SIDES_H
#define QMP_BSPLINE_INTERNAL_UNFOLD_SIDES_H

#include <qmp/bspline/Bspline_surface.h>
#include <qmp/bspline/internal/watertight_frame.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace qmp {
namespace bspline {
namespace internal {

// Knot insertion (Boehm) into a cubic with knots `knots` and control points `line`: the curve does
// not change; it gets one more control point.
inline void insert_knot(std::vector<double>& knots, std::vector<Point_3>& line, double t) {
  const int k = find_span(knots, t);  // knots[k] <= t < knots[k + 1]
  std::vector<Point_3> out;
  out.reserve(line.size() + 1);
  for (int i = 0; i <= k - 3; ++i) out.push_back(line[i]);
  for (int i = k - 2; i <= k; ++i) {
    const double alpha = (t - knots[i]) / (knots[i + 3] - knots[i]);
    out.push_back(alpha * line[i] + (1 - alpha) * line[i - 1]);
  }
  for (int i = k; i < static_cast<int>(line.size()); ++i) out.push_back(line[i]);
  line = std::move(out);
  knots.insert(knots.begin() + k + 1, t);
}

// The surface `s` with the knots `ts` inserted along u (`along_u`) or v: the same surface.
inline Bspline_surface refined(const Bspline_surface& s, const std::vector<double>& ts, bool along_u) {
  std::vector<double> ku = s.knots_u(), kv = s.knots_v();
  const int pu = s.poles_u(), pv = s.poles_v();
  std::vector<std::vector<Point_3>> lines(along_u ? pv : pu);
  for (std::size_t l = 0; l < lines.size(); ++l)
    for (int i = 0; i < (along_u ? pu : pv); ++i)
      lines[l].push_back(along_u ? s.pole(i, static_cast<int>(l)) : s.pole(static_cast<int>(l), i));
  std::vector<double>& k = along_u ? ku : kv;
  for (double t : ts) {
    for (auto& line : lines) {
      std::vector<double> copy = k;
      insert_knot(copy, line, t);
    }
    k.insert(k.begin() + find_span(k, t) + 1, t);
  }
  const int nu = static_cast<int>(ku.size()) - 4, nv = static_cast<int>(kv.size()) - 4;
  std::vector<Point_3> poles(static_cast<std::size_t>(nu) * nv);
  for (int b = 0; b < nv; ++b)
    for (int a = 0; a < nu; ++a) poles[static_cast<std::size_t>(b) * nu + a] = along_u ? lines[b][a] : lines[a][b];
  return Bspline_surface(std::move(ku), std::move(kv), std::move(poles));
}

// Knots added in a side cell that folds (`unfold_sides()`), evenly inside it: enough for basis
// functions that live inside the cell alone (zero at both its grid parameters), three in an
// inner cell.
constexpr int unfold_knots = 5;
// A side cell folds where the surface's normal leaves the normals at the cell's two grid vertices
// (interpolated) by more than this.
constexpr double unfold_angle = 0.5235987755982988;  // 30 degrees

// Side `side` of `s` at parameter t along it: the derivative along the side and the one across.
inline void side_derivatives(const Bspline_surface& s, int side, double t, Point_3& along, Point_3& across) {
  const double u = side % 2 == 0 ? t : side == 1 ? s.spans_u() : 0.0;
  const double v = side % 2 == 1 ? t : side == 2 ? s.spans_v() : 0.0;
  const auto d = s.evaluate(u, v, 1);
  along = side % 2 == 0 ? d.du : d.dv;
  across = side % 2 == 0 ? d.dv : d.du;
}

// The unit normal of the side cell at t, as the normal du x dv.
inline Point_3 side_normal(int side, const Point_3& along, const Point_3& across) {
  const Point_3 n = side % 2 == 0 ? along.cross(across) : across.cross(along);
  return n.norm() > 0 ? Point_3(n.normalized()) : n;
}

// A cell `cell` of side `side` of a surface.
struct Side_cell {
  int side, cell;
};

// Samples per cell, to find a fold and to fit the cross derivative.
constexpr int unfold_samples = 16;

// The derivatives along (`a`) and across (`c`) side `side` at both ends of its cell k, and the
// normals there (`n`): false if a normal vanishes or they point apart (no frame to follow).
inline bool cell_ends(const Bspline_surface& s, int side, int k, Point_3 a[2], Point_3 c[2], Point_3 n[2]) {
  const double eps = 1e-9;
  side_derivatives(s, side, k, a[0], c[0]);
  side_derivatives(s, side, k + 1 - eps, a[1], c[1]);  // the left limit at a junction
  for (int e = 0; e < 2; ++e) n[e] = side_normal(side, a[e], c[e]);
  return n[0].norm() > 0 && n[1].norm() > 0 && n[0].dot(n[1]) > 0;
}

// The normal interpolated between a cell's end normals `n` at `lambda` in [0, 1].
inline Point_3 mean_normal(const Point_3 n[2], double lambda) {
  const Point_3 m = (1 - lambda) * n[0] + lambda * n[1];
  return Point_3(m.normalized());
}

// Whether the surface's normal inside cell k of side `side` leaves the interpolated end normals by
// more than `unfold_angle`.
inline bool cell_folds(const Bspline_surface& s0, int side, int k) {
  const double cos_bound = std::cos(unfold_angle);
  const int samples = unfold_samples;
  Point_3 a[2], c[2], n[2];
  if (!cell_ends(s0, side, k, a, c, n)) return false;
  bool folds = false;
  for (int q = 1; q < samples && !folds; ++q) {
    const double lambda = static_cast<double>(q) / samples;
    Point_3 along, across;
    side_derivatives(s0, side, k + lambda, along, across);
    folds = !(side_normal(side, along, across).dot(mean_normal(n, lambda)) > cos_bound);
  }
  return folds;
}

// The correction of the poles `poles` of `s` (refined in the cell) that unfolds side cell `f`: the
// cross row's poles of the basis functions living inside the cell alone, by damped least squares,
// so that the cross derivative follows, in the frame that turns with the side's curve, the
// interpolation of its values at the cell's ends.
inline void unfold_cell(const Bspline_surface& s, const Side_cell& f, std::vector<Point_3>& poles) {
  const int samples = unfold_samples;
  const int pu = s.poles_u(), pv = s.poles_v();
  const bool u_side = f.side % 2 == 0;
  const std::vector<double>& along_knots = u_side ? s.knots_u() : s.knots_v();
  const std::vector<double>& across_knots = u_side ? s.knots_v() : s.knots_u();
  const int along_poles = u_side ? pu : pv, across_poles = u_side ? pv : pu;
  // The basis functions along the side that live inside the cell, away from the columns that
  // carry the adjacent sides and their cross derivatives.
  std::vector<int> bumps;
  for (int i = 2; i + 2 < along_poles; ++i)
    if (along_knots[i] >= f.cell && along_knots[i + 4] <= f.cell + 1) bumps.push_back(i);
  if (bumps.empty()) return;
  // The cross row and the derivative of its basis function at the side.
  const bool at_start = f.side == 0 || f.side == 3;
  const int row = at_start ? 1 : across_poles - 2;
  double d[3][4];
  const double at = at_start ? 0.0 : across_knots.back();
  const int span = find_span(across_knots, at, !at_start);
  basis_derivatives(across_knots, span, at, 1, d);
  const double factor = d[1][row - (span - 3)];
  Point_3 a[2], c[2], n[2];
  if (!cell_ends(s, f.side, f.cell, a, c, n)) return;
  // The cross derivative at the ends, in the frame (along, across, normal).
  auto frame = [&](const Point_3& along, const Point_3& normal, Point_3& t, Point_3& w, Point_3& nn) {
    t = along.normalized();
    nn = project_out(normal, t);
    if (!(nn.norm() > 0)) return false;
    nn.normalize();
    w = u_side ? nn.cross(t) : t.cross(nn);
    return true;
  };
  double coef[2][3];
  bool ok = a[0].norm() > 0 && a[1].norm() > 0;
  for (int e = 0; e < 2 && ok; ++e) {
    Point_3 t = Point_3::Zero(), w = Point_3::Zero(), nn = Point_3::Zero();
    ok = frame(a[e], n[e], t, w, nn);
    coef[e][0] = c[e].dot(t), coef[e][1] = c[e].dot(w), coef[e][2] = c[e].dot(nn);
    ok = ok && coef[e][1] > 0;
  }
  if (!ok) return;
  const int nb = static_cast<int>(bumps.size());
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(samples - 1 + nb, nb);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(samples - 1 + nb, 3);
  for (int q = 1; q < samples && ok; ++q) {
    const double lambda = static_cast<double>(q) / samples, t_along = f.cell + lambda;
    Point_3 along, across, t = Point_3::Zero(), w = Point_3::Zero(), nn = Point_3::Zero();
    side_derivatives(s, f.side, t_along, along, across);
    ok = along.norm() > 0 && frame(along, mean_normal(n, lambda), t, w, nn);
    if (!ok) break;
    const Point_3 target = ((1 - lambda) * coef[0][0] + lambda * coef[1][0]) * t +
                           ((1 - lambda) * coef[0][1] + lambda * coef[1][1]) * w +
                           ((1 - lambda) * coef[0][2] + lambda * coef[1][2]) * nn;
    double e[3][4];
    const int sp = find_span(along_knots, t_along);
    basis_derivatives(along_knots, sp, t_along, 0, e);
    for (int j = 0; j < 4; ++j) {
      const auto it = std::find(bumps.begin(), bumps.end(), sp - 3 + j);
      if (it != bumps.end()) m(q - 1, it - bumps.begin()) = factor * e[0][j];
    }
    rhs.row(q - 1) = (target - across).transpose();
  }
  if (!ok) return;
  // A little damping, for cells where the bumps are nearly dependent at the samples.
  const double damping = 1e-3 * m.norm() / std::sqrt(static_cast<double>(nb));
  for (int k = 0; k < nb; ++k) m(samples - 1 + k, k) = damping;
  const Eigen::MatrixXd delta = m.colPivHouseholderQr().solve(rhs);
  for (int k = 0; k < nb; ++k) {
    const int i = bumps[k];
    const std::size_t index = u_side ? static_cast<std::size_t>(row) * pu + i : static_cast<std::size_t>(i) * pu + row;
    poles[index] += delta.row(k).transpose();
  }
}

// Removes the folds between the grid vertices of the sides of `s`. The normal along a side is
// that of the side's curve and of the cross-boundary derivative there, which interpolates the
// cross tangents at the side's vertices; where the curve turns within a cell faster than that
// spline (a flat or reflex corner quad, whose first edge runs nearly along the adjacent side, or
// a curve turned at a junction), the two become parallel and the surface turns over. In such a
// cell, knots are inserted, along the side and across in the cell next to it (the surface does
// not change), and the control points of the cross row
// (the second row from the side) that belong to basis functions living inside the cell alone are
// set, by least squares, so that the cross derivative follows the interpolation of its values at
// the cell's ends in the frame that moves with the curve (along it, across it, along the normal
// interpolated between the ends). The grid vertices, the side curves and the cross tangents at
// every grid vertex stay as they were (those basis functions vanish there, and the rows and
// columns of the sides and their neighbours in the other direction are not touched).
inline Bspline_surface unfold_sides(const Bspline_surface& s0) {
  std::vector<Side_cell> folded;
  std::vector<int> cells_u, cells_v;
  for (int side = 0; side < 4; ++side) {
    const int length = side % 2 == 0 ? s0.spans_u() : s0.spans_v();
    for (int k = 0; k < length; ++k) {
      if (!cell_folds(s0, side, k)) continue;
      folded.push_back({side, k});
      (side % 2 == 0 ? cells_u : cells_v).push_back(k);
      // Knots across too, in the cell next to the side: the cross row's basis function then
      // lives in a thin strip along the side, and the surface changes only there.
      if (side == 0 || side == 2) cells_v.push_back(side == 0 ? 0 : s0.spans_v() - 1);
      if (side == 1 || side == 3) cells_u.push_back(side == 3 ? 0 : s0.spans_u() - 1);
    }
  }
  if (folded.empty()) return s0;
  Bspline_surface s = s0;
  for (int dir = 0; dir < 2; ++dir) {
    std::vector<int>& cells = dir == 0 ? cells_u : cells_v;
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    std::vector<double> ts;
    for (int k : cells)
      for (int r = 1; r <= unfold_knots; ++r) ts.push_back(k + static_cast<double>(r) / (unfold_knots + 1));
    if (!ts.empty()) s = refined(s, ts, dir == 0);
  }
  std::vector<Point_3> poles = s.poles();
  for (const Side_cell& f : folded) unfold_cell(s, f, poles);
  return Bspline_surface(s.knots_u(), s.knots_v(), std::move(poles));
}

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_UNFOLD_SIDES_H
