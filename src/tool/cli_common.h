// Pieces shared by the subcommands of the qmp tool.
#ifndef QMP_CLI_COMMON_H
#define QMP_CLI_COMMON_H

#include "staged_file.h"

#include <qmp/Partition_recorder.h>
#include <qmp/partition_quad_mesh.h>

#include <parse_number.h>
#include <partition_settings.h>
#include <nlohmann/json.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/Color.h>
#include <CGAL/Surface_mesh.h>

#include <boost/math/constants/constants.hpp>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace qmp_cli {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

// The exit statuses of the tool, as `qmp --help` lists them.
constexpr int exit_input_error = 1;      // unreadable or invalid input
constexpr int exit_usage_error = 2;      // bad command line (or a value the library rejects)
constexpr int exit_algorithm_error = 3;  // the computation failed: no valid partition, a singular fit
constexpr int exit_output_error = 4;     // an output cannot be written, or would replace the input
constexpr int exit_out_of_memory = 5;    // std::bad_alloc
constexpr int exit_internal_error = 6;   // a CGAL precondition or another bug of qmp

struct Usage_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// `--opt=value` as `--opt value`, for every argument that starts with `--`.
std::vector<std::string> split_option_values(const std::vector<std::string>& args);

/// Refuses, before anything is computed, outputs that cannot be written or that would lose a
/// file: an output that is the input or another output (the same file, by device and inode, or
/// the same path), a folder, a file in a folder that does not exist, and an existing file without
/// write permission (as `cp` does, qmp does not replace a read-only file). Empty names and "-"
/// (standard output) are skipped. \throws Usage_error (same file) or Output_error.
void check_outputs(const std::string& input, const std::vector<std::string>& outputs);

inline double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// A colour per patch id, neighbouring ids far apart.
CGAL::IO::Color patch_colour(std::size_t patch);

/// The output formats of `-o`, by the file's extension (case-insensitive).
enum class Mesh_format { off, obj, ply, vtu };

/// The format that `file`'s extension names. \throws Usage_error for any other extension.
Mesh_format mesh_format(const std::string& file);

/// Writes `mesh` to `path` in `format` with the patch of every face: PLY with a face property
/// `patch` (int) and a colour, OFF with a colour per face, OBJ with one group `patch_N` per patch
/// (its faces together), VTU (VTK XML UnstructuredGrid) with quad cells and the cell data `patch`.
/// \throws Output_error naming `target`.
void write_patch_mesh(const std::string& path, const std::string& target, Mesh_format format, const Mesh& mesh,
                      const std::vector<int>& face_patch);

/// The options of `qmp partition` that other subcommands (which partition first) share. The
/// defaults are the paper's full method: feature curves, speed control, path flipping and flat
/// path removal with the smoothness criterion.
struct Partition_options {
  std::string method = "fc";                                              // mcg, sc, pf or fc
  double alpha = qmp::defaults::alpha, epsilon = qmp::defaults::epsilon;  // path cost F = -C + alpha D
  double rho = qmp::defaults::rho;  // feature edges (curves and coverage): theta > rho
  qmp::Flip_search search = qmp::defaults::flip_search;
  unsigned seed = 0;
  double feature_length = qmp::defaults::feature_length;      // fc: shorter feature curves are dropped
  double tagging_distance = qmp::defaults::tagging_distance;  // fc: tagging's reach beside a curve
  std::size_t tau = qmp::defaults::tau;                       // fc with --tau: the paper's reading, in edges
  bool tagging = qmp::defaults::tagging;                      // fc
  bool remove_flat = true;                      // fc: flat path removal (the tool's default: the paper's full method)
  double eta = qmp::defaults::eta;              // removal: paths with F > eta
  bool smoothness = qmp::defaults::smoothness;  // removal: the boundary smoothness criterion
  double smooth_angle = qmp::defaults::smooth_angle;  // radians
  bool stages = false;  // also run the methods before this one (mcg, sc, pf), for the report
  std::optional<qmp_common::Tolerance_value> tolerance;  // --tolerance: the tolerance layout (fc, qmp fit's surfaces)
  // qmp fit's settings of the tolerance layout's fit; unset, the B-spline module's defaults
  std::optional<int> fit_samples_per_quad;  // of its deviation (qmp fit's --samples-per-quad)
  std::optional<double> fit_feature_angle;  // of its watertight fit (qmp fit's --feature-angle)
  bool fit_exact_deviation = false;         // of its last measure (qmp fit's --exact-deviation)
  std::vector<std::string> given;           // the options given on the command line, for check()

