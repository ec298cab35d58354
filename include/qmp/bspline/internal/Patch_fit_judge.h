// The judge of the tolerance layout (qmp/bspline/tolerance_layout.h says what and why): whether
// the patches that a tentative path removal creates have per-patch fits within the tolerance.
//
// Incremental: it holds the patches of the last kept state; a removal changes only the patches
// around the removed path, so only the patches of the new labels whose faces are not exactly
// those of an old patch are fitted (fit_patches.h's interpolation of the patch grid) and sampled,
// k x k per quad as measure_deviation() samples, each sample's distance searched from the quad it
// lies over. The sampling stops at the first sample beyond the tolerance: the answer is the same.
#ifndef QMP_BSPLINE_INTERNAL_PATCH_FIT_JUDGE_H
#define QMP_BSPLINE_INTERNAL_PATCH_FIT_JUDGE_H

#include <qmp/bspline/Uniform_bicubic_surface.h>
#include <qmp/bspline/internal/mesh_distance.h>
#include <qmp/bspline/internal/parallel.h>
#include <qmp/internal/Patch_grid.h>
#include <qmp/internal/Quad_topology.h>

#include <tbb/blocked_range.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <map>
#include <vector>

namespace qmp {
namespace bspline {
namespace internal {

class Patch_fit_judge {
 public:
  /// `points[v]`: vertex v's point; `frozen[f]`: face f may not change patch (a patch holding it
  /// must stay as it is; read at every `accept()`, so it may grow between searches); `distance`
  /// built with local search on the same mesh.
  Patch_fit_judge(const qmp::internal::Quad_topology& m, const std::vector<Point_3>& points,
                  const Mesh_distance& distance, int samples_per_quad, double tolerance,
                  const std::vector<char>& frozen)
      : m_(m), points_(points), distance_(distance), k_(samples_per_quad), tolerance_(tolerance), frozen_(frozen) {}

  /// The patches of the state the removals start from (a search; the judge may serve several).
  void start(const std::vector<int>& labels) {
    labels_ = labels;
    count(labels_, sizes_);
  }

  /// Whether every new patch of `labels` (the state with the removal applied) is free of frozen
  /// faces and has a fit within the tolerance; if so, `labels` becomes the kept state.
  bool accept(const std::vector<int>& labels) {
    count(labels, new_sizes_);
    // new patch p is an old one if all its faces had one old label q, and q had as many faces
    const int none = -1, mixed = -2;
    old_of_.assign(new_sizes_.size(), none);
    for (std::size_t f = 0; f < labels.size(); ++f) {
      int& o = old_of_[labels[f]];
      if (o == none)
        o = labels_[f];
      else if (o != labels_[f])
        o = mixed;
    }
    changed_faces_.assign(new_sizes_.size(), {});
    bool any = false;
    for (std::size_t p = 0; p < new_sizes_.size(); ++p) {
      const bool same = old_of_[p] >= 0 && sizes_[old_of_[p]] == new_sizes_[p];
      if (!same) {
        old_of_[p] = mixed;
        any = true;
      }
    }
    if (!any) return keep(labels);
    for (std::size_t f = 0; f < labels.size(); ++f)
      if (old_of_[labels[f]] == mixed) {
        if (frozen_[f]) {
          ++refused_frozen_;
          return false;
        }
        changed_faces_[labels[f]].push_back(static_cast<int>(f));
      }
    for (std::size_t p = 0; p < new_sizes_.size(); ++p) {
      if (changed_faces_[p].empty()) continue;
      // The verdict depends on the faces alone (their grid, its fit): a patch met before, in this
      // search or an earlier one, is not fitted again.
      auto known = verdicts_.find(changed_faces_[p]);
      if (known == verdicts_.end()) {
        ++fitted_;
        known = verdicts_.emplace(changed_faces_[p], within(labels, changed_faces_[p])).first;
      }
      if (!known->second) {
        ++refused_deviation_;
        return false;
      }
    }
    return keep(labels);
  }

  std::size_t refused_frozen() const { return refused_frozen_; }
  std::size_t refused_deviation() const { return refused_deviation_; }
  std::size_t patches_fitted() const { return fitted_; }

 private:
  static void count(const std::vector<int>& labels, std::vector<std::size_t>& sizes) {
    int top = -1;
    for (int l : labels) top = std::max(top, l);
    sizes.assign(static_cast<std::size_t>(top + 1), 0);
    for (int l : labels) ++sizes[l];
  }

  bool keep(const std::vector<int>& labels) {
    labels_ = labels;
    sizes_.swap(new_sizes_);
    return true;
  }

  // Whether the patch of `faces` (a region of `labels`) has its per-patch fit within the tolerance.
  bool within(const std::vector<int>& labels, const std::vector<int>& faces) {
    auto separates = [&](int h) {
      const int e = h >> 1;
      return m_.is_border_edge(e) || labels[m_.face[2 * e]] != labels[m_.face[2 * e + 1]];
    };
    qmp::internal::Grid grid;
    if (!qmp::internal::build_grid(m_, faces, separates, scratch_, grid, nullptr)) return false;
    grid_points_.clear();
    for (int v : grid.vertices) grid_points_.push_back(points_[v]);
    const Uniform_bicubic_surface s = interpolate_grid(grid.cols, grid.rows, grid_points_, solver_);
    const int columns = k_ * grid.cols + 1, rows = k_ * grid.rows + 1;
    std::atomic<bool> beyond(false);
    internal::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int>& range) {
      for (int t = range.begin(); t != range.end() && !beyond.load(std::memory_order_relaxed); ++t)
        for (int r = 0; r < columns; ++r) {
          const Point_3 p = s.point(static_cast<double>(r) / k_, static_cast<double>(t) / k_);
          const int i = std::min(r / k_, grid.cols - 1), j = std::min(t / k_, grid.rows - 1);
          const int face = m_.face[grid.bottom[static_cast<std::size_t>(j) * grid.cols + i]];
          if (distance_.from_face(p, static_cast<std::size_t>(face)) > tolerance_) {
            beyond.store(true, std::memory_order_relaxed);
            break;
          }
        }
    });
    return !beyond.load();
  }

  const qmp::internal::Quad_topology& m_;
  const std::vector<Point_3>& points_;
  const Mesh_distance& distance_;
  const int k_;
  const double tolerance_;
  const std::vector<char>& frozen_;
  std::vector<int> labels_;                     // the kept state's patches
  std::vector<std::size_t> sizes_, new_sizes_;  // faces per patch
  std::vector<int> old_of_;
  std::vector<std::vector<int>> changed_faces_;  // of each new patch, by increasing index
  std::map<std::vector<int>, bool> verdicts_;    // whether the patch of those faces is within
  std::vector<Point_3> grid_points_;
  qmp::internal::Analysis_scratch scratch_;
  Free_end_solver solver_;
  std::size_t refused_frozen_ = 0, refused_deviation_ = 0, fitted_ = 0;
};

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_PATCH_FIT_JUDGE_H
