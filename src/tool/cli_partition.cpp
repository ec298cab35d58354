// The partition pipeline of the qmp tool: read, validate, trace, cut, check, cost.
#include "cli_common.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/feature_curves.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <system_error>

#include <unistd.h>

namespace qmp_cli {

std::vector<std::string> split_option_values(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    const std::size_t eq = a.find('=');
    if (a.size() > 2 && a.compare(0, 2, "--") == 0 && eq != std::string::npos && eq > 2) {
      out.push_back(a.substr(0, eq));
      out.push_back(a.substr(eq + 1));
    } else {
      out.push_back(a);
    }
  }
  return out;
}

void check_outputs(const std::string& input, const std::vector<std::string>& outputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  auto same_file = [&](const std::string& a, const std::string& b) {
    if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
    return fs::weakly_canonical(fs::absolute(a, ec), ec) == fs::weakly_canonical(fs::absolute(b, ec), ec);
  };
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string& f = outputs[i];
    if (f.empty() || f == "-") continue;
    if (!input.empty() && same_file(f, input))
      throw Usage_error("output " + f + " is the input file: qmp does not overwrite its input");
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].empty() && outputs[j] != "-" && same_file(f, outputs[j]))
        throw Usage_error("outputs " + outputs[j] + " and " + f + " are the same file");
    const fs::path parent = fs::absolute(f, ec).parent_path();
    if (!fs::is_directory(parent, ec))
      throw Output_error("cannot write " + f + ": the folder " + parent.string() + " does not exist");
    if (fs::is_directory(f, ec)) throw Output_error("cannot write " + f + ": it is a folder");
    if (fs::exists(f, ec)) {
      // root may write any file: the permission bits say whether the user meant it to be kept
      const fs::perms p = fs::status(f, ec).permissions();
      const fs::perms write = fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write;
      if (::access(f.c_str(), W_OK) != 0 || (p & write) == fs::perms::none)
        throw Output_error("cannot write " + f + ": the file is read-only (qmp does not replace it)");
    }
    if (::access(parent.c_str(), W_OK) != 0) throw Output_error("cannot write " + f + ": the folder is not writable");
  }
}

const char* const partition_options_help =
    "    --method M           fc: the paper's feature-aware method (default): feature curves as extra\n"
    "                         seeds, speed control, path flipping, then flat path removal;\n"
    "                         mcg: the motorcycle graph of Eppstein et al. (canonical baseline);\n"
    "                         sc: speed control, particles run at the dihedral angle of their edge;\n"
    "                         pf: speed control, then path flipping\n"
    "    --stages             also run the methods before M (mcg, sc, pf; not with mcg) and report\n"
    "                         each stage with its paths and patches\n"
    "    --alpha A            weight of flat edges in the path cost F = -C + A D, A >= 0 (default 0.4)\n"
    "    --epsilon E          an edge with dihedral angle <= E is flat, E in [0, pi] (default 1.0;\n"
    "                         0.2 for smooth models)\n"
    "    --rho R              feature edges have a dihedral angle > R, R in [0, pi]: they make the\n"
    "                         feature curves of fc and the reported feature coverage (default 0.4)\n"
    "    --search greedy|random  pf, fc: path flipping search (default greedy)\n"
    "    --seed N             --search random: its seed (default 0)\n"
    "    --feature-length L   fc: feature curves shorter than L times the bounding-box diagonal are\n"
    "                         discarded, L in [0, 1] (default 0.1)\n"
    "    --tagging-distance D fc: tagging drops the sharp edges less than D times the diagonal beside\n"
    "                         a feature curve that are, run by run, less than 3/4 as sharp, D in [0, 1]\n"
    "                         (default 0.02)\n"
    "    --tau T              fc: the paper's reading instead, in edges: feature curves shorter than T\n"
    "                         edges are discarded and tagging drops the sharp edges one quad beside\n"
    "                         them (the layout then depends on the resolution)\n"
    "    --no-tagging         fc: keep the sharp edges alongside a feature curve\n"
    "    --no-remove-flat     fc: no flat path removal (--remove-flat, the default, removes them)\n"
    "    --eta H              removal: the cost above which a path is flat (default 0)\n"
    "    --smooth-angle P     removal: a path is kept where removing it would leave a kink above P,\n"
    "                         P in [0, pi] (default 25deg = 0.436)\n"
    "    --no-smoothness      removal: no smoothness criterion\n"
    "    --tolerance T        fc: then remove paths while every watertight surface of qmp fit stays\n"
    "                         within T of the mesh, for fewer patches (doc/bspline.md); T is a\n"
    "                         fraction of the bounding-box diagonal (0.002), a percentage of it\n"
    "                         (0.2%), or a length in the mesh's units (0.05units)\n"
    "  Angles (--epsilon, --rho, --smooth-angle, and --feature-angle of qmp fit) are radians, or take\n"
    "  the unit deg or rad: 25deg, 0.436rad; a bare number above pi is refused as surely degrees.\n"
    "  An option that does nothing with the chosen method (--tau without fc, --smooth-angle with\n"
    "  --no-remove-flat or --no-smoothness, --stages with mcg, --seed without --search random, ...),\n"
    "  an option given twice and a value outside its range are errors. --opt=value is --opt value.\n";

