/// \file fit_watertight.h
/// \ingroup PkgQmpBspline
/// Watertight fitting: one bicubic B-spline surface per patch such that neighbouring surfaces share
/// their boundary curves exactly, T-junctions included, interpolating every mesh vertex, with
/// tangent-plane continuity at the boundary vertices of smooth boundaries; and the measure of the
/// gaps and normal jumps across boundaries. Beyond section 5 of Gunpinar et al., Feature-aware
/// partitions from motorcycle graph (CAD 2014), which fits each patch alone (fit_patches.h): those
/// surfaces meet only at the grid points (doc/bspline.md has the derivation and the figures).
///
/// Construction.
///  1. The layout (qmp/partition_layout.h): boundary chains between junctions (patch corners).
///  2. One tangent per chain end: a central difference where the chain continues straight through
///     the junction (the other edge of a regular vertex, valence 4 inside or 3 on the border, is a
///     boundary edge too), so that the chains of one patch side meet with C1 continuity; a one-sided
///     difference otherwise. At a junction inside the mesh where only smooth chains meet, all its
///     chain tangents are projected into one plane (normal to the straight line's tangents, else the
///     vertex normal), so that every patch there has the same tangent plane.
///  3. One curve per chain: the complete cubic spline through its vertices with those end tangents
///     (Bspline_surface.h).
///  4. Per patch, the knots along u are the grid parameters with triple knots at the junctions of
///     its bottom and top sides, along v those of its left and right sides. Rows of the grid are
///     interpolated along u (two-stage tensor-product interpolation, as the paper's): the bottom and
///     top rows with the sides' own conditions (breaks at their junctions, the chain tangents), so
///     that they are the chain curves; inner rows with cross-boundary tangents of the left and right
///     sides as end conditions. Then the columns of those control points along v, with the left and
///     right sides' conditions for the first and last columns (so that they are the chain curves)
///     and, for inner columns, the control points of the interpolated cross-boundary tangents of
///     the bottom and top sides. Result: S(i, j) = P(i, j) at every grid point, the boundary over
///     each chain is that chain's curve (the same data and the same linear solve on both sides, so
///     the same curve up to rounding), and the cross-boundary derivative at every side grid vertex
///     is the prescribed one.
///  5. Cross-boundary tangents: a one-sided difference of the grid, projected, on smooth chains,
///     into the plane normal to n - (n.t)t (n the mesh's vertex normal, t the chain's tangent):
///     both patches then have the tangent plane of that normal at every boundary vertex (G1 at the
///     vertices exactly, between them approximately, measured by `measure_continuity()`). On
///     feature chains and the border nothing is projected: a feature stays sharp.
///  6. No folds (issue 12). The surface's normal S_u x S_v along a side is that of the side's
///     tangent and the interpolated cross tangent; where a mesh quad is sheared (its cross edge
///     nearly along the side, 175 degrees between the grid edges on part_qf) or degenerate, the
///     one-sided difference of step 5 is nearly parallel to the side or tiny, and the interpolant
///     between two vertices turns over: a 150-180 degree normal jump within one boundary edge,
///     while the jump at the vertices is zero. So every cross tangent is limited (`limit_shear()`):
///     at least 30 degrees from the side (its curve's tangent there, which a turned end tangent may
///     bend away from the chord: limited against the chord, a tangent could end up on the wrong side
///     of the curve, a 180-degree jump at the vertex itself), on the patch's side of it (oriented by the prescribed
///     plane, else by the normal of the patch's quads at the vertex), and a component across the
///     side of at least a quarter of the side's mean grid spacing; in the prescribed plane it stays
///     there, so G1 at the vertices is kept, and a tangent that satisfies this is left alone. The
///     same fold comes from a patch corner whose corner quad is reflex or flat (a T-junction on a
///     valence 3 vertex): its two side tangents, the chains' one-sided differences, then turn the
///     wrong way. At such a junction the chain end tangents are turned about the normal so that
///     every corner there turns by 30 to 150 degrees (one common shift of the corner angles between
///     the tangents that stay: feature and border chains; a patch whose side runs through a
///     T-junction may bend there by up to 15 degrees), unless a tangent would turn by over 90
///     degrees (its curve would hook within its end edge). A corner already inverted (its turn over
///     180 degrees where the turns around the junction add up to more than one turn) is counted as
///     the negative turn it is, so that the bounds turn it back; and between two fixed ends (a
///     feature curve through the junction) the corners turn in the plane of their own corner quads,
///     not in the junction's mean plane, which lies between the two sides of the feature and left
///     such corners inverted. Where even that would turn a tangent by over 90 degrees, the corners
///     may get thinner (down to 5 degrees). The chain curves are built after that, so both patches
///     of a chain still share its curve.
///  7. No folds within a cell of a side (`unfold_sides()`). The normal along a side depends only on
///     the chain's curve (S_u, for a bottom side) and on the cross derivative there (S_v, the spline
///     through the side's cross tangents, with the adjacent chains' tangents at its ends): no inner
///     control point enters it. Where the corner quad is flat (its angle at the side's second vertex
///     near 180 degrees: 13, 179, 25, 144 on spool_qf), the side's first edge runs a few degrees
///     from the adjacent side, S_v stays near that side over the edge, and the curve's component
///     across it, at least 30 degrees' worth at both ends (step 6), must average the chord's few
///     degrees: it changes sign inside the edge, and the surface folds there. Such a cell gets five
///     knots, and five across in the cell next to the side (the surface does not change; the change
///     below then stays in a strip a sixth of a quad wide, and so does the deviation), and the poles of the cross row
///     that belong to the basis functions living in that cell alone are set by least squares so that S_v follows the
///     curve: the interpolation, in the frame that turns with the curve, of its values at the cell's two vertices.
///     Those basis functions vanish at the grid parameters, and the side rows and the columns next to the other sides
///     are not touched: the grid points, the chain curves, the cross tangents at every vertex (G1 there) and the
///     adjacent sides' cross derivatives stay. Left: folds at a junction itself (a corner whose chains leave in nearly
///     the same direction, or between feature chains a few degrees apart) and at the mesh's own inverted quads, which
///     any interpolant folds over (recorded in benchmark/README.md).
///
/// Each step is a function of its own, in the header named after it (qmp/bspline/internal/):
/// watertight_frame.h (step 1, the per-vertex data and the model's topology), chain_tangents.h
/// (step 2), corner_frames.h (step 6 at the corners), chain_curves.h (step 3 and the tangent
/// planes of step 5), patch_surfaces.h (steps 4 and 5, with the shear limit of step 6) and
/// unfold_sides.h (step 7); `fit_watertight()` runs them in order.
#ifndef QMP_BSPLINE_FIT_WATERTIGHT_H
#define QMP_BSPLINE_FIT_WATERTIGHT_H

