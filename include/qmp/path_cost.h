// The cost of a path and of a set of paths (paper, section 3.4).
//
// For a path W with edges e_j: C(W) = sum of theta(e_j), the dihedral angles along it; D(W) = the
// number of its edges with theta <= epsilon (flat edges); F(W) = -C(W) + alpha D(W). Low cost means
// a path along sharp edges; alpha > 0 penalises long flat paths. The global cost is
// G_W = sum over the paths of F(W).
#ifndef QMP_PATH_COST_H
#define QMP_PATH_COST_H

#include <vector>

namespace qmp {

/// The parameters of F(W) = -C(W) + alpha D(W).
struct Path_cost_parameters {
  double alpha = 0.4;    ///< weight of the flat edges (the paper uses 0.4 for every model)
  double epsilon = 1.0;  ///< an edge with theta <= epsilon is flat (1.0 for CAD models, 0.2 for smooth ones)
};

/// F(W) of a path whose edges have the dihedral angles `[first, last)`.
template <typename AngleIterator>
double path_cost(AngleIterator first, AngleIterator last, const Path_cost_parameters& p = Path_cost_parameters()) {
  double c = 0;
  int d = 0;
  for (; first != last; ++first) {
    const double theta = *first;
    c += theta;
    if (theta <= p.epsilon) ++d;
  }
  return -c + p.alpha * d;
}

}  // namespace qmp

#endif  // QMP_PATH_COST_H
