// The partition pipeline of the qmp tool: read, validate, trace, cut, check, cost.
#include "cli_common.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/is_structured_partition.h>

#include <cmath>
#include <cstdio>

#include <unistd.h>

namespace qmp_cli {

Staged_file::Staged_file(std::string target)
    : target_(std::move(target)), temporary_(target_ + ".partial-" + std::to_string(getpid())) {}

Staged_file::Staged_file(Staged_file&& other) noexcept
    : target_(std::move(other.target_)), temporary_(std::move(other.temporary_)), done_(other.done_) {
  other.done_ = true;
}

Staged_file::~Staged_file() {
  if (!done_) std::remove(temporary_.c_str());
}

void Staged_file::commit() {
  if (std::rename(temporary_.c_str(), target_.c_str()) != 0) throw std::runtime_error("cannot write " + target_);
  done_ = true;
}

CGAL::IO::Color patch_colour(std::size_t patch) {
  // golden-ratio steps of hue
  const double h = std::fmod(0.1 + 0.618033988749895 * static_cast<double>(patch), 1.0) * 6.0;
  const double s = 0.55, v = 0.95, c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  auto byte = [&](double t) { return static_cast<unsigned char>(std::lround(255 * (t + m))); };
  return CGAL::IO::Color(byte(r), byte(g), byte(b));
}

const char* const partition_options_help =
    "    --method M           fc: the paper's feature-aware method (default): feature curves as extra\n"
    "                         seeds, speed control, path flipping, then flat path removal;\n"
    "                         mcg: the motorcycle graph of Eppstein et al. (canonical baseline);\n"
    "                         sc: speed control, particles run at the dihedral angle of their edge;\n"
    "                         pf: speed control, then path flipping\n"
    "    --stages             also run the methods before M (mcg, sc, pf) and report each stage\n"
    "    --alpha A            weight of flat edges in the path cost F = -C + A D (default 0.4)\n"
    "    --epsilon E          an edge with dihedral angle <= E radians is flat (default 1.0; 0.2 for smooth models)\n"
    "    --rho R              feature edges have a dihedral angle > R radians: the feature curves of fc\n"
    "                         and the reported feature coverage (default 0.4)\n"
    "    --search greedy|random  path flipping search (default greedy)\n"
    "    --seed N             seed of the random search (default 0)\n"
    "    --tau T              fc: feature curves shorter than T edges are discarded (default 15)\n"
    "    --no-tagging         fc: keep the sharp edges alongside a feature curve\n"
    "    --no-remove-flat     fc: no flat path removal (--remove-flat, the default, removes them)\n"
    "    --eta H              removal: the cost above which a path is flat (default 0)\n"
    "    --smooth-angle P     removal is undone where it would leave a kink above P degrees (default 25)\n"
    "    --no-smoothness      removal: no smoothness criterion\n";

bool parse_partition_option(const std::vector<std::string>& args, std::size_t& i, Partition_options& options) {
  const std::string& a = args[i];
  auto value = [&]() -> const std::string& {
    if (i + 1 >= args.size()) throw Usage_error("option " + a + " needs a value");
    return args[++i];
  };
  if (a == "--method") {
    options.method = value();
    if (options.method != "mcg" && options.method != "sc" && options.method != "pf" && options.method != "fc")
      throw Usage_error("unknown method '" + options.method + "' (available: mcg, sc, pf, fc)");
  } else if (a == "--alpha") {
    options.alpha = parse_number(a, value());
  } else if (a == "--epsilon") {
    options.epsilon = parse_number(a, value());
  } else if (a == "--rho") {
    options.rho = parse_number(a, value());
  } else if (a == "--tau") {
    options.tau = static_cast<std::size_t>(parse_integer(a, value(), 1, 1000000));
  } else if (a == "--no-tagging") {
    options.tagging = false;
  } else if (a == "--remove-flat") {
    options.remove_flat = true;
  } else if (a == "--no-remove-flat") {
    options.remove_flat = false;
  } else if (a == "--stages") {
    options.stages = true;
  } else if (a == "--eta") {
    options.eta = parse_number(a, value());
  } else if (a == "--smooth-angle") {
    options.smooth_angle = parse_number(a, value()) * boost::math::constants::pi<double>() / 180;
  } else if (a == "--no-smoothness") {
    options.smoothness = false;
  } else if (a == "--search") {
    const std::string& s = value();
    if (s == "greedy")
      options.search = qmp::Flip_search::greedy;
    else if (s == "random")
      options.search = qmp::Flip_search::random;
    else
      throw Usage_error("unknown search '" + s + "' (available: greedy, random)");
  } else if (a == "--seed") {
    options.seed = static_cast<unsigned>(parse_integer(a, value(), 0, 2147483647));
  } else {
    return false;
  }
  return true;
}

qmp::Method Partition_options::method_enum() const {
  if (method == "mcg") return qmp::Method::mcg;
  if (method == "sc") return qmp::Method::sc;
  if (method == "pf") return qmp::Method::pf;
  return qmp::Method::fc;
}

namespace {

using Graph = qmp::Motorcycle_graph<Mesh>;

Stage_result stage_result(const std::string& name, const qmp::Stage_record& r, double ms, const Graph* labels_of) {
  Stage_result s;
  s.name = name;
  s.cost = r.cost;
  s.patches = r.statistics.patches;
  s.t_junctions = r.statistics.t_junctions;
  s.coverage = r.coverage;
  s.ms = ms;
  s.paths = r.paths;
  if (labels_of != nullptr) labels_of->patch_labels(s.face_patch);
  return s;
}

// The face -> patch labels of a path snapshot, by re-flooding the mesh with its edges as separators.
std::vector<int> labels_of(const Graph& mg, const std::vector<qmp::Path_snapshot>& paths) {
  const qmp::internal::Quad_topology& m = mg.topology();
  std::vector<char> on_path(m.number_of_edges(), 0);
  for (const qmp::Path_snapshot& p : paths)
    for (std::size_t k = 1; k < p.vertices.size(); ++k)
      on_path[qmp::internal::Quad_topology::edge(m.halfedge(static_cast<int>(p.vertices[k - 1]), static_cast<int>(p.vertices[k])))] = 1;
  std::vector<int> label;
  qmp::internal::label_regions(m, [&](int e) { return on_path[e] != 0; }, label);
  return label;
}

}  // namespace

Partition_outcome compute_partition(const std::string& input, const Partition_options& options) {
  Partition_outcome out;
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&](const char* step) {
    const double ms = ms_since(clock);
    out.timings_ms.emplace_back(step, ms);
    clock = std::chrono::steady_clock::now();
    return ms;
  };
  qmp::IO::read_quad_mesh(input, out.mesh);
  lap("read");
  Graph mg(out.mesh);
  lap("validate");