#include <qmp/bspline/Bspline_surface.h>
#include <qmp/bspline/Watertight_model.h>
#include <qmp/bspline/internal/chain_curves.h>
#include <qmp/bspline/internal/chain_tangents.h>
#include <qmp/bspline/internal/corner_frames.h>
#include <qmp/bspline/internal/patch_surfaces.h>
#include <qmp/bspline/internal/watertight_frame.h>
#include <qmp/bspline/parameters.h>
#include <qmp/partition_layout.h>
#include <boost/math/constants/constants.hpp>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace qmp {
namespace bspline {

/// Fits the watertight model of the structured partition `face_patch` of the quad mesh `g`
/// (construction above).
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map} the points of `g` \cgalParamNEnd
///   \cgalParamNBegin{feature_angle} a chain whose dihedral angle exceeds this (radians) on most of
///     its edges is a feature curve: left sharp (default 0.4) \cgalParamNEnd
/// \cgalNamedParamsEnd
/// \throws Partition_failure if a patch is not an m x n grid of quads.
template <typename FaceGraph, typename FacePatchMap,
          typename NamedParameters = qmp::parameters::Default_named_parameters>
Watertight_model fit_watertight(const FaceGraph& g, FacePatchMap face_patch,
                                const NamedParameters& np = qmp::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using GT = boost::graph_traits<FaceGraph>;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  const double feature_angle =
      choose_parameter(get_parameter(np, qmp::internal_np::feature_angle), defaults::feature_angle);
  const auto vim = CGAL::get_initialized_vertex_index_map(g);

  // 1. The layout, the per-vertex data and the model's topology.
  const Partition_layout<FaceGraph> layout = compute_partition_layout(g, face_patch);
  internal::Watertight_frame frame;
  Watertight_model model = internal::model_topology(g, layout, vpm, feature_angle, frame);
  std::vector<typename GT::vertex_descriptor> vertex_of(num_vertices(g));
  for (auto v : vertices(g)) vertex_of[get(vim, v)] = v;

  // 2. The chain end tangents, one tangent plane at each smooth inner junction.
  internal::Chain_tangents tangents = internal::chain_end_tangents(g, vim, model, frame.points, vertex_of);
  internal::junction_tangent_planes(model, frame, tangents);
  // 6. Proper patch corners, before the curves are built from the tangents.
  internal::Corner_frames<FaceGraph, decltype(vim)>(g, vim, layout, model, frame, vertex_of, tangents).run();
  // 3. The chain curves; 5. the tangent planes along smooth chains, where they fold no patch.
  internal::fit_chain_curves(model, tangents, frame);
  internal::drop_folding_planes(layout, vim, frame);
  internal::record_tangent_planes(model, frame);
  // 4. The surfaces (with 5 and 6 along their sides, and 7).
  for (std::size_t pi = 0; pi < model.patches.size(); ++pi)
    internal::Patch_surface_fit<FaceGraph, decltype(vim)>(model.patches[pi], layout.grids[pi], vim, model, tangents,
                                                          frame)
        .run();
  return model;
}

