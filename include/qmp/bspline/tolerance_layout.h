/// \file tolerance_layout.h
/// \ingroup PkgQmpBspline
/// Layouts by tolerance: after the paper's stages, paths are removed while every fitted surface
/// stays within a deviation the user asks for, so that the layout has as few patches as the search
/// finds (the paper's future work: a cost that includes the fitting error, sections 3.4 and 6).
///
/// The search is flat path removal (qmp/remove_flat_paths.h) with another judge: every path is
/// tried once, by decreasing F(W) (flattest first); the smoothness criterion (no kink above P on
/// the merged patch's sides; default P = 25 degrees) and the grid test apply as there, so every
/// result is a structured partition; G_W and eta do not decide. The normal jumps of the fitted
/// joins are not checked yet: they can grow (doc/bspline.md, "Layouts by tolerance").
/// A removal is kept when the surface fitted to each patch it creates, alone (fit_patches.h, the
/// interpolation of the patch grid), is within the tolerance at every sample (k x k per quad, as
/// `measure_deviation()` samples). Only the patches a removal changes are fitted
/// (internal/Patch_fit_judge.h).
///
/// The surfaces exported are the watertight ones (fit_watertight.h), which differ from the
/// per-patch fits near the boundaries (shared curves, shared tangent planes). So the result is
/// checked with them: the watertight model of the layout is fitted and measured as `qmp fit` does;
/// where a surface exceeds the tolerance, its faces are frozen (no removal may change the patch that
/// holds them; if they were frozen already, the faces of its neighbours, whose chains and junctions
/// shape its surface) and the search runs again from the paper's layout. With every face frozen the
/// layout is the paper's: when its own fit is within the tolerance, so is the result.
#ifndef QMP_BSPLINE_TOLERANCE_LAYOUT_H
#define QMP_BSPLINE_TOLERANCE_LAYOUT_H

#include <qmp/bspline/deviation.h>
#include <qmp/bspline/fit_watertight.h>
#include <qmp/bspline/internal/Patch_fit_judge.h>
#include <qmp/bspline/internal/mesh_distance.h>
#include <qmp/bspline/parameters.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>
#include <boost/property_map/function_property_map.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace qmp {
namespace bspline {

/// What the tolerance stage did, and the model it checked last (the one to export).
struct Tolerance_layout {
  double tolerance = 0;            ///< the bound, in the mesh's units
  double bbox_diagonal = 0;        ///< of the mesh's bounding box
  std::size_t patches_before = 0;  ///< of the paper's layout
  std::size_t patches = 0;         ///< of the result
  std::size_t removed = 0;         ///< paths removed in the last round
  Removal_statistics removal;      ///< the last round's search (its `rejected_cost` counts the judge's refusals)
  std::size_t tried = 0;           ///< removals tried, over all rounds
  std::size_t refused_deviation = 0, refused_frozen = 0, patches_fitted = 0;  ///< the judge's, over all rounds
  std::size_t rounds = 0;         ///< searches run (each followed by a watertight fit)
  std::size_t frozen_faces = 0;   ///< at the end
  bool within_tolerance = false;  ///< every surface of `model` within `tolerance`
  std::vector<int> face_patch;    ///< the result, by face index
  Watertight_model model;         ///< its watertight fit
  Deviation_report deviation;     ///< and its deviation
};

namespace internal {

// The bound in the mesh's units from `tolerance` (a fraction of the diagonal) or
// `absolute_tolerance`; one of them must be given.
template <typename NamedParameters>
double tolerance_bound(const NamedParameters& np, double diagonal) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const double relative = choose_parameter(get_parameter(np, qmp::internal_np::tolerance), -1.0);
  const double absolute = choose_parameter(get_parameter(np, qmp::internal_np::absolute_tolerance), -1.0);
  constexpr bool has_relative =
      !CGAL::parameters::is_default_parameter<NamedParameters, qmp::internal_np::tolerance_t>::value;
  constexpr bool has_absolute =
      !CGAL::parameters::is_default_parameter<NamedParameters, qmp::internal_np::absolute_tolerance_t>::value;
  if (has_relative && has_absolute)
    throw std::invalid_argument(
        "qmp::bspline: give tolerance (a fraction of the diagonal) or absolute_tolerance "
        "(in the mesh's units), not both");
  if (!has_relative && !has_absolute)
    throw std::invalid_argument("qmp::bspline: the tolerance layout needs tolerance or absolute_tolerance");
  if (has_relative && !(relative > 0 && relative < 1))
    throw std::invalid_argument("qmp::bspline: tolerance is a fraction of the bounding-box diagonal in (0, 1), not " +
                                std::to_string(relative));
  if (has_absolute && !(absolute > 0 && std::isfinite(absolute)))
    throw std::invalid_argument("qmp::bspline: absolute_tolerance must be a length > 0, not " +
                                std::to_string(absolute));
  return has_relative ? relative * diagonal : absolute;
}

}  // namespace internal

