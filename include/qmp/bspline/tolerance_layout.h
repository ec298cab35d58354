/// \file tolerance_layout.h
/// \ingroup PkgQmpBspline
/// Layouts by tolerance: after the paper's stages, paths are removed while every fitted surface
/// stays within a deviation the user asks for, so that the layout has as few patches as the search
/// finds (the paper's future work: a cost that includes the fitting error, sections 3.4 and 6).
///
/// The search is flat path removal (qmp/remove_flat_paths.h) with another judge: every path is
/// tried once, by decreasing F(W) (flattest first); the grid test applies as there, so every result
/// is a structured partition; G_W and eta do not decide, and neither does the smoothness criterion's
/// kink test (a dihedral threshold standing in for the smoothness of the joins, which is measured
/// instead, below). A removal is kept when the surface fitted to each patch it creates, alone
/// (fit_patches.h, the interpolation of the patch grid), is within the tolerance at every sample
/// (k x k per quad, as `measure_deviation()` samples). Only the patches a removal changes are fitted,
/// and a patch's verdict is kept for the later searches (internal/Patch_fit_judge.h).
///
/// The surfaces exported are the watertight ones (fit_watertight.h), which differ from the
/// per-patch fits near the boundaries (shared curves, shared tangent planes). So the result is
/// checked with them: the watertight model of the layout is fitted and measured as `qmp fit` does,
/// its deviation and its continuity (`measure_continuity()`). A smooth join (a chain neither
/// feature nor border) is worse when its largest normal jump exceeds both the 99th percentile of the
/// paper's layout's smooth joins and the largest jump of the paper's smooth joins along the same mesh
/// edges: no join of the result exceeds the paper's largest, and only where the paper had a join that
/// rough may the result have one. Where a surface exceeds the tolerance or a join is worse, the faces
/// of those surfaces (of both sides of the join) are frozen (no removal may change the patch that
/// holds them; if they were frozen already, the faces of its neighbours, whose chains and junctions
/// shape its surface) and the search runs again from the paper's layout; a surface fitted and
/// measured in an earlier round is not measured again. With every face frozen the layout is the
/// paper's: when its own fit is within the tolerance, so is the result, and its joins are the
/// paper's.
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
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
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
  std::size_t worse_joins = 0;    ///< smooth joins found worse than the paper's (top of this file), over all rounds
  bool within_tolerance = false;  ///< every surface of `model` within `tolerance`
  std::vector<int> face_patch;    ///< the result, by face index
  Watertight_model model;         ///< its watertight fit
  Deviation_report deviation;     ///< and its deviation
  Continuity_report joins;        ///< and its continuity (`measure_continuity()`, 8 samples per edge)
  Continuity_report paper_joins;  ///< the continuity of the paper's layout's watertight fit: the bound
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

// A surface of a model for `measure_deviation()`, not copied.
struct Surface_of_patch {
  long long patch;
  const Bspline_surface& surface;
};

