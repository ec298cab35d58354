/// \file Bspline_surface.h
/// \ingroup PkgQmpBspline
/// Clamped cubic B-spline curves and bicubic surfaces with non-uniform knots (multiplicities up to
/// three), the representation of the watertight fitting (fit_watertight.h), and the curve
/// interpolation that it builds them with. Eigen only, no CGAL: the OpenCASCADE exporter uses it.
///
/// Knots. A curve over [0, m] has the breakpoints 0, 1, ..., m (the grid parameters: vertex i of a
/// patch side at t = i, as the paper parametrises its grids), multiplicity 4 at both ends (clamped:
/// the curve starts and ends at its first and last control points, with derivative 3 (P_1 - P_0)),
/// 1 at interior breakpoints and 3 at *junction* breakpoints, where the curve is only C0 in general
/// (a patch side made of several boundary chains: the side is exactly the chain curves put end to
/// end). With J junctions it has m + 3 + 2J control points.
///
/// Interpolation (`internal::Spline_system`). The control points are fixed by m + 3 + 2J linear
/// conditions: the value at each breakpoint 0..m (m + 1), the first derivative at both ends (2),
/// and at each junction either two more given first derivatives, from the left and from the right
/// (a *break*: the two pieces are independent complete cubic splines), or C1 and C2 continuity
/// (a *smooth* junction: the curve is then the ordinary C2 cubic spline, the junction a knot of
/// multiplicity three only because another curve of the same surface needs it there). With given
/// end derivatives this is the complete ("clamped") cubic spline interpolant on each piece, unique,
/// and linear in the data: the same data give the same curve, whichever surface computes it.
#ifndef QMP_BSPLINE_BSPLINE_SURFACE_H
#define QMP_BSPLINE_BSPLINE_SURFACE_H

#include <qmp/bspline/Uniform_bicubic_surface.h>

#include <Eigen/Dense>

#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

namespace qmp {
namespace bspline {
namespace internal {

/// The knot vector of a cubic over [0, spans] with triple knots at `junctions` (sorted, strictly
/// inside).
inline std::vector<double> junction_knots(int spans, const std::vector<int>& junctions) {
  std::vector<double> k(4, 0.0);
  for (int i = 1; i < spans; ++i) {
    const int mult = std::binary_search(junctions.begin(), junctions.end(), i) ? 3 : 1;
    for (int r = 0; r < mult; ++r) k.push_back(i);
  }
  for (int r = 0; r < 4; ++r) k.push_back(spans);
  return k;
}

/// The knot span of t: `from_left` selects the span ending at t (a left limit at a knot).
inline int find_span(const std::vector<double>& knots, double t, bool from_left = false) {
  const int poles = static_cast<int>(knots.size()) - 4;
  const auto it =
      from_left ? std::lower_bound(knots.begin(), knots.end(), t) : std::upper_bound(knots.begin(), knots.end(), t);
  const int s = static_cast<int>(it - knots.begin()) - 1;
  return std::min(std::max(s, 3), poles - 1);
}

/// The cubic basis functions N_{span-3} .. N_span at t and their derivatives up to `order` (<= 2):
/// `d[k][j]` is the k-th derivative of N_{span-3+j} (The NURBS Book, algorithm A2.3).
inline void basis_derivatives(const std::vector<double>& U, int span, double t, int order, double d[3][4]) {
  constexpr int p = 3;
  double ndu[4][4], left[4], right[4];
  ndu[0][0] = 1;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - U[span + 1 - j];
    right[j] = U[span + j] - t;
    double saved = 0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j) d[0][j] = ndu[j][p];
  for (int k = 1; k <= 2; ++k)
    for (int j = 0; j <= p; ++j) d[k][j] = 0;
  double a[2][4] = {};  // every entry read is written first; zeroed for the compiler's flow analysis
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1;
    for (int k = 1; k <= order; ++k) {
      double sum = 0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        sum = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = r - 1 <= pk ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        sum += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        sum += a[s2][k] * ndu[r][pk];
      }
      d[k][r] = sum;
      std::swap(s1, s2);
    }
  }
  double factor = p;
  for (int k = 1; k <= order; ++k) {
    for (int j = 0; j <= p; ++j) d[k][j] *= factor;
    factor *= p - k;
  }
}

}  // namespace internal

