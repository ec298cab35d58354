/// \file Partition_recorder.h
/// \ingroup PkgQmpPipeline
/// A visitor of `partition_quad_mesh()` / `run_partition_stages()` that records each stage: its wall
/// time and, after each stage that leaves a complete set of paths (trace, cut, flip, removal), a
/// snapshot of the partition: its counts, G_W, feature coverage and, on request, its paths. These
/// are the figures of the paper's evaluation table (N_t, N_s and the times t_FC, t_SC, t_PF, t_R),
/// and what the tool's report and the benchmark print. Both use this recorder.
///
/// \code
/// qmp::Partition_recorder recorder;
/// qmp::partition_quad_mesh(mesh, patch, np.visitor(std::ref(recorder)));
/// for (const qmp::Stage_record& r : recorder.records()) ...  // r.stage, r.ms, r.statistics, r.cost
/// \endcode
///
/// The recorder only records what the stages hand it (`Stage_results`, in public types): the cost
/// and the coverage are those of the run's parameters. With the named parameter
/// `removal_variant(true)` the pipeline also runs the removal with the other setting of the
/// smoothness criterion on a copy of the partition (the paper reports both); the recorder keeps
/// its record as `variant()`, timed apart from the run.
#ifndef QMP_PARTITION_RECORDER_H
#define QMP_PARTITION_RECORDER_H

#include <qmp/Partition_visitor.h>
#include <qmp/partition_types.h>

#include <chrono>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace qmp {

/// One stage as `Partition_recorder` saw it.
struct Stage_record {
  Partition_stage stage;
  double ms = 0;              ///< wall time of the stage, snapshot excluded
  bool has_snapshot = false;  ///< the fields below are set (stages trace, cut, flip, removal)
  Partition_statistics statistics;
  double cost = 0;  ///< G_W
  Feature_coverage coverage;
  std::vector<Path_snapshot> paths;  ///< with `keep_paths(true)` only
};

/// \ingroup PkgQmpPipeline
/// A model of `PartitionVisitor` that records every stage (see the top of this file).
class Partition_recorder : public Default_partition_visitor {
 public:
  /// Keep the paths of every snapshot (default `false`).
  Partition_recorder& keep_paths(bool on) {
    keep_paths_ = on;
    return *this;
  }

  void start_stage(Partition_stage) { start_ = std::chrono::steady_clock::now(); }

  void end_stage(Partition_stage s, const Stage_results& results) {
    Stage_record r;
    r.stage = s;
    r.ms = elapsed_ms();
    if (s == Partition_stage::trace || s == Partition_stage::cut || s == Partition_stage::flip ||
        s == Partition_stage::removal)
      snapshot(results, r);
    records_.push_back(std::move(r));
  }

  void flip_applied(const Flip_step&) { ++flips_; }

  void start_removal_variant() { start_ = std::chrono::steady_clock::now(); }

  void end_removal_variant(const Stage_results& results) {
    Stage_record r;
    r.stage = Partition_stage::removal;
    r.ms = elapsed_ms();
    snapshot(results, r);
    variant_ = std::move(r);
  }

  const std::vector<Stage_record>& records() const { return records_; }
  /// The record of stage `s`, or null if it did not run.
  const Stage_record* find(Partition_stage s) const {
    for (const Stage_record& r : records_)
      if (r.stage == s) return &r;
    return nullptr;
  }
  /// The last record with a snapshot: the partition the run returned.
  const Stage_record* result() const {
    for (auto it = records_.rbegin(); it != records_.rend(); ++it)
      if (it->has_snapshot) return &*it;
    return nullptr;
  }
  /// The sum of the stage times.
  double total_ms() const {
    double t = 0;
    for (const Stage_record& r : records_) t += r.ms;
    return t;
  }
  /// The removal with the other smoothness setting (stage `removal`), if it ran.
  const std::optional<Stage_record>& variant() const { return variant_; }
  std::size_t flips_applied() const { return flips_; }

 private:
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }

  void snapshot(const Stage_results& results, Stage_record& r) const {
    r.has_snapshot = true;
    r.statistics = results.statistics();
    r.coverage = results.feature_coverage();  // first: the normals serve both
    r.cost = results.cost();
    if (!keep_paths_) return;
    const std::vector<Indexed_path> paths = results.paths();
    r.paths.reserve(paths.size());
    for (std::size_t i = 0; i < paths.size(); ++i)
      r.paths.push_back(Path_snapshot{
          {paths[i].vertices.begin(), paths[i].vertices.end()}, paths[i].kind, paths[i].end, results.path_cost(i)});
  }

  bool keep_paths_ = false;
  std::chrono::steady_clock::time_point start_;
  std::vector<Stage_record> records_;
  std::optional<Stage_record> variant_;
  std::size_t flips_ = 0;
};

}  // namespace qmp

#endif  // QMP_PARTITION_RECORDER_H