// The deviation of `model`, the watertight fit of the partition `labels` (by face index; `face_patch`
// reads it), measured with `np` as `measure_deviation()` does, where `before` is the deviation of
// `before_model`, the fit of `before_labels`: a patch with the faces and the surface of a patch
// there has its figures (measuring it again would give them, bit for bit), the others are measured.
// The overall RMS is combined from the patches' (equal to a new measure up to rounding).
template <typename FaceGraph, typename FacePatchMap, typename NamedParameters>
Deviation_report deviation_of_changes(const FaceGraph& g, const Watertight_model& model, const std::vector<int>& labels,
                                      FacePatchMap face_patch, const Watertight_model& before_model,
                                      const std::vector<int>& before_labels, const Deviation_report& before,
                                      const NamedParameters& np) {
  const std::size_t patches = model.patches.size();
  constexpr long long none = -1, mixed = -2;
  std::vector<long long> old_of(patches, none);
  std::vector<std::size_t> size(patches, 0), old_size(before_model.patches.size(), 0);
  for (std::size_t f = 0; f < labels.size(); ++f) {
    long long& o = old_of[labels[f]];
    o = o == none || o == before_labels[f] ? before_labels[f] : mixed;
    ++size[labels[f]];
    ++old_size[before_labels[f]];
  }
  std::vector<Surface_of_patch> changed;
  for (std::size_t p = 0; p < patches; ++p) {
    const long long q = old_of[p];
    const bool same = q >= 0 && old_size[q] == size[p] && [&] {
      const Bspline_surface &s = model.patches[p].surface, &t = before_model.patches[q].surface;
      return s.knots_u() == t.knots_u() && s.knots_v() == t.knots_v() && s.poles() == t.poles();
    }();
    if (!same) {
      old_of[p] = mixed;
      changed.push_back({static_cast<long long>(p), model.patches[p].surface});
    }
  }
  const Deviation_report measured =
      changed.empty() ? Deviation_report() : measure_deviation(g, changed, np.face_patch_map(face_patch));
  Deviation_report r;
  r.bbox_diagonal = before.bbox_diagonal;
  r.samples_per_quad = before.samples_per_quad;
  r.patches.resize(patches);
  for (std::size_t p = 0, next = 0; p < patches; ++p) {
    r.patches[p] = old_of[p] >= 0 ? before.patches[static_cast<std::size_t>(old_of[p])] : measured.patches[next++];
    r.patches[p].patch = static_cast<long long>(p);
  }
  double squares = 0;
  for (const Patch_deviation& d : r.patches) {
    r.max = std::max(r.max, d.max);
    r.samples += d.samples;
    squares += d.rms * d.rms * static_cast<double>(d.samples);
  }
  if (r.samples > 0) r.rms = std::sqrt(squares / static_cast<double>(r.samples));
  if (r.bbox_diagonal > 0) {
    r.max_relative = r.max / r.bbox_diagonal;
    r.rms_relative = r.rms / r.bbox_diagonal;
  }
  return r;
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
///   \cgalParamNBegin{smoothness, smooth_angle} the smoothness criterion of the paper's flat path
///     removal (default on, 25 degrees); the removals of this stage are judged by the fit instead \cgalParamNEnd
///   \cgalParamNBegin{...} the partition's, as given to `run_partition_stages()` \cgalParamNEnd
/// \cgalNamedParamsEnd
/// \returns the layout, its watertight model, deviation and continuity; `within_tolerance` is false
///   only when the paper's layout itself exceeds the tolerance (then the result is that layout);
///   its smooth joins are never worse than the paper's (top of this file).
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
  std::vector<int> labels, paper_labels;
  result.patches_before = mg.patch_labels(paper_labels);
  result.face_patch = paper_labels;
  const auto face_patch =
      boost::make_function_property_map<Face>([&result, fim](Face f) { return result.face_patch[get(fim, f)]; });
  // The joins of the paper's layout's exported fit are the reference of the joins check. Its model is
  // kept, to be handed back when the result is that layout.
  const Watertight_model paper_model = fit_watertight(g, face_patch, np);
  result.paper_joins = measure_continuity(paper_model, result.bbox_diagonal);
  // A smooth join of the result is worse when its largest normal jump exceeds both the paper's 99th
  // percentile and the largest jump of the paper's smooth joins along the same mesh edges: so no
  // join exceeds the paper's largest, and only joins the paper had as rough may be that rough.
  const auto edge_key = [](std::size_t a, std::size_t b) {
    return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
  };
  std::map<std::pair<std::size_t, std::size_t>, double> paper_jump_along;
  for (std::size_t c = 0; c < paper_model.chains.size(); ++c) {
    const Model_chain& chain = paper_model.chains[c];
    if (chain.feature || chain.on_border()) continue;
    for (std::size_t i = 1; i < chain.vertices.size(); ++i)
      paper_jump_along[edge_key(chain.vertices[i - 1], chain.vertices[i])] =
          result.paper_joins.max_normal_jump_by_chain[c];
  }
  const auto worse_join = [&](const Model_chain& chain, double jump) {
    if (chain.feature || chain.on_border() || !(jump > result.paper_joins.p99_normal_jump_smooth)) return false;
    for (std::size_t i = 1; i < chain.vertices.size(); ++i) {
      const auto along = paper_jump_along.find(edge_key(chain.vertices[i - 1], chain.vertices[i]));
      if (along != paper_jump_along.end() && jump <= along->second) return false;
    }
    return true;
  };
  constexpr int most_rounds = 8;  // then every face is frozen: the paper's layout
  internal::Patch_fit_judge judge(m, points, distance, k, result.tolerance, frozen);  // for every round
  for (int round = 1;; ++round) {
    if (round > 1) run_partition_stages(mg, np);
    if (frozen_count < face_count) {
      mg.patch_labels(labels);
      judge.start(labels);
      auto accept = [&](const auto& graph) {
        graph.patch_labels(labels);
        return judge.accept(labels);
      };
      // The judge of a removal is the fit: the kink test of the smoothness criterion does not apply
      // (its dihedral threshold is the paper's stand-in for the joins, which are measured here).
      const Removal_statistics removal = mg.remove_paths_if(
          accept, CGAL::Named_function_parameters<bool, qmp::internal_np::smoothness_t, NamedParameters>(false, np));
      result.removed = removal.removed;
      result.removal = removal;
      result.tried += removal.tried;
      result.refused_deviation = judge.refused_deviation();
      result.refused_frozen = judge.refused_frozen();
      result.patches_fitted = judge.patches_fitted();
    } else {
      result.removed = 0;
      result.removal = Removal_statistics();
    }
    ++result.rounds;
    const std::vector<int> previous_labels = std::move(result.face_patch);
    const Watertight_model previous_model = std::move(result.model);
    const Deviation_report previous_deviation = std::move(result.deviation);
    result.patches = mg.patch_labels(result.face_patch);
    if (result.face_patch == paper_labels) {
      result.model = paper_model;
      result.joins = result.paper_joins;
    } else {
      result.model = fit_watertight(g, face_patch, np);
      result.joins = measure_continuity(result.model, result.bbox_diagonal);
    }
    const auto deviation_np = parameters::samples_per_quad(k, parameters::exact_deviation(exact));
    result.deviation =
        round == 1 ? measure_deviation(g, result.model.patches, deviation_np.face_patch_map(face_patch))
                   : internal::deviation_of_changes(g, result.model, result.face_patch, face_patch, previous_model,
                                                    previous_labels, previous_deviation, deviation_np);
    result.within_tolerance = result.deviation.max <= result.tolerance;
    std::vector<std::size_t> worse;  // chains
    for (std::size_t c = 0; c < result.model.chains.size(); ++c)
      if (worse_join(result.model.chains[c], result.joins.max_normal_jump_by_chain[c])) worse.push_back(c);
    result.worse_joins += worse.size();
    if ((result.within_tolerance && worse.empty()) || frozen_count == face_count) break;
    // Freeze the faces of the surfaces beyond the tolerance and of the two surfaces of every worse
    // join; where they are frozen already, the faces of every patch sharing a vertex with them.
    std::vector<char> beyond(result.patches, 0), spread(result.patches, 0);
    for (const Patch_deviation& d : result.deviation.patches)
      if (d.max > result.tolerance) beyond[static_cast<std::size_t>(d.patch)] = 1;
    for (std::size_t c : worse) {
      const Model_chain& chain = result.model.chains[c];
      beyond[static_cast<std::size_t>(chain.left_patch)] = beyond[static_cast<std::size_t>(chain.right_patch)] = 1;
    }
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
