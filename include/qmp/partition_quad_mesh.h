// One call: a quad mesh in, a face -> patch map out.
#ifndef QMP_PARTITION_QUAD_MESH_H
#define QMP_PARTITION_QUAD_MESH_H

#include <qmp/Motorcycle_graph.h>
#include <qmp/parameters.h>

#include <CGAL/boost/graph/named_params_helper.h>

namespace qmp {

/// Partitions the quad mesh `g` into structured patches (m x n grids of quads, no extraordinary
/// vertex inside, T-junctions allowed) and writes the patch of each face into `face_patch`, as
/// `CGAL::Polygon_mesh_processing::connected_components()` does. Patches are numbered from 0 in
/// the order of their first face.
///
/// \tparam FacePatchMap a writable face property map with an integer value type
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{method} `qmp::Method::mcg` (default): the motorcycle graph; `Method::sc`: speed
///     control; `Method::pf`: speed control then path flipping \cgalParamNEnd
///   \cgalParamNBegin{alpha, epsilon} the path cost F(W) = -C(W) + alpha D(W), defaults 0.4 and 1.0 \cgalParamNEnd
///   \cgalParamNBegin{min_speed} the lower bound of the speed-control speed, default 0.01 \cgalParamNEnd
///   \cgalParamNBegin{speed_map} a readable edge property map of speeds (> 0) used instead of the
///     dihedral angle by `sc` and `pf` \cgalParamNEnd
///   \cgalParamNBegin{flip_search} `Flip_search::greedy` (default) or `Flip_search::random` \cgalParamNEnd
///   \cgalParamNBegin{random_seed} the seed of the random search, default 0 \cgalParamNEnd
///   \cgalParamNBegin{number_of_iterations} the most flips applied, default unbounded \cgalParamNEnd
///   \cgalParamNBegin{rho, tau, tagging} feature curve extraction for `Method::fc` (0.4, 15, true) \cgalParamNEnd
///   \cgalParamNBegin{remove_flat_paths} flat path removal after `Method::fc` (default false) \cgalParamNEnd
///   \cgalParamNBegin{eta, smoothness, smooth_angle} its parameters (0, true, 25 degrees) \cgalParamNEnd
///   \cgalParamNBegin{cut_non_disk_regions} `true` (default): cut the regions that the tracing leaves
///     as annuli, tori or pinched disks; with `false` such regions are returned as they are and the
///     partition may not be structured \cgalParamNEnd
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
  using VPM = typename CGAL::GetVertexPointMap<FaceGraph, NamedParameters>::const_type;
  using Traits = typename CGAL::GetGeomTraits<FaceGraph, NamedParameters>::type;

  const Method method = choose_parameter(get_parameter(np, internal_np::method), Method::mcg);
  const bool cut = choose_parameter(get_parameter(np, internal_np::cut_non_disk_regions), true);

  Motorcycle_graph<FaceGraph, VPM, Traits> mg(g, np);
  mg.add_extraordinary_seeds();
  if (method == Method::fc) {
    Feature_curve_options fc;
    fc.rho = choose_parameter(get_parameter(np, internal_np::rho), fc.rho);
    fc.tau = choose_parameter(get_parameter(np, internal_np::tau), fc.tau);
    fc.tagging = choose_parameter(get_parameter(np, internal_np::tagging), fc.tagging);
    mg.add_feature_curves(fc);
  }
  if (method == Method::mcg) {
    mg.trace();
  } else if constexpr (!CGAL::parameters::is_default_parameter<NamedParameters, internal_np::speed_map_t>::value) {
    mg.trace(speed_from_map(get_parameter(np, internal_np::speed_map)));
  } else {
    mg.trace(Dihedral_speed{choose_parameter(get_parameter(np, internal_np::min_speed), 0.01)});
  }
  if (cut) mg.cut_non_disk_regions();
  Path_cost_parameters cost;
  cost.alpha = choose_parameter(get_parameter(np, internal_np::alpha), cost.alpha);
  cost.epsilon = choose_parameter(get_parameter(np, internal_np::epsilon), cost.epsilon);
  if (method == Method::pf || method == Method::fc) {
    Flip_options options;
    options.cost = cost;
    options.search = choose_parameter(get_parameter(np, internal_np::flip_search), Flip_search::greedy);
    options.random_seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u);
    options.max_iterations = choose_parameter(get_parameter(np, CGAL::internal_np::number_of_iterations),
                                              options.max_iterations);
    mg.flip_paths(options);
  }
  if (method == Method::fc && choose_parameter(get_parameter(np, internal_np::remove_flat_paths), false)) {
    Removal_options removal;
    removal.cost = cost;
    removal.eta = choose_parameter(get_parameter(np, internal_np::eta), removal.eta);
    removal.smoothness = choose_parameter(get_parameter(np, internal_np::smoothness), removal.smoothness);
    removal.smooth_angle = choose_parameter(get_parameter(np, internal_np::smooth_angle), removal.smooth_angle);
    mg.remove_flat_paths(removal);
  }
  mg.output_partition(face_patch);
  if constexpr (!CGAL::parameters::is_default_parameter<NamedParameters, CGAL::internal_np::edge_is_constrained_t>::value) {
    mg.output_constrained_edges(get_parameter(np, CGAL::internal_np::edge_is_constrained));
  }
  return mg.statistics();
}

}  // namespace qmp

#endif  // QMP_PARTITION_QUAD_MESH_H