/// A clamped cubic B-spline curve over [0, spans] (knots as described above).
class Bspline_curve {
 public:
  Bspline_curve() = default;
  Bspline_curve(std::vector<double> knots, std::vector<Point_3> poles)
      : knots_(std::move(knots)), poles_(std::move(poles)) {
    if (knots_.size() < 8 || poles_.size() + 4 != knots_.size())
      throw std::invalid_argument("Bspline_curve: needs #knots = #poles + 4 >= 8");
  }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<Point_3>& poles() const { return poles_; }
  double last_parameter() const { return knots_.back(); }
  /// The point (order 0) or a derivative (1, 2) at t; `from_left` for left limits at knots.
  Point_3 evaluate(double t, int order = 0, bool from_left = false) const {
    t = std::min(std::max(t, knots_.front()), knots_.back());
    const int s = internal::find_span(knots_, t, from_left);
    double d[3][4];
    internal::basis_derivatives(knots_, s, t, order, d);
    Point_3 r = Point_3::Zero();
    for (int j = 0; j < 4; ++j) r += d[order][j] * poles_[s - 3 + j];
    return r;
  }

 private:
  std::vector<double> knots_;
  std::vector<Point_3> poles_;
};

/// A clamped bicubic B-spline surface over [0, m] x [0, n], knots as described above along u and v.
/// Control point (a, b) is `poles()[b * poles_u() + a]`. Its interface follows
/// `Uniform_bicubic_surface` (spans, `point`, `evaluate`), so that the deviation and continuity
/// measures take either.
class Bspline_surface {
 public:
  static constexpr int degree = 3;
  using Derivatives = Uniform_bicubic_surface::Derivatives;

  Bspline_surface() = default;
  Bspline_surface(std::vector<double> knots_u, std::vector<double> knots_v, std::vector<Point_3> poles)
      : ku_(std::move(knots_u)), kv_(std::move(knots_v)), poles_(std::move(poles)) {
    if (ku_.size() < 8 || kv_.size() < 8 || poles_.size() != (ku_.size() - 4) * (kv_.size() - 4))
      throw std::invalid_argument("Bspline_surface: needs (#knots_u - 4)(#knots_v - 4) poles");
  }
  int spans_u() const { return static_cast<int>(ku_.back()); }
  int spans_v() const { return static_cast<int>(kv_.back()); }
  int poles_u() const { return static_cast<int>(ku_.size()) - 4; }
  int poles_v() const { return static_cast<int>(kv_.size()) - 4; }
  const std::vector<double>& knots_u() const { return ku_; }
  const std::vector<double>& knots_v() const { return kv_; }
  const std::vector<Point_3>& poles() const { return poles_; }
  const Point_3& pole(int a, int b) const { return poles_[static_cast<std::size_t>(b) * poles_u() + a]; }

  Point_3 point(double u, double v) const { return evaluate(u, v, 0).point; }
  Derivatives evaluate(double u, double v, int order = 2) const { return evaluate(u, v, order, false, false); }
  /// The derivatives at (u, v) as limits from below in u (`from_left_u`) and/or in v: on a knot
  /// line of multiplicity three the surface is only C0, and the two sides' derivatives differ.
  Derivatives evaluate(double u, double v, int order, bool from_left_u, bool from_left_v) const {
    u = std::min(std::max(u, 0.0), ku_.back());
    v = std::min(std::max(v, 0.0), kv_.back());
    const int su = internal::find_span(ku_, u, from_left_u), sv = internal::find_span(kv_, v, from_left_v);
    double bu[3][4], bv[3][4];
    internal::basis_derivatives(ku_, su, u, std::min(order, 2), bu);
    internal::basis_derivatives(kv_, sv, v, std::min(order, 2), bv);
    Derivatives d;
    d.point = d.du = d.dv = d.duu = d.duv = d.dvv = Point_3::Zero();
    for (int q = 0; q < 4; ++q) {
      Point_3 r0 = Point_3::Zero(), r1 = Point_3::Zero(), r2 = Point_3::Zero();
      for (int p = 0; p < 4; ++p) {
        const Point_3& c = pole(su - 3 + p, sv - 3 + q);
        r0 += bu[0][p] * c;
        r1 += bu[1][p] * c;
        r2 += bu[2][p] * c;
      }
      d.point += bv[0][q] * r0;
      d.du += bv[0][q] * r1;
      d.dv += bv[1][q] * r0;
      d.duu += bv[0][q] * r2;
      d.duv += bv[1][q] * r1;
      d.dvv += bv[2][q] * r0;
    }
    return d;
  }

