// One case of qmp_bench (run_case.h). Every method is the library's: `qmp::run_partition_stages()`
// with the stages of `qmp::Method`, observed by a `qmp::Partition_recorder` (fc with flat path
// removal, and the removal variant for the paper's N_t2/N_s2). The benchmark adds what the library
// does not measure: reading step by step, the raw-walk baseline of the MCG trace, the check, peak
// memory and the fitting deviation.
#include "run_case.h"

#include "case_times.h"
#include "measure.h"
#include "tables.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/Motorcycle_graph.h>
#include <qmp/Partition_recorder.h>
#include <qmp/generators.h>
#include <qmp/is_structured_partition.h>
#include <qmp/partition_quad_mesh.h>

#include <partition_settings.h>

#ifdef QMP_WITH_BSPLINE
#include <qmp/bspline/deviation.h>
#include <qmp/bspline/face_creases.h>
#include <qmp/bspline/fit_patches.h>
#include <qmp/bspline/fit_watertight.h>
#include <qmp/bspline/tolerance_layout.h>
#include <boost/property_map/function_property_map.hpp>
#endif

#ifdef QMP_WITH_HTML_VIEW
#include <html_view.h>
#endif

#include <boost/math/constants/constants.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/Surface_mesh.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <utility>
#include <vector>

#include <malloc.h>
#include <unistd.h>

