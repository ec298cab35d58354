/// \file Partition_visitor.h
/// \ingroup PkgQmpPipeline
/// The visitor of the pipeline, as CGAL's `Polygon_mesh_processing::corefine()` has one: the
/// concept `PartitionVisitor` (the functions `partition_quad_mesh()` and `run_partition_stages()`
/// call, with their arguments), `Stage_results` (what each stage hands the visitor, in public
/// types), and `Default_partition_visitor`, the model that does nothing. A visitor sees results; it
/// never sees the staged algorithm, so it can neither change the run nor depend on its state.
#ifndef QMP_PARTITION_VISITOR_H
#define QMP_PARTITION_VISITOR_H

#include <qmp/partition_types.h>

#include <cstddef>
#include <vector>

namespace qmp {

/// \ingroup PkgQmpPipeline
/// What a stage hands its visitor: the partition after the stage and the stage's own counts, in
/// public types. Each function computes its answer when called, so a visitor pays only for what
/// it asks. The cost and the coverage are measured with the run's named parameters (`alpha`,
/// `epsilon`, `rho`). The object is valid during the call it is passed to only.
class Stage_results {
 public:
  virtual ~Stage_results() = default;
  /// The counts of the partition after the stage (patches, T-junctions, paths, ...).
  virtual Partition_statistics statistics() const = 0;
  /// G_W, the sum of F(W) over the paths.
  virtual double cost() const = 0;
  /// F(W) of path `i` of `paths()`.
  virtual double path_cost(std::size_t i) const = 0;
  /// The share of the feature weight on paths.
  virtual Feature_coverage feature_coverage() const = 0;
  /// Every path by vertex indices.
  virtual std::vector<Indexed_path> paths() const = 0;
  /// The feature curves added by the stage `feature_curves` (none before it, or for the methods
  /// without it).
  virtual const std::vector<Indexed_feature_curve>& feature_curves() const = 0;
  /// What the stage `flip` did (zero before it).
  virtual const Flip_statistics& flip_statistics() const = 0;
  /// What the stage `removal` did (zero before it).
  virtual const Removal_statistics& removal_statistics() const = 0;

 protected:
  Stage_results() = default;
  Stage_results(const Stage_results&) = default;
  Stage_results& operator=(const Stage_results&) = default;
};

#ifdef QMP_DOXYGEN_RUNNING
/// \ingroup PkgQmpPipeline
/// The concept of the `visitor` named parameter of `partition_quad_mesh()` and
/// `run_partition_stages()` (documentation only: a concept, as CGAL writes its own). A model
/// provides the functions below; `Default_partition_visitor` provides them all and does nothing,
/// so a visitor of one's own derives from it and defines the ones it needs. Pass it by `std::ref`
/// to keep what it records: `qmp::parameters::visitor(std::ref(my_visitor))`.
///
/// The calls come in the order of the stages (`stages_of()`), the validation first for
/// `partition_quad_mesh()`: `start_stage(s)`, then `flip_applied()` during the flip stage, then
/// `end_stage(s, results)`. With `removal_variant(true)` the pair `start_removal_variant()`,
/// `end_removal_variant(results)` comes between the flip and the removal stages.
///
/// Models: `Default_partition_visitor`, `Partition_recorder`.
struct PartitionVisitor {
  /// Called before stage `s`.
  void start_stage(Partition_stage s);
  /// Called after stage `s`, with the partition it left and its counts.
  void end_stage(Partition_stage s, const Stage_results& results);
  /// Called after each applied PF operation of the flip stage, with the operation and G_W after it.
  void flip_applied(const Flip_step& step);
  /// Called before the flat path removal with the other setting of the smoothness criterion, run
  /// on a copy of the partition after the flip stage (named parameter `removal_variant`).
  void start_removal_variant();
  /// Called after it, with the partition that variant gives; the run continues from the flip
  /// stage's partition, unchanged.
  void end_removal_variant(const Stage_results& results);
};
#endif

/// \ingroup PkgQmpPipeline
/// The visitor that `partition_quad_mesh()` and `run_partition_stages()` use by default: a model of
/// `PartitionVisitor` that does nothing, as `Polygon_mesh_processing::Corefinement::Default_visitor`
/// is of CGAL's corefinement visitor. Derive from it to define only some of the functions.
struct Default_partition_visitor {
  void start_stage(Partition_stage /*s*/) {}
  void end_stage(Partition_stage /*s*/, const Stage_results& /*results*/) {}
  void flip_applied(const Flip_step& /*step*/) {}
  void start_removal_variant() {}
  void end_removal_variant(const Stage_results& /*results*/) {}
};

}  // namespace qmp

#endif  // QMP_PARTITION_VISITOR_H
