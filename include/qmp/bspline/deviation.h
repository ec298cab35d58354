/// \file deviation.h
/// \ingroup PkgQmpBspline
/// How far fitted B-spline surfaces are from the quad mesh they were fitted to: the measure behind
/// Figs. 13 and 14 of Gunpinar et al., Feature-aware partitions from motorcycle graph (CAD
/// 2014, section 5), whose point is that partitions whose boundaries follow the feature curves fit
/// better, because a smooth bicubic patch cannot follow a sharp crease inside it.
///
/// Each surface is sampled densely and every sample's distance to the input mesh is found from the
/// quad the sample lies over (internal/mesh_distance.h), or with CGAL's AABB tree over the whole
/// mesh. The surfaces interpolate the grid points, so the deviation lives between them.
///
/// Patches, and the rows of samples of a patch, are measured in parallel (oneTBB); each patch's sums
/// are then formed sample by sample in lattice order and the patches' in patch order, so that the
/// result does not depend on the number of threads.
/// The distance is one-sided (surface to mesh), as in the paper's colour maps: every part of the
/// mesh is covered by the patch fitted to it, so the other direction adds little for interpolants.
#ifndef QMP_BSPLINE_DEVIATION_H
#define QMP_BSPLINE_DEVIATION_H

#include <qmp/bspline/Bspline_surface.h>
#include <qmp/bspline/Uniform_bicubic_surface.h>
#include <qmp/bspline/parameters.h>

#include <qmp/bspline/internal/mesh_distance.h>
#include <qmp/patch_grids.h>

#include <CGAL/boost/graph/named_params_helper.h>
#include <tbb/blocked_range.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace qmp {
namespace bspline {
namespace internal {

// The samples of a surface by rows of the lattice: the basis functions of the k m + 1 columns are
// found once per surface, and the control points of a row blended once per row, so that a sample
// costs one blend of four points instead of a full evaluation. For the two B-spline surfaces of the
// module (their poles row by row along u, their full knot vectors); other surfaces are sampled by
// `point(u, v)`.
class Lattice_rows {
 public:
  Lattice_rows(const Uniform_bicubic_surface& s, int k)
      : Lattice_rows(s.knots_u(), s.knots_v(), s.control_points().data(), s.number_of_control_points_u(), k) {}
  Lattice_rows(const Bspline_surface& s, int k)
      : Lattice_rows(s.knots_u(), s.knots_v(), s.poles().data(), s.poles_u(), k) {}

  /// Fills `row` with the samples (s / k, t / k), s = 0 .. k m; `blend` is scratch space.
  void row(int t, std::vector<Point_3>& blend, Point_3* row) const {
    const double v = std::min(static_cast<double>(t) / k_, kv_[kv_.size() - 4]);
    const int sv = find_span(kv_, v);
    double b[3][4];
    basis_derivatives(kv_, sv, v, 0, b);
    blend.resize(static_cast<std::size_t>(poles_u_));
    for (int a = 0; a < poles_u_; ++a) {
      Point_3 p = Point_3::Zero();
      for (int q = 0; q < 4; ++q) p += b[0][q] * poles_[static_cast<std::size_t>(sv - 3 + q) * poles_u_ + a];
      blend[a] = p;
    }
    for (std::size_t r = 0; r < span_u_.size(); ++r) {
      const double* w = &basis_u_[4 * r];
      const Point_3* c = &blend[span_u_[r] - 3];
      row[r] = w[0] * c[0] + w[1] * c[1] + w[2] * c[2] + w[3] * c[3];
    }
  }

