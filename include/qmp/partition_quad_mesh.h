/// \file partition_quad_mesh.h
/// \ingroup PkgQmpPipeline
/// One call: a quad mesh in, a face -> patch map out. The stages of each method are the table of
/// `stages_of()` (partition_types.h), which `run_partition_stages()` runs; the tool and the
/// benchmark run it too, and observe the stages through a visitor (the `visitor` named parameter,
/// as in CGAL's `corefine()`): a model of the concept `PartitionVisitor` below.
#ifndef QMP_PARTITION_QUAD_MESH_H
#define QMP_PARTITION_QUAD_MESH_H

#include <qmp/Motorcycle_graph.h>
#include <qmp/parameters.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

namespace qmp {

/// \ingroup PkgQmpPipeline
/// The visitor that `partition_quad_mesh()` uses by default: it does nothing. It is the model of
/// the concept `PartitionVisitor`, which any `visitor` named parameter models, as CGAL's
/// `Polygon_mesh_processing::Corefinement::Default_visitor` is of its corefinement visitor:
///  - `start_stage(Partition_stage s)`, before stage `s`;
///  - `end_stage(Partition_stage s, const G& mg)`, after it, with `mg` the `Motorcycle_graph` in its
///    state after the stage. The stage's results are read from it in public types:
///    `mg.statistics()`, `mg.cost(np)`, `mg.feature_coverage(np)`, `mg.indexed_paths()`,
///    `mg.patch_labels(labels)`, `mg.feature_curve_records()`, `mg.last_flip_statistics()`,
///    `mg.last_removal_statistics()`; a visitor changes nothing (it sees a const graph);
///  - `flip_applied(const Flip_step& step)`, after each applied PF operation of the flip stage.
///
/// The calls come in the order of the stages (`stages_of()`), `start_stage()` and `end_stage()`
/// paired, the validation first for `partition_quad_mesh()`. A visitor of one's own provides the
/// three functions (deriving from this one gives the defaults); pass it by `std::ref` to keep what
/// it records: `qmp::parameters::visitor(std::ref(my_visitor))`. `Partition_recorder` is one.
struct Default_partition_visitor {
  /// Called before stage `s`.
  void start_stage(Partition_stage /*s*/) {}
  /// Called after stage `s`, with the staged algorithm in its state after it (paths, statistics,
  /// cost, feature coverage can be read from `mg`).
  template <typename MotorcycleGraph>
  void end_stage(Partition_stage /*s*/, const MotorcycleGraph& /*mg*/) {}
  /// Called after each applied PF operation of the flip stage.
  void flip_applied(const Flip_step& /*step*/) {}
};

/// Runs the stages of a method (see the top of this file) on `mg`, from no paths: the paths of a
/// previous run are cleared first. Returns the counts of the partition.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{method} `Method`, default `Method::mcg` \cgalParamNEnd
///   \cgalParamNBegin{visitor} a visitor with the functions of `Default_partition_visitor` \cgalParamNEnd
///   \cgalParamNBegin{...} the parameters of each stage: see `partition_quad_mesh()` \cgalParamNEnd
/// \cgalNamedParamsEnd
template <typename FaceGraph, typename VertexPointMap, typename GeomTraits,
          typename NamedParameters = parameters::Default_named_parameters>
Partition_statistics run_partition_stages(Motorcycle_graph<FaceGraph, VertexPointMap, GeomTraits>& mg,
                                          const NamedParameters& np = parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using CGAL::parameters::get_parameter_reference;
  using Visitor = typename CGAL::internal_np::Lookup_named_param_def<CGAL::internal_np::visitor_t, NamedParameters,
                                                                     Default_partition_visitor>::reference;
  Default_partition_visitor default_visitor;
  Visitor visitor = choose_parameter(get_parameter_reference(np, CGAL::internal_np::visitor), default_visitor);

  const Method method = choose_parameter(get_parameter(np, internal_np::method), Method::mcg);
  const bool cut = choose_parameter(get_parameter(np, internal_np::cut_non_disk_regions), true);
  const bool removal =
      method == Method::fc && choose_parameter(get_parameter(np, internal_np::remove_flat_paths), false);
  auto stage = [&](Partition_stage s, auto&& run) {
    visitor.start_stage(s);
    run();
    visitor.end_stage(s, static_cast<const Motorcycle_graph<FaceGraph, VertexPointMap, GeomTraits>&>(mg));
  };

  mg.clear_paths();
  for (const Partition_stage s : stages_of(method)) {
    switch (s) {
      case Partition_stage::dihedral_angles:
        stage(s, [&] {
          // fc decides its feature edges on the same face normals as the angles, in one pass
          if (method == Method::fc) mg.feature_edges(internal::Feature_curve_parameters::from(np).rho);
          mg.dihedral_angles();
        });
        break;
      case Partition_stage::seeds:
        stage(s, [&] { mg.add_extraordinary_seeds(); });
        break;
      case Partition_stage::feature_curves:
        stage(s, [&] { mg.add_feature_curves(np); });
        break;
      case Partition_stage::trace:
        stage(s, [&] {
          if (method == Method::mcg) {
            mg.trace();
          } else if constexpr (!CGAL::parameters::is_default_parameter<NamedParameters,
                                                                       internal_np::speed_map_t>::value) {
            mg.trace(speed_from_map(get_parameter(np, internal_np::speed_map)));
          } else {
            mg.trace(Dihedral_speed{choose_parameter(get_parameter(np, internal_np::min_speed), defaults::min_speed)});
          }
        });
        break;
      case Partition_stage::cut:
        if (cut) stage(s, [&] { mg.cut_non_disk_regions(); });
        break;
      case Partition_stage::flip:
        stage(s, [&] { mg.flip_paths(np, [&visitor](const Flip_step& step) { visitor.flip_applied(step); }); });
        break;
      case Partition_stage::removal:
        if (removal) stage(s, [&] { mg.remove_flat_paths(np); });
        break;
      case Partition_stage::validation:
        break;  // partition_quad_mesh()'s, before the graph exists
    }
  }
  return mg.statistics();
}

/// Partitions the quad mesh `g` into structured patches (m x n grids of quads, no extraordinary
/// vertex inside, T-junctions allowed) and writes the patch of each face into `face_patch`, as
/// `CGAL::Polygon_mesh_processing::connected_components()` does. Patches are numbered from 0 in
/// the order of their first face.
///
/// \tparam FacePatchMap a writable face property map with an integer value type
///
/// Angles are in radians everywhere.
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{method} `Method::mcg` (default): the canonical motorcycle graph; `Method::sc`:
///     speed control; `Method::pf`: speed control then path flipping; `Method::fc`: the paper's
///     feature-aware method (feature curves, speed control, path flipping), with flat path removal
///     when `remove_flat_paths(true)` \cgalParamNEnd
///   \cgalParamNBegin{alpha} `double`, the weight of flat edges in the path cost F(W) = -C(W) + alpha D(W), default 0.4
///   \cgalParamNEnd \cgalParamNBegin{epsilon} `double` (radians), an edge with theta <= epsilon is flat, default 1.0
///   \cgalParamNEnd \cgalParamNBegin{min_speed} `double`, the lower bound of the speed-control speed, default 0.01
///   \cgalParamNEnd \cgalParamNBegin{speed_map} a readable edge property map of speeds (> 0) used instead of the
///     dihedral angle by `sc`, `pf` and `fc` \cgalParamNEnd
///   \cgalParamNBegin{flip_search} `Flip_search::greedy` (default) or `Flip_search::random` \cgalParamNEnd
///   \cgalParamNBegin{random_seed} `unsigned`, the seed of the random search, default 0 \cgalParamNEnd
///   \cgalParamNBegin{number_of_iterations} `std::size_t`, the most flips applied, default unbounded \cgalParamNEnd
///   \cgalParamNBegin{rho} `double` (radians), feature edges have theta > rho, default 0.4 \cgalParamNEnd
///   \cgalParamNBegin{feature_length} `double` in [0, 1], feature curves shorter than this fraction of the
///     bounding-box diagonal are discarded, default 0.1 \cgalParamNEnd
///   \cgalParamNBegin{tagging_distance} `double` in [0, 1], tagging looks this fraction of the diagonal
///     beside a feature curve, default 0.02 \cgalParamNEnd
///   \cgalParamNBegin{tau} `std::size_t`, the paper's reading instead, in edges: feature curves of fewer
///     edges are discarded, tagging looks one quad beside a curve (feature_curves.h) \cgalParamNEnd
///   \cgalParamNBegin{count_edges} `bool`, which reading applies, default `true` if `tau` is given \cgalParamNEnd
///   \cgalParamNBegin{tagging} `bool`, drop the sharp edges alongside a kept feature curve, default `true`
///   \cgalParamNEnd \cgalParamNBegin{remove_flat_paths} `bool`, flat path removal after `Method::fc`, default `false`
///   \cgalParamNEnd \cgalParamNBegin{eta} `double`, removal removes paths with F(W) > eta, default 0 \cgalParamNEnd
///   \cgalParamNBegin{smoothness} `bool`, the boundary smoothness criterion of removal, default `true` \cgalParamNEnd
///   \cgalParamNBegin{smooth_angle} `double` in [0, pi] (radians), its angle P, default 25 degrees (0.436);
///     a value outside [0, pi] throws `std::invalid_argument` \cgalParamNEnd
///   \cgalParamNBegin{cut_non_disk_regions} `bool`, default `true`: cut the regions that the tracing
///     leaves as annuli, tori or pinched disks; with `false` such regions are returned as they are and
///     the partition may not be structured \cgalParamNEnd
///   \cgalParamNBegin{visitor} a visitor with the functions of `Default_partition_visitor`, called
///     around every stage \cgalParamNEnd
///   \cgalParamNBegin{edge_is_constrained_map} a writable edge property map with value type `bool`,
///     set to `true` on the edges of the paths (the patch boundaries inside the mesh) \cgalParamNEnd
///   \cgalParamNBegin{vertex_point_map} the points of `g` (default: `get(CGAL::vertex_point, g)`) \cgalParamNEnd
///   \cgalParamNBegin{geom_traits} a model of `Kernel` (default: the kernel of the point type) \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the counts of the partition (patches, T-junctions, ...).
/// \throws Invalid_mesh_error if `g` is not a valid quad mesh (see `validate_quad_mesh()`).
template <typename FaceGraph, typename FacePatchMap, typename NamedParameters = parameters::Default_named_parameters>
Partition_statistics partition_quad_mesh(const FaceGraph& g, FacePatchMap face_patch,
                                         const NamedParameters& np = parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using CGAL::parameters::get_parameter_reference;
  using VPM = typename CGAL::GetVertexPointMap<FaceGraph, NamedParameters>::const_type;
  using Traits = typename CGAL::GetGeomTraits<FaceGraph, NamedParameters>::type;
  using Visitor = typename CGAL::internal_np::Lookup_named_param_def<CGAL::internal_np::visitor_t, NamedParameters,
                                                                     Default_partition_visitor>::reference;
  Default_partition_visitor default_visitor;
  Visitor visitor = choose_parameter(get_parameter_reference(np, CGAL::internal_np::visitor), default_visitor);

  visitor.start_stage(Partition_stage::validation);
  Motorcycle_graph<FaceGraph, VPM, Traits> mg(g, np);
  visitor.end_stage(Partition_stage::validation, static_cast<const Motorcycle_graph<FaceGraph, VPM, Traits>&>(mg));
  const Partition_statistics statistics = run_partition_stages(mg, np);
  mg.output_partition(face_patch);
  if constexpr (!CGAL::parameters::is_default_parameter<NamedParameters,
                                                        CGAL::internal_np::edge_is_constrained_t>::value) {
    mg.output_constrained_edges(get_parameter(np, CGAL::internal_np::edge_is_constrained));
  }
  return statistics;
}

}  // namespace qmp

#endif  // QMP_PARTITION_QUAD_MESH_H
