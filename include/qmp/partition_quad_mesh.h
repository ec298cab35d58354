/// \file partition_quad_mesh.h
/// One call: a quad mesh in, a face -> patch map out. This header is the only place where a method
/// is a sequence of stages; the tool and the benchmark run it too, and observe the stages through a
/// visitor (the `visitor` named parameter, as in CGAL's `corefine()`).
///
/// | method | stages, in order |
/// |---|---|
/// | mcg | seeds, trace (constant speed), cut |
/// | sc | dihedral_angles, seeds, trace (speed control), cut |
/// | pf | dihedral_angles, seeds, trace (speed control), cut, flip |
/// | fc | dihedral_angles, seeds, feature_curves, trace (speed control), cut, flip, and removal with
/// `remove_flat_paths(true)` |
#ifndef QMP_PARTITION_QUAD_MESH_H
#define QMP_PARTITION_QUAD_MESH_H

#include <qmp/Motorcycle_graph.h>
#include <qmp/parameters.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

namespace qmp {

/// The stages of `partition_quad_mesh()`, as its visitor sees them.
enum class Partition_stage {
  validation,       ///< the input is validated and its connectivity copied (`Motorcycle_graph`'s constructor)
  dihedral_angles,  ///< theta of every edge (methods sc, pf, fc), and for fc the feature edges
  seeds,            ///< particles on the edges of extraordinary vertices
  feature_curves,   ///< feature curves extracted and added as paths (fc)
  trace,            ///< motorcycle tracing, constant speed (mcg) or speed control
  cut,              ///< cuts of the regions that are not grid disks
  flip,             ///< path flipping (pf, fc)
  removal           ///< flat path removal (fc with `remove_flat_paths(true)`)
};

inline const char* to_string(Partition_stage s) {
  switch (s) {
    case Partition_stage::validation:
      return "validation";
    case Partition_stage::dihedral_angles:
      return "dihedral_angles";
    case Partition_stage::seeds:
      return "seeds";
    case Partition_stage::feature_curves:
      return "feature_curves";
    case Partition_stage::trace:
      return "trace";
    case Partition_stage::cut:
      return "cut";
    case Partition_stage::flip:
      return "flip";
    case Partition_stage::removal:
      return "removal";
  }
  return "?";
}

inline const char* to_string(Method m) {
  switch (m) {
    case Method::mcg:
      return "mcg";
    case Method::sc:
      return "sc";
    case Method::pf:
      return "pf";
    case Method::fc:
      return "fc";
  }
  return "?";
}

/// The visitor that `partition_quad_mesh()` uses by default: it does nothing. A visitor of one's
/// own provides the same three functions (deriving from this one gives the defaults); pass it by
/// `std::ref` to keep what it records: `qmp::parameters::visitor(std::ref(my_visitor))`.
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

namespace internal {

template <typename Visitor>
struct Flip_forwarder {
  Visitor* visitor;
  void operator()(const Flip_step& step) const { visitor->flip_applied(step); }
};

}  // namespace internal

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
  if (method != Method::mcg)
    stage(Partition_stage::dihedral_angles, [&] {
      // fc decides its feature edges on the same face normals as the angles, in one pass
      if (method == Method::fc) mg.feature_edges(internal::Feature_curve_parameters::from(np).rho);
      mg.dihedral_angles();
    });
  stage(Partition_stage::seeds, [&] { mg.add_extraordinary_seeds(); });
  if (method == Method::fc) stage(Partition_stage::feature_curves, [&] { mg.add_feature_curves(np); });
  stage(Partition_stage::trace, [&] {
    if (method == Method::mcg) {
      mg.trace();
    } else if constexpr (!CGAL::parameters::is_default_parameter<NamedParameters, internal_np::speed_map_t>::value) {
      mg.trace(speed_from_map(get_parameter(np, internal_np::speed_map)));
    } else {
      mg.trace(Dihedral_speed{choose_parameter(get_parameter(np, internal_np::min_speed), 0.01)});
    }
  });
  if (cut) stage(Partition_stage::cut, [&] { mg.cut_non_disk_regions(); });
  if (method == Method::pf || method == Method::fc) {
    using Forwarder = internal::Flip_forwarder<std::remove_reference_t<Visitor>>;
    stage(Partition_stage::flip, [&] { mg.flip_paths(np, Forwarder{&visitor}); });
  }
  if (removal) stage(Partition_stage::removal, [&] { mg.remove_flat_paths(np); });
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
