// The options of qmp_bench and its list of cases (meshes x refinement levels). No CGAL.
#ifndef QMP_BENCH_OPTIONS_H
#define QMP_BENCH_OPTIONS_H

#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace qmp_bench {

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
    double alpha = 0.4, epsilon = 1.0;
  } cost;
  double rho = 0.4;
  bool fork = true;
  bool progress = true;
  int jobs = 1;                       ///< meshes run at once (each in its own child)
  std::size_t shard = 0, shards = 1;  ///< run the cases k with k % shards == shard
  std::string refined_dir;
  std::string html_dir;                ///< one viewer page per mesh and an index page (index.html) in this folder
  std::vector<std::string> from_json;  ///< render (and merge) previous --format json outputs instead of running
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
/// The keys of `stages_ms` of method `name` that the CSV output has columns for (the JSON output
/// has one more, "dihedral": ~0, as the angles are computed once per mesh, before the methods).
std::vector<std::string> stage_keys(const std::string& name);

/// The options of the command line. \throws std::invalid_argument for a bad one.
Options parse_options(int argc, char** argv);
/// The usage text.
void print_usage(std::FILE* out);

/// The cases of the suites, times the refinement levels, restricted to the shard.
std::vector<Case> collect_cases(const Options& o);

}  // namespace qmp_bench

#endif  // QMP_BENCH_OPTIONS_H
