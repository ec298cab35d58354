/// \file parameters.h
/// \ingroup PkgQmpTypes
/// Named parameters of qmp.
///
/// CGAL's list of named parameters is closed, so qmp declares its own tags and a parameter pack
/// type, `qmp::Named_parameters`, derived from `CGAL::Named_function_parameters`. The pack offers
/// qmp's parameters and every CGAL parameter as member functions, so chains mix both freely:
///
/// \code
/// qmp::parameters::method(qmp::Method::mcg).geom_traits(k).face_index_map(fim)
/// \endcode
///
/// Any function of qmp also accepts a plain CGAL pack (`CGAL::parameters::geom_traits(k)`); CGAL's
/// own `get_parameter` / `choose_parameter` read both.
#ifndef QMP_PARAMETERS_H
#define QMP_PARAMETERS_H

#include <qmp/partition_types.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

namespace qmp {

namespace internal_np {
enum method_t { method };
enum cut_non_disk_regions_t { cut_non_disk_regions };
enum alpha_t { alpha };
enum epsilon_t { epsilon };
enum min_speed_t { min_speed };
enum speed_map_t { speed_map };
enum flip_search_t { flip_search };
enum rho_t { rho };
enum tau_t { tau };
enum feature_length_t { feature_length };
enum tagging_distance_t { tagging_distance };
enum count_edges_t { count_edges };
enum tagging_t { tagging };
enum remove_flat_paths_t { remove_flat_paths };
enum eta_t { eta };
enum smoothness_t { smoothness };
enum smooth_angle_t { smooth_angle };
enum removal_variant_t { removal_variant };
enum validate_input_t { validate_input };
}  // namespace internal_np

/// A pack of named parameters; see the comment at the top of this file.
template <typename T, typename Tag, typename Base = CGAL::internal_np::No_property>
struct Named_parameters : CGAL::Named_function_parameters<T, Tag, Base> {
  using Cgal_pack = CGAL::Named_function_parameters<T, Tag, Base>;

  Named_parameters() : Cgal_pack() {}
  explicit Named_parameters(const T& v) : Cgal_pack(v) {}
  Named_parameters(const T& v, const Base& b) : Cgal_pack(v, b) {}

#define QMP_ADD_NAMED_PARAMETER(TAG, NAME)                            \
  template <typename K>                                               \
  Named_parameters<K, TAG, Named_parameters> NAME(const K& k) const { \
    return Named_parameters<K, TAG, Named_parameters>(k, *this);      \
  }
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::method_t, method)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::cut_non_disk_regions_t, cut_non_disk_regions)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::alpha_t, alpha)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::epsilon_t, epsilon)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::min_speed_t, min_speed)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::speed_map_t, speed_map)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::flip_search_t, flip_search)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::rho_t, rho)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::tau_t, tau)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::feature_length_t, feature_length)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::tagging_distance_t, tagging_distance)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::count_edges_t, count_edges)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::tagging_t, tagging)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::remove_flat_paths_t, remove_flat_paths)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::eta_t, eta)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::smoothness_t, smoothness)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::smooth_angle_t, smooth_angle)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::removal_variant_t, removal_variant)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::validate_input_t, validate_input)

  // CGAL's parameters, returning qmp packs so that qmp's parameters can follow them.
#define CGAL_add_named_parameter(X, Y, Z) QMP_ADD_NAMED_PARAMETER(CGAL::internal_np::X, Z)
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter
#undef QMP_ADD_NAMED_PARAMETER
};

