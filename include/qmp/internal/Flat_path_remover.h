// The flat path remover (remove_flat_paths.h says what and why): each removal is path flipping's
// PF operation at the first edge after the path's feature-curve part, applied and kept or undone.
#ifndef QMP_INTERNAL_FLAT_PATH_REMOVER_H
#define QMP_INTERNAL_FLAT_PATH_REMOVER_H

#include <qmp/internal/Dihedral_angles.h>
#include <qmp/internal/Path_cost.h>
#include <qmp/internal/Path_flipper.h>
#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/parameters.h>
#include <qmp/partition_types.h>

#include <CGAL/Named_function_parameters.h>

#include <boost/math/constants/constants.hpp>

#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

namespace qmp {
namespace internal {

/// The parameters of flat path removal, read from named parameters.
struct Removal_parameters {
  Path_cost cost;
  double eta = defaults::eta;                    // remove paths with F(W) > eta
  bool smoothness = defaults::smoothness;        // the boundary smoothness criterion
  double smooth_angle = defaults::smooth_angle;  // P, radians

  template <typename NamedParameters>
  static Removal_parameters from(const NamedParameters& np) {
    using CGAL::parameters::choose_parameter;
    using CGAL::parameters::get_parameter;
    Removal_parameters p;
    p.cost = Path_cost::from(np);
    p.eta = choose_parameter(get_parameter(np, internal_np::eta), p.eta);
    p.smoothness = choose_parameter(get_parameter(np, internal_np::smoothness), p.smoothness);
    p.smooth_angle = choose_parameter(get_parameter(np, internal_np::smooth_angle), p.smooth_angle);
    if (!(p.smooth_angle >= 0 && p.smooth_angle <= boost::math::constants::pi<double>()))
      throw std::invalid_argument("qmp: smooth_angle must be in [0, pi] radians, not " +
                                  std::to_string(p.smooth_angle));
    return p;
  }
};

/// The kink test of the smoothness criterion: whether the two edges beside the outgoing halfedge
/// `h` of `v` (the ones before and after it around `v`), which become one side of the merged patch
/// when `h`'s path is removed, meet at an angle above `smooth_angle`. `points[v]` is the point of
/// vertex v.
template <typename GeomTraits, typename VertexPoints>
bool boundary_kink(const Quad_topology& m, const VertexPoints& points, int v, int h, double smooth_angle,
                   const GeomTraits& traits) {
  int before = h;
  while (m.next_around_source(before) != h) before = m.next_around_source(before);
  const int after = m.next_around_source(h);
  auto vector = traits.construct_vector_3_object();
  const auto d1 = vector(points[m.target[before]], points[v]);
  const auto d2 = vector(points[v], points[m.target[after]]);
  return angle_cosine_below(d1, d2, std::cos(smooth_angle), traits);  // dihedral_angle_exceeds()
}

/// What decides a removal once it is applied and the regions it touched are grids. Without
/// `accept` (the paper's rule), only paths with F(W) > eta are tried and a removal that raises G_W
/// is undone. With it, every path is tried and `accept()`, called on the applied removal (the
/// tracing state then holds it), keeps it or has it undone: the tolerance layout
/// (qmp/bspline/tolerance_layout.h) judges by the deviation of the fitted surfaces.
struct Removal_judge {
  std::function<bool()> accept;
};

/// The remover; `points[v]` is the point of vertex v, for the kink test.
template <typename SpeedPolicy, typename SeedOrder>
class Flat_path_remover {
 public:
  using Flipper = Path_flipper<SpeedPolicy, SeedOrder>;

  Flat_path_remover(const Quad_topology& mesh, Tracing_state& state, Flipper& flipper)
      : m_(mesh), s_(state), flipper_(flipper) {}

  template <typename VertexPoints, typename GeomTraits>
  Removal_statistics run(const Removal_parameters& options, const VertexPoints& points, const GeomTraits& traits,
                         const Removal_judge& judge = Removal_judge()) {
    const bool by_cost = !judge.accept;
    auto kink = [&](int v, int h) { return boundary_kink(m_, points, v, h, options.smooth_angle, traits); };
    Removal_statistics stats;
    double g = flipper_.total_cost();
    stats.cost_before = g;
    std::vector<char> tried(s_.paths.size(), 0);
    // The paths to try by decreasing F(W), ties by increasing path; a kept removal queues the paths
    // it changed again, with their new F(W) (an entry is current while its path's version is).
    std::vector<unsigned> version(s_.paths.size(), 0);
    std::priority_queue<Queued> queue;
    auto enqueue = [&](std::size_t p) {
      const double cost = options.cost(m_, s_.paths[p], flipper_.theta());
      ++version[p];
      if ((!by_cost || cost > options.eta) && !tried[p]) queue.push(Queued{cost, static_cast<int>(p), version[p]});
    };
    for (std::size_t p = 0; p < s_.paths.size(); ++p) enqueue(p);
    // what the removals read: kept up to date by commit_keeping_index(), restored by undo()
    flipper_.index_path_ends();
    for (;;) {
      // the untried path of largest F(W) above eta that has a part after its feature curve
      int best = -1;
      while (best == -1 && !queue.empty()) {
        const Queued top = queue.top();
        queue.pop();
        const Path_record& r = s_.paths[top.path];
        if (top.version == version[top.path] && !tried[top.path] && r.kind != Path_kind::cut &&
            r.number_of_edges() > r.fixed_edges)
          best = top.path;
      }
      if (best == -1) break;
      tried[best] = 1;
      const Path_record& w = s_.paths[best];
      const std::size_t k0 = w.fixed_edges;
      // the edges at both ends of the removed part, as halfedges leaving the end vertices
      const int first = m_.halfedge(w.vertices[k0], w.vertices[k0 + 1]);
      const int last = m_.halfedge(w.last(), w.vertices[w.vertices.size() - 2]);
      ++stats.tried;
      // The kink is the mesh's geometry at the ends of the removed part, whatever the paths: tested
      // first, it spares applying and undoing the removals it refuses (most of them on CAD parts).
      if (options.smoothness && (kink(m_.source(first), first) || kink(m_.source(last), last))) {
        ++stats.rejected_kink;
        continue;
      }
      const double delta = flipper_.apply(typename Flipper::Candidate{best, static_cast<int>(k0)});
      bool keep = !by_cost || delta <= 1e-9;
      if (!keep) ++stats.rejected_cost;
      if (keep && !flipper_.touched_regions_are_grids()) {
        keep = false;
        ++stats.rejected_structure;
      }
      if (keep && !by_cost && !judge.accept()) {
        keep = false;
        ++stats.rejected_cost;  // by the judge's measure
      }
      if (keep) {
        s_.for_each_changed_path([&](int p) {
          if (static_cast<std::size_t>(p) >= tried.size()) {
            tried.resize(p + 1, 0);
            version.resize(p + 1, 0);
          }
          enqueue(static_cast<std::size_t>(p));
        });
        flipper_.commit_keeping_index();
        g += delta;
        ++stats.removed;
      } else {
        flipper_.undo();
      }
    }
    stats.cost_after = g;
    return stats;
  }

 private:
  struct Queued {
    double cost;
    int path;
    unsigned version;
    bool operator<(const Queued& o) const { return cost != o.cost ? cost < o.cost : path > o.path; }
  };

  const Quad_topology& m_;
  Tracing_state& s_;
  Flipper& flipper_;
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_FLAT_PATH_REMOVER_H
