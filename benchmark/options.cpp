#include "options.h"

#include <parse_number.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace qmp_bench {

namespace fs = std::filesystem;

namespace {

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
  --jobs N            run up to N meshes at once, each in its own process (default 1); the results
                      keep the suite's order. Times measured with N > 1 share the machine.
  --shard I/N         run only the I-th (0 <= I < N) of N interleaved shards of the cases: case k
                      when k %% N == I (for job arrays; merge the JSON outputs with --from-json)
  --from-json FILE... write the tables of previous --format json outputs (no run); several files
                      are merged in the order given (a mesh in two of them is an error)
  --html-dir DIR      write one page of the offline viewer per mesh into DIR (every method run is a
                      stage of it: mcg, sc, pf, fc), and DIR/index.html, which links them with their
                      numbers; with --from-json, only the index of the merged results (the pages of
                      the runs, e.g. of the shards, written with the same DIR)
  --sweep [fc]        also run fc over a grid of its feature-curve and removal parameters (feature
                      length 0.025 to 0.4 of the diagonal with and without tagging, the paper's tau
                      8 and 15 edges, removal without smoothness or with P = 15 and 45 degrees) and
                      report per mesh and setting: patches, T-junctions, coverage, the chain bound
                      and the fitted deviation; with --format csv, the CSV holds these rows
  --sweep tolerance[=LIST]  also run the layout by tolerance (qmp fit --tolerance T) for each T of
                      the comma-separated LIST (default %s), each written as qmp's
                      --tolerance: a fraction of the bounding-box diagonal (0.002), a percentage of
                      it (0.2%%) or a length in the mesh's units (0.05units); report per mesh and T:
                      patches, max deviation of the watertight fit, within T, rounds, time, and the
                      default layout's patches and max deviation; with --format csv, the CSV holds
                      these rows. Both sweeps: --sweep fc --sweep tolerance (not with --format csv)
  --no-fit            skip the B-spline fitting deviation (it is measured when the fitting module is built)
  --fit-samples K     samples per quad along u and v for the deviation (default 8)
  --alpha A, --epsilon E  path cost F = -C + A D (defaults 0.4, 1.0)
  --rho R             feature edges for the feature coverage: theta > R (default 0.4)
                      (angles in radians, or with the unit deg or rad, as in qmp)
  --no-fork           run every mesh in this process (VmHWM reset through /proc/self/clear_refs)
  --quiet             no progress line
)";

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> r;
  std::stringstream in(s);
  for (std::string t; std::getline(in, t, ',');)
    if (!t.empty()) r.push_back(t);
  return r;
}

int parse_int(const std::string& option, const std::string& v, int lo, int hi) {
  return static_cast<int>(qmp_common::parse_integer(option, v, lo, hi));
}

void parse_shard(const std::string& option, const std::string& v, Options& o) {
  const std::size_t slash = v.find('/');
  if (slash == std::string::npos) throw std::invalid_argument("option " + option + " needs I/N, not '" + v + "'");
  o.shards = static_cast<std::size_t>(qmp_common::parse_integer(option, v.substr(slash + 1), 1, 1000000));
  o.shard = static_cast<std::size_t>(
      qmp_common::parse_integer(option, v.substr(0, slash), 0, static_cast<long>(o.shards) - 1));
}

// "--sweep tolerance=LIST": the tolerances of LIST, each as qmp's --tolerance reads it.
std::vector<Tolerance_setting> parse_tolerance_list(const std::string& list) {
  const std::string option = "--sweep tolerance";
  if (list.empty()) throw std::invalid_argument(option + "= needs at least one tolerance (e.g. tolerance=0.2%,1%)");
  if (list.front() == ',' || list.back() == ',' || list.find(",,") != std::string::npos)
    throw std::invalid_argument(option + ": an empty tolerance in '" + list + "'");
  std::vector<Tolerance_setting> r;
  for (const std::string& t : split(list)) {
    const Tolerance_setting s{t, qmp_common::parse_tolerance(option, t)};
    for (const Tolerance_setting& e : r)
      if (e.value.absolute == s.value.absolute &&
          std::abs(e.value.value - s.value.value) <= 1e-12 * std::max(e.value.value, s.value.value))  // 0.7% = 0.007
        throw std::invalid_argument(option + ": '" + t + "' is the tolerance '" + e.label + "' again");
    r.push_back(s);
  }
  return r;
}