 private:
  Lattice_rows(std::vector<double> knots_u, std::vector<double> knots_v, const Point_3* poles, int poles_u, int k)
      : kv_(std::move(knots_v)), poles_(poles), poles_u_(poles_u), k_(k) {
    const int columns = k * static_cast<int>(std::lround(knots_u[knots_u.size() - 4])) + 1;
    span_u_.resize(columns);
    basis_u_.resize(4 * static_cast<std::size_t>(columns));
    for (int r = 0; r < columns; ++r) {
      const double u = std::min(static_cast<double>(r) / k, knots_u[knots_u.size() - 4]);
      span_u_[r] = find_span(knots_u, u);
      double b[3][4];
      basis_derivatives(knots_u, span_u_[r], u, 0, b);
      std::copy(b[0], b[0] + 4, &basis_u_[4 * static_cast<std::size_t>(r)]);
    }
  }
  std::vector<double> kv_;
  const Point_3* poles_;
  int poles_u_, k_;
  std::vector<int> span_u_;      // the knot span of each column
  std::vector<double> basis_u_;  // its four basis functions
};

}  // namespace internal

/// The deviation of one surface.
struct Patch_deviation {
  long long patch = 0;
  int rows = 0, cols = 0;   ///< n and m of the patch
  double max = 0, rms = 0;  ///< absolute, in the mesh's units
  std::size_t samples = 0;
};

/// The samples of one surface: a (k m + 1) x (k n + 1) lattice of parameters (s / k, t / k),
/// sample (s, t) at index t * (k m + 1) + s, with its point and its distance to the mesh.
struct Surface_samples {
  long long patch = 0;
  int columns = 0, rows = 0;  ///< lattice size along u (k m + 1) and v (k n + 1)
  std::vector<Point_3> points;
  std::vector<double> distances;
};

/// The deviation of all surfaces from the mesh.
struct Deviation_report {
  double max = 0, rms = 0;                    ///< over all samples, absolute
  double max_relative = 0, rms_relative = 0;  ///< divided by `bbox_diagonal`
  double bbox_diagonal = 0;                   ///< of the mesh's bounding box
  int samples_per_quad = 0;                   ///< k
  std::size_t samples = 0;
  std::vector<Patch_deviation> patches;          ///< in the order of the surfaces
  std::vector<Surface_samples> surface_samples;  ///< filled only with `keep_samples(true)`
};

/// Samples each surface of `surfaces` at k x k parameters per quad (a (k m + 1) x (k n + 1)
/// lattice, the patch borders included) and measures the distance of every sample to the mesh
/// `g`, the one the surfaces were fitted to.
///
/// With `face_patch_map`, the partition the surfaces were fitted to, each sample's distance is
/// searched from the quad of the patch grid it lies over (`qmp::extract_patch_grids()`), and the
/// AABB tree of the whole mesh is asked only when that quad's neighbourhood cannot certify the
/// answer; without it, or with `exact_deviation(true)`, every sample asks the tree. Both give the
/// distance to the same triangles, equal up to rounding.
///
/// The work runs in parallel in the current oneTBB arena (limit it with `tbb::global_control` or
/// a `tbb::task_arena`); the result is the same, bit for bit, whatever the number of threads.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{samples_per_quad} k >= 1 (default 8) \cgalParamNEnd
///   \cgalParamNBegin{keep_samples} `true` to return every sample in `surface_samples`
///     (default `false`) \cgalParamNEnd
///   \cgalParamNBegin{face_patch_map} the partition of `g` the surfaces were fitted to (a
///     readable face property map with integer values; default: none, every sample asks the
///     tree) \cgalParamNEnd
///   \cgalParamNBegin{exact_deviation} `true` to search every sample over the whole mesh even
///     with `face_patch_map` (default `false`) \cgalParamNEnd
///   \cgalParamNBegin{vertex_point_map} the points of `g` (default: `get(CGAL::vertex_point, g)`) \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns max and RMS distance, absolute and relative to the diagonal of the mesh's bounding
/// box, overall and per surface.
///
/// \tparam PatchSurface `Patch_surface` or any type with the members `patch` and `surface`, a surface
///   over [0, m] x [0, n] with `spans_u()`, `spans_v()` and a thread-safe `point(u, v)` (e.g.
///   `Model_patch` of the watertight model)
template <typename FaceGraph, typename PatchSurface,
          typename NamedParameters = qmp::parameters::Default_named_parameters>
Deviation_report measure_deviation(const FaceGraph& g, const std::vector<PatchSurface>& surfaces,
                                   const NamedParameters& np = qmp::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  const int k = choose_parameter(get_parameter(np, qmp::internal_np::samples_per_quad), defaults::samples_per_quad);
  const bool keep = choose_parameter(get_parameter(np, qmp::internal_np::keep_samples), false);
  const bool exact = choose_parameter(get_parameter(np, qmp::internal_np::exact_deviation), false);
  if (k < 1) throw std::invalid_argument("qmp::bspline::measure_deviation: samples_per_quad must be at least 1");
  const auto face_patch = get_parameter(np, CGAL::internal_np::face_patch);
  constexpr bool partitioned =
      !std::is_same<std::decay_t<decltype(face_patch)>, CGAL::internal_np::Param_not_found>::value;
  const bool local = partitioned && !exact;
  const auto fim = CGAL::get_initialized_face_index_map(g);

  // The grid of each surface's patch, when the search starts from the sample's quad.
  std::vector<Patch_grid<FaceGraph>> grids;
  if constexpr (partitioned) {
    if (local) grids = extract_patch_grids(g, face_patch);
  }
  std::unordered_map<long long, const Patch_grid<FaceGraph>*> grid_of;
  for (const Patch_grid<FaceGraph>& grid : grids) grid_of[grid.patch] = &grid;

  const internal::Mesh_distance distance(g, vpm, fim, local);
  Deviation_report report;
  report.bbox_diagonal = distance.bbox_diagonal();
  report.samples_per_quad = k;
  std::vector<Patch_deviation> patches(surfaces.size());
  std::vector<double> patch_squares(surfaces.size(), 0.0);
  std::vector<Surface_samples> kept(keep ? surfaces.size() : 0);
  auto measure_patch = [&](std::size_t index) {
    const auto& s = surfaces[index].surface;
    const int columns = k * s.spans_u() + 1, rows = k * s.spans_v() + 1;
    const auto found = grid_of.find(surfaces[index].patch);
    const Patch_grid<FaceGraph>* grid =
        found != grid_of.end() && found->second->cols == s.spans_u() && found->second->rows == s.spans_v()
            ? found->second
            : nullptr;  // a surface of another partition: the tree
    std::vector<double> distances(static_cast<std::size_t>(rows) * columns);
    std::vector<Point_3> points(keep ? distances.size() : 0);
    using Surface = std::decay_t<decltype(s)>;
    constexpr bool by_rows = std::is_constructible<internal::Lattice_rows, const Surface&, int>::value;
    std::optional<internal::Lattice_rows> lattice;
    if constexpr (by_rows) lattice.emplace(s, k);
    internal::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int>& range) {
      std::vector<Point_3> blend, row(static_cast<std::size_t>(columns));
      for (int t = range.begin(); t != range.end(); ++t) {
        if constexpr (by_rows) {
          lattice->row(t, blend, row.data());
        } else {
          for (int r = 0; r < columns; ++r) row[r] = s.point(static_cast<double>(r) / k, static_cast<double>(t) / k);
        }
        for (int r = 0; r < columns; ++r) {
          const Point_3& p = row[r];
          const std::size_t at = static_cast<std::size_t>(t) * columns + r;
          distances[at] =
              grid ? distance.from_face(
                         p, get(fim, grid->face(std::min(r / k, grid->cols - 1), std::min(t / k, grid->rows - 1))))
                   : distance(p);
          if (keep) points[at] = p;
        }
      }
    });
    Patch_deviation& d = patches[index];
    d.patch = surfaces[index].patch;
    d.cols = s.spans_u();
    d.rows = s.spans_v();
    for (double e : distances) {  // in lattice order, as one thread would
      d.max = std::max(d.max, e);
      patch_squares[index] += e * e;
    }
    d.samples = distances.size();
    d.rms = std::sqrt(patch_squares[index] / d.samples);
    if (keep) {
      Surface_samples& samples = kept[index];
      samples.patch = d.patch;
      samples.columns = columns;
      samples.rows = rows;
      samples.points = std::move(points);
      samples.distances = std::move(distances);
    }
  };
  internal::parallel_for(tbb::blocked_range<std::size_t>(0, surfaces.size(), 1),
                         [&](const tbb::blocked_range<std::size_t>& range) {
                           for (std::size_t i = range.begin(); i != range.end(); ++i) measure_patch(i);
                         });
  double sum_squares = 0;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {  // in patch order
    report.max = std::max(report.max, patches[i].max);
    report.samples += patches[i].samples;
    sum_squares += patch_squares[i];
  }
  report.patches = std::move(patches);
  report.surface_samples = std::move(kept);
  if (report.samples > 0) report.rms = std::sqrt(sum_squares / report.samples);
  if (report.bbox_diagonal > 0) {
    report.max_relative = report.max / report.bbox_diagonal;
    report.rms_relative = report.rms / report.bbox_diagonal;
  }
  return report;
}

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_DEVIATION_H
