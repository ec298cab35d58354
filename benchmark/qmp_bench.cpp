// qmp_bench: the benchmark executable over mesh suites (benchmark/README.md).
//
//   qmp_bench SUITE... [--methods mcg,sc,pf] [--repeat N] [--format md|csv|json] [-o FILE]
//             [--refine 0,1,2] [--no-fit] [--fit-samples K] [--no-fork]
//
// Every mesh runs in a child process (fork): its peak RSS (VmHWM) is its own, and a crash of one
// mesh is reported in the table instead of ending the run. The child sends its results to the parent
// as one JSON object per mesh (the objects of the `--format json` output); the parent writes the
// tables from them.
//
// The methods and their stages are one table, `method_table()`; the paper's columns are another,
// `paper_columns()`, which say which stage of which method gives each column. Adding a method is
// adding a row to the first; its columns appear in every output format.
#include <qmp/IO/read_quad_mesh.h>
#include <qmp/Motorcycle_graph.h>
#include <qmp/generators.h>
#include <qmp/is_structured_partition.h>

#ifdef QMP_WITH_BSPLINE
#include <qmp/bspline/deviation.h>
#include <qmp/bspline/fit_patches.h>
#include <boost/property_map/function_property_map.hpp>
#endif

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/Surface_mesh.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <malloc.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Graph = qmp::Motorcycle_graph<Mesh>;
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

const char* const usage = R"(usage: qmp_bench [SUITE...] [options]
  A SUITE is a folder (searched recursively for .off, .obj and .ply files), a mesh file, a list
  file (one mesh path a line, relative to the list's folder; '#' starts a comment), or
  builtin[:bracket|torus|cylinder] (the meshes the library generates). Default: ../shared/meshes
  beside the source tree when present, otherwise builtin.
options:
  --methods LIST      comma-separated methods (default mcg,sc,pf,fc; available: %s)
  --repeat N          run every mesh N times and report the median times (default 1)
  --format md|csv|json  output format (default md)
  -o FILE             write the output to FILE (default: standard output)
  --refine LIST       comma-separated refinement levels (default 0): level L splits every quad into
                      four L times before partitioning (the mesh is then written to a temporary OFF
                      file and read back, so that reading is timed at that size)
  --refined-dir DIR   keep the refined meshes in DIR (and reuse them: no refinement then)
  --from-json FILE    write the tables of a previous --format json output (no run): e.g. its
                      markdown and CSV from one run
  --no-fit            skip the B-spline fitting deviation (it is measured when the fitting module is built)
  --fit-samples K     samples per quad along u and v for the deviation (default 8)
  --alpha A, --epsilon E  path cost F = -C + A D (defaults 0.4, 1.0)
  --rho R             feature edges for the feature coverage: theta > R (default 0.4)
  --no-fork           run every mesh in this process (VmHWM reset through /proc/self/clear_refs)
  --quiet             no progress line
)";

// ----------------------------------------------------------------------------------------------
// clock, memory

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// A field of /proc/self/status in MB (VmRSS, VmHWM), or -1.
double status_mb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(field);
  while (std::getline(in, line))
    if (line.compare(0, n, field) == 0 && line.size() > n && line[n] == ':') return std::stod(line.substr(n + 1)) / 1024.0;
  return -1;
}

/// Resets VmHWM to the current RSS (Linux >= 4.0).
bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ----------------------------------------------------------------------------------------------
// options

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
  std::string refined_dir;
  std::string from_json;  // render a previous --format json output instead of running
  std::string command_line;
};

// ----------------------------------------------------------------------------------------------
// the methods and their stages

/// What a stage works on: the staged algorithm, the options, and what the stage wants reported.
struct Run_context {
  Graph& mg;
  const Options& options;
  Json extra = Json::object();  ///< method-specific results (e.g. flip iterations), reported as is
  std::optional<Graph> snapshot = std::nullopt;  ///< an alternative the stage measured on a copy of mg
};

struct Stage {
  std::string name;
  std::function<void(Run_context&)> run;
  bool snapshot = false;  ///< record patches and T-junctions after this stage (for the paper's columns)
};

struct Method {
  std::string name;
  std::string description;
  std::vector<Stage> stages;  ///< run in order after clear_paths(); the method's time is their sum
};

Stage seeds_stage() {
  return {"seeds", [](Run_context& c) { c.mg.add_extraordinary_seeds(); }};
}
Stage cut_stage() {
  return {"cut", [](Run_context& c) { c.mg.cut_non_disk_regions(); }};
}
Stage sc_trace_stage() {
  return {"trace", [](Run_context& c) { c.mg.trace(qmp::Dihedral_speed()); }};
}
Stage flip_stage() {
  return {"flip",
          [](Run_context& c) {
            const qmp::Flip_statistics s =
                c.mg.flip_paths(qmp::parameters::alpha(c.options.cost.alpha).epsilon(c.options.cost.epsilon));
            c.extra["flip_iterations"] = s.iterations;
            c.extra["flip_candidates_evaluated"] = s.candidates_evaluated;
          },
          true};
}