  /// \throws Usage_error for an option that does nothing with the chosen method (`--tau` without
  /// fc, `--smooth-angle` without removal or with `--no-smoothness`, `--stages` with mcg, `--seed`
  /// without `--search random`, ...) and for an option given twice.
  void check() const;

  qmp::Method method_enum() const;

  /// Whether the feature-curve tests count edges (`--tau`, the paper's reading) rather than measure
  /// lengths relative to the model.
  bool counts_edges() const { return std::find(given.begin(), given.end(), "--tau") != given.end(); }
};

/// Calls `f` with the named parameters of `options` for `method`.
template <typename F>
decltype(auto) with_named_parameters(const Partition_options& o, qmp::Method method, F&& f) {
  return f(qmp_common::named_parameters({method, o.alpha, o.epsilon, o.rho, o.counts_edges(), o.tau, o.feature_length,
                                         o.tagging_distance, o.tagging, o.remove_flat, o.eta, o.smoothness,
                                         o.smooth_angle, o.search, o.seed}));
}

/// The columns of the paper's evaluation table, for `fc`: T-junctions and patches before flat path
/// removal, after it without and with the smoothness criterion; times of each step (ms).
struct Paper_table {
  std::size_t n_t1 = 0, n_s1 = 0, n_t2 = 0, n_s2 = 0, n_t3 = 0, n_s3 = 0;
  double t_fc = 0, t_sc = 0, t_pf = 0, t_r = 0, t_t = 0;
  bool has_variant = false;  // N_t2/N_s2 measured (with --stages)
};

/// What one stage (MCG, SC, PF, FC, removal) gave.
struct Stage_result {
  std::string name;
  double cost = 0;
  std::size_t patches = 0, t_junctions = 0;
  qmp::Feature_coverage coverage;
  double ms = 0;
  std::vector<qmp::Path_snapshot> paths;  // with --stages
  std::vector<int> face_patch;            // with --stages
};

/// The figures of stage `name` from its record (`r.paths` kept only with `keep_paths`); `ms` its time.
inline Stage_result stage_result(const std::string& name, const qmp::Stage_record& r, double ms) {
  Stage_result s;
  s.name = name;
  s.cost = r.cost;
  s.patches = r.statistics.patches;
  s.t_junctions = r.statistics.t_junctions;
  s.coverage = r.coverage;
  s.ms = ms;
  s.paths = r.paths;
  return s;
}

/// The number `text` given to `option`. \throws Usage_error if it is not a finite number.
inline double parse_number(const std::string& option, const std::string& text) {
  return qmp_common::parse_number<Usage_error>(option, text);
}

/// The angle `text` given to `option` in radians, in [lo, hi]: a bare number in radians, or with
/// the unit deg or rad (qmp_common::parse_angle()). \throws Usage_error otherwise.
inline double parse_angle(const std::string& option, const std::string& text, double lo, double hi) {
  return qmp_common::parse_angle<Usage_error>(option, text, lo, hi);
}

/// The integer `text` given to `option`, in [lo, hi]. \throws Usage_error otherwise.
inline long parse_integer(const std::string& option, const std::string& text, long lo, long hi) {
  return qmp_common::parse_integer<Usage_error>(option, text, lo, hi);
}

/// Reads the partition option at `args[i]` (advancing `i` past its value); false if `args[i]` is
/// not one. \throws Usage_error for a bad value.
bool parse_partition_option(const std::vector<std::string>& args, std::size_t& i, Partition_options& options);

/// The help text of the partition options.
extern const char* const partition_options_help;

