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
    "    --method M           mcg: the motorcycle graph of Eppstein et al. (default, canonical);\n"
    "                         sc: speed control, particles run at the dihedral angle of their edge;\n"
    "                         pf: speed control, then path flipping\n"
    "    --alpha A            weight of flat edges in the path cost F = -C + A D (default 0.4)\n"
    "    --epsilon E          an edge with dihedral angle <= E is flat (default 1.0; 0.2 for smooth models)\n"
    "    --rho R              feature edges, for the reported feature coverage: angle > R (default 0.4)\n"
    "                         fc: feature curves as extra seeds, speed control, path flipping\n"
    "                         (the paper's full method)\n"
    "    --search greedy|random  path flipping search (default greedy)\n"
    "    --seed N             seed of the random search (default 0)\n"
    "    --tau T              fc: feature curves shorter than T edges are discarded (default 15)\n"
    "    --no-tagging         fc: keep the sharp edges alongside a feature curve\n"
    "    --remove-flat        fc: then remove flat paths (cost > eta), costliest first\n"
    "    --eta H              the cost above which a path is flat (default 0)\n"
    "    --smooth-angle P     removal is undone where it would leave a kink above P degrees (default 25)\n"
    "    --no-smoothness      no smoothness criterion\n";

double parse_number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value)) throw Usage_error("option " + option + " needs a number, not '" + text + "'");
  return value;
}

long parse_integer(const std::string& option, const std::string& text, long lo, long hi) {
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < lo || value > hi)
    throw Usage_error("option " + option + " needs an integer from " + std::to_string(lo) + " to " + std::to_string(hi) +
                      ", not '" + text + "'");
  return value;
}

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
    options.cost.alpha = parse_number(a, value());
  } else if (a == "--epsilon") {
    options.cost.epsilon = parse_number(a, value());
  } else if (a == "--rho") {
    options.rho = options.curves.rho = parse_number(a, value());
  } else if (a == "--tau") {
    options.curves.tau = static_cast<std::size_t>(parse_integer(a, value(), 1, 1000000));
  } else if (a == "--no-tagging") {
    options.curves.tagging = false;
  } else if (a == "--remove-flat") {
    options.remove_flat = true;
  } else if (a == "--eta") {
    options.removal.eta = parse_number(a, value());
  } else if (a == "--smooth-angle") {
    options.removal.smooth_angle = parse_number(a, value()) * 3.14159265358979323846 / 180;
  } else if (a == "--no-smoothness") {
    options.removal.smoothness = false;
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
  qmp::Motorcycle_graph<Mesh> mg(out.mesh);
  lap("validate");
  mg.dihedral_angles();
  lap("dihedral");
  auto stage = [&](const char* name, double ms) {
    Stage_result r;
    r.name = name;
    r.cost = mg.cost(options.cost);
    const qmp::Partition_statistics st = mg.statistics();
    r.patches = st.patches;
    r.t_junctions = st.t_junctions;
    r.coverage = mg.feature_coverage(options.rho);
    r.ms = ms;
    out.stages.push_back(r);
  };
  // The motorcycle graph first: the reference every method is compared with.
  mg.add_extraordinary_seeds();
  mg.trace();
  double ms = lap("trace_mcg");
  mg.cut_non_disk_regions();
  ms += lap("cut_mcg");
  stage("mcg", ms);
  if (options.method != "mcg") {
    mg.clear_paths();
    mg.add_extraordinary_seeds();
    mg.trace(qmp::Dihedral_speed());
    ms = lap("trace_sc");
    mg.cut_non_disk_regions();
    ms += lap("cut_sc");
    stage("sc", ms);
  }
  qmp::Flip_options flip;
  flip.cost = options.cost;
  flip.search = options.search;
  flip.random_seed = options.seed;
  if (options.method == "pf" || options.method == "fc") {
    out.flips = mg.flip_paths(flip);
    stage("pf", lap("flip"));
  }
  if (options.method == "fc") {
    Paper_table& t = out.table;
    mg.clear_paths();
    mg.add_extraordinary_seeds();
    mg.add_feature_curves(options.curves);
    t.t_fc = lap("feature_curves");
    mg.trace(qmp::Dihedral_speed());
    mg.cut_non_disk_regions();
    t.t_sc = lap("trace_fc");
    out.flips = mg.flip_paths(flip);
    t.t_pf = lap("flip_fc");
    stage("fc", t.t_fc + t.t_sc + t.t_pf);
    out.feature_curves = mg.feature_curve_records();
    qmp::Partition_statistics st = mg.statistics();
    t.n_t1 = t.n_t2 = t.n_t3 = st.t_junctions;
    t.n_s1 = t.n_s2 = t.n_s3 = st.patches;
    if (options.remove_flat) {
      out.has_removal = true;
      qmp::Removal_options removal = options.removal;
      removal.cost = options.cost;
      // the other variant of the smoothness criterion, on a copy, for the paper's table
      qmp::Removal_options other = removal;
      other.smoothness = !removal.smoothness;
      qmp::Motorcycle_graph<Mesh> variant(mg);
      variant.remove_flat_paths(other);
      lap("removal_variant");
      out.removal = mg.remove_flat_paths(removal);
      t.t_r = lap("removal");
      stage("removal", t.t_r);
      const qmp::Partition_statistics with = removal.smoothness ? mg.statistics() : variant.statistics();
      const qmp::Partition_statistics without = removal.smoothness ? variant.statistics() : mg.statistics();
      t.n_t2 = without.t_junctions;
      t.n_s2 = without.patches;
      t.n_t3 = with.t_junctions;
      t.n_s3 = with.patches;
    }
    t.t_t = t.t_fc + t.t_sc + t.t_pf + t.t_r;
  }

  mg.patch_labels(out.face_patch);
  out.statistics = mg.statistics();
  out.coverage = mg.feature_coverage(options.rho);
  out.paths = mg.tracing_state().paths;
  std::vector<long long> labels(out.face_patch.begin(), out.face_patch.end());
  std::vector<std::vector<int>> path_vertices;
  for (const qmp::internal::Path_record& p : out.paths) path_vertices.push_back(p.vertices);
  const qmp::Partition_check check = qmp::internal::check_partition(mg.topology(), labels, &path_vertices);
  if (!check.valid) throw qmp::Partition_failure(input + ": the partition is not structured: " + check.message);
  lap("check");

  out.cost_parameters = options.cost;
  for (std::size_t i = 0; i < out.paths.size(); ++i) {
    out.path_costs.push_back(mg.path_cost(i, options.cost));
    out.cost += out.path_costs.back();
  }
  for (Mesh::Edge_index e : edges(out.mesh)) out.border_edges += is_border(e, out.mesh);
  lap("cost");
  return out;
}

}  // namespace qmp_cli
