// Flat path removal (paper, section 5, "Removal of Flat Paths"), with the boundary smoothness
// criterion.
//
// Paths whose cost F(W) exceeds eta (default 0: paths that are mostly flat) are removed, the
// costliest first. A removal is the PF operation at the first vertex after the path's feature-curve
// part (the whole path for an ordinary one): the path loses its edges, and the paths that had
// stopped on it are resumed by motorcycle tracing, so that none is left dangling. The removal is
// undone if
//  - G_W is then higher than before;
//  - with the boundary smoothness criterion (default on, P = 25 degrees): at the first and at the
//    last edge of the removed part, the two boundary edges beside it, which become one side of the
//    merged patch, meet at an angle above P (a kink);
//  - a region next to the change is no longer an m x n grid disk. This covers the paper's rule
//    that no two consecutive edges at an extraordinary vertex be removed: that would leave three
//    faces of one patch around it, a concave corner.
// Every path is tried once, in order of decreasing cost at the time it is tried. Feature-curve
// edges are never removed, nor cut paths (they keep regions disks).
#ifndef QMP_REMOVE_FLAT_PATHS_H
#define QMP_REMOVE_FLAT_PATHS_H

#include <qmp/path_flipping.h>

#include <functional>
#include <vector>

namespace qmp {

struct Removal_options {
  Path_cost_parameters cost;
  double eta = 0;                               ///< remove paths with F(W) > eta
  bool smoothness = true;                       ///< the boundary smoothness criterion
  double smooth_angle = 25 * 3.14159265358979323846 / 180;  ///< P, radians
};

struct Removal_statistics {
  std::size_t removed = 0;           ///< paths removed
  std::size_t tried = 0;             ///< removals applied and measured
  std::size_t rejected_cost = 0;     ///< undone because G_W rose
  std::size_t rejected_kink = 0;     ///< undone by the smoothness criterion
  std::size_t rejected_structure = 0;  ///< undone because a region was no longer a grid disk
  double cost_before = 0, cost_after = 0;
};

namespace internal {

/// `kink(v, h)`: whether the two boundary edges beside the outgoing halfedge h of v (the ones
/// before and after it around v) meet at an angle above P.
template <typename SpeedPolicy, typename SeedOrder>
class Flat_path_remover : public Path_flipper<SpeedPolicy, SeedOrder> {
  using Base = Path_flipper<SpeedPolicy, SeedOrder>;
  using typename Base::Candidate;

 public:
  using Base::Base;

  Removal_statistics run(const Removal_options& options, const std::function<bool(int, int)>& kink) {
    Removal_statistics stats;
    double g = this->total_cost();
    stats.cost_before = g;
    std::vector<char> tried(this->s_.paths.size(), 0);
    for (;;) {
      int best = -1;
      double best_cost = options.eta;
      for (std::size_t p = 0; p < this->s_.paths.size(); ++p) {
        const Path_record& r = this->s_.paths[p];
        if (tried[p] || r.kind == Path_kind::cut || r.number_of_edges() <= r.fixed_edges) continue;
        const double c = path_cost(this->m_, r, this->theta_, options.cost);
        if (c > best_cost) {
          best_cost = c;
          best = static_cast<int>(p);
        }
      }
      if (best == -1) break;
      tried[best] = 1;
      const Path_record& w = this->s_.paths[best];
      const std::size_t k0 = w.fixed_edges;
      // the edges at both ends of the removed part, as halfedges leaving the end vertices
      const int first = this->halfedge_between(w.vertices[k0], w.vertices[k0 + 1]);
      const int last = this->halfedge_between(w.last(), w.vertices[w.vertices.size() - 2]);
      this->enumerate();
      const double delta = this->apply(Candidate{best, static_cast<int>(k0)});
      ++stats.tried;
      bool keep = delta <= 1e-9;
      if (!keep) ++stats.rejected_cost;
      if (keep && options.smoothness && (kink(this->m_.source(first), first) || kink(this->m_.source(last), last))) {
        keep = false;
        ++stats.rejected_kink;
      }
      if (keep && !this->touched_regions_are_grids()) {
        keep = false;
        ++stats.rejected_structure;
      }
      if (keep) {
        this->commit();
        g += delta;
        ++stats.removed;
      } else {
        this->undo();
      }
    }
    stats.cost_after = g;
    return stats;
  }
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_REMOVE_FLAT_PATHS_H