/// The topology of the watertight model (chains with feature flags, patch sides) without curves
/// or surfaces: what `measure_continuity()` needs to measure other surfaces, e.g. those of
/// `fit_patches()`, on the same partition. Named parameters as `fit_watertight()`.
template <typename FaceGraph, typename FacePatchMap,
          typename NamedParameters = qmp::parameters::Default_named_parameters>
Watertight_model model_topology(const FaceGraph& g, FacePatchMap face_patch,
                                const NamedParameters& np = qmp::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  const double feature_angle =
      choose_parameter(get_parameter(np, qmp::internal_np::feature_angle), defaults::feature_angle);
  internal::Watertight_frame frame;
  return internal::model_topology(g, compute_partition_layout(g, face_patch), vpm, feature_angle, frame);
}

/// Gaps and normal jumps across the patch boundaries.
struct Continuity_report {
  double bbox_diagonal = 0;
  double max_gap = 0, max_gap_relative = 0;  ///< between the two surfaces along each inner chain
  double max_curve_gap = 0;                  ///< between the chain curves and the surfaces (absolute)
  /// Angles between the two surfaces' normals (degrees), on chains that are smooth in the mesh and
  /// on feature chains. On smooth chains: the max over all samples; over the samples away from
  /// junctions where the mesh is not smooth (the end edges of a chain that ends on a feature curve
  /// or the border are left out: there the surfaces' tangent planes follow the feature); and at
  /// the vertices with a prescribed tangent plane (`Model_chain::tangent_plane`; for surfaces
  /// without that information, at every vertex).
  double max_normal_jump_smooth = 0, mean_normal_jump_smooth = 0, max_normal_jump_smooth_interior = 0,
         max_normal_jump_smooth_at_vertices = 0;
  /// The distribution of the smooth-chain samples: the 99th percentile (degrees) and the share of
  /// samples under 0.1 degree (what a reflection-line check sees as tangent-continuous).
  double p99_normal_jump_smooth = 0, share_smooth_under_tenth_degree = 0;
  double max_normal_jump_feature = 0, mean_normal_jump_feature = 0;
  /// Where the largest smooth-chain jump is: the chain (index into `model.chains`) and parameter.
  std::size_t worst_smooth_chain = 0;
  double worst_smooth_parameter = 0;
  /// By chain (index into `model.chains`): the largest normal jump on it (degrees; feature chains
  /// too, 0 on the border), to find the joins above a bound (the tolerance layout's check).
  std::vector<double> max_normal_jump_by_chain;
  std::size_t smooth_chains = 0, feature_chains = 0, border_chains = 0;
  std::size_t samples = 0;
  int samples_per_edge = 0;
};