namespace parameters {

using Default_named_parameters = Named_parameters<bool, CGAL::internal_np::all_default_t>;

/// The empty pack: every parameter takes its default.
inline Default_named_parameters default_values() { return Default_named_parameters(); }

/// Which method `partition_quad_mesh()` runs (default `Method::mcg`).
template <typename K>
Named_parameters<K, qmp::internal_np::method_t> method(const K& k) {
  return Named_parameters<K, qmp::internal_np::method_t>(k);
}
/// Whether regions the tracing leaves that are not grid disks are cut by extra paths
/// (default `true`). With `false` the result may contain annuli; the checker reports them.
template <typename K>
Named_parameters<K, qmp::internal_np::cut_non_disk_regions_t> cut_non_disk_regions(const K& k) {
  return Named_parameters<K, qmp::internal_np::cut_non_disk_regions_t>(k);
}
#define QMP_FREE_NAMED_PARAMETER(TAG, NAME)                     \
  template <typename K>                                         \
  Named_parameters<K, qmp::internal_np::TAG> NAME(const K& k) { \
    return Named_parameters<K, qmp::internal_np::TAG>(k);       \
  }
/// The weight of flat edges in the path cost F(W) = -C(W) + alpha D(W) (default 0.4).
QMP_FREE_NAMED_PARAMETER(alpha_t, alpha)
/// The flatness bound of the path cost: an edge with theta <= epsilon counts in D(W) (default 1.0).
QMP_FREE_NAMED_PARAMETER(epsilon_t, epsilon)
/// The lower bound of the speed-control speed (default 0.01).
QMP_FREE_NAMED_PARAMETER(min_speed_t, min_speed)
/// A readable edge property map of speeds (> 0) replacing the dihedral speed of `Method::sc` and
/// `Method::pf`: a user speed policy.
QMP_FREE_NAMED_PARAMETER(speed_map_t, speed_map)
/// `Flip_search::greedy` (default) or `Flip_search::random` (seeded by `random_seed`).
QMP_FREE_NAMED_PARAMETER(flip_search_t, flip_search)
/// Feature curves: an edge is sharp if theta > rho (default 0.4 rad).
QMP_FREE_NAMED_PARAMETER(rho_t, rho)
/// Feature curves shorter than `feature_length` times the bounding-box diagonal are discarded
/// (default 0.1).
QMP_FREE_NAMED_PARAMETER(feature_length_t, feature_length)
/// Tagging looks up to `tagging_distance` times the bounding-box diagonal beside a feature curve
/// (default 0.02).
QMP_FREE_NAMED_PARAMETER(tagging_distance_t, tagging_distance)
/// The paper's reading of the feature-curve tests, in edges: curves of fewer than tau edges are
/// discarded, and tagging looks one quad beside a curve. Excludes `feature_length` and
/// `tagging_distance`. Without it, lengths are measured (see feature_curves.h).
QMP_FREE_NAMED_PARAMETER(tau_t, tau)
/// Which reading of the feature-curve tests applies: `true` counts edges (`tau`, one quad of
/// tagging), `false` measures lengths (`feature_length`, `tagging_distance`). Default: `true` if
/// `tau` is given. For callers that pass every parameter and choose at run time.
QMP_FREE_NAMED_PARAMETER(count_edges_t, count_edges)
/// Feature curves: drop the sharp edges alongside a kept curve (default true).
QMP_FREE_NAMED_PARAMETER(tagging_t, tagging)
/// Run flat path removal after `Method::fc` (default false).
QMP_FREE_NAMED_PARAMETER(remove_flat_paths_t, remove_flat_paths)
/// Flat path removal removes paths with F(W) > eta (default 0).
QMP_FREE_NAMED_PARAMETER(eta_t, eta)
/// Flat path removal: the boundary smoothness criterion (default true).
QMP_FREE_NAMED_PARAMETER(smoothness_t, smoothness)
/// The angle P of the smoothness criterion, radians (default 25 degrees).
QMP_FREE_NAMED_PARAMETER(smooth_angle_t, smooth_angle)
/// With flat path removal, also run it with the other setting of `smoothness` on a copy of the
/// partition after path flipping, and hand its result to the visitor's `end_removal_variant()`
/// (default false); the partition returned is the same.
QMP_FREE_NAMED_PARAMETER(removal_variant_t, removal_variant)
/// Whether `Motorcycle_graph` (and so `partition_quad_mesh()`) validates its input with
/// `validate_quad_mesh()` (default true). `false` is for a mesh already validated, such as one from
/// `qmp::IO::read_quad_mesh()`: the check is then not run twice. An invalid mesh passed with
/// `false` is the caller's responsibility: the behaviour is undefined (no error is raised).
QMP_FREE_NAMED_PARAMETER(validate_input_t, validate_input)
#undef QMP_FREE_NAMED_PARAMETER

// Every CGAL parameter can start a qmp pack too.
#define CGAL_add_named_parameter(X, Y, Z)                   \
  template <typename K>                                     \
  Named_parameters<K, CGAL::internal_np::X> Z(const K& k) { \
    return Named_parameters<K, CGAL::internal_np::X>(k);    \
  }
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter

}  // namespace parameters
}  // namespace qmp

#endif  // QMP_PARAMETERS_H
