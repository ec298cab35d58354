// The options of qmp_bench and its list of cases (meshes x refinement levels). No CGAL.
#ifndef QMP_BENCH_OPTIONS_H
#define QMP_BENCH_OPTIONS_H

#include <qmp/partition_types.h>

#include <parse_number.h>

#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace qmp_bench {

/// One setting of the feature-curve and removal parameters of method fc, for --sweep.
struct Fc_setting {
  std::string label;
  double feature_length = qmp::defaults::feature_length;      ///< fraction of the bounding-box diagonal
  double tagging_distance = qmp::defaults::tagging_distance;  ///< fraction of the bounding-box diagonal
  bool count_edges = false;                                   ///< the paper's reading: tau edges, one quad of tagging
  std::size_t tau = qmp::defaults::tau;
  bool tagging = qmp::defaults::tagging;
  bool smoothness = qmp::defaults::smoothness;
  double smooth_angle_degrees = 25;
};

/// The settings --sweep runs: feature lengths 0.025 to 0.4 of the diagonal with and without
/// tagging, the paper's edge counts (tau 8 and 15), and the removal without the smoothness
/// criterion or with another angle P. The library's defaults are the setting labelled "default".
const std::vector<Fc_setting>& sweep_settings();

/// One tolerance of `--sweep tolerance`, as written (`0.2%`, `0.002`, `0.05units`) and as read.
struct Tolerance_setting {
  std::string label;
  qmp_common::Tolerance_value value;
};

/// The tolerances of `--sweep tolerance` given without a list: 0.1 % to 2 % of the diagonal.
const char* default_sweep_tolerances();

struct Options {
  std::vector<std::string> suites;
  std::vector<std::string> methods{"mcg", "sc", "pf", "fc"};
  int repeat = 1;
  std::string format = "md";
  std::string output;
  std::vector<int> refine{0};
  bool fit = true;
  int fit_samples = 8;
  struct {
    double alpha = qmp::defaults::alpha, epsilon = qmp::defaults::epsilon;
  } cost;
  double rho = qmp::defaults::rho;
  bool fork = true;
  bool progress = true;
  int jobs = 1;                       ///< meshes run at once (each in its own child)
  std::size_t shard = 0, shards = 1;  ///< run the cases k with k % shards == shard
  std::string refined_dir;
  std::string html_dir;                ///< one viewer page per mesh and an index page (index.html) in this folder
  std::vector<std::string> from_json;  ///< render (and merge) previous --format json outputs instead of running
  bool sweep = false;                  ///< also run fc over `sweep_settings()` (`--sweep` or `--sweep fc`)
  std::vector<Tolerance_setting> tolerance_sweep;  ///< `--sweep tolerance=...`: the tolerance layouts
  std::string command_line;
};

/// One mesh at one refinement level.
struct Case {
  std::string name;     ///< as shown in the tables
  std::string file;     ///< empty for a built-in mesh
  std::string builtin;  ///< bracket, torus, cylinder
  int refine = 0;
  std::size_t index = 0;  ///< in the whole suite, before sharding (merged shards are sorted by it)
};

/// The methods qmp_bench runs, in the order of `qmp::Method`.
const std::vector<std::string>& method_names();
/// Their names, comma-separated, for messages.
std::string method_list();
/// The key of a stage in the JSON output: the old names of the benchmark, which the paper's columns
/// and the figures of README.md use. The removal the run keeps is "removal_smooth" (with the
/// smoothness criterion, N_t3/N_s3); the variant without it (`removal_variant(true)`) is "removal" (N_t2/N_s2).
const char* stage_key(qmp::Partition_stage s);
/// The keys of `stages_ms` of method `name` that the CSV output has columns for, from the stages
/// of `qmp::stages_of()` (the JSON output has one more, "dihedral": ~0, as the angles are computed
/// once per mesh, before the methods).
std::vector<std::string> stage_keys(const std::string& name);

/// The options of the command line. \throws std::invalid_argument for a bad one.
Options parse_options(int argc, char** argv);
/// The usage text.
void print_usage(std::FILE* out);

/// The cases of the suites, times the refinement levels, restricted to the shard.
std::vector<Case> collect_cases(const Options& o);

}  // namespace qmp_bench

#endif  // QMP_BENCH_OPTIONS_H
