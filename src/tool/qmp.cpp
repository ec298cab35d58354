// qmp: the command-line tool.
//
//   qmp partition INPUT [--method mcg] [-o OUT.ply] [--report REPORT.json]
//   qmp example NAME -o OUT.off
//
// Every output is written to a temporary file and renamed into place only once everything has been
// computed and checked: a failing run leaves no partial file behind.
#include "cli_common.h"

#include <qmp/generators.h>

#include <boost/math/constants/constants.hpp>

#include <CGAL/Surface_mesh/IO/OFF.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#ifdef QMP_WITH_BSPLINE
#include "fit_command.h"
#endif

namespace {

using namespace qmp_cli;
using Json = nlohmann::ordered_json;

const char* const usage_head =
    R"(qmp: feature-aware partitions of quad meshes from the motorcycle graph

Usage:
  qmp partition INPUT [partition options] [-o OUT.ply] [--report REPORT.json] [--quiet]
  qmp fit INPUT [partition options] [fit options]      (when built with the B-spline module)
  qmp example NAME -o OUT.off
  qmp --help | --version

qmp partition
  Reads INPUT (.off, .obj or .ply; a pure quad mesh, manifold, consistently oriented), partitions
  it into structured patches (grids of quads with no extraordinary vertex inside, T-junctions
  allowed) whose boundaries follow the feature curves, and prints a summary. Without -o or
  --report nothing is written. Partition options:
)";

const char* const usage_tail =
    R"(    -o, --output FILE    the mesh as PLY, with per-face properties `patch` (int) and a colour
    --report FILE        a JSON report: counts, every path, timings, the patch of every face
                         (schema in doc/report.md)
    --quiet              no summary on standard output
  Exit status: 0 on success, 1 for an unreadable or invalid input (the message names the file and
  the offending element), 2 for a bad command line, 3 if no valid partition could be made, 4 if
  an output cannot be written (no output is left half-written in any case).

qmp example NAME
  Writes a built-in example mesh as OFF. NAME is one of:
    bracket   an L-shaped bracket with a hole through its base: sharp feature curves,
              extraordinary vertices of valence 3, 5 and 6, genus 1 (1312 quads)
    torus     a torus grid without any extraordinary vertex: the motorcycle graph alone leaves
              it uncut, qmp cuts it into rectangles (768 quads)
    cylinder  an open cylinder grid without any extraordinary vertex (384 quads)

Example:
  qmp example bracket -o bracket.off
  qmp partition bracket.off -o bracket_patches.ply --report bracket_report.json
)";

void print_usage(std::ostream& out) {
  out << usage_head << partition_options_help << usage_tail;
#ifdef QMP_WITH_BSPLINE
  out << fit_usage;
#endif
}