  const qmp::Method method = options.method_enum();
  const bool removal = method == qmp::Method::fc && options.remove_flat;
  // With --stages, the methods that come before this one first, each run whole by the library.
  if (options.stages) {
    for (qmp::Method before : {qmp::Method::mcg, qmp::Method::sc, qmp::Method::pf}) {
      if (static_cast<int>(before) >= static_cast<int>(method)) break;
      with_named_parameters(options, before, [&](const auto& np) {
        qmp::Partition_recorder recorder(np);
        recorder.keep_paths(true);
        qmp::run_partition_stages(mg, np.visitor(std::ref(recorder)));
        out.stages.push_back(stage_result(qmp::to_string(before), *recorder.result(), recorder.total_ms(), &mg));
      });
      lap(before == qmp::Method::mcg ? "stage_mcg" : before == qmp::Method::sc ? "stage_sc" : "stage_pf");
    }
  }
  with_named_parameters(options, method, [&](const auto& np) {
    qmp::Partition_recorder recorder(np);
    recorder.keep_paths(options.stages).removal_variant(options.stages && removal);
    qmp::run_partition_stages(mg, np.visitor(std::ref(recorder)));
    auto ms = [&](qmp::Partition_stage s) {
      const qmp::Stage_record* r = recorder.find(s);
      return r != nullptr ? r->ms : 0.;
    };
    using S = qmp::Partition_stage;
    for (const qmp::Stage_record& r : recorder.records()) out.timings_ms.emplace_back(qmp::to_string(r.stage), r.ms);
    if (method == qmp::Method::fc) {
      // the paper's columns: N_t1/N_s1 after FC + SC + PF, N_t2/N_s2 after removal without the
      // smoothness criterion, N_t3/N_s3 with it
      Paper_table& t = out.table;
      const qmp::Stage_record& fc = *recorder.find(S::flip);
      t.n_t1 = t.n_t2 = t.n_t3 = fc.statistics.t_junctions;
      t.n_s1 = t.n_s2 = t.n_s3 = fc.statistics.patches;
      t.t_fc = ms(S::feature_curves);
      t.t_sc = ms(S::dihedral_angles) + ms(S::seeds) + ms(S::trace) + ms(S::cut);
      t.t_pf = ms(S::flip);
      t.t_r = ms(S::removal);
      t.t_t = t.t_fc + t.t_sc + t.t_pf + t.t_r;
      const double fc_ms = t.t_fc + t.t_sc + t.t_pf;
      // the stage "fc" has the paths only when the intermediate stages were asked for
      out.stages.push_back(stage_result("fc", fc, fc_ms, nullptr));
      if (options.stages) out.stages.back().face_patch = labels_of(mg, fc.paths);
      if (removal) {
        const qmp::Stage_record& with = *recorder.find(S::removal);
        out.stages.push_back(stage_result("removal", with, t.t_r, options.stages ? &mg : nullptr));
        out.has_removal = true;
        out.removal = mg.last_removal_statistics();
        if (recorder.variant()) {
          const qmp::Stage_record& other = *recorder.variant();
          const qmp::Stage_record& without = options.smoothness ? other : with;
          const qmp::Stage_record& smooth = options.smoothness ? with : other;
          t.n_t2 = without.statistics.t_junctions;
          t.n_s2 = without.statistics.patches;
          t.n_t3 = smooth.statistics.t_junctions;
          t.n_s3 = smooth.statistics.patches;
          t.has_variant = true;
          out.timings_ms.emplace_back("removal_variant", other.ms);
        } else if (!options.smoothness) {
          t.n_t2 = with.statistics.t_junctions;
          t.n_s2 = with.statistics.patches;
        } else {
          t.n_t3 = with.statistics.t_junctions;
          t.n_s3 = with.statistics.patches;
        }
      }
    } else {
      out.stages.push_back(stage_result(qmp::to_string(method), *recorder.result(), recorder.total_ms(),
                                        options.stages ? &mg : nullptr));
    }
    if (method == qmp::Method::pf || method == qmp::Method::fc) out.flips = mg.last_flip_statistics();
  });
  clock = std::chrono::steady_clock::now();

