/// \defgroup PkgQmpBspline B-spline fitting and CAD export
/// The separate fitting module (`qmp::bspline`): surfaces fitted on a partition, their deviation
/// and continuity measures, the layouts by tolerance, and the STEP/IGES export.

/// \file parameters.h
/// \ingroup PkgQmpBspline
/// Named parameters of the B-spline fitting module.
///
/// qmp's pack type `qmp::Named_parameters` (qmp/parameters.h) has a closed set of member functions,
/// and the partitioning library must not know about this optional module; so the module's tags are
/// declared here, in `qmp::internal_np` like qmp's own, and their free functions, in
/// `qmp::bspline::parameters`, start a `qmp::Named_parameters` pack that CGAL's (and qmp's)
/// parameters can follow:
///
///   qmp::bspline::parameters::samples_per_quad(8).vertex_point_map(vpm)
///
/// and, since a free function cannot be a member of an existing pack, each also takes a pack to
/// extend as a second argument:
///
///   samples_per_quad(8, keep_samples(true))
///
/// A function of the module also accepts any CGAL pack without these parameters (they then take
/// their defaults).
#ifndef QMP_BSPLINE_PARAMETERS_H
#define QMP_BSPLINE_PARAMETERS_H

#include <qmp/parameters.h>

namespace qmp {
namespace internal_np {
enum samples_per_quad_t { samples_per_quad };
enum keep_samples_t { keep_samples };
enum feature_angle_t { feature_angle };
enum samples_per_edge_t { samples_per_edge };
enum exact_deviation_t { exact_deviation };
enum tolerance_t { tolerance };
enum absolute_tolerance_t { absolute_tolerance };
}  // namespace internal_np

namespace bspline {

/// The defaults of the module's named parameters, each written here once (the tool and the Python
/// package read them from here too).
namespace defaults {
inline constexpr int samples_per_quad = 8;                   ///< deviation samples per quad, per side
inline constexpr double feature_angle = qmp::defaults::rho;  ///< the partition's feature threshold
inline constexpr int samples_per_edge = 8;                   ///< continuity samples per boundary edge
}  // namespace defaults

namespace parameters {

using qmp::parameters::default_values;

// Each parameter as CGAL writes its free functions: `name(k)` starts a pack, `name(k, np)` puts it in
// front of the pack `np` (qmp's or CGAL's), so that the module's parameters can follow the partition's.
#define QMP_BSPLINE_NAMED_PARAMETER(TAG, NAME)                                                    \
  template <typename K>                                                                           \
  Named_parameters<K, qmp::internal_np::TAG> NAME(const K& k) {                                   \
    return Named_parameters<K, qmp::internal_np::TAG>(k);                                         \
  }                                                                                               \
  template <typename K, typename T, typename Tag, typename Base>                                  \
  Named_parameters<K, qmp::internal_np::TAG, CGAL::Named_function_parameters<T, Tag, Base>> NAME( \
      const K& k, const CGAL::Named_function_parameters<T, Tag, Base>& np) {                      \
    return {k, np};                                                                               \
  }
/// The deviation is measured at k x k samples per quad of each patch (default 8; k >= 1).
QMP_BSPLINE_NAMED_PARAMETER(samples_per_quad_t, samples_per_quad)
/// Whether `measure_deviation()` returns every sample with its distance (default `false`), e.g.
/// to write a colour map.
QMP_BSPLINE_NAMED_PARAMETER(keep_samples_t, keep_samples)
/// Watertight fitting: a boundary chain lies on a feature curve (and stays sharp) when the
/// dihedral angle exceeds this bound (radians, default 0.4, the tool's rho) on most of its edges.
QMP_BSPLINE_NAMED_PARAMETER(feature_angle_t, feature_angle)
/// The continuity measure samples each boundary chain this many times per edge (default 8).
QMP_BSPLINE_NAMED_PARAMETER(samples_per_edge_t, samples_per_edge)
/// Whether `measure_deviation()` searches every sample's closest point over the whole mesh, even
/// when it knows the partition and so the quad each sample lies over (default `false`).
QMP_BSPLINE_NAMED_PARAMETER(exact_deviation_t, exact_deviation)
/// The tolerance layout (tolerance_layout.h): the largest deviation allowed of every fitted
/// surface, as a fraction of the mesh's bounding-box diagonal, in (0, 1).
QMP_BSPLINE_NAMED_PARAMETER(tolerance_t, tolerance)
/// The same bound in the mesh's units (> 0), instead of `tolerance`.
QMP_BSPLINE_NAMED_PARAMETER(absolute_tolerance_t, absolute_tolerance)
#undef QMP_BSPLINE_NAMED_PARAMETER

}  // namespace parameters
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_PARAMETERS_H