// --sweep [KEY[=VALUES]]: the argument after --sweep is its key when it is one (fc, tolerance) or
// reads KEY=VALUES; otherwise --sweep alone is the grid of fc and that argument is a suite.
void parse_sweep(int argc, char** argv, int& i, Options& o) {
  const std::string next = i + 1 < argc ? argv[i + 1] : "";
  const std::size_t equals = next.find('=');
  const std::string key = next.substr(0, equals);
  if (key != "fc" && key != "tolerance" && (equals == std::string::npos || next[0] == '-')) {
    o.sweep = true;
    return;
  }
  ++i;
  if (key == "fc") {
    if (equals != std::string::npos)
      throw std::invalid_argument("--sweep fc takes no values (its grid is fixed, see --help), not '" + next + "'");
    o.sweep = true;
  } else if (key == "tolerance") {
    if (!o.tolerance_sweep.empty())
      throw std::invalid_argument("--sweep tolerance is given twice: give one list of tolerances");
    o.tolerance_sweep =
        parse_tolerance_list(equals == std::string::npos ? default_sweep_tolerances() : next.substr(equals + 1));
  } else {
    throw std::invalid_argument("unknown sweep '" + key + "' in '--sweep " + next + "' (available: fc, tolerance)");
  }
}

bool is_mesh_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".off" || ext == ".obj" || ext == ".ply";
}