  mg.patch_labels(out.face_patch);
  out.statistics = mg.statistics();
  out.coverage = mg.feature_coverage(qmp::parameters::rho(options.rho));
  out.paths = mg.tracing_state().paths;
  out.feature_curves = mg.feature_curve_records();
  for (int v = 0; v < mg.topology().number_of_vertices(); ++v)
    if (mg.topology().is_extraordinary(v)) out.extraordinary_vertices.push_back(static_cast<std::size_t>(v));
  std::vector<long long> labels(out.face_patch.begin(), out.face_patch.end());
  std::vector<std::vector<int>> path_vertices;
  for (const qmp::internal::Path_record& p : out.paths) path_vertices.push_back(p.vertices);
  const qmp::Partition_check check = qmp::internal::check_partition(mg.topology(), labels, &path_vertices);
  if (!check.valid) throw qmp::Partition_failure(input + ": the partition is not structured: " + check.message);
  lap("check");

  const auto cost = qmp::parameters::alpha(options.alpha).epsilon(options.epsilon);
  for (std::size_t i = 0; i < out.paths.size(); ++i) {
    out.path_costs.push_back(mg.path_cost(i, cost));
    out.cost += out.path_costs.back();
  }
  for (Mesh::Edge_index e : edges(out.mesh)) out.border_edges += is_border(e, out.mesh);
  lap("cost");
  return out;
}

}  // namespace qmp_cli
