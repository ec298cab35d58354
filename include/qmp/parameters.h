// Named parameters of qmp.
//
// CGAL's list of named parameters is closed, so qmp declares its own tags and a parameter pack
// type, `qmp::Named_parameters`, derived from `CGAL::Named_function_parameters`. The pack offers
// qmp's parameters and every CGAL parameter as member functions, so chains mix both freely:
//
//   qmp::parameters::method(qmp::Method::mcg).geom_traits(k).face_index_map(fim)
//
// Any function of qmp also accepts a plain CGAL pack (`CGAL::parameters::geom_traits(k)`); CGAL's
// own `get_parameter` / `choose_parameter` read both.
#ifndef QMP_PARAMETERS_H
#define QMP_PARAMETERS_H

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

namespace qmp {

/// The partitioning methods of the paper (section 3 and 4).
enum class Method {
  mcg  ///< plain motorcycle graph (Eppstein et al. 2008): equal speeds, canonical
};

namespace internal_np {
enum method_t { method };
enum cut_non_disk_regions_t { cut_non_disk_regions };
}  // namespace internal_np

/// A pack of named parameters; see the comment at the top of this file.
template <typename T, typename Tag, typename Base = CGAL::internal_np::No_property>
struct Named_parameters : CGAL::Named_function_parameters<T, Tag, Base> {
  using Cgal_pack = CGAL::Named_function_parameters<T, Tag, Base>;

  Named_parameters() : Cgal_pack() {}
  explicit Named_parameters(const T& v) : Cgal_pack(v) {}
  Named_parameters(const T& v, const Base& b) : Cgal_pack(v, b) {}

#define QMP_ADD_NAMED_PARAMETER(TAG, NAME)                                   \
  template <typename K>                                                      \
  Named_parameters<K, TAG, Named_parameters> NAME(const K& k) const {       \
    return Named_parameters<K, TAG, Named_parameters>(k, *this);            \
  }
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::method_t, method)
  QMP_ADD_NAMED_PARAMETER(qmp::internal_np::cut_non_disk_regions_t, cut_non_disk_regions)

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
// Every CGAL parameter can start a qmp pack too.
#define CGAL_add_named_parameter(X, Y, Z)                               \
  template <typename K>                                                 \
  Named_parameters<K, CGAL::internal_np::X> Z(const K& k) {             \
    return Named_parameters<K, CGAL::internal_np::X>(k);                \
  }
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter

}  // namespace parameters
}  // namespace qmp

#endif  // QMP_PARAMETERS_H
