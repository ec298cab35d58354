/// \file partition_quad_mesh.h
/// \ingroup PkgQmpPipeline
/// One call: a quad mesh in, a face -> patch map out. The stages of each method are the table of
/// `stages_of()` (partition_types.h), which `run_partition_stages()` runs; the tool and the
/// benchmark run it too, and observe the stages through a visitor (the `visitor` named parameter,
/// as in CGAL's `corefine()`): a model of the concept `PartitionVisitor` (Partition_visitor.h),
/// which receives each stage's results as `Stage_results`.
#ifndef QMP_PARTITION_QUAD_MESH_H
#define QMP_PARTITION_QUAD_MESH_H

#include <qmp/Motorcycle_graph.h>
#include <qmp/Partition_visitor.h>
#include <qmp/parameters.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

namespace qmp {

/// \ingroup PkgQmpPipeline
/// The model of `Stage_results` that the pipeline hands its visitor: the results are read from
/// the graph `mg` when asked, the cost and the coverage with the run's named parameters `np`.
template <typename MotorcycleGraph, typename NamedParameters>
class Motorcycle_graph_results final : public Stage_results {
 public:
  Motorcycle_graph_results(const MotorcycleGraph& mg, const NamedParameters& np) : mg_(mg), np_(np) {}
  Partition_statistics statistics() const override { return mg_.statistics(); }
  double cost() const override { return mg_.cost(np_); }
  double path_cost(std::size_t i) const override { return mg_.path_cost(i, np_); }
  Feature_coverage feature_coverage() const override { return mg_.feature_coverage(np_); }
  std::vector<Indexed_path> paths() const override { return mg_.indexed_paths(); }
  const std::vector<Indexed_feature_curve>& feature_curves() const override { return mg_.feature_curve_records(); }
  const Flip_statistics& flip_statistics() const override { return mg_.last_flip_statistics(); }
  const Removal_statistics& removal_statistics() const override { return mg_.last_removal_statistics(); }

 private:
  const MotorcycleGraph& mg_;
  const NamedParameters& np_;
};

/// Runs the stages of a method (see the top of this file) on `mg`, from no paths: the paths of a
/// previous run are cleared first. Returns the counts of the partition.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{method} `Method`, default `Method::mcg` \cgalParamNEnd
///   \cgalParamNBegin{visitor} a model of `PartitionVisitor`, default `Default_partition_visitor` \cgalParamNEnd
///   \cgalParamNBegin{removal_variant} `bool`, default `false`: with flat path removal, also run it with the
///     other setting of `smoothness` on a copy of the partition after the flip stage, for the
///     visitor's `end_removal_variant()` (the paper reports both); the result is not changed \cgalParamNEnd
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

  const Method method = choose_parameter(get_parameter(np, internal_np::method), defaults::method);
  const bool cut =
      choose_parameter(get_parameter(np, internal_np::cut_non_disk_regions), defaults::cut_non_disk_regions);
  const bool removal = method == Method::fc &&
                       choose_parameter(get_parameter(np, internal_np::remove_flat_paths), defaults::remove_flat_paths);
  using Graph = Motorcycle_graph<FaceGraph, VertexPointMap, GeomTraits>;
  auto stage = [&](Partition_stage s, auto&& run) {
    visitor.start_stage(s);
    run();
    visitor.end_stage(s, Motorcycle_graph_results<Graph, NamedParameters>(mg, np));
  };
  // the removal with the other smoothness setting, on a copy: the run goes on from `mg` unchanged
  auto run_removal_variant = [&] {
    visitor.start_removal_variant();
    Graph copy(mg);
    using Variant_parameters = Named_parameters<bool, internal_np::smoothness_t, NamedParameters>;
    const bool smoothness = choose_parameter(get_parameter(np, internal_np::smoothness), defaults::smoothness);
    const Variant_parameters variant_np(!smoothness, np);
    copy.remove_flat_paths(variant_np);
    visitor.end_removal_variant(Motorcycle_graph_results<Graph, Variant_parameters>(copy, variant_np));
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
        if (removal && choose_parameter(get_parameter(np, internal_np::removal_variant), defaults::removal_variant))
          run_removal_variant();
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
///   \cgalParamNBegin{alpha} `double`, the weight of flat edges in the path cost F(W) = -C(W) + alpha D(W),
///     default 0.4 \cgalParamNEnd
///   \cgalParamNBegin{epsilon} `double` (radians), an edge with theta <= epsilon is flat, default 1.0 \cgalParamNEnd
///   \cgalParamNBegin{min_speed} `double`, the lower bound of the speed-control speed, default 0.01 \cgalParamNEnd
///   \cgalParamNBegin{speed_map} a readable edge property map of speeds (> 0) used instead of the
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
///     \cgalParamNEnd
///   \cgalParamNBegin{remove_flat_paths} `bool`, flat path removal after `Method::fc`, default `false` \cgalParamNEnd
///   \cgalParamNBegin{eta} `double`, removal removes paths with F(W) > eta, default 0 \cgalParamNEnd
///   \cgalParamNBegin{smoothness} `bool`, the boundary smoothness criterion of removal, default `true` \cgalParamNEnd
///   \cgalParamNBegin{smooth_angle} `double` in [0, pi] (radians), its angle P, default 25 degrees (0.436);
///     a value outside [0, pi] throws `std::invalid_argument` \cgalParamNEnd
///   \cgalParamNBegin{cut_non_disk_regions} `bool`, default `true`: cut the regions that the tracing
///     leaves as annuli, tori or pinched disks; with `false` such regions are returned as they are and
///     the partition may not be structured \cgalParamNEnd
///   \cgalParamNBegin{visitor} a model of `PartitionVisitor` (default `Default_partition_visitor`, which
///     does nothing), called around every stage with its results \cgalParamNEnd
///   \cgalParamNBegin{removal_variant} `bool`, default `false`: see `run_partition_stages()` \cgalParamNEnd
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
  visitor.end_stage(Partition_stage::validation,
                    Motorcycle_graph_results<Motorcycle_graph<FaceGraph, VPM, Traits>, NamedParameters>(mg, np));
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
