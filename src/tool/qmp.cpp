// qmp: the command-line tool.
//
//   qmp partition INPUT [partition options] [-o OUT.ply|OUT.off|OUT.obj] [--report REPORT.json|-]
//                 [--html VIEW.html] [--layout L.obj]
//   qmp fit INPUT [partition options] [fit options]
//   qmp view INPUT REPORT.json -o VIEW.html
//   qmp example NAME -o OUT.off
//
// Outputs are checked before anything is computed (not the input, not each other, writable), each
// is written to a temporary file in its folder, and all are renamed into place only once the whole
// run has succeeded: a failing run leaves no file behind. The summary is printed after that.
#include "cli_common.h"
#include "html_view.h"  // the HTML viewer: --html, qmp view

#include <qmp/IO/write_layout.h>
#include <qmp/generators.h>
#include <qmp/partition_layout.h>

#include <boost/property_map/function_property_map.hpp>

#include <boost/math/constants/constants.hpp>

#include <CGAL/Surface_mesh/IO/OFF.h>
#include <CGAL/exceptions.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <new>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#ifdef QMP_WITH_BSPLINE
#include "fit_command.h"
#endif

namespace {

using namespace qmp_cli;
using Json = nlohmann::ordered_json;

const char* const commands_usage =
    R"(Usage:
  qmp partition INPUT [partition options] [-o OUT.ply|.off|.obj|.vtu] [--report REPORT.json|-]
                [--html VIEW.html] [--layout L.obj] [--quiet]
  qmp fit INPUT [partition options] [fit options]      (when built with the B-spline module)
  qmp view INPUT REPORT.json -o VIEW.html
  qmp example NAME -o OUT.off
  qmp --help | --version
`qmp COMMAND --help` (or `qmp help COMMAND`) prints the options of COMMAND.
)";

const char* const partition_usage =
    R"(qmp partition INPUT [partition options] [-o OUT.ply|.off|.obj|.vtu] [--report REPORT.json|-]
              [--html VIEW.html] [--layout L.obj] [--quiet]
  Reads INPUT (.off, .obj or .ply; a pure quad mesh, manifold, consistently oriented), partitions
  it into structured patches (grids of quads with no extraordinary vertex inside, T-junctions
  allowed) whose boundaries follow the feature curves, and prints a summary. Without an output
  option nothing is written. Partition options (--opt=value is --opt value):
)";

const char* const partition_outputs =
    R"(  Outputs:
    -o, --output FILE    the mesh with the patch of every face, in the format of FILE's extension:
                         .ply (binary; face properties `patch` (int) and a colour), .off (a
                         colour per face), .obj (one group `patch_N` per patch, its faces
                         together), .vtu (VTK XML for ParaView and meshio: quad cells, cell data
                         `patch`); any other is refused
    --report FILE        a JSON report: counts, every path, timings, the patch of every face
                         (schema in doc/report.md); `--report -` writes it to standard output,
                         instead of the summary
    --html FILE          a self-contained HTML page that shows the patches, paths, feature curves
                         and stages in 3D, offline (doc/viewer.md)
    --layout FILE        the coarse layout as OBJ: one polygon per patch through its corners and
                         the T-junctions on its sides, in the mesh's coordinates (the report then
                         also lists every patch's grid size and corners under "layout")
    --quiet              no summary on standard output (not with --report -)
  An output that is the input or another output of the same run is refused (exit 2); an
  existing output is replaced, unless it is read-only: as `cp` does, qmp then refuses (exit 4).
  Outputs are checked before the computation, and written only once the whole run has succeeded.
)";

const char* const example_usage =
    R"(qmp example NAME -o OUT.off
  Writes a built-in example mesh as OFF. NAME is one of:
    bracket   an L-shaped bracket with a hole through its base: sharp feature curves,
              extraordinary vertices of valence 3, 5 and 6, genus 1 (1312 quads)
    torus     a torus grid without any extraordinary vertex: the motorcycle graph alone leaves
              it uncut, qmp cuts it into rectangles (768 quads)
    cylinder  an open cylinder grid without any extraordinary vertex (384 quads)
  For example:
    qmp example bracket -o bracket.off
    qmp partition bracket.off -o bracket_patches.ply --report bracket_report.json
)";