/// Measures `model`'s surfaces, or with `surface_of` (patch index -> a surface with `evaluate(u, v,
/// order)`, e.g. of `fit_patches()`) other surfaces on `model`'s topology, at `samples_per_edge`
/// samples per boundary edge. `bbox_diagonal` only scales `max_gap_relative`.
template <typename SurfaceOf>
Continuity_report measure_continuity(const Watertight_model& model, SurfaceOf surface_of, double bbox_diagonal,
                                     int samples_per_edge = defaults::samples_per_edge) {
  if (samples_per_edge < 1)
    throw std::invalid_argument("qmp::bspline::measure_continuity: samples_per_edge must be at least 1");
  struct Occurrence {
    std::size_t patch;
    int side;
    Model_side_piece piece;
  };
  std::vector<std::vector<Occurrence>> where(model.chains.size());
  for (std::size_t p = 0; p < model.patches.size(); ++p)
    for (int s = 0; s < 4; ++s)
      for (const Model_side_piece& piece : model.patches[p].sides[s]) where[piece.chain].push_back({p, s, piece});
  Continuity_report r;
  r.bbox_diagonal = bbox_diagonal;
  r.samples_per_edge = samples_per_edge;
  const double degrees = 180 / boost::math::constants::pi<double>();
  double sum_smooth = 0, sum_feature = 0;
  std::size_t count_smooth = 0, count_feature = 0;
  std::vector<double> smooth_angles;
  r.max_normal_jump_by_chain.assign(model.chains.size(), 0.0);
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    const Model_chain& mc = model.chains[c];
    const double edges = static_cast<double>(mc.vertices.size() - 1);
    const bool has_curve = !mc.curve.poles().empty();
    if (mc.on_border())
      ++r.border_chains;
    else if (mc.feature)
      ++r.feature_chains;
    else
      ++r.smooth_chains;
    const int count = samples_per_edge * static_cast<int>(edges);
    for (int k = 0; k <= count; ++k) {
      const double t = static_cast<double>(k) / samples_per_edge;
      Point_3 point[2], normal[2];
      std::size_t found = 0;
      for (const Occurrence& o : where[c]) {
        const auto& s = surface_of(o.patch);
        const double along = o.piece.reversed ? o.piece.first + edges - t : o.piece.first + t;
        const double u = o.side == 0 || o.side == 2 ? along : o.side == 1 ? s.spans_u() : 0.0;
        const double v = o.side == 1 || o.side == 3 ? along : o.side == 2 ? s.spans_v() : 0.0;
        const auto d = s.evaluate(u, v, 1);
        if (has_curve) r.max_curve_gap = std::max(r.max_curve_gap, (d.point - mc.curve.evaluate(t)).norm());
        if (found < 2) {
          point[found] = d.point;
          normal[found] = d.du.cross(d.dv);
        }
        ++found;
      }
      if (found != 2) continue;
      ++r.samples;
      r.max_gap = std::max(r.max_gap, (point[0] - point[1]).norm());
      const double n0 = normal[0].norm(), n1 = normal[1].norm();
      if (!(n0 > 0 && n1 > 0)) continue;  // a degenerate corner
      const double angle = std::atan2(normal[0].cross(normal[1]).norm(), normal[0].dot(normal[1])) * degrees;
      r.max_normal_jump_by_chain[c] = std::max(r.max_normal_jump_by_chain[c], angle);
      if (mc.feature) {
        r.max_normal_jump_feature = std::max(r.max_normal_jump_feature, angle);
        sum_feature += angle;
        ++count_feature;
      } else {
        if (angle > r.max_normal_jump_smooth) {
          r.max_normal_jump_smooth = angle;
          r.worst_smooth_chain = c;
          r.worst_smooth_parameter = t;
        }
        const std::size_t last = mc.vertices.size() - 1;
        const bool planes = mc.tangent_plane.size() == mc.vertices.size();
        if (k % samples_per_edge == 0 && (!planes || mc.tangent_plane[k / samples_per_edge]))
          r.max_normal_jump_smooth_at_vertices = std::max(r.max_normal_jump_smooth_at_vertices, angle);
        const bool near_corner =
            planes && ((t < 1 && !mc.tangent_plane[0]) || (t > last - 1 && !mc.tangent_plane[last]));
        if (!near_corner) r.max_normal_jump_smooth_interior = std::max(r.max_normal_jump_smooth_interior, angle);
        sum_smooth += angle;
        ++count_smooth;
        smooth_angles.push_back(angle);
      }
    }
  }
  if (count_smooth > 0) {
    r.mean_normal_jump_smooth = sum_smooth / count_smooth;
    const auto p99 = smooth_angles.begin() + static_cast<std::ptrdiff_t>(0.99 * (smooth_angles.size() - 1));
    std::nth_element(smooth_angles.begin(), p99, smooth_angles.end());
    r.p99_normal_jump_smooth = *p99;
    const auto under = std::count_if(smooth_angles.begin(), smooth_angles.end(), [](double a) { return a < 0.1; });
    r.share_smooth_under_tenth_degree = static_cast<double>(under) / smooth_angles.size();
  }
  if (count_feature > 0) r.mean_normal_jump_feature = sum_feature / count_feature;
  if (bbox_diagonal > 0) r.max_gap_relative = r.max_gap / bbox_diagonal;
  return r;
}

/// The continuity of the watertight model's own surfaces.
inline Continuity_report measure_continuity(const Watertight_model& model, double bbox_diagonal,
                                            int samples_per_edge = defaults::samples_per_edge) {
  return measure_continuity(
      model, [&model](std::size_t p) -> const Bspline_surface& { return model.patches[p].surface; }, bbox_diagonal,
      samples_per_edge);
}

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_FIT_WATERTIGHT_H