const std::vector<Method>& method_table() {
  static const std::vector<Method> table = {
      {"mcg", "motorcycle graph (constant speed)", {seeds_stage(), {"trace", [](Run_context& c) { c.mg.trace(); }}, cut_stage()}},
      {"sc", "speed control", {seeds_stage(), sc_trace_stage(), cut_stage()}},
      {"pf", "speed control + path flipping", {seeds_stage(), sc_trace_stage(), cut_stage(), flip_stage()}},
      // fc: feature curves + SC + PF, then flat path removal. The paper reports the removal without
      // the smoothness criterion (measured on a copy: "removal") and with it (the result:
      // "removal_smooth"); the method's time counts both, t_R only the second.
      {"fc", "feature curves + SC + PF + flat path removal",
       {{"features", [](Run_context& c) { c.mg.add_feature_curves(qmp::parameters::rho(c.options.rho)); }},
        seeds_stage(), sc_trace_stage(), cut_stage(), flip_stage(),
        {"removal",
         [](Run_context& c) {
           c.snapshot.emplace(c.mg);
           c.snapshot->remove_flat_paths(
               qmp::parameters::alpha(c.options.cost.alpha).epsilon(c.options.cost.epsilon).smoothness(false));
         },
         true},
        {"removal_smooth",
         [](Run_context& c) {
           const qmp::Removal_statistics s =
               c.mg.remove_flat_paths(qmp::parameters::alpha(c.options.cost.alpha).epsilon(c.options.cost.epsilon));
           c.extra["removed_paths"] = s.removed;
         },
         true}}},
  };
  return table;
}

const Method* find_method(const std::string& name) {
  for (const Method& m : method_table())
    if (m.name == name) return &m;
  return nullptr;
}

/// A column of the paper's evaluation table: from the first of `methods` that was run, either the
/// snapshot after `stages[0]` (field "T" = T-junctions, "S" = patches) or the sum of the times of
/// `stages` ("ms"; "total" = the method's whole time plus the dihedral angles, less fc's "removal"
/// stage, the removal without smoothness measured on a copy for N_t2/N_s2).
struct Paper_column {
  const char* name;
  const char* field;
  std::vector<const char*> methods;
  std::vector<const char*> stages;
};

const std::vector<Paper_column>& paper_columns() {
  static const std::vector<Paper_column> columns = {
      {"N_t1", "T", {"fc"}, {"flip"}},
      {"N_s1", "S", {"fc"}, {"flip"}},
      {"N_t2", "T", {"fc"}, {"removal"}},
      {"N_s2", "S", {"fc"}, {"removal"}},
      {"N_t3", "T", {"fc"}, {"removal_smooth"}},
      {"N_s3", "S", {"fc"}, {"removal_smooth"}},
      {"t_FC", "ms", {"fc"}, {"features"}},
      {"t_SC", "ms", {"fc", "pf", "sc"}, {"seeds", "trace", "cut"}},
      {"t_PF", "ms", {"fc", "pf"}, {"flip"}},
      {"t_R", "ms", {"fc"}, {"removal_smooth"}},
      {"t_T", "total", {"fc", "pf", "sc", "mcg"}, {}},
  };
  return columns;
}

// ----------------------------------------------------------------------------------------------
// the cases

struct Case {
  std::string name;     // as shown in the tables
  std::string file;     // empty for a built-in mesh
  std::string builtin;  // bracket, torus, cylinder
  int refine = 0;
};

bool is_mesh_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".off" || ext == ".obj" || ext == ".ply";
}