namespace qmp_bench {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Graph = qmp::Motorcycle_graph<Mesh>;
namespace fs = std::filesystem;

// ----------------------------------------------------------------------------------------------
// reading

void read_timed(const std::string& file, Mesh& mesh, Json& j) {
  qmp::IO::Read_timings t;
  qmp::IO::read_quad_mesh(file, mesh, &t);
  j["read_parse_ms"] = t.parse_ms;
  j["read_validate_ms"] = t.validate_ms;
  j["read_build_ms"] = t.build_ms;
}

// The case's name as a file name: letters, digits, '.' and '-' kept, anything else '_'.
std::string file_name_of(const Case& c) {
  std::string base = c.name;
  for (char& ch : base)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-') ch = '_';
  return base;
}

std::string refined_file(const Case& c, const Options& o) {
  if (o.refined_dir.empty())
    return (fs::temp_directory_path() / ("qmp_bench_" + std::to_string(getpid()) + ".off")).string();
  return (fs::path(o.refined_dir) / (file_name_of(c) + ".off")).string();
}

// The refined mesh is written to an OFF file and read back, so that reading is timed at this size
// and the refinement's own memory is not counted; with --refined-dir the file is kept and reused.
void refine_and_reread(const Case& c, const Options& o, Mesh& mesh, Json& j, const Progress& progress) {
  const std::string file = refined_file(c, o);
  const bool keep = !o.refined_dir.empty();
  std::error_code ec;
  if (!keep || !fs::exists(file, ec)) {
    progress("refine");
    const double t0 = now_ms();
    qmp::refine_quad_mesh(mesh, c.refine);
    j["refine_ms"] = now_ms() - t0;
    if (keep) fs::create_directories(o.refined_dir, ec);
    std::ofstream out(file);
    out << std::setprecision(17);
    if (!CGAL::IO::write_OFF(out, mesh) || !out.flush()) throw std::runtime_error("cannot write " + file);
  }
  mesh = Mesh();
  malloc_trim(0);
  reset_peak_rss();
  progress("read (refined)");
  const double t0 = now_ms();
  try {
    read_timed(file, mesh, j);
  } catch (...) {
    if (!keep) std::remove(file.c_str());
    throw;
  }
  j["read_ms"] = now_ms() - t0;
  if (!keep) std::remove(file.c_str());
}

void load(const Case& c, const Options& o, Mesh& mesh, Json& j, const Progress& progress) {
  progress("read");
  const double t0 = now_ms();
  if (c.file.empty()) {
    if (!qmp::make_example(c.builtin, mesh)) throw std::runtime_error("no built-in mesh '" + c.builtin + "'");
  } else {
    read_timed(c.file, mesh, j);
  }
  j["read_ms"] = now_ms() - t0;
  if (c.refine > 0) refine_and_reread(c, o, mesh, j, progress);
}

// ----------------------------------------------------------------------------------------------
// the raw-walk baseline of the MCG trace

struct Walk_path {
  int halfedge, edges;
};

// The floor of tracing: each path of the MCG walked from its seed along straight(), one edge at a
// time, touching only `next`, `target` and an edge-owner array; no queue, no events, no checks.
// Returns a checksum so that the walk cannot be optimised away.
// `t` is the engine's compact connectivity (`Motorcycle_graph::topology()`): the walk measures the
// floor of the engine on the arrays it reads.
template <typename Topology>
long long raw_walk(const Topology& t, const std::vector<Walk_path>& paths, std::vector<int>& owner) {
  long long sum = 0;
  const int* next = t.next.data();
  const int* target = t.target.data();
  int* own = owner.data();
  for (std::size_t p = 0; p < paths.size(); ++p) {
    int h = paths[p].halfedge;
    for (int k = paths[p].edges; k > 0; --k) {
      own[h >> 1] = static_cast<int>(p);
      sum += target[h];
      h = next[next[h] ^ 1];
    }
  }
  return sum;
}

// The walk over the paths the MCG trace just made: warm (repeated for 20 ms) and cold (median of
// 5 walks, each after evicting the caches, the flush's memory left out of the peak).
void measure_walk(const Graph& mg, Walk_times& w, Peak_rss& peak_rss) {
  std::vector<Walk_path> walk;
  std::size_t edges = 0;
  for (const auto& p : mg.tracing_state().paths) {
    walk.push_back({p.first_halfedge, static_cast<int>(p.number_of_edges())});
    edges += p.number_of_edges();
  }
  w.traced_edges = edges;
  std::vector<int> owner(mg.topology().number_of_edges(), -1);
  long long sink = raw_walk(mg.topology(), walk, owner);  // warm up
  int times = 0;
  const double w0 = now_ms();
  double elapsed = 0;
  do {
    sink += raw_walk(mg.topology(), walk, owner);
    ++times;
    elapsed = now_ms() - w0;
  } while (elapsed < 20 && times < 1000000);
  w.warm_ms.push_back(elapsed / times);
  std::vector<double> cold;
  peak_rss.pause();
  for (int k = 0; k < 5; ++k) {
    flush_caches();
    const double c0 = now_ms();
    sink += raw_walk(mg.topology(), walk, owner);
    cold.push_back(now_ms() - c0);
  }
  peak_rss.resume();
  w.cold_ms.push_back(median(cold));
  if (sink == 42) std::fprintf(stderr, " ");  // keeps the walk
}

// ----------------------------------------------------------------------------------------------
// one method

/// The recorder, plus `after` right after each stage (the raw walk after the MCG trace: between
/// two stages, not in any stage's time).
struct Bench_visitor : qmp::Partition_recorder {
  std::function<void(qmp::Partition_stage)> after;