Json report_json(const std::string& input, const Partition_options& options, const Partition_outcome& r) {
  const qmp::Partition_statistics& s = r.statistics;
  Json report;
  report["mesh"] = {{"file", input},
                    {"vertices", num_vertices(r.mesh)},
                    {"faces", num_faces(r.mesh)},
                    {"extraordinary_vertices", s.extraordinary_vertices},
                    {"boundary_edges", r.border_edges}};
  report["method"] = options.method;
  report["parameters"] = {{"alpha", options.alpha},
                          {"epsilon", options.epsilon},
                          {"rho", options.rho},
                          {"search", options.search == qmp::Flip_search::greedy ? "greedy" : "random"},
                          {"seed", options.seed}};
  Json paths = Json::array();
  for (std::size_t i = 0; i < r.paths.size(); ++i) {
    const qmp::internal::Path_record& p = r.paths[i];
    paths.push_back({{"vertices", p.vertices},
                     {"kind", qmp::to_string(p.kind)},
                     {"seed", p.seed()},
                     {"end", qmp::to_string(p.end)},
                     {"cost", r.path_costs[i]}});
  }
  report["paths"] = std::move(paths);
  report["patches"] = s.patches;
  report["t_junctions"] = s.t_junctions;
  report["plus_junctions"] = s.plus_junctions;
  report["cut_paths"] = s.cut_paths;
  report["traced_edges"] = s.traced_edges;
  report["cost"] = r.cost;
  report["feature_coverage"] = {{"weight", r.coverage.covered},
                                {"feature_edges", r.coverage.feature_edges},
                                {"covered_edges", r.coverage.covered_edges}};
  Json stages = Json::array();
  for (const Stage_result& st : r.stages) {
    Json stage = {{"name", st.name},
                  {"cost", st.cost},
                  {"patches", st.patches},
                  {"t_junctions", st.t_junctions},
                  {"feature_coverage", st.coverage.covered},
                  {"ms", st.ms}};
    if (!st.paths.empty()) {
      Json stage_paths = Json::array();
      for (const qmp::Path_snapshot& p : st.paths)
        stage_paths.push_back({{"vertices", p.vertices},
                               {"kind", qmp::to_string(p.kind)},
                               {"seed", p.vertices.front()},
                               {"end", qmp::to_string(p.end)},
                               {"cost", p.cost}});
      stage["paths"] = std::move(stage_paths);
    }
    if (!st.face_patch.empty()) stage["face_patch"] = st.face_patch;
    stages.push_back(std::move(stage));
  }
  report["stages"] = std::move(stages);
  if (options.method == "pf" || options.method == "fc")
    report["path_flipping"] = {{"iterations", r.flips.iterations},
                               {"candidates_evaluated", r.flips.candidates_evaluated},
                               {"cost_before", r.flips.cost_before},
                               {"cost_after", r.flips.cost_after}};
  if (options.method == "fc") {
    report["parameters"]["tau"] = options.tau;
    report["parameters"]["tagging"] = options.tagging;
    report["parameters"]["remove_flat"] = options.remove_flat;
    Json curves = Json::array();
    for (const auto& c : r.feature_curves) curves.push_back({{"vertices", c.vertices}, {"type", qmp::to_string(c.type)}});
    report["feature_curves"] = std::move(curves);
    const Paper_table& t = r.table;
    Json table = {{"N_t1", t.n_t1}, {"N_s1", t.n_s1}};
    // N_t2/N_s2 (removal without the smoothness criterion) and N_t3/N_s3 (with it): the one that ran,
    // both with --stages
    if (r.has_removal && (t.has_variant || !options.smoothness)) table.update({{"N_t2", t.n_t2}, {"N_s2", t.n_s2}});
    if (!r.has_removal || t.has_variant || options.smoothness) table.update({{"N_t3", t.n_t3}, {"N_s3", t.n_s3}});
    table.update({{"t_FC_ms", t.t_fc}, {"t_SC_ms", t.t_sc}, {"t_PF_ms", t.t_pf}, {"t_R_ms", t.t_r}, {"t_T_ms", t.t_t}});
    report["paper_table"] = std::move(table);
    if (r.has_removal) {
      report["parameters"]["eta"] = options.eta;
      report["parameters"]["smoothness"] = options.smoothness;
      report["parameters"]["smooth_angle_degrees"] = options.smooth_angle * 180 / boost::math::constants::pi<double>();
      report["flat_path_removal"] = {{"removed", r.removal.removed},
                                     {"tried", r.removal.tried},
                                     {"rejected_cost", r.removal.rejected_cost},
                                     {"rejected_kink", r.removal.rejected_kink},
                                     {"rejected_structure", r.removal.rejected_structure}};
    }
  }
  report["valid"] = true;  // compute_partition() returns checked partitions only
  Json timings = Json::object();
  for (const auto& t : r.timings_ms) timings[t.first] = t.second;
  report["timings_ms"] = std::move(timings);
  report["face_patch"] = r.face_patch;
  return report;
}