 private:
  std::vector<double> ku_, kv_;
  std::vector<Point_3> poles_;
};

namespace internal {

/// The interpolation conditions of one curve (see the top of this file): its knots and the LU
/// factorisation of its collocation matrix, for any number of right-hand sides.
///
/// Right-hand side layout, one row per condition: rows 0..m the values at t = 0..m; row m+1 the
/// derivative at 0, row m+2 the derivative at m; then two rows per junction, in increasing order:
/// for a break the derivatives from the left and from the right, for a smooth junction zeros (the
/// C1 and C2 jumps).
class Spline_system {
 public:
  /// `junctions`: sorted triple-knot parameters in (0, spans); `breaks`: whether each is a break.
  Spline_system(int spans, std::vector<int> junctions, const std::vector<bool>& breaks)
      : spans_(spans), junctions_(std::move(junctions)), knots_(junction_knots(spans_, junctions_)) {
    const int size = static_cast<int>(knots_.size()) - 4;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(size, size);
    double d[3][4];
    auto put = [&](int row, double t, int order, bool from_left, double sign) {
      const int s = find_span(knots_, t, from_left);
      basis_derivatives(knots_, s, t, order, d);
      for (int j = 0; j < 4; ++j) a(row, s - 3 + j) += sign * d[order][j];
    };
    for (int i = 0; i <= spans_; ++i) put(i, i, 0, i == spans_, 1);
    put(spans_ + 1, 0, 1, false, 1);
    put(spans_ + 2, spans_, 1, true, 1);
    for (std::size_t k = 0; k < junctions_.size(); ++k) {
      const int row = spans_ + 3 + 2 * static_cast<int>(k);
      const double t = junctions_[k];
      if (breaks[k]) {
        put(row, t, 1, true, 1);
        put(row + 1, t, 1, false, 1);
      } else {
        for (int order = 1; order <= 2; ++order) {
          put(row + order - 1, t, order, true, 1);
          put(row + order - 1, t, order, false, -1);
        }
      }
    }
    lu_.compute(a);
    // The conditions are independent for every knot configuration used here; check anyway (the
    // reciprocal condition number, not the determinant, which under- or overflows on long curves).
    if (!(lu_.rcond() > 1e-13)) throw std::runtime_error("qmp::bspline: singular spline interpolation system");
  }
  int spans() const { return spans_; }
  int size() const { return static_cast<int>(knots_.size()) - 4; }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<int>& junctions() const { return junctions_; }
  /// Control points, one column of the result per column of `rhs` (size() rows).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const { return lu_.solve(rhs); }

 private:
  int spans_;
  std::vector<int> junctions_;
  std::vector<double> knots_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

}  // namespace internal

/// The complete cubic spline through `points` (point i at t = i) with end derivatives `d0` and `d1`
/// (with respect to t), as a clamped B-spline with simple knots 1 .. k-1.
inline Bspline_curve interpolate_curve(const std::vector<Point_3>& points, const Point_3& d0, const Point_3& d1) {
  if (points.size() < 2) throw std::invalid_argument("qmp::bspline::interpolate_curve: needs two points");
  const int k = static_cast<int>(points.size()) - 1;
  const internal::Spline_system system(k, {}, {});
  Eigen::MatrixXd rhs(k + 3, 3);
  for (int i = 0; i <= k; ++i) rhs.row(i) = points[i].transpose();
  rhs.row(k + 1) = d0.transpose();
  rhs.row(k + 2) = d1.transpose();
  const Eigen::MatrixXd c = system.solve(rhs);
  std::vector<Point_3> poles;
  for (int r = 0; r < c.rows(); ++r) poles.push_back(c.row(r).transpose());
  return Bspline_curve(system.knots(), std::move(poles));
}

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_BSPLINE_SURFACE_H