/// The layout by tolerance of `--tolerance` (a `qmp::bspline::Tolerance_layout`, cli_tolerance.h), opaque
/// here so that the subcommands compile no fitting: only cli_tolerance.cpp and fit_command.cpp see it.
struct Tolerance_outcome;

/// A feature edge on a straight chain of fewer feature edges than this counts as on no straight
/// chain (`qmp::straight_chain_coverage()`): a crease that crosses the quads at more than
/// atan(1/2), about 27 degrees, to their edges runs as a staircase of one- and two-edge steps, which no
/// straight path follows, while a crease along the quad edges is a chain of many, and even a short
/// feature (a chamfer three quads long) counts as straight.
constexpr std::size_t straight_chain_min_edges = 3;

/// Above this share of the feature weight on no straight chain, the tool warns that the sharp edges
/// do not run along the quad edges (`zigzag_warning()`). The shared meshes whose quads follow their
/// sharp edges stay at 0.33 or below, a crease at 30 degrees or more to the quads gives 0.78 or more
/// (the figures: doc/report.md).
constexpr double zigzag_warning_share = 0.5;

/// A partition of the mesh read from a file, checked by `qmp::Motorcycle_graph::check()`.
struct Partition_outcome {
  Mesh mesh;
  std::vector<int> face_patch;           // by face index (the file's order)
  std::vector<qmp::Indexed_path> paths;  // vertex indices in the file's order
  qmp::Partition_statistics statistics;
  std::size_t border_edges = 0;
  std::vector<double> path_costs;
  double cost = 0;                                         // G_W
  std::vector<std::pair<std::string, double>> timings_ms;  // by step, in order
  std::vector<Stage_result> stages;
  qmp::Flip_statistics flips;  // for pf and fc
  qmp::Feature_coverage coverage;
  std::vector<std::pair<int, int>> feature_edges;  // the edges the coverage counts, by their vertices
  double off_straight_chains = 0;  // the share of the feature weight on no straight chain (0 without feature edges)
  std::vector<std::pair<int, int>> feature_edges_off_chains;  // those edges, by their vertices
  std::vector<qmp::Indexed_feature_curve> feature_curves;     // for fc
  std::vector<std::size_t> extraordinary_vertices;            // vertex indices
  bool has_removal = false;
  qmp::Removal_statistics removal;
  Paper_table table;                             // for fc
  std::shared_ptr<Tolerance_outcome> tolerance;  // with --tolerance (a shared_ptr: its type is incomplete here)
};

#ifdef QMP_WITH_BSPLINE
/// The tolerance layout's figures for the reports ("Layouts by tolerance" in doc/bspline.md).
nlohmann::ordered_json tolerance_json(const Tolerance_outcome& t);

/// One line: the paper's patches, the tolerance layout's, and its deviation.
std::string tolerance_summary(const Tolerance_outcome& t);

/// Removes the paths of `mg`'s partition of `mesh` (read from `input`) that the tolerance of
/// `options` allows (`qmp::bspline::reduce_to_tolerance()`, with the named parameters of `method`).
/// \throws std::runtime_error when the paper's layout itself deviates beyond the tolerance.
std::shared_ptr<Tolerance_outcome> reduce_to_tolerance(const std::string& input, const Mesh& mesh,
                                                       qmp::Motorcycle_graph<Mesh>& mg,
                                                       const Partition_options& options, qmp::Method method);
#endif

/// The warning that most of the feature weight of `r`'s mesh lies on no straight chain (more than
/// `zigzag_warning_share`), with the figures and the remedy; empty if it does not.
std::string zigzag_warning(const std::string& input, const Partition_outcome& r);

/// Reads `input`, partitions it and checks the result; calls `options.check()` first.
/// \throws Usage_error, qmp::Invalid_mesh_error for a bad file, qmp::Partition_failure if no valid partition
/// could be made (the partition is checked before it is returned).
Partition_outcome compute_partition(const std::string& input, const Partition_options& options);

}  // namespace qmp_cli

#endif  // QMP_CLI_COMMON_H
