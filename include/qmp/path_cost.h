/// \file path_cost.h
/// \ingroup PkgQmpCost
/// The cost of a path and of a set of paths (paper, section 3.4).
///
/// For a path W with edges e_j: C(W) = sum of theta(e_j), the dihedral angles along it; D(W) = the
/// number of its edges with theta <= epsilon (flat edges); F(W) = -C(W) + alpha D(W). Low cost means
/// a path along sharp edges; alpha > 0 penalises long flat paths. The global cost is
/// G_W = sum over the paths of F(W). Path flipping lowers G_W; flat path removal removes the paths
/// of high F(W). Both, and `Motorcycle_graph::path_cost()` / `cost()`, evaluate `internal::Path_cost`
/// (internal/Path_cost.h), which `path_cost()` below also is.
#ifndef QMP_PATH_COST_H
#define QMP_PATH_COST_H

#include <qmp/internal/Path_cost.h>
#include <qmp/parameters.h>

#include <vector>

namespace qmp {
/// F(W) of a path whose edges have the dihedral angles `[first, last)` (radians).
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{alpha} the weight of flat edges, `double`, default 0.4 \cgalParamNEnd
///   \cgalParamNBegin{epsilon} an edge with theta <= epsilon is flat, `double` (radians), default 1.0 \cgalParamNEnd
/// \cgalNamedParamsEnd
template <typename AngleIterator, typename NamedParameters = parameters::Default_named_parameters>
double path_cost(AngleIterator first, AngleIterator last, const NamedParameters& np = parameters::default_values()) {
  const std::vector<double> angles(first, last);
  return internal::Path_cost::from(np).of_edges(angles.size(), [&](std::size_t k) { return angles[k]; });
}

}  // namespace qmp

#endif  // QMP_PATH_COST_H