/// The tolerance stage (top of this file) on `mg`, which holds the paper's layout of `g`: the
/// result of `run_partition_stages(mg, np)`, with the same `np`; the stages are run again with it
/// when removals must be put back. On return `mg` holds the result.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{tolerance} the largest deviation of a surface, a fraction of the bounding-box
///     diagonal in (0, 1) \cgalParamNEnd
///   \cgalParamNBegin{absolute_tolerance} the same in the mesh's units, instead \cgalParamNEnd
///   \cgalParamNBegin{samples_per_quad} the samples per quad of the deviation (default 8) \cgalParamNEnd
///   \cgalParamNBegin{feature_angle} of the watertight fit (default 0.4) \cgalParamNEnd
///   \cgalParamNBegin{exact_deviation} of the final measure (default `false`) \cgalParamNEnd
///   \cgalParamNBegin{smoothness, smooth_angle} the smoothness criterion of the removals (default on,
///     25 degrees) \cgalParamNEnd
///   \cgalParamNBegin{...} the partition's, as given to `run_partition_stages()` \cgalParamNEnd
/// \cgalNamedParamsEnd
/// \returns the layout, its watertight model and deviation; `within_tolerance` is false only when
///   the paper's layout itself exceeds the tolerance (then the result is that layout).
/// \throws std::invalid_argument for a missing, non-positive or contradictory tolerance.
template <typename FaceGraph, typename VertexPointMap, typename GeomTraits, typename NamedParameters>
Tolerance_layout reduce_to_tolerance(const FaceGraph& g, Motorcycle_graph<FaceGraph, VertexPointMap, GeomTraits>& mg,
                                     const NamedParameters& np) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using Face = typename boost::graph_traits<FaceGraph>::face_descriptor;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  const int k = choose_parameter(get_parameter(np, qmp::internal_np::samples_per_quad), defaults::samples_per_quad);
  const bool exact = choose_parameter(get_parameter(np, qmp::internal_np::exact_deviation), false);
  if (k < 1) throw std::invalid_argument("qmp::bspline::reduce_to_tolerance: samples_per_quad must be at least 1");
  const auto fim = CGAL::get_initialized_face_index_map(g);
  const qmp::internal::Quad_topology& m = mg.topology();
  const std::size_t face_count = static_cast<std::size_t>(m.number_of_faces());
  std::vector<Point_3> points(static_cast<std::size_t>(m.number_of_vertices()));
  Point_3 low = Point_3::Constant(std::numeric_limits<double>::infinity()), high = -low;
  for (std::size_t v = 0; v < points.size(); ++v) {
    const auto& p = mg.point(static_cast<int>(v));
    points[v] = Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    low = low.cwiseMin(points[v]);
    high = high.cwiseMax(points[v]);
  }
  Tolerance_layout result;
  result.bbox_diagonal = points.empty() ? 0.0 : (high - low).norm();
  result.tolerance = internal::tolerance_bound(np, result.bbox_diagonal);  // before any work
  const internal::Mesh_distance distance(g, vpm, fim, true);
  std::vector<char> frozen(face_count, 0);
  std::size_t frozen_count = 0;
  std::vector<int> labels;
  result.patches_before = mg.patch_labels(labels);
  const auto face_patch =
      boost::make_function_property_map<Face>([&result, fim](Face f) { return result.face_patch[get(fim, f)]; });
  constexpr int most_rounds = 8;  // then every face is frozen: the paper's layout
  for (int round = 1;; ++round) {
    if (round > 1) run_partition_stages(mg, np);
    if (frozen_count < face_count) {
      internal::Patch_fit_judge judge(m, points, distance, k, result.tolerance, frozen);
      mg.patch_labels(labels);
      judge.start(labels);
      const Removal_statistics removal = mg.remove_paths_if(
          [&](const auto& graph) {
            graph.patch_labels(labels);
            return judge.accept(labels);
          },
          np);
      result.removed = removal.removed;
      result.removal = removal;
      result.tried += removal.tried;
      result.refused_deviation += judge.refused_deviation();
      result.refused_frozen += judge.refused_frozen();
      result.patches_fitted += judge.patches_fitted();
    } else {
      result.removed = 0;
      result.removal = Removal_statistics();
    }
    ++result.rounds;
    result.patches = mg.patch_labels(result.face_patch);
    result.model = fit_watertight(g, face_patch, np);
    result.deviation = measure_deviation(
        g, result.model.patches,
        parameters::samples_per_quad(k, parameters::exact_deviation(exact).face_patch_map(face_patch)));
    result.within_tolerance = result.deviation.max <= result.tolerance;
    if (result.within_tolerance || frozen_count == face_count) break;
    // Freeze the faces of the surfaces beyond the tolerance; where they are frozen already, the
    // faces of every patch sharing a vertex with them.
    std::vector<char> beyond(result.patches, 0), spread(result.patches, 0);
    for (const Patch_deviation& d : result.deviation.patches)
      if (d.max > result.tolerance) beyond[static_cast<std::size_t>(d.patch)] = 1;
    for (std::size_t f = 0; f < face_count; ++f)
      if (beyond[result.face_patch[f]] && !frozen[f]) beyond[result.face_patch[f]] = 2;  // has a face to freeze
    for (std::size_t f = 0; f < face_count; ++f) {
      const int p = result.face_patch[f];
      if (beyond[p] != 1) continue;  // all frozen: its neighbours'
      int h = m.face_halfedge[f];
      for (int side = 0; side < 4; ++side, h = m.next[h]) {
        int around = h;
        do {
          const int other = m.face[around];
          if (other != qmp::internal::Quad_topology::null) spread[result.face_patch[other]] = 1;
          around = m.next_around_source(around);
        } while (around != h);
      }
    }
    const std::size_t before = frozen_count;
    for (std::size_t f = 0; f < face_count; ++f) {
      const int p = result.face_patch[f];
      if ((beyond[p] == 2 || spread[p]) && !frozen[f]) {
        frozen[f] = 1;
        ++frozen_count;
      }
    }
    if (frozen_count == before || round + 1 >= most_rounds) {
      std::fill(frozen.begin(), frozen.end(), 1);
      frozen_count = face_count;
    }
  }
  result.frozen_faces = frozen_count;
  return result;
}

/// Partitions `g` with the paper's stages (`run_partition_stages()`, the method and parameters
/// of `np`), then reduces the layout to the tolerance (`reduce_to_tolerance()`), and writes the
/// patch of every face into `face_patch`. Named parameters: those of both.
template <typename FaceGraph, typename FacePatchMap, typename NamedParameters>
Tolerance_layout partition_to_tolerance(const FaceGraph& g, FacePatchMap face_patch, const NamedParameters& np) {
  using VPM = typename CGAL::GetVertexPointMap<FaceGraph, NamedParameters>::const_type;
  using Traits = typename CGAL::GetGeomTraits<FaceGraph, NamedParameters>::type;
  Motorcycle_graph<FaceGraph, VPM, Traits> mg(g, np);
  run_partition_stages(mg, np);
  Tolerance_layout result = reduce_to_tolerance(g, mg, np);
  mg.output_partition(face_patch);
  return result;
}

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_TOLERANCE_LAYOUT_H