  void end_stage(qmp::Partition_stage s, const qmp::Stage_results& results) {
    qmp::Partition_recorder::end_stage(s, results);
    after(s);
  }
};

Json snapshot_json(const qmp::Stage_record& r) {
  return {{"patches", r.statistics.patches}, {"t_junctions", r.statistics.t_junctions}};
}

// The counts of the partition `mg` holds after `method`, with what the recorder saw.
Json method_result(const Graph& mg, const std::string& method, const qmp::Partition_recorder& recorder,
                   const Options& o, const qmp::Partition_check& check) {
  Json res;
  const qmp::Partition_statistics st = mg.statistics();
  const qmp::Feature_coverage cov = mg.feature_coverage(qmp::parameters::rho(o.rho));
  qmp_common::put_statistics(res, st, true);
  res["cost"] = mg.cost(qmp::parameters::alpha(o.cost.alpha).epsilon(o.cost.epsilon));
  res["feature_coverage"] = cov.covered;
  res["feature_edges"] = cov.feature_edges;
  res["covered_feature_edges"] = cov.covered_edges;
  res["valid"] = check.valid;
  if (!check.valid) res["check_message"] = check.message;
  if (method == "pf" || method == "fc") {
    res["flip_iterations"] = mg.last_flip_statistics().iterations;
    res["flip_candidates_evaluated"] = mg.last_flip_statistics().candidates_evaluated;
  }
  if (method == "fc") res["removed_paths"] = mg.last_removal_statistics().removed;
  Json snapshots = Json::object();
  if (const qmp::Stage_record* flip = recorder.find(qmp::Partition_stage::flip))
    snapshots["flip"] = snapshot_json(*flip);
  if (recorder.variant()) snapshots["removal"] = snapshot_json(*recorder.variant());
  if (const qmp::Stage_record* removal = recorder.find(qmp::Partition_stage::removal))
    snapshots["removal_smooth"] = snapshot_json(*removal);
  if (!snapshots.empty()) res["snapshots"] = snapshots;
  return res;
}

qmp::Partition_check check_labels(const Graph& mg, std::vector<int>& face_patch) {
  mg.patch_labels(face_patch);
  return mg.check();
}

/// What one run of a method gives: its times, and (on the first repeat) its result and labels.
struct Method_outcome {
  Method_run run;
  Json result;
  std::vector<int> labels;
  Json view_stage;      // with --html-dir: the method as a stage of the viewer's report (doc/report.md)
  Json feature_curves;  // with --html-dir, for fc
};

// The partition `mg` holds as a stage of the viewer's report: its numbers, paths (with F(W)) and labels.
Json view_stage_json(const Graph& mg, const std::string& name, const Json& result, double ms,
                     const std::vector<int>& labels, const Options& o) {
  const auto cost = qmp::parameters::alpha(o.cost.alpha).epsilon(o.cost.epsilon);
  Json paths = Json::array();
  const std::vector<qmp::Indexed_path> records = mg.indexed_paths();
  for (std::size_t i = 0; i < records.size(); ++i)
    paths.push_back({{"vertices", records[i].vertices},
                     {"kind", qmp::to_string(records[i].kind)},
                     {"end", qmp::to_string(records[i].end)},
                     {"cost", mg.path_cost(i, cost)}});
  return {{"name", name},
          {"cost", result["cost"]},
          {"patches", result["patches"]},
          {"t_junctions", result["t_junctions"]},
          {"feature_coverage", result["feature_coverage"]},
          {"ms", ms},
          {"paths", std::move(paths)},
          {"face_patch", labels}};
}

// Runs method `name`; fc with the feature-curve and removal parameters of `setting`, and with the
// removal variant without the smoothness criterion (for N_t2/N_s2) if `variant`.
Method_outcome run_method(Graph& mg, const std::string& name, const Options& o, const std::string& rep, bool view,
                          const Progress& progress, const std::function<void(const Graph&)>& after_mcg_trace,
                          const Fc_setting& setting = Fc_setting(), bool variant = true) {
  Method_outcome out;
  const bool fc = name == "fc";
  qmp_common::Partition_settings settings;
  settings.method = qmp::to_method(name);
  settings.alpha = o.cost.alpha;
  settings.epsilon = o.cost.epsilon;
  settings.rho = o.rho;
  settings.count_edges = setting.count_edges;
  settings.tau = setting.tau;
  settings.feature_length = setting.feature_length;
  settings.tagging_distance = setting.tagging_distance;
  settings.tagging = setting.tagging;
  settings.smoothness = setting.smoothness;
  settings.smooth_angle = setting.smooth_angle_degrees * boost::math::constants::pi<double>() / 180;
  settings.remove_flat = fc;
  const auto np = qmp_common::named_parameters(settings);
  Bench_visitor recorder;
  recorder.after = [&](qmp::Partition_stage s) {
    if (name == "mcg" && s == qmp::Partition_stage::trace) after_mcg_trace(mg);
  };
  progress(name + rep);
  double t0 = now_ms();
  mg.clear_paths();  // run_partition_stages clears them again: on no paths, nearly free
  out.run.reset_ms = now_ms() - t0;
  qmp::run_partition_stages(mg, np.visitor(std::ref(recorder)).removal_variant(fc && variant));
  for (const qmp::Stage_record& r : recorder.records()) out.run.stage_ms[stage_key(r.stage)] += r.ms;
  if (recorder.variant()) out.run.stage_ms["removal"] += recorder.variant()->ms;
  for (const auto& [key, ms] : out.run.stage_ms) out.run.ms += ms;
  progress(name + ": check" + rep);
  t0 = now_ms();
  const qmp::Partition_check check = check_labels(mg, out.labels);
  out.run.check_ms = now_ms() - t0;
  out.result = method_result(mg, name, recorder, o, check);
  if (view) {
    // the time a user waits for: without the removal variant measured on a copy
    const double variant_ms = recorder.variant() ? recorder.variant()->ms : 0.;
    out.view_stage = view_stage_json(mg, name, out.result, out.run.ms - variant_ms, out.labels, o);
    if (fc) {
      out.feature_curves = Json::array();
      for (const qmp::Indexed_feature_curve& c : mg.feature_curve_records())
        out.feature_curves.push_back({{"vertices", c.vertices}, {"type", qmp::to_string(c.type)}});
    }
  }
  return out;
}

// ----------------------------------------------------------------------------------------------
// the case: repeats of every method, medians

struct Case_runs {
  std::vector<double> validate_ms, dihedral_ms;
  Walk_times walk;
  std::vector<std::vector<Method_run>> runs;  // per method, per repeat
  std::vector<Json> results;                  // per method, of the first repeat
  std::vector<std::vector<int>> labels;
  bool deterministic = true;
  Json view_stages = Json::array();  // with --html-dir, in the order of the methods
  Json feature_curves = Json::array();
  std::vector<std::pair<int, int>> feature_edges;  // with --html-dir: the coverage's feature edges, by their vertices
};

void run_repeat(const Mesh& mesh, const Options& o, int r, Case_runs& cr, Json& j, Peak_rss& peak_rss,
                const Progress& progress) {
  const std::string rep =
      o.repeat > 1 ? " (run " + std::to_string(r + 1) + " of " + std::to_string(o.repeat) + ")" : "";
  progress("validate" + rep);
  double t0 = now_ms();
  Graph mg(mesh);
  cr.validate_ms.push_back(now_ms() - t0);
  progress("dihedral" + rep);
  t0 = now_ms();
  mg.dihedral_angles();
  cr.dihedral_ms.push_back(now_ms() - t0);
  if (r == 0) {
    j["extraordinary_vertices"] = mg.extraordinary_vertices().size();
    j["straight_chain_coverage"] = qmp::straight_chain_coverage(mg, o.rho, 8);
  }
  for (std::size_t mi = 0; mi < o.methods.size(); ++mi) {
    try {
      Method_outcome m = run_method(mg, o.methods[mi], o, rep, r == 0 && !o.html_dir.empty(), progress,
                                    [&](const Graph& g) { measure_walk(g, cr.walk, peak_rss); });
      cr.runs[mi].push_back(m.run);
      if (r == 0) {
        cr.results[mi] = std::move(m.result);
        cr.labels[mi] = std::move(m.labels);
        if (!m.view_stage.is_null()) cr.view_stages.push_back(std::move(m.view_stage));
        if (!m.feature_curves.is_null()) cr.feature_curves = std::move(m.feature_curves);
      } else if (cr.results[mi].contains("patches") && (cr.results[mi]["patches"] != m.result["patches"] ||
                                                        cr.results[mi]["t_junctions"] != m.result["t_junctions"])) {
        cr.deterministic = false;
      }
    } catch (const std::exception& e) {
      if (r == 0) cr.results[mi] = Json{{"error", e.what()}};
      cr.runs[mi].push_back(Method_run{});
    }
  }
#ifdef QMP_WITH_HTML_VIEW
  // once, after the timed runs: the same edges for every method
  if (r == 0 && !o.html_dir.empty()) cr.feature_edges = mg.feature_edge_vertices(o.rho);
#endif
}

#ifdef QMP_WITH_BSPLINE
Json continuity_json(const qmp::bspline::Continuity_report& c) {
  return {{"max_gap_relative", c.max_gap_relative},
          {"max_normal_jump_smooth", c.max_normal_jump_smooth},
          {"max_normal_jump_smooth_interior", c.max_normal_jump_smooth_interior},
          {"max_normal_jump_smooth_at_vertices", c.max_normal_jump_smooth_at_vertices},
          {"mean_normal_jump_smooth", c.mean_normal_jump_smooth},
          {"p99_normal_jump_smooth", c.p99_normal_jump_smooth},
          {"share_smooth_under_0.1_degree", c.share_smooth_under_tenth_degree},
          {"max_normal_jump_feature", c.max_normal_jump_feature},
          {"mean_normal_jump_feature", c.mean_normal_jump_feature},
          {"smooth_chains", c.smooth_chains},
          {"feature_chains", c.feature_chains}};
}

// The paper's fitting (one uniform surface per patch, each alone: `fit_patches`) and the watertight
// one (`fit_watertight`: shared boundary curves, tangent continuity across smooth boundaries), each
// with its deviation from the mesh and the gaps and normal jumps across the patch boundaries
// (`measure_continuity`, on the same boundary chains for both).
Json deviation(const Mesh& mesh, const std::vector<int>& lab, const Options& o, bool watertight = true) {
  Json out;
  const auto face_patch = boost::make_function_property_map<Mesh::Face_index>(
      [&lab](Mesh::Face_index f) { return lab[static_cast<std::size_t>(f)]; });
  // The partition goes with the samples, so that each sample is searched from its quad, as `qmp
  // fit` does (the tree only where that quad's neighbourhood cannot certify the answer).
  const auto samples = qmp::bspline::parameters::samples_per_quad(o.fit_samples).face_patch_map(face_patch);
  try {
    const double t0 = now_ms();
    const std::vector<qmp::bspline::Patch_surface> surfaces = qmp::bspline::fit_patches(mesh, face_patch);
    const qmp::bspline::Deviation_report d = qmp::bspline::measure_deviation(mesh, surfaces, samples);
    const double ms = now_ms() - t0;
    std::size_t thin = 0;
    for (const qmp::bspline::Patch_deviation& p : d.patches) thin += std::min(p.rows, p.cols) <= 2;
    out = {{"max", d.max},
           {"rms", d.rms},
           {"max_relative", d.max_relative},
           {"rms_relative", d.rms_relative},
           {"thin_patches", thin},
           {"samples_per_quad", d.samples_per_quad},
           {"ms", ms}};
    const qmp::bspline::Watertight_model topology = qmp::bspline::model_topology(mesh, face_patch);
    out["continuity"] = continuity_json(qmp::bspline::measure_continuity(
        topology,
        [&surfaces](std::size_t p) -> const qmp::bspline::Uniform_bicubic_surface& { return surfaces[p].surface; },
        d.bbox_diagonal));
  } catch (const std::exception& e) {
    out["error"] = e.what();
  }
  if (!watertight) return out;
  try {
    const double t0 = now_ms();
    const qmp::bspline::Watertight_model model = qmp::bspline::fit_watertight(mesh, face_patch);
    const qmp::bspline::Deviation_report d = qmp::bspline::measure_deviation(mesh, model.patches, samples);
    const double ms = now_ms() - t0;
    Json w = {{"max_relative", d.max_relative}, {"rms_relative", d.rms_relative}, {"ms", ms}};
    w["continuity"] = continuity_json(qmp::bspline::measure_continuity(model, d.bbox_diagonal));
    const qmp::bspline::Face_crease_report creases = qmp::bspline::measure_face_creases(model.patches);
    w["continuity"]["face_crease_lines"] = creases.lines;
    w["continuity"]["face_crease_lines_over_1_degree"] = creases.lines_over_one_degree;
    w["continuity"]["max_face_crease"] = creases.max_normal_jump;
    out["watertight"] = std::move(w);
  } catch (const std::exception& e) {
    out["watertight"] = {{"error", e.what()}};
  }
  return out;
}
#endif

void fit_methods(const Mesh& mesh, const Case_runs& cr, const Options& o, Json& methods, const Progress& progress) {
#ifdef QMP_WITH_BSPLINE
  if (!o.fit) return;
  for (std::size_t mi = 0; mi < o.methods.size(); ++mi) {
    Json& res = methods[o.methods[mi]];
    if (res.contains("error") || !res["valid"].get<bool>()) continue;
    progress(o.methods[mi] + ": fitting");
    res["deviation"] = deviation(mesh, cr.labels[mi], o);
  }
#else
  (void)mesh, (void)cr, (void)o, (void)methods, (void)progress;
#endif
}

// --sweep: fc over every setting of `sweep_settings()`, each with its counts, coverage and (with
// the fitting module) the deviation of the paper's fitting.
Json run_sweep(const Mesh& mesh, const Options& o, const Progress& progress) {
  Graph mg(mesh);
  Json rows = Json::array();
  for (const Fc_setting& s : sweep_settings()) {
    Json row = {{"setting", s.label},
                {"lengths", s.count_edges ? "edges" : "diagonal"},
                {"tagging", s.tagging},
                {"smoothness", s.smoothness}};
    if (s.count_edges)
      row["tau"] = s.tau;
    else
      row["feature_length"] = s.feature_length;
    if (s.smoothness) row["smooth_angle_degrees"] = s.smooth_angle_degrees;
    try {
      progress("sweep: " + s.label);
      Method_outcome m = run_method(
          mg, "fc", o, " (sweep: " + s.label + ")", false, progress, [](const Graph&) {}, s, false);
      for (const char* key : {"patches", "t_junctions", "feature_coverage", "cost", "valid"}) row[key] = m.result[key];
      row["feature_curves"] = mg.feature_curve_records().size();
      row["ms"] = m.run.ms;
#ifdef QMP_WITH_BSPLINE
      if (o.fit && m.result["valid"].get<bool>()) {
        progress("sweep: " + s.label + ": fitting");
        row["deviation"] = deviation(mesh, m.labels, o, false);
      }
#endif
    } catch (const std::exception& e) {
      row["error"] = e.what();
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

#ifdef QMP_WITH_BSPLINE
// --sweep tolerance: the default layout (the paper's method as `qmp fit` runs it: fc with flat path
// removal) and the max deviation of its watertight fit, then the layout by tolerance
// (`reduce_to_tolerance()`, as `qmp fit --tolerance T`) for each T, each from the paper's layout.
// "ms" of a row is the tolerance stage (its searches, watertight fits and measures); the default's
// "fit_ms" is its watertight fit and measure, "partition_ms" the paper's stages both start with;
// "cpu_ms", "fit_cpu_ms" and "partition_cpu_ms" the same in CPU time (of all threads).
Json run_tolerance_sweep(const Mesh& mesh, const Options& o, const Progress& progress) {
  namespace bp = qmp::bspline::parameters;
  qmp_common::Partition_settings settings;
  settings.method = qmp::Method::fc;
  settings.alpha = o.cost.alpha;
  settings.epsilon = o.cost.epsilon;
  settings.rho = o.rho;
  settings.remove_flat = true;
  const auto np = qmp_common::named_parameters(settings);
  Graph mg(mesh);
  Json out;
  try {
    progress("tolerance sweep: default layout");
    double t0 = now_ms(), c0 = cpu_ms();
    qmp::run_partition_stages(mg, np);
    const double partition_ms = now_ms() - t0, partition_cpu_ms = cpu_ms() - c0;
    std::vector<int> labels;
    const std::size_t patches = mg.patch_labels(labels);
    const auto face_patch = boost::make_function_property_map<Mesh::Face_index>(
        [&labels](Mesh::Face_index f) { return labels[static_cast<std::size_t>(f)]; });
    t0 = now_ms();
    c0 = cpu_ms();
    const qmp::bspline::Watertight_model model = qmp::bspline::fit_watertight(mesh, face_patch);
    const qmp::bspline::Deviation_report d = qmp::bspline::measure_deviation(
        mesh, model.patches, bp::samples_per_quad(o.fit_samples).face_patch_map(face_patch));
    out["default"] = {{"patches", patches},
                      {"max_deviation", d.max},
                      {"max_deviation_relative", d.max_relative},
                      {"bbox_diagonal", d.bbox_diagonal},
                      {"partition_ms", partition_ms},
                      {"fit_ms", now_ms() - t0},
                      {"partition_cpu_ms", partition_cpu_ms},
                      {"fit_cpu_ms", cpu_ms() - c0}};
  } catch (const std::exception& e) {
    out["default"] = {{"error", e.what()}};
    return out;
  }
  Json rows = Json::array();
  for (std::size_t k = 0; k < o.tolerance_sweep.size(); ++k) {
    const Tolerance_setting& s = o.tolerance_sweep[k];
    Json row = {{"tolerance", s.label}};
    try {
      progress("tolerance sweep: " + s.label);
      if (k > 0) qmp::run_partition_stages(mg, np);  // back to the paper's layout
      const double t0 = now_ms(), c0 = cpu_ms();
      const qmp::bspline::Tolerance_layout t =
          s.value.absolute
              ? qmp::bspline::reduce_to_tolerance(
                    mesh, mg, bp::samples_per_quad(o.fit_samples, bp::absolute_tolerance(s.value.value, np)))
              : qmp::bspline::reduce_to_tolerance(
                    mesh, mg, bp::samples_per_quad(o.fit_samples, bp::tolerance(s.value.value, np)));
      row["ms"] = now_ms() - t0;
      row["cpu_ms"] = cpu_ms() - c0;
      const qmp::Partition_check check = mg.check();
      row["tolerance_absolute"] = t.tolerance;
      row["tolerance_relative"] = t.bbox_diagonal > 0 ? t.tolerance / t.bbox_diagonal : 0.0;
      row["patches_before"] = t.patches_before;
      row["patches"] = t.patches;
      row["removed"] = t.removed;
      row["max_deviation"] = t.deviation.max;
      row["max_deviation_relative"] = t.deviation.max_relative;
      row["within_tolerance"] = t.within_tolerance;
      row["rounds"] = t.rounds;
      row["frozen_faces"] = t.frozen_faces;
      row["refused_by_deviation"] = t.refused_deviation;
      row["valid"] = check.valid;
      if (!check.valid) row["check_message"] = check.message;
    } catch (const std::exception& e) {
      row["error"] = e.what();
    }
    rows.push_back(std::move(row));
  }
  out["rows"] = std::move(rows);
  return out;
}
#endif

// --html-dir: the viewer's page of the case, every method run a stage of it; the page's file name
// (in the folder) goes to "html", or why it could not be written to "html_error".
void write_view_page(const Case& c, const Mesh& mesh, const Case_runs& cr, const Options& o, Json& j,
                     const Progress& progress) {
  if (o.html_dir.empty() || cr.view_stages.empty()) return;
#ifdef QMP_WITH_HTML_VIEW
  progress("viewer page");
  Json report;
  report["mesh"] = {{"file", c.name}};
  std::string methods;
  for (const Json& s : cr.view_stages) methods += (methods.empty() ? "" : ", ") + s["name"].get<std::string>();
  report["method"] = methods;
  report["stages"] = cr.view_stages;
  report["feature_curves"] = cr.feature_curves;
  if (!cr.feature_edges.empty()) report["feature_coverage"] = {{"edges", cr.feature_edges}};
  // the case's index first: unique (two suites may hold meshes of the same name), in the suite's order
  char number[32];
  std::snprintf(number, sizeof number, "%04zu-", c.index);
  const std::string page = number + file_name_of(c) + ".html";
  try {
    std::error_code ec;
    fs::create_directories(o.html_dir, ec);
    qmp_cli::write_partition_html((fs::path(o.html_dir) / page).string(), mesh, report);
    j["html"] = page;
  } catch (const std::exception& e) {
    j["html_error"] = e.what();
  }
#else
  (void)c, (void)mesh, (void)j, (void)progress;
#endif
}

}  // namespace

Json run_case(const Case& c, const Options& o, const Progress& progress) {
  Json j;
  j["mesh"] = c.name;
  if (!c.file.empty()) j["file"] = c.file;
  j["refine"] = c.refine;
  j["case"] = c.index;
  const double rss_start = status_mb("VmRSS");
  reset_peak_rss();
  Mesh mesh;
  try {
    load(c, o, mesh, j, progress);
  } catch (const std::exception& e) {
    j["error"] = e.what();
    j["peak_rss_mb"] = status_mb("VmHWM");
    return j;
  }
  const double peak_before_pipeline = status_mb("VmHWM");  // reading (for a refined mesh: of the file)
  malloc_trim(0);
  const double rss_loaded = status_mb("VmRSS");
  j["vertices"] = num_vertices(mesh);
  j["faces"] = num_faces(mesh);
  j["rss_baseline_mb"] = rss_start;       // the process before the mesh (code, libraries)
  j["mesh_mb"] = rss_loaded - rss_start;  // the loaded Surface_mesh (RSS growth, after malloc_trim)
  j["peak_rss_mb"] = nullptr;             // filled below, kept here for the order of the keys
  j["pipeline_peak_rss_mb"] = nullptr;
  Peak_rss peak_rss;
  peak_rss.start();
  Case_runs cr;
  cr.runs.resize(o.methods.size());
  cr.results.resize(o.methods.size());
  cr.labels.resize(o.methods.size());
  try {
    for (int r = 0; r < o.repeat; ++r) run_repeat(mesh, o, r, cr, j, peak_rss, progress);
  } catch (const std::exception& e) {  // validation
    j["error"] = e.what();
    j.erase("pipeline_peak_rss_mb");
    j["peak_rss_mb"] = status_mb("VmHWM");
    return j;
  }
  const double pipeline_peak = peak_rss.peak();
  j["validate_ms"] = median(cr.validate_ms);
  j["dihedral_ms"] = median(cr.dihedral_ms);
  Json methods = Json::object();
  for (std::size_t mi = 0; mi < o.methods.size(); ++mi)
    methods[o.methods[mi]] = method_medians(cr.results[mi], cr.runs[mi]);
  walk_ratios(cr.walk, methods, j);
  if (!cr.deterministic) j["nondeterministic"] = true;
  write_view_page(c, mesh, cr, o, j, progress);
  fit_methods(mesh, cr, o, methods, progress);
  j["methods"] = methods;
  if (o.sweep) j["sweep"] = run_sweep(mesh, o, progress);
#ifdef QMP_WITH_BSPLINE
  if (!o.tolerance_sweep.empty()) j["tolerance_sweep"] = run_tolerance_sweep(mesh, o, progress);
#endif
  j["paper"] = paper_values(j);
  j["pipeline_peak_rss_mb"] = pipeline_peak;
  j["peak_rss_mb"] = std::max(peak_before_pipeline, peak_rss.peak());  // reading and fitting included
  return j;
}

}  // namespace qmp_bench
