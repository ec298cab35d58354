/// \file Partition_recorder.h
/// \ingroup PkgQmpPipeline
/// A visitor of `partition_quad_mesh()` / `run_partition_stages()` that records each stage: its wall
/// time and, after each stage that leaves a complete set of paths (trace, cut, flip, removal), a
/// snapshot of the partition: its counts, G_W, feature coverage and, on request, its paths. These
/// are the figures of the paper's evaluation table (N_t, N_s and the times t_FC, t_SC, t_PF, t_R),
/// and what the tool's report and the benchmark print. Both use this recorder.
///
/// \code
/// qmp::Partition_recorder recorder(np);   // the named parameters of the run (alpha, epsilon, rho, ...)
/// qmp::partition_quad_mesh(mesh, patch, np.visitor(std::ref(recorder)));
/// for (const qmp::Stage_record& r : recorder.records()) ...  // r.stage, r.ms, r.statistics, r.cost
/// \endcode
///
/// With `removal_variant(true)`, after the flip stage of a run with flat path removal the recorder
/// also runs the removal with the other setting of the smoothness criterion on a copy of the
/// partition (the paper reports both); its record is `variant()`, timed apart from the run.
#ifndef QMP_PARTITION_RECORDER_H
#define QMP_PARTITION_RECORDER_H

#include <qmp/Motorcycle_graph.h>
#include <qmp/parameters.h>
#include <qmp/partition_quad_mesh.h>
#include <qmp/partition_types.h>

#include <CGAL/Named_function_parameters.h>

#include <chrono>
#include <optional>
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

class Partition_recorder : public Default_partition_visitor {
 public:
  /// `np`: the parameters of the run, for the cost (`alpha`, `epsilon`), the coverage (`rho`) and
  /// the removal variant (`eta`, `smoothness`, `smooth_angle`).
  template <typename NamedParameters = parameters::Default_named_parameters>
  explicit Partition_recorder(const NamedParameters& np = parameters::default_values()) {
    using CGAL::parameters::choose_parameter;
    using CGAL::parameters::get_parameter;
    cost_ = internal::Path_cost::from(np);
    rho_ = choose_parameter(get_parameter(np, internal_np::rho), rho_);
    removal_ = internal::Removal_parameters::from(np);
  }

  /// Keep the paths of every snapshot (default `false`).
  Partition_recorder& keep_paths(bool on) {
    keep_paths_ = on;
    return *this;
  }
  /// Run the removal variant after the flip stage (default `false`).
  Partition_recorder& removal_variant(bool on) {
    removal_variant_ = on;
    return *this;
  }

  void start_stage(Partition_stage) { start_ = std::chrono::steady_clock::now(); }

  template <typename MotorcycleGraph>
  void end_stage(Partition_stage s, const MotorcycleGraph& mg) {
    Stage_record r;
    r.stage = s;
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
    if (s == Partition_stage::trace || s == Partition_stage::cut || s == Partition_stage::flip ||
        s == Partition_stage::removal)
      snapshot(mg, r);
    records_.push_back(std::move(r));
    if (removal_variant_ && s == Partition_stage::flip) run_variant(mg);
  }

  void flip_applied(const Flip_step&) { ++flips_; }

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
  template <typename MotorcycleGraph>
  void snapshot(const MotorcycleGraph& mg, Stage_record& r) const {
    r.has_snapshot = true;
    r.statistics = mg.statistics();
    const auto np = parameters::alpha(cost_.alpha).epsilon(cost_.epsilon);
    r.coverage = mg.feature_coverage(parameters::rho(rho_));  // first: the normals serve both
    r.cost = mg.cost(np);
    if (!keep_paths_) return;
    const std::vector<Indexed_path> paths = mg.indexed_paths();
    r.paths.reserve(paths.size());
    for (std::size_t i = 0; i < paths.size(); ++i) {
      Path_snapshot p{
          {paths[i].vertices.begin(), paths[i].vertices.end()}, paths[i].kind, paths[i].end, mg.path_cost(i, np)};
      r.paths.push_back(std::move(p));
    }
  }

  template <typename MotorcycleGraph>
  void run_variant(const MotorcycleGraph& mg) {
    const auto start = std::chrono::steady_clock::now();
    MotorcycleGraph copy(mg);
    copy.remove_flat_paths(parameters::alpha(removal_.cost.alpha)
                               .epsilon(removal_.cost.epsilon)
                               .eta(removal_.eta)
                               .smoothness(!removal_.smoothness)
                               .smooth_angle(removal_.smooth_angle));
    Stage_record r;
    r.stage = Partition_stage::removal;
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    snapshot(copy, r);
    variant_ = std::move(r);
  }

  internal::Path_cost cost_;
  double rho_ = defaults::rho;
  internal::Removal_parameters removal_;
  bool keep_paths_ = false, removal_variant_ = false;
  std::chrono::steady_clock::time_point start_;
  std::vector<Stage_record> records_;
  std::optional<Stage_record> variant_;
  std::size_t flips_ = 0;
};

}  // namespace qmp

#endif  // QMP_PARTITION_RECORDER_H