int run_partition(const std::vector<std::string>& args) {
  std::string input, output, report_file;
  Partition_options options;
  bool quiet = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw Usage_error("option " + a + " needs a value");
      return args[++i];
    };
    if (parse_partition_option(args, i, options)) continue;
    if (a == "-o" || a == "--output") {
      output = value();
    } else if (a == "--report") {
      report_file = value();
    } else if (a == "--quiet") {
      quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      throw Usage_error("unknown option " + a);
    } else if (input.empty()) {
      input = a;
    } else {
      throw Usage_error("more than one input file: " + input + " and " + a);
    }
  }
  if (input.empty()) throw Usage_error("qmp partition needs an input file");

  Partition_outcome r = compute_partition(input, options);
  const qmp::Partition_statistics& s = r.statistics;
  if (!quiet) {
    std::cout << input << ": " << num_vertices(r.mesh) << " vertices, " << num_faces(r.mesh) << " quads, "
              << s.extraordinary_vertices << " extraordinary vertices, " << r.border_edges << " border edges\n"
              << "method " << options.method << ": " << s.patches << " patches, " << s.t_junctions
              << " T-junctions, " << s.plus_junctions << " + junctions, " << s.paths << " paths (" << s.cut_paths
              << " cuts), " << s.traced_edges << " traced edges\n";
    for (const Stage_result& st : r.stages)
      std::cout << "  stage " << st.name << ": G_W = " << st.cost << ", " << st.patches << " patches, "
                << st.t_junctions << " T-junctions, feature coverage " << st.coverage.covered << ", " << st.ms
                << " ms\n";
    if (options.method == "fc") {
      const Paper_table& t = r.table;
      std::cout << "  feature curves: " << r.feature_curves.size() << "; N_t1/N_s1 " << t.n_t1 << "/" << t.n_s1;
      if (r.has_removal && (t.has_variant || !options.smoothness))
        std::cout << ", after flat path removal without smoothness N_t2/N_s2 " << t.n_t2 << "/" << t.n_s2;
      if (r.has_removal && (t.has_variant || options.smoothness))
        std::cout << ", after flat path removal with smoothness N_t3/N_s3 " << t.n_t3 << "/" << t.n_s3;
      std::cout << "\n";
    }
    if (options.method == "pf" || options.method == "fc")
      std::cout << "  path flipping: " << r.flips.iterations << " flips, " << r.flips.candidates_evaluated
                << " candidates evaluated\n";
    std::cout << "every patch is a grid disk (checked)\n";
  }

  std::vector<Staged_file> staged;
  if (!report_file.empty()) {
    staged.emplace_back(report_file);
    std::ofstream out(staged.back().temporary());
    out << report_json(input, options, r).dump(1) << "\n";
    if (!out) throw std::runtime_error("cannot write " + report_file);
  }
  if (!output.empty()) {
    auto patch_map = r.mesh.add_property_map<Mesh::Face_index, int>("f:patch", -1).first;
    auto colour_map = r.mesh.add_property_map<Mesh::Face_index, CGAL::IO::Color>("f:color").first;
    for (Mesh::Face_index f : faces(r.mesh)) {
      patch_map[f] = r.face_patch[f];
      colour_map[f] = patch_colour(static_cast<std::size_t>(r.face_patch[f]));
    }
    staged.emplace_back(output);
    std::ofstream out(staged.back().temporary(), std::ios::binary);
    if (!CGAL::IO::write_PLY(out, r.mesh, CGAL::parameters::use_binary_mode(false).stream_precision(17)) || !out)
      throw std::runtime_error("cannot write " + output);
  }
  for (Staged_file& f : staged) f.commit();
  return 0;
}

int run_example(const std::vector<std::string>& args) {
  std::string name, output;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "-o" || args[i] == "--output") {
      if (i + 1 >= args.size()) throw Usage_error("option -o needs a value");
      output = args[++i];
    } else if (name.empty() && !args[i].empty() && args[i][0] != '-') {
      name = args[i];
    } else {
      throw Usage_error("unexpected argument " + args[i]);
    }
  }
  if (name.empty() || output.empty()) throw Usage_error("qmp example needs a NAME and -o OUT.off");
  Mesh mesh;
  if (!qmp::make_example(name, mesh)) throw Usage_error("unknown example '" + name + "' (available: bracket, torus, cylinder)");
  Staged_file file(output);
  {
    std::ofstream out(file.temporary());
    if (!CGAL::IO::write_OFF(out, mesh, CGAL::parameters::stream_precision(17)) || !out)
      throw std::runtime_error("cannot write " + output);
  }
  file.commit();
  std::cout << "wrote " << output << ": " << num_vertices(mesh) << " vertices, " << num_faces(mesh) << " quads\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) {
      print_usage(std::cerr);
      return exit_usage_error;
    }
    for (const std::string& a : args)
      if (a == "--help" || a == "-h" || (a == "help" && &a == &args.front())) {
        print_usage(std::cout);
        return 0;
      }
    if (args[0] == "--version") {
      std::cout << "qmp " << QMP_VERSION << "\n";
      return 0;
    }
    const std::string command = args[0];
    args.erase(args.begin());
    if (command == "partition") return run_partition(args);
    if (command == "example") return run_example(args);
#ifdef QMP_WITH_BSPLINE
    if (command == "fit") return run_fit(args);
#endif
    throw Usage_error("unknown command '" + command + "'");
  } catch (const Usage_error& e) {
    std::cerr << "qmp: " << e.what() << "\n(qmp --help shows the usage)\n";
    return exit_usage_error;
  } catch (const qmp::Invalid_mesh_error& e) {
    std::cerr << "qmp: error: " << e.what() << "\n";
    return exit_input_error;
  } catch (const qmp::Partition_failure& e) {
    std::cerr << "qmp: error: " << e.what() << "\n";
    return exit_algorithm_error;
  } catch (const std::exception& e) {  // an output that cannot be written, and the like
    std::cerr << "qmp: error: " << e.what() << "\n";
    return exit_output_error;
  }
}