const char* const exit_statuses =
    R"(Exit status (every command):
  0  success
  1  unreadable or invalid input (the message names the file and the offending element)
  2  bad command line: unknown option, bad value, an option that does nothing with the chosen
     method or given twice, an output that is the input or another output
  3  the computation failed: no valid partition could be made, a fitting system is singular
  4  an output cannot be written (folder missing or not writable, read-only file, disk full)
  5  out of memory
  6  internal error (a CGAL precondition or another bug of qmp: please report it)
  128+N  interrupted by signal N (SIGHUP 129, SIGINT 130, SIGTERM 143): the process ends by the
     signal once it has removed its temporary files
  No output is written, in part or whole, unless the status is 0.
)";

// CGAL's messages span several lines; the tool's errors are one line.
std::string one_line(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out += (out.empty() ? "" : "; ") + line;
  return out;
}

// `qmp --help`: the commands and the exit statuses; `qmp COMMAND --help`: that command's own.
void print_help(std::ostream& out, const std::string& command) {
  if (command == "partition") {
    out << partition_usage << partition_options_help << partition_outputs;
  } else if (command == "view") {
    out << (view_usage + 1);  // without its leading blank line
  } else if (command == "example") {
    out << example_usage;
#ifdef QMP_WITH_BSPLINE
  } else if (command == "fit") {
    out << (fit_usage + 1) << "  Partition options, as for qmp partition:\n" << partition_options_help;
#endif
  } else {
    out << "qmp: feature-aware partitions of quad meshes from the motorcycle graph\n\n" << commands_usage;
  }
  out << "\n" << exit_statuses;
}

bool is_command(const std::string& name) {
#ifdef QMP_WITH_BSPLINE
  if (name == "fit") return true;
#endif
  return name == "partition" || name == "view" || name == "example";
}

// The share of the feature edges' weight on paths, or null when the mesh has no feature edge.
Json coverage_json(const qmp::Feature_coverage& c) { return c.feature_edges > 0 ? Json(c.covered) : Json(); }

// The feature weight on no straight chain (doc/report.md): its share, null without feature edges.
Json off_straight_chains_json(const Partition_outcome& r) {
  return {{"min_edges", straight_chain_min_edges},
          {"weight", r.coverage.feature_edges > 0 ? Json(r.off_straight_chains) : Json()},
          {"edges", r.feature_edges_off_chains}};
}