std::vector<Case> collect_cases(const Options& o) {
  std::vector<Case> base;
  for (const std::string& suite : o.suites) {
    if (suite.rfind("builtin", 0) == 0) {
      const std::string which = suite.size() > 8 ? suite.substr(8) : "";
      for (const char* b : {"bracket", "torus", "cylinder"})
        if (which.empty() || which == b) base.push_back({std::string("builtin:") + b, "", b});
      continue;
    }
    const fs::path p(suite);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<Case> found;
      for (auto it = fs::recursive_directory_iterator(p, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
        if (it->is_regular_file() && is_mesh_file(it->path()))
          found.push_back({fs::relative(it->path(), p).generic_string(), it->path().string(), ""});
      std::sort(found.begin(), found.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
      base.insert(base.end(), found.begin(), found.end());
    } else if (is_mesh_file(p) || !fs::exists(p, ec)) {
      base.push_back({p.generic_string(), p.string(), ""});  // a missing file is reported as an error
    } else {
      std::ifstream in(p);
      std::string line;
      while (std::getline(in, line)) {
        line = line.substr(0, line.find('#'));
        line.erase(0, line.find_first_not_of(" \t\r"));
        line.erase(line.find_last_not_of(" \t\r") + 1);
        if (line.empty()) continue;
        const fs::path f = fs::path(line).is_absolute() ? fs::path(line) : p.parent_path() / line;
        base.push_back({line, f.string(), ""});
      }
    }
  }
  std::vector<Case> cases;
  for (const Case& c : base)
    for (int level : o.refine) {
      Case r = c;
      r.refine = level;
      if (level > 0) r.name += " x4^" + std::to_string(level);
      cases.push_back(r);
    }
  return cases;
}

// ----------------------------------------------------------------------------------------------
// one mesh

class Progress {
 public:
  Progress(bool on, std::size_t k, std::size_t n, std::string name)
      : on_(on && isatty(STDERR_FILENO)), k_(k), n_(n), name_(std::move(name)) {}
  void operator()(const std::string& what) const {
    if (!on_) return;
    std::fprintf(stderr, "\r\033[Kmesh %zu of %zu: %s: %s", k_, n_, name_.c_str(), what.c_str());
    std::fflush(stderr);
  }

 private:
  bool on_;
  std::size_t k_, n_;
  std::string name_;
};

struct Walk_path {
  int halfedge, edges;
};

// The floor of tracing: each path of the MCG walked from its seed along straight(), one edge at a
// time, touching only `next`, `target` and an edge-owner array; no queue, no events, no checks.
// Returns a checksum so that the walk cannot be optimised away.
long long raw_walk(const qmp::internal::Quad_topology& t, const std::vector<Walk_path>& paths, std::vector<int>& owner) {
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

// Evicts the caches: writes and reads a buffer well beyond the last-level cache. The buffer is
// mapped for the occasion and unmapped after; the peak RSS it causes is taken out by the caller
// (`Peak_rss`).
void flush_caches() {
  const std::size_t size = 64u << 20;
  void* p = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return;
  volatile char* buffer = static_cast<volatile char*>(p);
  for (std::size_t i = 0; i < size; i += 64) buffer[i] = static_cast<char>(i);
  long sum = 0;
  for (std::size_t i = 0; i < size; i += 64) sum += buffer[i];
  munmap(p, size);
  if (sum == 1) std::fprintf(stderr, " ");
}

/// The peak RSS of a phase, leaving out excursions of the benchmark's own (the cache flush):
/// `pause()` before one records the peak so far, `resume()` after it resets VmHWM.
class Peak_rss {
 public:
  void start() {
    peak_ = 0;
    reset_peak_rss();
  }
  void pause() { peak_ = std::max(peak_, status_mb("VmHWM")); }
  void resume() { reset_peak_rss(); }
  double peak() const { return std::max(peak_, status_mb("VmHWM")); }

 private:
  double peak_ = 0;
};

// qmp::IO::read_quad_mesh() step by step (same calls, same messages), to time each step.
void read_timed(const std::string& file, Mesh& mesh, Json& j) {
  std::vector<Kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  mesh.clear();
  double t0 = now_ms();
  qmp::IO::read_polygon_soup(file, points, polygons);
  j["read_parse_ms"] = now_ms() - t0;
  t0 = now_ms();
  try {
    qmp::validate_quad_soup(points, polygons);
  } catch (const qmp::Invalid_mesh_error& e) {
    throw qmp::Invalid_mesh_error(file + ": " + e.what(), e.element(), e.index());
  }
  j["read_validate_ms"] = now_ms() - t0;
  t0 = now_ms();
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  j["read_build_ms"] = now_ms() - t0;
}

struct Method_run {  // one run of one method
  std::map<std::string, double> stage_ms;
  double ms = 0, check_ms = 0, reset_ms = 0;
};

Json run_case(const Case& c, const Options& o, const Progress& progress) {
  Json j;
  j["mesh"] = c.name;
  if (!c.file.empty()) j["file"] = c.file;
  j["refine"] = c.refine;
  const double rss_start = status_mb("VmRSS");
  reset_peak_rss();
  Mesh mesh;
  try {
    progress("read");
    double t0 = now_ms();
    if (c.file.empty()) {
      if (c.builtin == "bracket")
        qmp::make_bracket(mesh);
      else if (c.builtin == "torus")
        qmp::make_torus(mesh, 48, 24);
      else
        qmp::make_cylinder(mesh, 48, 24);
    } else {
      read_timed(c.file, mesh, j);
    }
    j["read_ms"] = now_ms() - t0;
    if (c.refine > 0) {
      // The refined mesh is written to an OFF file and read back, so that reading is timed at this
      // size and the refinement's own memory is not counted; with --refined-dir the file is kept and
      // reused by later runs.
      std::string file;
      bool keep = !o.refined_dir.empty();
      if (keep) {
        std::string base = c.name;
        for (char& ch : base)
          if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-') ch = '_';
        file = (fs::path(o.refined_dir) / (base + ".off")).string();
      } else {
        file = (fs::temp_directory_path() / ("qmp_bench_" + std::to_string(getpid()) + ".off")).string();
      }
      std::error_code ec;
      if (!keep || !fs::exists(file, ec)) {
        progress("refine");
        t0 = now_ms();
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
      t0 = now_ms();
      try {
        read_timed(file, mesh, j);
      } catch (...) {
        if (!keep) std::remove(file.c_str());
        throw;
      }
      j["read_ms"] = now_ms() - t0;
      if (!keep) std::remove(file.c_str());
    }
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

  // per repeat: validate+topology, dihedral, walk, every method
  std::vector<double> validate_ms, dihedral_ms, walk_ms, walk_cold_ms;
  std::vector<std::vector<Method_run>> runs(o.methods.size());
  std::vector<Json> results(o.methods.size());      // counts, of the first repeat
  std::vector<std::vector<int>> labels(o.methods.size());
  std::size_t traced_edges = 0;
  bool deterministic = true;
  try {
    for (int r = 0; r < o.repeat; ++r) {
      const std::string rep = o.repeat > 1 ? " (run " + std::to_string(r + 1) + " of " + std::to_string(o.repeat) + ")" : "";
      progress("validate" + rep);
      double t0 = now_ms();
      Graph mg(mesh);
      validate_ms.push_back(now_ms() - t0);
      progress("dihedral" + rep);
      t0 = now_ms();
      mg.dihedral_angles();
      dihedral_ms.push_back(now_ms() - t0);
      if (r == 0) {
        std::size_t ev = 0;
        for (int v = 0; v < mg.topology().number_of_vertices(); ++v) ev += mg.topology().is_extraordinary(v);
        j["extraordinary_vertices"] = ev;
      }

      for (std::size_t mi = 0; mi < o.methods.size(); ++mi) {
        const Method& method = *find_method(o.methods[mi]);
        Json res;
        Method_run run;
        Run_context ctx{mg, o};
        try {
          t0 = now_ms();
          mg.clear_paths();
          run.reset_ms = now_ms() - t0;
          Json snapshots = Json::object();
          for (const Stage& s : method.stages) {
            progress(method.name + ": " + s.name + rep);
            t0 = now_ms();
            s.run(ctx);
            const double ms = now_ms() - t0;
            run.stage_ms[s.name] += ms;
            run.ms += ms;
            if (s.snapshot && r == 0) {
              // a stage that measured an alternative on a copy reports that copy's counts
              const qmp::Partition_statistics st = ctx.snapshot ? ctx.snapshot->statistics() : mg.statistics();
              snapshots[s.name] = {{"patches", st.patches}, {"t_junctions", st.t_junctions}};
            }
            ctx.snapshot.reset();
            // the raw walk over the paths the MCG trace made, right after it
            if (method.name == "mcg" && s.name == "trace") {
              std::vector<Walk_path> walk;
              std::size_t edges = 0;
              for (const qmp::internal::Path_record& p : mg.tracing_state().paths) {
                walk.push_back({p.first_halfedge, static_cast<int>(p.number_of_edges())});
                edges += p.number_of_edges();
              }
              traced_edges = edges;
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
              walk_ms.push_back(elapsed / times);
              // the same walk with cold caches, as the engine meets the arrays: median of 5 walks,
              // each after writing a buffer larger than the last-level cache
              std::vector<double> cold;
              peak_rss.pause();
              for (int k = 0; k < 5; ++k) {
                flush_caches();
                const double c0 = now_ms();
                sink += raw_walk(mg.topology(), walk, owner);
                cold.push_back(now_ms() - c0);
              }
              peak_rss.resume();
              walk_cold_ms.push_back(median(cold));
              if (sink == 42) std::fprintf(stderr, " ");  // keeps the walk
            }
          }
          // check
          progress(method.name + ": check" + rep);
          t0 = now_ms();
          std::vector<int> face_patch;
          mg.patch_labels(face_patch);
          std::vector<long long> lab(face_patch.begin(), face_patch.end());
          std::vector<std::vector<int>> path_vertices;
          path_vertices.reserve(mg.tracing_state().paths.size());
          for (const qmp::internal::Path_record& p : mg.tracing_state().paths) path_vertices.push_back(p.vertices);
          const qmp::Partition_check check = qmp::internal::check_partition(mg.topology(), lab, &path_vertices);
          run.check_ms = now_ms() - t0;

          const qmp::Partition_statistics st = mg.statistics();
          if (r == 0) {
            const qmp::Feature_coverage cov = mg.feature_coverage(qmp::parameters::rho(o.rho));
            res["patches"] = st.patches;
            res["t_junctions"] = st.t_junctions;
            res["plus_junctions"] = st.plus_junctions;
            res["paths"] = st.paths;
            res["cut_paths"] = st.cut_paths;
            res["traced_edges"] = st.traced_edges;
            res["cost"] = mg.cost(qmp::parameters::alpha(o.cost.alpha).epsilon(o.cost.epsilon));
            res["feature_coverage"] = cov.covered;
            res["feature_edges"] = cov.feature_edges;
            res["covered_feature_edges"] = cov.covered_edges;
            res["valid"] = check.valid;
            if (!check.valid) res["check_message"] = check.message;
            for (auto& [k, v] : ctx.extra.items()) res[k] = v;
            if (!snapshots.empty()) res["snapshots"] = snapshots;
            results[mi] = res;
            labels[mi] = std::move(face_patch);
          } else if (results[mi].contains("patches") &&
                     (results[mi]["patches"] != st.patches || results[mi]["t_junctions"] != st.t_junctions)) {
            deterministic = false;
          }
        } catch (const std::exception& e) {
          if (r == 0) results[mi] = Json{{"error", e.what()}};
        }
        runs[mi].push_back(run);
      }
    }
  } catch (const std::exception& e) {  // validation
    j["error"] = e.what();
    j.erase("pipeline_peak_rss_mb");
    j["peak_rss_mb"] = status_mb("VmHWM");
    return j;
  }
  const double pipeline_peak = peak_rss.peak();

  j["validate_ms"] = median(validate_ms);
  j["dihedral_ms"] = median(dihedral_ms);
  if (!walk_ms.empty()) {
    j["traced_edges"] = traced_edges;
    j["walk_ms"] = median(walk_ms);
    j["walk_cold_ms"] = median(walk_cold_ms);
  }
  Json methods = Json::object();
  for (std::size_t mi = 0; mi < o.methods.size(); ++mi) {
    Json res = results[mi];
    if (!res.contains("error")) {
      std::vector<double> total, check, reset;
      std::map<std::string, std::vector<double>> per_stage;
      for (const Method_run& run : runs[mi]) {
        total.push_back(run.ms);
        check.push_back(run.check_ms);
        reset.push_back(run.reset_ms);
        for (const auto& [name, ms] : run.stage_ms) per_stage[name].push_back(ms);
      }
      res["ms"] = median(total);
      Json stages = Json::object();
      for (const Stage& s : find_method(o.methods[mi])->stages) stages[s.name] = median(per_stage[s.name]);
      stages["check"] = median(check);
      stages["reset"] = median(reset);
      res["stages_ms"] = stages;
    }
    methods[o.methods[mi]] = res;
  }
  if (methods.contains("mcg") && methods["mcg"].contains("stages_ms") && j.contains("walk_ms") && traced_edges > 0 &&
      j["walk_ms"].get<double>() > 0)
    j["trace_walk_ratio"] = methods["mcg"]["stages_ms"]["trace"].get<double>() / j["walk_ms"].get<double>();
  if (j.contains("trace_walk_ratio") && j["walk_cold_ms"].get<double>() > 0)
    j["trace_cold_walk_ratio"] = methods["mcg"]["stages_ms"]["trace"].get<double>() / j["walk_cold_ms"].get<double>();
  if (!deterministic) j["nondeterministic"] = true;

#ifdef QMP_WITH_BSPLINE
  if (o.fit) {
    for (std::size_t mi = 0; mi < o.methods.size(); ++mi) {
      Json& res = methods[o.methods[mi]];
      if (res.contains("error") || !res["valid"].get<bool>()) continue;
      progress(o.methods[mi] + ": fitting");
      try {
        const std::vector<int>& lab = labels[mi];
        const auto face_patch = boost::make_function_property_map<Mesh::Face_index>(
            [&lab](Mesh::Face_index f) { return lab[static_cast<std::size_t>(f)]; });
        const double t0 = now_ms();
        const std::vector<qmp::bspline::Patch_surface> surfaces = qmp::bspline::fit_patches(mesh, face_patch);
        const qmp::bspline::Deviation_report d = qmp::bspline::measure_deviation(
            mesh, surfaces, qmp::bspline::parameters::samples_per_quad(o.fit_samples));
        std::size_t thin = 0;
        for (const qmp::bspline::Patch_deviation& p : d.patches) thin += std::min(p.rows, p.cols) <= 2;
        res["deviation"] = {{"max", d.max},
                            {"rms", d.rms},
                            {"max_relative", d.max_relative},
                            {"rms_relative", d.rms_relative},
                            {"thin_patches", thin},
                            {"samples_per_quad", d.samples_per_quad},
                            {"ms", now_ms() - t0}};
      } catch (const std::exception& e) {
        res["deviation"] = {{"error", e.what()}};
      }
    }
  }
#endif
  j["methods"] = methods;

  // the paper's columns
  Json paper = Json::object();
  for (const Paper_column& col : paper_columns()) {
    Json value = nullptr;
    for (const char* m : col.methods) {
      if (!methods.contains(m) || methods[m].contains("error")) continue;
      const Json& res = methods[m];
      const std::string field = col.field;
      if (field == "total") {
        // the pipeline a user runs: without the alternative measured on a copy for N_t2/N_s2
        double alternative = res["stages_ms"].contains("removal") ? res["stages_ms"]["removal"].get<double>() : 0.;
        value = res["ms"].get<double>() - alternative + j["dihedral_ms"].get<double>();
      } else if (field == "ms") {
        double sum = 0;
        bool any = false;
        for (const char* s : col.stages)
          if (res["stages_ms"].contains(s)) sum += res["stages_ms"][s].get<double>(), any = true;
        if (any) value = sum;
      } else if (res.contains("snapshots") && res["snapshots"].contains(col.stages[0])) {
        value = res["snapshots"][col.stages[0]][field == "T" ? "t_junctions" : "patches"];
      }
      break;  // the first method that was run decides
    }
    paper[col.name] = value;
  }
  j["paper"] = paper;
  j["pipeline_peak_rss_mb"] = pipeline_peak;
  j["peak_rss_mb"] = std::max(peak_before_pipeline, peak_rss.peak());  // reading and fitting included
  return j;
}

// Runs `c` in a child process and returns its JSON, or the reason it gave none.
Json run_isolated(const Case& c, const Options& o, const Progress& progress) {
  int fds[2];
  if (pipe(fds) != 0) return run_case(c, o, progress);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return run_case(c, o, progress);
  }
  if (pid == 0) {
    close(fds[0]);
    Json j;
    try {
      j = run_case(c, o, progress);
    } catch (const std::exception& e) {
      j = Json{{"mesh", c.name}, {"error", e.what()}};
    }
    const std::string text = j.dump();
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t w = write(fds[1], text.data() + done, text.size() - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buffer[65536];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status) || text.empty()) {
    std::ostringstream why;
    if (WIFSIGNALED(status))
      why << "crashed: " << strsignal(WTERMSIG(status)) << " (signal " << WTERMSIG(status) << ")";
    else
      why << "the child process gave no result (exit status " << WEXITSTATUS(status) << ")";
    return Json{{"mesh", c.name}, {"error", why.str()}};
  }
  try {
    return Json::parse(text);
  } catch (const std::exception& e) {
    return Json{{"mesh", c.name}, {"error", std::string("unreadable result: ") + e.what()}};
  }
}

// ----------------------------------------------------------------------------------------------
// output

const std::string dash = "\xE2\x80\x93";  // "–": no value

std::string fmt(const Json& v, int digits = 3, bool fixed = false) {
  if (v.is_null()) return dash;
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    std::ostringstream out;
    if (fixed)
      out << std::fixed << std::setprecision(digits) << v.get<double>();
    else
      out << std::setprecision(digits) << v.get<double>();
    return out.str();
  }
  return v.get<std::string>();
}

const Json& at(const Json& j, std::initializer_list<const char*> keys) {
  static const Json null = nullptr;
  const Json* p = &j;
  for (const char* k : keys) {
    if (!p->is_object() || !p->contains(k)) return null;
    p = &(*p)[k];
  }
  return *p;
}

std::string ms(const Json& v) {  // times: 3 significant digits, at least 2 decimals below 1 ms
  if (v.is_null()) return dash;
  const double x = v.get<double>();
  std::ostringstream out;
  if (x < 1)
    out << std::fixed << std::setprecision(3) << x;
  else if (x < 100)
    out << std::fixed << std::setprecision(1) << x;
  else
    out << std::fixed << std::setprecision(0) << x;
  return out.str();
}

std::string escape_md(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  for (char& ch : s)
    if (ch == '\n') ch = ' ';
  return s;
}

void write_md(std::ostream& out, const std::vector<Json>& meshes, const Options& o) {
  out << "<!-- generated by: " << o.command_line << " -->\n\n";
  out << "### Partitions\n\n"
         "V, F, EV = vertices, quads, extraordinary vertices; P = patches, T = T-junctions, + = + junctions, "
         "cut = cut paths, G_W = sum of F(W) (alpha " << o.cost.alpha << ", epsilon " << o.cost.epsilon
      << "), cov = feature coverage (share of the dihedral weight of edges with theta > " << o.rho
      << " that lies on paths), valid = every patch passes `check_partition`, ms = median time of the method's stages"
         " over " << o.repeat << " run(s) (check excluded).\n\n";
  out << "| mesh | V | F | EV | method | P | T | + | cut | G_W | cov | valid | ms |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Json& m : meshes) {
    if (m.contains("error") && !m.contains("methods")) {
      out << "| " << escape_md(m["mesh"]) << " | " << fmt(at(m, {"vertices"})) << " | " << fmt(at(m, {"faces"}))
          << " | " << dash << " | " << dash << " | error: " << escape_md(m["error"]) << " |||||||\n";
      continue;
    }
    bool first = true;
    for (const std::string& name : o.methods) {
      const Json& r = at(m, {"methods", name.c_str()});
      out << "| " << (first ? escape_md(m["mesh"]) : "") << " | " << (first ? fmt(m["vertices"]) : "") << " | "
          << (first ? fmt(m["faces"]) : "") << " | " << (first ? fmt(at(m, {"extraordinary_vertices"})) : "") << " | "
          << name << " | ";
      if (r.contains("error")) {
        out << "error: " << escape_md(r["error"]) << " |||||||\n";
      } else {
        out << fmt(r["patches"]) << " | " << fmt(r["t_junctions"]) << " | " << fmt(r["plus_junctions"]) << " | "
            << fmt(r["cut_paths"]) << " | " << fmt(r["cost"], 1, true) << " | " << fmt(r["feature_coverage"], 3, true)
            << " | " << fmt(r["valid"]) << (r.contains("check_message") ? " (" + escape_md(r["check_message"]) + ")" : "")
            << " | " << ms(r["ms"]) << " |\n";
      }
      first = false;
    }
  }

  out << "\n### The paper's columns\n\n"
         "N_t1/N_s1, N_t2/N_s2, N_t3/N_s3: T-junctions/patches before flat path removal, after it without and "
         "with the smoothness criterion (method fc); times in ms: t_FC feature curves, t_SC speed-controlled "
         "tracing with its cuts, t_PF path flipping, t_R flat path removal, t_T = the whole pipeline of the most "
         "complete method run (fc, else pf, sc, mcg) plus the dihedral angles. " << dash << " = not measured (method not run).\n\n";
  out << "| mesh |";
  for (const Paper_column& c : paper_columns()) out << " " << c.name << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < paper_columns().size(); ++i) out << "---|";
  out << "\n";
  for (const Json& m : meshes) {
    if (!m.contains("paper")) continue;
    out << "| " << escape_md(m["mesh"]) << " |";
    for (const Paper_column& c : paper_columns()) {
      const Json& v = m["paper"][c.name];
      out << " " << (std::string(c.field) == "T" || std::string(c.field) == "S" ? fmt(v) : ms(v)) << " |";
    }
    out << "\n";
  }

  out << "\n### Time per stage and memory\n\n"
         "Medians over " << o.repeat << " run(s), ms. E_t = edges traced by the MCG trace; read = parse + soup "
         "validation + Surface_mesh; setup = Motorcycle_graph constructor (validation + compact topology); "
         "walk = raw straight walk over the MCG's traced edges (warm caches: repeated for 20 ms), cold walk = the same "
         "after evicting the caches (median of 5); trace/walk, trace/cold walk = MCG trace time over them; "
         "SC = speed-controlled trace; PF = path flipping; check = `check_partition` of the MCG result; "
         "mesh MB = RSS growth from loading the Surface_mesh (after malloc_trim); peak MB = peak RSS of the pipeline "
         "(VmHWM reset after loading; mesh, code and libraries included, fitting excluded); peak/mesh = (peak MB - RSS "
         "before loading) / mesh MB, i.e. 1 + what the pipeline adds over the mesh.\n\n";
  out << "| mesh | F | E_t | read | setup | dihedral | walk | cold walk | MCG trace | trace/walk | trace/cold walk | MCG cut | SC trace | PF | check | mesh MB | peak MB | peak/mesh |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Json& m : meshes) {
    if (!m.contains("methods")) continue;
    const Json& sc_trace = !at(m, {"methods", "sc", "stages_ms", "trace"}).is_null() ? at(m, {"methods", "sc", "stages_ms", "trace"})
                                                                                   : at(m, {"methods", "pf", "stages_ms", "trace"});
    const Json& mesh_mb = at(m, {"mesh_mb"});
    const Json& peak = at(m, {"pipeline_peak_rss_mb"});
    Json ratio = nullptr;
    if (!mesh_mb.is_null() && !peak.is_null() && mesh_mb.get<double>() > 0)
      ratio = (peak.get<double>() - m["rss_baseline_mb"].get<double>()) / mesh_mb.get<double>();
    out << "| " << escape_md(m["mesh"]) << " | " << fmt(m["faces"]) << " | " << fmt(at(m, {"traced_edges"})) << " | "
        << ms(at(m, {"read_ms"})) << " | " << ms(at(m, {"validate_ms"})) << " | " << ms(at(m, {"dihedral_ms"})) << " | "
        << ms(at(m, {"walk_ms"})) << " | " << ms(at(m, {"walk_cold_ms"})) << " | "
        << ms(at(m, {"methods", "mcg", "stages_ms", "trace"})) << " | " << fmt(at(m, {"trace_walk_ratio"}), 3) << " | "
        << fmt(at(m, {"trace_cold_walk_ratio"}), 3) << " | " << ms(at(m, {"methods", "mcg", "stages_ms", "cut"})) << " | "
        << ms(sc_trace) << " | " << ms(at(m, {"methods", "pf", "stages_ms", "flip"})) << " | "
        << ms(at(m, {"methods", "mcg", "stages_ms", "check"})) << " | " << fmt(mesh_mb, 3) << " | " << fmt(peak, 3)
        << " | " << fmt(ratio, 3) << " |\n";
  }

  bool any_fit = false;
  for (const Json& m : meshes)
    for (const std::string& name : o.methods) any_fit |= !at(m, {"methods", name.c_str(), "deviation"}).is_null();
  if (any_fit) {
    out << "\n### Fitting deviation\n\n"
           "One uniform bicubic B-spline surface per patch (`qmp::bspline::fit_patches`), sampled "
        << o.fit_samples << " x " << o.fit_samples
        << " times per quad, distance to the mesh (`qmp::bspline::measure_deviation`); relative = over the "
           "bounding-box diagonal; thin = patches 1 or 2 quads wide; t = fit + deviation, ms.\n\n"
           "| mesh | method | P | thin | max/diag | rms/diag | t |\n|---|---|---|---|---|---|---|\n";
    for (const Json& m : meshes) {
      bool first = true;
      for (const std::string& name : o.methods) {
        const Json& r = at(m, {"methods", name.c_str()});
        const Json& d = at(r, {"deviation"});
        if (d.is_null()) continue;
        out << "| " << (first ? escape_md(m["mesh"]) : "") << " | " << name << " | " << fmt(r["patches"]) << " | ";
        if (d.contains("error"))
          out << "error: " << escape_md(d["error"]) << " ||||\n";
        else
          out << fmt(d["thin_patches"]) << " | " << fmt(d["max_relative"], 3) << " | " << fmt(d["rms_relative"], 3)
              << " | " << ms(d["ms"]) << " |\n";
        first = false;
      }
    }
  }
}

