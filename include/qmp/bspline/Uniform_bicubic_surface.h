/// \file Uniform_bicubic_surface.h
/// \ingroup PkgQmpBspline
/// Uniform bicubic B-spline surfaces: the surface type of the fitting module, its evaluation and
/// derivatives, and the interpolation of an (m+1) x (n+1) grid of points by two-stage curve blending
/// under the free-end condition, as in section 5 ("B-spline Surface Fitting") of
///
///   E. Gunpinar, M. Moriguchi, H. Suzuki, Y. Ohtake, Feature-aware partitions from
///   motorcycle graph, Computer-Aided Design 47 (2014).
///
/// This header depends on Eigen only (no CGAL): the OpenCASCADE exporter, a compiled component, is
/// built against it without paying for CGAL.
///
/// The math (doc/bspline.md has the derivation). A uniform cubic B-spline with control points
/// C_0 .. C_{m+2} has m polynomial spans; with the parameter t of the grid (t = i at data point i),
/// its value at t = i is (C_i + 4 C_{i+1} + C_{i+2}) / 6. Interpolating P_0 .. P_m gives m+1
/// equations for m+3 unknowns; the paper closes the system with the free-end rows C_0 - C_1 = 0 and
/// C_{m+2} - C_{m+1} = 0. (The paper's right-hand side lists 6 P_0 .. 6 P_{m+1}, one point too many for
/// m+3 rows: the middle rows are the m+1 interpolation conditions at P_0 .. P_m, as its second system,
/// 6 C_{i,0} .. 6 C_{i,n}, has it.) Eliminating C_0 and C_{m+2} leaves a tridiagonal system with
/// diagonal (5, 4, ..., 4, 5) and off-diagonals 1: strictly diagonally dominant, hence non-singular
/// for every m >= 1, and in particular for the strips one or two quads wide that motorcycle graphs
/// produce. The surface is the tensor product: each row of the grid is interpolated first
/// (P_{.,j} -> C_{.,j}), then each column of those control points (C_{i,.} -> V_{i,.}); since the
/// column curves interpolate C_{i,j} at v = j, S(i, j) = sum_a B_a(i) C_{a,j} = P_{i,j} exactly.
#ifndef QMP_BSPLINE_UNIFORM_BICUBIC_SURFACE_H
#define QMP_BSPLINE_UNIFORM_BICUBIC_SURFACE_H

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace qmp {
namespace bspline {

/// A point (or vector) of the module: three doubles, whatever the kernel of the input mesh.
using Point_3 = Eigen::Vector3d;

/// A non-rational uniform bicubic B-spline surface with `m` x `n` polynomial spans.
///
/// Parametrisation: u in [0, m], v in [0, n], with uniform, *unclamped* knot vectors
/// -3, -2, ..., m+3 (m+7 knots, each of multiplicity one) and -3, ..., n+3. The span [i, i+1] x
/// [j, j+1] is the image of quad (i, j) of the fitted grid, and S(i, j) is grid point (i, j).
/// Control point (a, b), 0 <= a <= m+2, 0 <= b <= n+2, is `control_points()[b * (m+3) + a]`.
class Uniform_bicubic_surface {
 public:
  static constexpr int degree = 3;

  /// The value and the partial derivatives up to order two at one parameter.
  struct Derivatives {
    Point_3 point, du, dv, duu, duv, dvv;
  };

  Uniform_bicubic_surface() = default;

  /// \pre `m >= 1`, `n >= 1`, `control_points.size() == (m+3)(n+3)`
  Uniform_bicubic_surface(int m, int n, std::vector<Point_3> control_points)
      : m_(m), n_(n), control_(std::move(control_points)) {
    if (m < 1 || n < 1 || control_.size() != static_cast<std::size_t>(m + 3) * (n + 3))
      throw std::invalid_argument("Uniform_bicubic_surface: needs m, n >= 1 and (m+3)(n+3) control points");
  }

  int spans_u() const { return m_; }  ///< m: the quads of the grid along u
  int spans_v() const { return n_; }  ///< n: the quads of the grid along v
  int number_of_control_points_u() const { return m_ + 3; }
  int number_of_control_points_v() const { return n_ + 3; }
  const std::vector<Point_3>& control_points() const { return control_; }
  const Point_3& control_point(int a, int b) const { return control_[static_cast<std::size_t>(b) * (m_ + 3) + a]; }

  /// The knot vectors -3, ..., spans + 3 (uniform, unclamped, all multiplicities one).
  std::vector<double> knots_u() const { return knots(m_); }
  std::vector<double> knots_v() const { return knots(n_); }

  Point_3 point(double u, double v) const { return evaluate(u, v, 0).point; }

  /// The point and its derivatives at (u, v), clamped into [0, m] x [0, n]. `order` 0 fills
  /// `point` only, 1 adds `du`, `dv`, 2 adds the second derivatives.
  Derivatives evaluate(double u, double v, int order = 2) const {
    double bu[3][4], bv[3][4];
    const int a = span(u, m_), b = span(v, n_);
    basis(u - a, bu);
    basis(v - b, bv);
    Derivatives d;
    d.point = d.du = d.dv = d.duu = d.duv = d.dvv = Point_3::Zero();
    for (int q = 0; q < 4; ++q) {
      // Blend the row first: r_k = sum_p B_p^(k)(u) V_{a+p, b+q}.
      Point_3 r0 = Point_3::Zero(), r1 = Point_3::Zero(), r2 = Point_3::Zero();
      for (int p = 0; p < 4; ++p) {
        const Point_3& c = control_point(a + p, b + q);
        r0 += bu[0][p] * c;
        if (order >= 1) r1 += bu[1][p] * c;
        if (order >= 2) r2 += bu[2][p] * c;
      }
      d.point += bv[0][q] * r0;
      if (order >= 1) {
        d.du += bv[0][q] * r1;
        d.dv += bv[1][q] * r0;
      }
      if (order >= 2) {
        d.duu += bv[0][q] * r2;
        d.duv += bv[1][q] * r1;
        d.dvv += bv[2][q] * r0;
      }
    }
    return d;
  }

 private:
  static std::vector<double> knots(int spans) {
    std::vector<double> k;
    for (int i = -3; i <= spans + 3; ++i) k.push_back(i);
    return k;
  }
  // The span of t (the last span holds t = spans, so that the domain is closed).
  static int span(double& t, int spans) {
    t = std::min(std::max(t, 0.0), static_cast<double>(spans));
    return std::min(static_cast<int>(std::floor(t)), spans - 1);
  }
  // The four uniform cubic basis functions on a span, local parameter t in [0, 1], and their
  // first and second derivatives.
  static void basis(double t, double b[3][4]) {
    const double s = 1 - t, t2 = t * t, t3 = t2 * t;
    b[0][0] = s * s * s / 6;
    b[0][1] = (3 * t3 - 6 * t2 + 4) / 6;
    b[0][2] = (-3 * t3 + 3 * t2 + 3 * t + 1) / 6;
    b[0][3] = t3 / 6;
    b[1][0] = -s * s / 2;
    b[1][1] = (3 * t2 - 4 * t) / 2;
    b[1][2] = (-3 * t2 + 2 * t + 1) / 2;
    b[1][3] = t2 / 2;
    b[2][0] = s;
    b[2][1] = 3 * t - 2;
    b[2][2] = 1 - 3 * t;
    b[2][3] = t;
  }

  int m_ = 0, n_ = 0;
  std::vector<Point_3> control_;
};

namespace internal {

/// The paper's (m+3) x (m+3) matrix: free-end rows first and last, (1 4 1) rows between.
inline Eigen::SparseMatrix<double> free_end_matrix(int m) {
  const int size = m + 3;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(3 * size);
  t.emplace_back(0, 0, 1.0);
  t.emplace_back(0, 1, -1.0);
  for (int r = 1; r <= m + 1; ++r) {
    t.emplace_back(r, r - 1, 1.0);
    t.emplace_back(r, r, 4.0);
    t.emplace_back(r, r + 1, 1.0);
  }
  t.emplace_back(size - 1, size - 2, -1.0);
  t.emplace_back(size - 1, size - 1, 1.0);
  Eigen::SparseMatrix<double> a(size, size);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

/// Sparse LU factorisations of the free-end matrices, one per curve length, reused for every row
/// and column of that length across all patches. The matrix is not symmetric (its first and last
/// rows), so neither Cholesky nor LDLT applies; LU of a tridiagonal-plus-two-entries matrix is
/// linear in m.
class Free_end_solver {
 public:
  using LU = Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>;

  /// Solves the m-span system for each column of `rhs` ((m+3) rows).
  Eigen::MatrixXd solve(int m, const Eigen::MatrixXd& rhs) {
    std::unique_ptr<LU>& lu = cache_[m];
    if (!lu) {
      lu = std::make_unique<LU>();
      const Eigen::SparseMatrix<double> a = free_end_matrix(m);
      lu->analyzePattern(a);
      lu->factorize(a);
      if (lu->info() != Eigen::Success)
        throw std::runtime_error("qmp::bspline: the free-end system of " + std::to_string(m) + " spans is singular");
    }
    Eigen::MatrixXd x = lu->solve(rhs);
    if (lu->info() != Eigen::Success) throw std::runtime_error("qmp::bspline: solving the free-end system failed");
    return x;
  }

 private:
  std::map<int, std::unique_ptr<LU>> cache_;
};

}  // namespace internal

/// Interpolates the grid `points` of (m+1) x (n+1) points, point (i, j) at `points[j * (m+1) + i]`,
/// by the paper's two-stage curve blending: S(i, j) = point (i, j). `solver` may be shared between
/// calls so that factorisations are reused.
/// \pre `m >= 1`, `n >= 1`, `points.size() == (m+1)(n+1)`
inline Uniform_bicubic_surface interpolate_grid(int m, int n, const std::vector<Point_3>& points,
                                                internal::Free_end_solver& solver) {
  if (m < 1 || n < 1 || points.size() != static_cast<std::size_t>(m + 1) * (n + 1))
    throw std::invalid_argument("qmp::bspline::interpolate_grid: needs m, n >= 1 and (m+1)(n+1) points");
  // Stage 1: the rows. Column 3j+k of the right-hand side is coordinate k of row j; the first and
  // last entries (the free-end rows) stay zero.
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(m + 3, 3 * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= m; ++i)
      rows.block<1, 3>(i + 1, 3 * j) = 6 * points[static_cast<std::size_t>(j) * (m + 1) + i].transpose();
  const Eigen::MatrixXd c = solver.solve(m, rows);  // c(a, 3j+k): C_{a,j}
  // Stage 2: the columns of C. Column 3a+k of the right-hand side is coordinate k of column a.
  Eigen::MatrixXd columns = Eigen::MatrixXd::Zero(n + 3, 3 * (m + 3));
  for (int a = 0; a <= m + 2; ++a)
    for (int j = 0; j <= n; ++j) columns.block<1, 3>(j + 1, 3 * a) = 6 * c.block<1, 3>(a, 3 * j);
  const Eigen::MatrixXd v = solver.solve(n, columns);  // v(b, 3a+k): V_{a,b}
  std::vector<Point_3> control(static_cast<std::size_t>(m + 3) * (n + 3));
  for (int b = 0; b <= n + 2; ++b)
    for (int a = 0; a <= m + 2; ++a)
      control[static_cast<std::size_t>(b) * (m + 3) + a] = v.block<1, 3>(b, 3 * a).transpose();
  return Uniform_bicubic_surface(m, n, std::move(control));
}

/// As above, with a solver of its own.
inline Uniform_bicubic_surface interpolate_grid(int m, int n, const std::vector<Point_3>& points) {
  internal::Free_end_solver solver;
  return interpolate_grid(m, n, points, solver);
}

/// A fitted surface and the patch it was fitted to.
struct Patch_surface {
  long long patch = 0;  ///< the patch id, as in the face -> patch map
  Uniform_bicubic_surface surface;
};

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_UNIFORM_BICUBIC_SURFACE_H