// The same for the summary.
std::string coverage_text(const qmp::Feature_coverage& c, double rho) {
  std::ostringstream out;
  if (c.feature_edges > 0)
    out << "feature coverage " << c.covered;
  else
    out << "no feature edge to cover (none sharper than rho = " << rho << ")";
  return out.str();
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
    const qmp::Indexed_path& p = r.paths[i];
    paths.push_back({{"vertices", p.vertices},
                     {"kind", qmp::to_string(p.kind)},
                     {"seed", p.seed()},
                     {"end", qmp::to_string(p.end)},
                     {"cost", r.path_costs[i]}});
  }
  report["paths"] = std::move(paths);
  qmp_common::put_statistics(report, s, false);  // the paths are listed above
  report["cost"] = r.cost;
  // without any feature edge there is nothing to cover: no share (null) rather than 1 of 0
  report["feature_coverage"] = {{"weight", coverage_json(r.coverage)},
                                {"feature_edges", r.coverage.feature_edges},
                                {"covered_edges", r.coverage.covered_edges},
                                {"edges", r.feature_edges},
                                {"off_straight_chains", off_straight_chains_json(r)}};
  Json stages = Json::array();
  for (const Stage_result& st : r.stages) {
    Json stage = {{"name", st.name},
                  {"cost", st.cost},
                  {"patches", st.patches},
                  {"t_junctions", st.t_junctions},
                  {"feature_coverage", coverage_json(st.coverage)},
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
    if (options.counts_edges()) {
      report["parameters"]["tau"] = options.tau;
    } else {
      report["parameters"]["feature_length"] = options.feature_length;
      if (options.tagging) report["parameters"]["tagging_distance"] = options.tagging_distance;
    }
    report["parameters"]["tagging"] = options.tagging;
    report["parameters"]["remove_flat"] = options.remove_flat;
#ifdef QMP_WITH_BSPLINE
    if (r.tolerance) report["tolerance"] = tolerance_json(*r.tolerance);
#endif
    Json curves = Json::array();
    for (const auto& c : r.feature_curves)
      curves.push_back({{"vertices", c.vertices}, {"type", qmp::to_string(c.type)}});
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

void print_summary(const std::string& input, const Partition_options& options, const Partition_outcome& r) {
  const qmp::Partition_statistics& s = r.statistics;
  std::cout << input << ": " << num_vertices(r.mesh) << " vertices, " << num_faces(r.mesh) << " quads, "
            << s.extraordinary_vertices << " extraordinary vertices, " << r.border_edges << " border edges\n"
            << "method " << options.method << ": " << s.patches << " patches, " << s.t_junctions << " T-junctions, "
            << s.plus_junctions << " + junctions, " << s.paths << " paths (" << s.cut_paths << " cuts), "
            << s.traced_edges << " traced edges\n";
  for (const Stage_result& st : r.stages)
    std::cout << "  stage " << st.name << ": G_W = " << st.cost << ", " << st.patches << " patches, " << st.t_junctions
              << " T-junctions, " << coverage_text(st.coverage, options.rho) << ", " << st.ms << " ms\n";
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
#ifdef QMP_WITH_BSPLINE
  if (r.tolerance) std::cout << "  " << tolerance_summary(*r.tolerance);
#endif
  std::cout << "every patch is a grid disk (checked)\n";
}

int run_partition(const std::vector<std::string>& args) {
  std::string input, output, report_file, html_file, layout_file;
  Partition_options options;
  bool quiet = false;
  std::set<std::string> given;  // the options other than the partition options, once each
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw Usage_error("option " + a + " needs a value");
      return args[++i];
    };
    if (parse_partition_option(args, i, options)) continue;
    if ((a == "-o" || a.rfind("--", 0) == 0) && !given.insert(a == "-o" ? "--output" : a).second)
      throw Usage_error("option " + a + " is given twice");
    if (a == "-o" || a == "--output") {
      output = value();
      if (output == "-")
        throw Usage_error("-o - : the mesh cannot go to standard output; name a .ply, .off, .obj or .vtu file");
    } else if (a == "--report") {
      report_file = value();
    } else if (a == "--html") {
      html_file = value();
    } else if (a == "--layout") {
      layout_file = value();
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
  if (quiet && report_file == "-")
    throw Usage_error("option --quiet does nothing with --report -, which prints the report instead of the summary");
  options.check();
  const Mesh_format format = output.empty() ? Mesh_format::ply : mesh_format(output);
  check_outputs(input, {output, report_file, html_file, layout_file});

  Partition_outcome r = compute_partition(input, options);
  std::cerr << zigzag_warning(input, r);

  // Everything is computed: write each output to its temporary file, then rename them all.
  std::vector<Staged_file> staged;
  // the coarse layout (qmp/partition_layout.h, qmp/IO/write_layout.h): its OBJ, and in the report
  qmp::Partition_layout<Mesh> layout;
  if (!report_file.empty() || !layout_file.empty())
    layout = qmp::compute_partition_layout(
        r.mesh, boost::make_function_property_map<Mesh::Face_index>(
                    [&r](Mesh::Face_index f) { return r.face_patch[static_cast<std::size_t>(f)]; }));
  if (!layout_file.empty()) {
    staged.emplace_back(layout_file);
    std::ofstream out(staged.back().temporary());
    if (!qmp::IO::write_layout_OBJ(out, r.mesh, layout) || !out) throw Output_error("cannot write " + layout_file);
  }
  std::string report_text;
  if (!report_file.empty()) {
    Json report = report_json(input, options, r);
    Json patches = Json::array();  // per patch its grid and corners
    for (const qmp::Layout_patch& p : layout.patches)
      patches.push_back({{"id", p.patch}, {"grid", {p.cols, p.rows}}, {"corners", p.corners}, {"polygon", p.polygon}});
    report["layout"] = {{"patches", std::move(patches)}, {"chains", layout.chains.size()}};
    report_text = report.dump(1) + "\n";
  }
  if (!report_file.empty() && report_file != "-") {
    staged.emplace_back(report_file);
    std::ofstream out(staged.back().temporary());
    out << report_text;
    out.flush();
    if (!out) throw Output_error("cannot write " + report_file);
  }
  if (!html_file.empty()) {  // the HTML viewer (html_view.h)
    staged.emplace_back(html_file);
    std::ofstream out(staged.back().temporary(), std::ios::binary);
    write_partition_html(out, r.mesh, report_json(input, options, r));
    if (!out) throw Output_error("cannot write " + html_file);
  }
  if (!output.empty()) {
    staged.emplace_back(output);
    write_patch_mesh(staged.back().temporary(), output, format, r.mesh, r.face_patch);
  }
  for (Staged_file& f : staged) f.commit();
  if (report_file == "-") {
    std::cout << report_text << std::flush;
    if (!std::cout) throw Output_error("cannot write the report to standard output");
  } else if (!quiet) {
    print_summary(input, options, r);
  }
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
  if (!qmp::make_example(name, mesh))
    throw Usage_error("unknown example '" + name + "' (available: bracket, torus, cylinder)");
  check_outputs("", {output});
  Staged_file file(output);
  {
    std::ofstream out(file.temporary());
    if (!CGAL::IO::write_OFF(out, mesh, CGAL::parameters::stream_precision(17)) || !out)
      throw Output_error("cannot write " + output);
  }
  file.commit();
  std::cout << "wrote " << output << ": " << num_vertices(mesh) << " vertices, " << num_faces(mesh) << " quads\n";
  return 0;
}

// A run allocates and frees arrays of the mesh's size stage after stage. glibc maps each block
// above its mmap threshold (128 KiB, raised as such blocks are freed, to 32 MiB at most) afresh and
// unmaps it on free, so each stage pays the kernel again for the pages the last one gave back: on
// a million quads, a sixth of the wall time on our virtualised test machine. The tool keeps its
// memory instead: every block comes from the heap, freed ones are reused and none is given back
// before exit (the peak grew by about 1 % at 1.5M quads).
void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory_for_reuse();
  remove_temporaries_on_signals();
  std::vector<std::string> args = split_option_values(std::vector<std::string>(argv + 1, argv + argc));
  std::string command;  // for the hint after a usage error
  try {
    if (args.empty()) {
      std::cerr << commands_usage;
      return exit_usage_error;
    }
    if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      const std::string topic = args.size() > 1 && args[0] == "help" ? args[1] : "";
      if (!topic.empty() && !is_command(topic)) throw Usage_error("unknown command '" + topic + "'");
      print_help(std::cout, topic);
      return 0;
    }
    if (args[0] == "--version") {
      std::cout << "qmp " << QMP_VERSION << "\n";
      return 0;
    }
    if (!is_command(args[0])) throw Usage_error("unknown command '" + args[0] + "'");
    command = args[0];
    args.erase(args.begin());
    for (const std::string& a : args)
      if (a == "--help" || a == "-h") {
        print_help(std::cout, command);
        return 0;
      }
    if (command == "partition") return run_partition(args);
    if (command == "example") return run_example(args);
    if (command == "view") return run_view(args);
#ifdef QMP_WITH_BSPLINE
    if (command == "fit") return run_fit(args);
#endif
    throw std::logic_error("the command " + command + " has no runner");
  } catch (const Usage_error& e) {
    std::cerr << "qmp: " << e.what() << "\n("
              << (command.empty() ? "qmp --help shows the commands" : "qmp " + command + " --help shows its options")
              << ")\n";
    return exit_usage_error;
  } catch (const qmp::Invalid_mesh_error& e) {
    std::cerr << "qmp: error: " << e.what() << "\n";
    return exit_input_error;
  } catch (const Invalid_report_error& e) {  // qmp view: a report that does not fit its mesh
    std::cerr << "qmp: error: " << e.what() << "\n";
    return exit_input_error;
  } catch (const Output_error& e) {
    std::cerr << "qmp: error: " << e.what() << "\n";
    return exit_output_error;
  } catch (const qmp::Partition_failure& e) {
    std::cerr << "qmp: error: no valid partition: " << e.what() << "\n";
    return exit_algorithm_error;
  } catch (const std::bad_alloc&) {
    std::cerr << "qmp: error: out of memory\n";
    return exit_out_of_memory;
  } catch (const CGAL::Failure_exception& e) {  // a CGAL precondition, assertion or postcondition
    std::cerr << "qmp: internal error (please report it): " << one_line(e.what()) << "\n";
    return exit_internal_error;
  } catch (const std::invalid_argument& e) {
    // every command-line value is checked against the library's ranges before the computation, so
    // this is a value the library computed and then rejected
    std::cerr << "qmp: error: the computation failed: " << e.what() << "\n";
    return exit_algorithm_error;
  } catch (const std::logic_error& e) {
    std::cerr << "qmp: internal error (please report it): " << e.what() << "\n";
    return exit_internal_error;
  } catch (const std::runtime_error& e) {  // a singular fitting system and the like
    std::cerr << "qmp: error: the computation failed: " << e.what() << "\n";
    return exit_algorithm_error;
  } catch (const std::exception& e) {
    std::cerr << "qmp: internal error (please report it): " << e.what() << "\n";
    return exit_internal_error;
  } catch (...) {
    std::cerr << "qmp: internal error (please report it): an unknown exception\n";
    return exit_internal_error;
  }
}