std::string csv_field(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>(), q = "\"";
    for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch == '\n' ? ' ' : ch);
    return q + "\"";
  }
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_float()) {
    std::ostringstream out;
    out << std::setprecision(6) << v.get<double>();
    return out.str();
  }
  return v.dump();
}

// One row per mesh: the mesh's fields, then <method>_<field> and <method>_<stage>_ms for each method.
void write_csv(std::ostream& out, const std::vector<Json>& meshes, const Options& o) {
  std::vector<std::pair<std::string, std::function<Json(const Json&)>>> cols;
  auto field = [&](const std::string& name, std::initializer_list<const char*> path) {
    std::vector<std::string> keys;
    for (const char* k : path) keys.emplace_back(k);
    cols.emplace_back(name, [keys](const Json& m) {
      const Json* p = &m;
      for (const std::string& k : keys) {
        if (!p->is_object() || !p->contains(k)) return Json(nullptr);
        p = &(*p)[k];
      }
      return *p;
    });
  };
  for (const char* k : {"mesh", "refine", "vertices", "faces", "extraordinary_vertices", "traced_edges", "read_ms", "refine_ms",
                        "read_parse_ms", "read_validate_ms", "read_build_ms", "validate_ms", "dihedral_ms", "walk_ms", "walk_cold_ms",
                        "trace_walk_ratio", "trace_cold_walk_ratio", "rss_baseline_mb", "mesh_mb", "pipeline_peak_rss_mb",
                        "peak_rss_mb", "error"})
    field(k, {k});
  for (const Paper_column& c : paper_columns()) field(c.name, {"paper", c.name});
  for (const std::string& name : o.methods) {
    const char* n = name.c_str();
    for (const char* k : {"patches", "t_junctions", "plus_junctions", "cut_paths", "traced_edges", "cost", "feature_coverage",
                          "valid", "ms", "error"})
      field(name + "_" + k, {n, k});
    for (const Stage& s : find_method(name)->stages) field(name + "_" + s.name + "_ms", {n, "stages_ms", s.name.c_str()});
    field(name + "_check_ms", {n, "stages_ms", "check"});
    field(name + "_dev_max_rel", {n, "deviation", "max_relative"});
    field(name + "_dev_rms_rel", {n, "deviation", "rms_relative"});
  }
  for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i].first;
  out << "\n";
  for (const Json& m : meshes) {
    Json flat = m;
    if (m.contains("methods"))
      for (auto& [k, v] : m["methods"].items()) flat[k] = v;
    for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << csv_field(cols[i].second(flat));
    out << "\n";
  }
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> r;
  std::stringstream in(s);
  for (std::string t; std::getline(in, t, ',');)
    if (!t.empty()) r.push_back(t);
  return r;
}