void add_folder(const fs::path& p, std::vector<Case>& base) {
  std::vector<Case> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(p, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_regular_file() && is_mesh_file(it->path()))
      found.push_back({fs::relative(it->path(), p).generic_string(), it->path().string(), ""});
  std::sort(found.begin(), found.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
  base.insert(base.end(), found.begin(), found.end());
}

void add_list(const fs::path& p, std::vector<Case>& base) {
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

void default_suite(Options& o) {
  const fs::path shared = fs::path(QMP_SOURCE_DIR) / ".." / "shared" / "meshes";
  std::error_code ec;
  o.suites.push_back(fs::is_directory(shared, ec) ? shared.lexically_normal().string() : "builtin");
}

// The option at argv[i] (advancing i past its values); false if it is not one of the run's.
bool parse_option(int argc, char** argv, int& i, Options& o) {
  const std::string a = argv[i];
  auto value = [&]() -> std::string {
    if (i + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
    return argv[++i];
  };
  if (a == "--methods") {
    o.methods = split(value());
    if (o.methods.empty()) throw std::invalid_argument("--methods needs at least one method");
    for (const std::string& m : o.methods)
      if (std::find(method_names().begin(), method_names().end(), m) == method_names().end())
        throw std::invalid_argument("unknown method '" + m + "' (available: " + method_list() + ")");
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
  } else if (a == "--jobs" || a == "-j") {
    o.jobs = parse_int(a, value(), 1, 1024);
  } else if (a == "--shard") {
    parse_shard(a, value(), o);
  } else if (a == "--fit-samples") {
    o.fit_samples = parse_int(a, value(), 1, 100);
  } else if (a == "--alpha") {
    o.cost.alpha = qmp_common::parse_number(a, value());
  } else if (a == "--epsilon") {
    o.cost.epsilon = qmp_common::parse_angle(a, value(), 0, 3.141592653589793);
  } else if (a == "--rho") {
    o.rho = qmp_common::parse_angle(a, value(), 0, 3.141592653589793);
  } else if (a == "--refined-dir") {
    o.refined_dir = value();
  } else if (a == "--html-dir") {
    o.html_dir = value();
    if (o.html_dir.empty()) throw std::invalid_argument("--html-dir needs a folder");
#ifndef QMP_WITH_HTML_VIEW
    throw std::invalid_argument(
        "--html-dir: this qmp_bench is built without the viewer (it comes with the qmp tool, "
        "QMP_BUILD_CLI=ON)");
#endif
  } else if (a == "--from-json") {
    o.from_json.push_back(value());
    while (i + 1 < argc && argv[i + 1][0] != '-') o.from_json.push_back(argv[++i]);
  } else {
    return false;
  }
  return true;
}

}  // namespace

const std::vector<Fc_setting>& sweep_settings() {
  static const std::vector<Fc_setting> settings = [] {
    std::vector<Fc_setting> v;
    Fc_setting d;
    d.label = "default";
    v.push_back(d);
    for (double length : {0.025, 0.05, 0.1, 0.2, 0.4})
      for (bool tagging : {true, false}) {
        if (length == 0.1 && tagging) continue;  // the default
        Fc_setting s;
        s.feature_length = length;
        s.tagging = tagging;
        std::ostringstream label;
        label << "length " << length << (tagging ? "" : " no-tagging");
        s.label = label.str();
        v.push_back(s);
      }
    for (std::size_t tau : {8, 15})
      for (bool tagging : {true, false}) {
        Fc_setting s;
        s.count_edges = true;
        s.tau = tau;
        s.tagging = tagging;
        s.label = "tau " + std::to_string(tau) + (tagging ? "" : " no-tagging");
        v.push_back(s);
      }
    for (double angle : {15., 45.}) {
      Fc_setting s;
      s.smooth_angle_degrees = angle;
      s.label = "P " + std::to_string(static_cast<int>(angle));
      v.push_back(s);
    }
    Fc_setting rough;
    rough.smoothness = false;
    rough.label = "no-smoothness";
    v.push_back(rough);
    Fc_setting paper;
    paper.count_edges = true;
    paper.smoothness = false;
    paper.label = "tau 15 no-smoothness";
    v.push_back(paper);
    return v;
  }();
  return settings;
}

const char* default_sweep_tolerances() { return "0.1%,0.2%,0.5%,1%,2%"; }

const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names{"mcg", "sc", "pf", "fc"};
  return names;
}

std::string method_list() {
  std::string s;
  for (const std::string& m : method_names()) s += (s.empty() ? "" : ", ") + m;
  return s;
}

const char* stage_key(qmp::Partition_stage s) {
  switch (s) {
    case qmp::Partition_stage::dihedral_angles:
      return "dihedral";
    case qmp::Partition_stage::feature_curves:
      return "features";
    case qmp::Partition_stage::removal:
      return "removal_smooth";
    default:
      return qmp::to_string(s);
  }
}

std::vector<std::string> stage_keys(const std::string& name) {
  std::vector<std::string> keys;
  for (const qmp::Partition_stage s : qmp::stages_of(qmp::to_method(name))) {
    if (s == qmp::Partition_stage::dihedral_angles) continue;           // once per mesh: dihedral_ms
    if (s == qmp::Partition_stage::removal) keys.push_back("removal");  // the variant, before the removal kept
    keys.push_back(stage_key(s));
  }
  return keys;
}

void print_usage(std::FILE* out) { std::fprintf(out, usage, method_list().c_str(), default_sweep_tolerances()); }

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(i ? argv[i] : "qmp_bench");
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (parse_option(argc, argv, i, o)) continue;
    if (a == "--sweep") {
      parse_sweep(argc, argv, i, o);
    } else if (a == "--no-fit") {
      o.fit = false;
    } else if (a == "--no-fork") {
      o.fork = false;
    } else if (a == "--quiet") {
      o.progress = false;
    } else if (a == "-h" || a == "--help") {
      print_usage(stdout);
      std::exit(0);
    } else if (!a.empty() && a[0] == '-') {
      throw std::invalid_argument("unknown option " + a);
    } else {
      o.suites.push_back(a);
    }
  }
  if (!o.tolerance_sweep.empty()) {
#ifndef QMP_WITH_BSPLINE
    throw std::invalid_argument(
        "--sweep tolerance judges layouts by their fitted surfaces, and this qmp_bench is built without the "
        "B-spline module (QMP_BUILD_BSPLINE=ON)");
#endif
    if (!o.fit)
      throw std::invalid_argument("--sweep tolerance judges layouts by their fitted surfaces: not with --no-fit");
    if (o.sweep && o.format == "csv")
      throw std::invalid_argument(
          "--format csv holds the rows of one sweep: give --sweep fc and --sweep tolerance in two runs, or use "
          "--format md or json");
  }
  if (o.jobs > 1 && !o.fork) throw std::invalid_argument("--jobs needs the child processes (not --no-fork)");
  if (o.suites.empty()) default_suite(o);
  return o;
}

std::vector<Case> collect_cases(const Options& o) {
  std::vector<Case> base;
  for (const std::string& suite : o.suites) {
    const fs::path p(suite);
    std::error_code ec;
    if (suite.rfind("builtin", 0) == 0) {
      const std::string which = suite.size() > 8 ? suite.substr(8) : "";
      for (const char* b : {"bracket", "torus", "cylinder"})
        if (which.empty() || which == b) base.push_back({std::string("builtin:") + b, "", b});
    } else if (fs::is_directory(p, ec)) {
      add_folder(p, base);
    } else if (is_mesh_file(p) || !fs::exists(p, ec)) {
      base.push_back({p.generic_string(), p.string(), ""});  // a missing file is reported as an error
    } else {
      add_list(p, base);
    }
  }
  std::vector<Case> cases;
  std::size_t k = 0;
  for (const Case& c : base)
    for (int level : o.refine) {
      const std::size_t index = k++;
      if (index % o.shards != o.shard) continue;
      Case r = c;
      r.index = index;
      r.refine = level;
      if (level > 0) r.name += " x4^" + std::to_string(level);
      cases.push_back(r);
    }
  return cases;
}

}  // namespace qmp_bench
