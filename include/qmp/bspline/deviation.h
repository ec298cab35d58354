// How far fitted B-spline surfaces are from the quad mesh they were fitted to: the measure behind
// Figs. 13 and 14 of Gunpinar et al., Feature-aware partitions from motorcycle graph (CAD
// 2014, section 5), whose point is that partitions whose boundaries follow the feature curves fit
// better, because a smooth bicubic patch cannot follow a sharp crease inside it.
//
// Each surface is sampled densely and every sample's distance to the input mesh is found with
// CGAL's AABB tree. The surfaces interpolate the grid points, so the deviation lives between them.
// The distance is one-sided (surface to mesh), as in the paper's colour maps: every part of the
// mesh is covered by the patch fitted to it, so the other direction adds little for interpolants.
#ifndef QMP_BSPLINE_DEVIATION_H
#define QMP_BSPLINE_DEVIATION_H

#include <qmp/bspline/Uniform_bicubic_surface.h>
#include <qmp/bspline/parameters.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace qmp {
namespace bspline {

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

namespace internal {

// The mesh as triangles in double precision, whatever its kernel: the surfaces are in doubles,
// and an exact kernel would only slow the queries down. Each quad becomes four triangles around
// its centroid rather than two along a diagonal, so that a non-planar quad's surface does not
// depend on an arbitrary choice of diagonal.
class Mesh_distance {
 public:
  using K = CGAL::Simple_cartesian<double>;
  using Triangle = K::Triangle_3;
  using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

  template <typename FaceGraph, typename VPM>
  Mesh_distance(const FaceGraph& g, VPM vpm) {
    auto point = [&](typename boost::graph_traits<FaceGraph>::vertex_descriptor v) {
      const auto& p = get(vpm, v);
      return K::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    };
    bool first = true;
    for (auto v : vertices(g)) {
      const CGAL::Bbox_3 b = point(v).bbox();
      bbox_ = first ? b : bbox_ + b;
      first = false;
    }
    std::vector<K::Point_3> corners;
    for (auto f : faces(g)) {
      corners.clear();
      for (auto v : CGAL::vertices_around_face(halfedge(f, g), g)) corners.push_back(point(v));
      if (corners.size() < 3) continue;
      double c[3] = {0, 0, 0};
      for (const K::Point_3& p : corners)
        for (int d = 0; d < 3; ++d) c[d] += p[d] / corners.size();
      const K::Point_3 centre(c[0], c[1], c[2]);
      for (std::size_t i = 0; i < corners.size(); ++i) {
        const Triangle t(corners[i], corners[(i + 1) % corners.size()], centre);
        if (!t.is_degenerate()) triangles_.push_back(t);  // zero-length edges occur in real meshes
      }
    }
    if (triangles_.empty()) throw std::invalid_argument("qmp::bspline: the mesh has no non-degenerate face");
    tree_.insert(triangles_.begin(), triangles_.end());
    tree_.build();
    tree_.accelerate_distance_queries();
  }
  Mesh_distance(const Mesh_distance&) = delete;
  Mesh_distance& operator=(const Mesh_distance&) = delete;

  double operator()(const Point_3& p) const {
    return std::sqrt(tree_.squared_distance(K::Point_3(p.x(), p.y(), p.z())));
  }
  double bbox_diagonal() const {
    const double dx = bbox_.xmax() - bbox_.xmin(), dy = bbox_.ymax() - bbox_.ymin(), dz = bbox_.zmax() - bbox_.zmin();
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  }

 private:
  std::vector<Triangle> triangles_;  // the tree refers to them: declared before it
  Tree tree_;
  CGAL::Bbox_3 bbox_;
};

}  // namespace internal

/// Samples each surface of `surfaces` at k x k parameters per quad (a (k m + 1) x (k n + 1)
/// lattice, the patch borders included) and measures the distance of every sample to the mesh
/// `g`, the one the surfaces were fitted to.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{samples_per_quad} k >= 1 (default 8) \cgalParamNEnd
///   \cgalParamNBegin{keep_samples} `true` to return every sample in `surface_samples`
///     (default `false`) \cgalParamNEnd
///   \cgalParamNBegin{vertex_point_map} the points of `g` (default: `get(CGAL::vertex_point, g)`) \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns max and RMS distance, absolute and relative to the diagonal of the mesh's bounding
/// box, overall and per surface.
///
/// \tparam PatchSurface `Patch_surface` or any type with the members `patch` and `surface`, a surface
///   over [0, m] x [0, n] with `spans_u()`, `spans_v()` and `point(u, v)` (e.g. `Model_patch` of the
///   watertight model)
template <typename FaceGraph, typename PatchSurface,
          typename NamedParameters = qmp::parameters::Default_named_parameters>
Deviation_report measure_deviation(const FaceGraph& g, const std::vector<PatchSurface>& surfaces,
                                   const NamedParameters& np = qmp::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  const int k = choose_parameter(get_parameter(np, qmp::internal_np::samples_per_quad), 8);
  const bool keep = choose_parameter(get_parameter(np, qmp::internal_np::keep_samples), false);
  if (k < 1) throw std::invalid_argument("qmp::bspline::measure_deviation: samples_per_quad must be at least 1");

  const internal::Mesh_distance distance(g, vpm);
  Deviation_report report;
  report.bbox_diagonal = distance.bbox_diagonal();
  report.samples_per_quad = k;
  double sum_squares = 0;
  for (const PatchSurface& ps : surfaces) {
    const auto& s = ps.surface;
    Surface_samples samples;
    samples.patch = ps.patch;
    samples.columns = k * s.spans_u() + 1;
    samples.rows = k * s.spans_v() + 1;
    Patch_deviation d;
    d.patch = ps.patch;
    d.cols = s.spans_u();
    d.rows = s.spans_v();
    double patch_squares = 0;
    for (int t = 0; t < samples.rows; ++t)
      for (int r = 0; r < samples.columns; ++r) {
        const Point_3 p = s.point(static_cast<double>(r) / k, static_cast<double>(t) / k);
        const double e = distance(p);
        d.max = std::max(d.max, e);
        patch_squares += e * e;
        if (keep) {
          samples.points.push_back(p);
          samples.distances.push_back(e);
        }
      }
    d.samples = static_cast<std::size_t>(samples.rows) * samples.columns;
    d.rms = std::sqrt(patch_squares / d.samples);
    report.max = std::max(report.max, d.max);
    report.samples += d.samples;
    sum_squares += patch_squares;
    report.patches.push_back(d);
    if (keep) report.surface_samples.push_back(std::move(samples));
  }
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