int parse_int(const std::string& option, const std::string& v, int lo, int hi) {
  std::size_t used = 0;
  long n = 0;
  try {
    n = std::stol(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || n < lo || n > hi)
    throw std::invalid_argument("option " + option + " needs an integer from " + std::to_string(lo) + " to " +
                                std::to_string(hi) + ", not '" + v + "'");
  return static_cast<int>(n);
}

double parse_double(const std::string& option, const std::string& v) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !std::isfinite(x)) throw std::invalid_argument("option " + option + " needs a number, not '" + v + "'");
  return x;
}

std::string method_names() {
  std::string s;
  for (const Method& m : method_table()) s += (s.empty() ? "" : ", ") + m.name;
  return s;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(i ? argv[i] : "qmp_bench");
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--methods") {
      o.methods = split(value());
      if (o.methods.empty()) throw std::invalid_argument("--methods needs at least one method");
      for (const std::string& m : o.methods)
        if (!find_method(m)) throw std::invalid_argument("unknown method '" + m + "' (available: " + method_names() + ")");
    } else if (a == "--repeat") {
      o.repeat = parse_int(a, value(), 1, 1000);
    } else if (a == "--format") {
      o.format = value();
      if (o.format != "md" && o.format != "csv" && o.format != "json")
        throw std::invalid_argument("unknown format '" + o.format + "' (available: md, csv, json)");
    } else if (a == "-o" || a == "--output") {
      o.output = value();
    } else if (a == "--refine") {
      o.refine.clear();
      for (const std::string& l : split(value())) o.refine.push_back(parse_int(a, l, 0, 6));
      if (o.refine.empty()) throw std::invalid_argument("--refine needs at least one level");
    } else if (a == "--no-fit") {
      o.fit = false;
    } else if (a == "--fit-samples") {
      o.fit_samples = parse_int(a, value(), 1, 100);
    } else if (a == "--alpha") {
      o.cost.alpha = parse_double(a, value());
    } else if (a == "--epsilon") {
      o.cost.epsilon = parse_double(a, value());
    } else if (a == "--rho") {
      o.rho = parse_double(a, value());
    } else if (a == "--from-json") {
      o.from_json = value();
    } else if (a == "--refined-dir") {
      o.refined_dir = value();
    } else if (a == "--no-fork") {
      o.fork = false;
    } else if (a == "--quiet") {
      o.progress = false;
    } else if (a == "-h" || a == "--help") {
      std::printf(usage, method_names().c_str());
      std::exit(0);
    } else if (!a.empty() && a[0] == '-') {
      throw std::invalid_argument("unknown option " + a);
    } else {
      o.suites.push_back(a);
    }
  }
  if (o.suites.empty()) {
    const fs::path shared = fs::path(QMP_SOURCE_DIR) / ".." / "shared" / "meshes";
    std::error_code ec;
    if (fs::is_directory(shared, ec))
      o.suites.push_back(shared.lexically_normal().string());
    else
      o.suites.push_back("builtin");
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qmp_bench: %s\n", e.what());
    std::fprintf(stderr, usage, method_names().c_str());
    return 2;
  }
  if (!o.from_json.empty()) {
    try {
      std::ifstream in(o.from_json);
      const Json doc = Json::parse(in);
      o.command_line = doc.value("command", o.command_line);
      o.repeat = doc.value("repeat", o.repeat);
      o.methods = doc.value("methods_run", o.methods);
      o.fit_samples = doc.value("fit_samples", o.fit_samples);
      for (const std::string& m : o.methods)
        if (!find_method(m)) throw std::invalid_argument("unknown method '" + m + "' in " + o.from_json);
      std::vector<Json> meshes(doc.at("meshes").begin(), doc.at("meshes").end());
      std::ostringstream text;
      if (o.format == "csv")
        write_csv(text, meshes, o);
      else if (o.format == "json")
        text << doc.dump(1) << "\n";
      else
        write_md(text, meshes, o);
      if (o.output.empty()) {
        std::cout << text.str();
      } else {
        std::ofstream out(o.output);
        out << text.str();
        if (!out) throw std::runtime_error("cannot write " + o.output);
      }
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "qmp_bench: %s: %s\n", o.from_json.c_str(), e.what());
      return 1;
    }
  }
  const std::vector<Case> cases = collect_cases(o);
  if (cases.empty()) {
    std::fprintf(stderr, "qmp_bench: no mesh in %s\n", o.suites.front().c_str());
    return 1;
  }
  std::vector<Json> meshes;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Progress progress(o.progress, k + 1, cases.size(), cases[k].name);
    progress("start");
    Json j;
    if (o.fork) {
      j = run_isolated(cases[k], o, progress);
    } else {
      try {
        j = run_case(cases[k], o, progress);
      } catch (const std::exception& e) {
        j = Json{{"mesh", cases[k].name}, {"error", e.what()}};
      }
    }
    meshes.push_back(std::move(j));
  }
  if (o.progress && isatty(STDERR_FILENO)) std::fprintf(stderr, "\r\033[K");

  std::ostringstream text;
  if (o.format == "json") {
    Json doc;
    doc["command"] = o.command_line;
    doc["repeat"] = o.repeat;
    doc["methods_run"] = o.methods;
    doc["peak_rss_method"] = o.fork ? "fork" : "clear_refs";
    doc["fit_samples"] = o.fit_samples;
    doc["meshes"] = meshes;
    text << doc.dump(1) << "\n";
  } else if (o.format == "csv") {
    write_csv(text, meshes, o);
  } else {
    write_md(text, meshes, o);
  }
  if (o.output.empty()) {
    std::cout << text.str();
  } else {
    std::ofstream out(o.output);
    out << text.str();
    if (!out) {
      std::fprintf(stderr, "qmp_bench: cannot write %s\n", o.output.c_str());
      return 1;
    }
  }
  return 0;
}