namespace {

template <typename Value, typename Angle>
bool parse_option(const std::vector<std::string>& args, std::size_t& i, Partition_options& options, Value value,
                  Angle angle) {
  const std::string& a = args[i];
  if (a == "--method") {
    options.method = value();
    if (options.method != "mcg" && options.method != "sc" && options.method != "pf" && options.method != "fc")
      throw Usage_error("unknown method '" + options.method + "' (available: mcg, sc, pf, fc)");
  } else if (a == "--alpha") {
    const std::string& text = value();
    options.alpha = parse_number(a, text);
    if (!(options.alpha >= 0))  // a negative weight would reward flat edges
      throw Usage_error("option --alpha weighs the flat edges of a path: it needs a number >= 0, not '" + text + "'");
  } else if (a == "--epsilon") {
    options.epsilon = angle();
  } else if (a == "--rho") {
    options.rho = angle();
  } else if (a == "--tau") {
    options.tau = static_cast<std::size_t>(parse_integer(a, value(), 1, 1000000));
  } else if (a == "--feature-length" || a == "--tagging-distance") {
    const std::string& text = value();
    const double x = parse_number(a, text);
    if (!(x >= 0 && x <= 1))
      throw Usage_error("option " + a + " needs a fraction of the bounding-box diagonal from 0 to 1, not '" + text +
                        "'");
    (a == "--feature-length" ? options.feature_length : options.tagging_distance) = x;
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
    options.smooth_angle = angle();
  } else if (a == "--no-smoothness") {
    options.smoothness = false;
  } else if (a == "--tolerance") {
    options.tolerance = qmp_common::parse_tolerance<Usage_error>(a, value());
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

}  // namespace

bool parse_partition_option(const std::vector<std::string>& args, std::size_t& i, Partition_options& options) {
  const std::string& a = args[i];
  auto value = [&]() -> const std::string& {
    if (i + 1 >= args.size()) throw Usage_error("option " + a + " needs a value");
    return args[++i];
  };
  auto angle = [&]() { return parse_angle(a, value(), 0, boost::math::constants::pi<double>()); };
  const std::size_t before = i;
  const bool known = parse_option(args, i, options, value, angle);
  if (known) options.given.push_back(args[before]);
  return known;
}

void Partition_options::check() const {
  auto has = [&](const char* o) { return std::find(given.begin(), given.end(), o) != given.end(); };
  for (auto o = given.begin(); o != given.end(); ++o)
    if (std::find(given.begin(), o, *o) != o) throw Usage_error("option " + *o + " is given twice");
  if (has("--remove-flat") && has("--no-remove-flat"))
    throw Usage_error("option --no-remove-flat contradicts --remove-flat: give one or the other");
  if (has("--stages") && method == "mcg")
    throw Usage_error("option --stages runs the methods before the chosen one, and none comes before mcg");
  if (has("--search") && (method == "mcg" || method == "sc"))
    throw Usage_error("option --search sets path flipping, which --method " + method + " does not run");
  if (has("--seed") && search != qmp::Flip_search::random)
    throw Usage_error("option --seed seeds the random search: it needs --search random");
  const bool fc = method == "fc";
  for (const char* o : {"--tau", "--feature-length", "--tagging-distance", "--no-tagging", "--remove-flat",
                        "--no-remove-flat", "--eta", "--smooth-angle", "--no-smoothness", "--tolerance"})
    if (has(o) && !fc) throw Usage_error(std::string("option ") + o + " applies to --method fc only, not " + method);
  for (const char* o : {"--feature-length", "--tagging-distance"})
    if (has(o) && has("--tau"))
      throw Usage_error(std::string("option ") + o +
                        " measures lengths relative to the model, --tau counts edges: give one or the other");
  if (has("--tagging-distance") && !tagging)
    throw Usage_error("option --tagging-distance sets the tagging, which --no-tagging turns off");
  for (const char* o : {"--eta", "--smooth-angle", "--no-smoothness"})
    if (has(o) && !remove_flat)
      throw Usage_error(std::string("option ") + o + " applies to flat path removal, which --no-remove-flat turns off");
  if (has("--smooth-angle") && !smoothness)
    throw Usage_error("option --smooth-angle sets the smoothness criterion, which --no-smoothness turns off");
#ifndef QMP_WITH_BSPLINE
  if (has("--tolerance"))
    throw Usage_error(
        "option --tolerance judges layouts by their fitted surfaces, and this qmp was built without the "
        "B-spline module");
#endif
}

qmp::Method Partition_options::method_enum() const { return qmp::to_method(method); }

namespace {

using Graph = qmp::Motorcycle_graph<Mesh>;

// The stage's figures, with the patches of `labels_of`'s current paths when it is given.
Stage_result stage_result(const std::string& name, const qmp::Stage_record& r, double ms, const Graph* labels_of) {
  Stage_result s = qmp_cli::stage_result(name, r, ms);
  if (labels_of != nullptr) labels_of->patch_labels(s.face_patch);
  return s;
}

}  // namespace

std::string zigzag_warning(const std::string& input, const Partition_outcome& r) {
  if (r.off_straight_chains <= zigzag_warning_share) return {};
  std::ostringstream out;
  out << "qmp: warning: " << input << ": " << r.off_straight_chains << " of the feature weight ("
      << r.feature_edges_off_chains.size() << " of " << r.coverage.feature_edges
      << " feature edges) lies on no straight chain of " << straight_chain_min_edges
      << " or more feature edges: the sharp edges do not run along the quad edges but zigzag across the quads, "
         "and no straight path, no feature curve, can follow them. Remesh with the quads aligned to the sharp "
         "edges (a feature-aligned remesher, e.g. QuadriFlow with its sharp-feature option).\n";
  return out.str();
}

Partition_outcome compute_partition(const std::string& input, const Partition_options& options) {
  options.check();
  Partition_outcome out;
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&](const char* step) {
    const double ms = ms_since(clock);
    out.timings_ms.emplace_back(step, ms);
    clock = std::chrono::steady_clock::now();
    return ms;
  };
  qmp::IO::read_quad_mesh(input, out.mesh);  // validates what it reads
  lap("read");
  Graph mg(out.mesh, qmp::parameters::validate_input(false));  // not twice
  lap("validate");

  const qmp::Method method = options.method_enum();
  const bool removal = method == qmp::Method::fc && options.remove_flat;
  // With --stages, the methods that come before this one first, each run whole by the library.
  if (options.stages) {
    for (qmp::Method before : {qmp::Method::mcg, qmp::Method::sc, qmp::Method::pf}) {
      if (static_cast<int>(before) >= static_cast<int>(method)) break;
      with_named_parameters(options, before, [&](const auto& np) {
        qmp::Partition_recorder recorder;
        recorder.keep_paths(true);
        qmp::run_partition_stages(mg, np.visitor(std::ref(recorder)));
        out.stages.push_back(stage_result(qmp::to_string(before), *recorder.result(), recorder.total_ms(), &mg));
      });
      lap(before == qmp::Method::mcg ? "stage_mcg" : before == qmp::Method::sc ? "stage_sc" : "stage_pf");
    }
  }
  with_named_parameters(options, method, [&](const auto& np) {
    qmp::Partition_recorder recorder;
    recorder.keep_paths(options.stages);
    qmp::run_partition_stages(mg, np.visitor(std::ref(recorder)).removal_variant(options.stages && removal));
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
      for (const S s : qmp::speed_control_stages()) t.t_sc += ms(s);
      t.t_pf = ms(S::flip);
      t.t_r = ms(S::removal);
      t.t_t = t.t_fc + t.t_sc + t.t_pf + t.t_r;
      const double fc_ms = t.t_fc + t.t_sc + t.t_pf;
      // the stage "fc" has the paths only when the intermediate stages were asked for
      out.stages.push_back(stage_result("fc", fc, fc_ms, nullptr));
      if (options.stages) out.stages.back().face_patch = mg.patch_labels(fc.paths);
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
#ifdef QMP_WITH_BSPLINE
    if (options.tolerance) {
      clock = std::chrono::steady_clock::now();  // the stages' times are the recorder's
      out.tolerance = reduce_to_tolerance(input, out.mesh, mg, options, method);
      lap("tolerance");
    }
#endif
  });
  clock = std::chrono::steady_clock::now();

  mg.patch_labels(out.face_patch);
  out.statistics = mg.statistics();
  out.coverage = mg.feature_coverage(qmp::parameters::rho(options.rho));
  out.feature_edges = mg.feature_edge_vertices(options.rho);  // those the coverage just decided, kept
  if (out.coverage.feature_edges > 0) {
    // at least 0: the share on chains sums the weights in another order than the total
    out.off_straight_chains =
        std::max(0.0, 1 - qmp::straight_chain_coverage(mg, options.rho, straight_chain_min_edges));
    out.feature_edges_off_chains = qmp::feature_edges_off_straight_chains(mg, options.rho, straight_chain_min_edges);
  }
  out.paths = mg.indexed_paths();
  out.feature_curves = mg.feature_curve_records();
  out.extraordinary_vertices = mg.extraordinary_vertices();
  const qmp::Partition_check check = mg.check();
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
