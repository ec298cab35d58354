// `qmp fit`: partition, fit one uniform bicubic B-spline surface per patch (paper, section 5),
// measure the deviation from the input mesh, write the report, the surfaces, a colour map and
// STEP/IGES files. Every output goes through a Staged_file and is committed only once all of them
// have been written.
#include "fit_command.h"

#include "cli_common.h"
#include "cli_tolerance.h"
#include "html_view.h"  // --html (the HTML viewer hook)

#include <qmp/bspline/deviation.h>
#include <qmp/bspline/face_creases.h>
#include <qmp/bspline/fit_patches.h>
#include <qmp/bspline/fit_watertight.h>
#include <qmp/inverted_quads.h>
#include <qmp/patch_grids.h>
#include <boost/math/constants/constants.hpp>
#ifdef QMP_WITH_OCCT
#include <qmp/bspline/step_export.h>
#endif

#include <tbb/global_control.h>
#include <boost/property_map/function_property_map.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <type_traits>

namespace qmp_cli {

const char* const fit_usage =
    R"(
qmp fit INPUT [partition options] [--samples-per-quad K] [--report FIT.json] [--surfaces S.json]
        [--sampled S.ply] [--step OUT.step] [--iges OUT.igs] [--html FIT.html]
        [--surface watertight|uniform] [--feature-angle A] [--threads N] [--exact-deviation]
        [--quiet]
  Partitions INPUT as `qmp partition` does and fits one bicubic B-spline surface through the
  grid of every patch. Watertight (the default): one cubic curve per boundary chain between
  junctions, shared exactly by the surfaces on both sides (T-junctions included), tangent planes
  shared at the vertices of smooth boundaries, feature curves left sharp. Uniform: the paper's
  surfaces (section 5), each fitted alone, meeting only at grid points. Samples each surface K x K
  times per quad and measures the distance to INPUT, and samples every boundary to measure the
  gaps and normal jumps across it. Prints both; writes only the files asked for (doc/bspline.md):
    --surface KIND       watertight (default) or uniform
    --feature-angle A    watertight: a boundary chain is a feature curve, left sharp, where the
                         dihedral angle exceeds A on most of its edges, A in (0, pi), radians
                         or with the unit deg or rad (default 0.4)
    --samples-per-quad K  samples per quad along u and along v for the deviation (default 8)
    --threads N          threads for the deviation and the STEP export (default: all cores);
                         the results are the same whatever N
    --exact-deviation    search every sample's closest point over the whole mesh instead of from
                         the quad it lies over (slower; equal up to rounding)
    --report FILE        JSON (doc/bspline.md; `-`: to standard output, instead of the
                         summary): the partition's counts; the fitting; the
                         deviation (max, rms, absolute and relative to the bounding-box
                         diagonal) overall and per patch; the continuity across boundaries
                         (gaps, normal jumps on smooth and feature chains); with --step or
                         --iges, the CAD summary of each file (solids, shells, faces, edges,
                         validity, free edges); timings
    --surfaces FILE      JSON: degree, knot vectors and control net of every surface
    --sampled FILE       PLY: the sampled surfaces, coloured by deviation (blue 0 .. red max),
                         per-vertex property `deviation`, per-face property `patch`
    --step FILE          a STEP (AP214) file: watertight, one B-rep (a closed shell and solid per
                         closed component, an open shell per open one, edges shared); uniform,
                         one separate face per surface)"
#ifndef QMP_WITH_OCCT
    R"( (not in this build:
                         it was built without OpenCASCADE))"
#endif
    R"(
    --iges FILE          the same in an IGES file (watertight: IGES 5.3 B-rep entities)
    --html FILE          a self-contained HTML page: the sampled surfaces coloured by deviation,
                         switchable with the partitioned mesh (doc/viewer.md)
    --quiet              no summary on standard output
)";

namespace {

using Json = nlohmann::ordered_json;
using qmp::bspline::Patch_surface;

struct Fit_options {
  std::string input, report, surfaces, sampled, step, iges;
  std::string html;  // --html (the HTML viewer hook)
  int samples_per_quad = qmp::bspline::defaults::samples_per_quad;
  bool watertight = true;
  double feature_angle = qmp::bspline::defaults::feature_angle;
  bool quiet = false;
  int threads = 0;  // 0: oneTBB's default, all cores
  bool exact_deviation = false;
};

Fit_options parse(const std::vector<std::string>& args, Partition_options& partition) {
  Fit_options o;
  std::set<std::string> given;  // the fit options, once each
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw Usage_error("option " + a + " needs a value");
      return args[++i];
    };
    if (parse_partition_option(args, i, partition)) continue;
    if (a.rfind("--", 0) == 0 && !given.insert(a).second) throw Usage_error("option " + a + " is given twice");
    if (a == "--report") {
      o.report = value();
    } else if (a == "--surfaces") {
      o.surfaces = value();
    } else if (a == "--sampled") {
      o.sampled = value();
    } else if (a == "--step") {
      o.step = value();
    } else if (a == "--iges") {
      o.iges = value();
    } else if (a == "--surface") {
      const std::string& kind = value();
      if (kind != "watertight" && kind != "uniform")
        throw Usage_error("--surface must be watertight or uniform, not " + kind);
      o.watertight = kind == "watertight";
    } else if (a == "--feature-angle") {
      const std::string& text = value();
      o.feature_angle = parse_angle(a, text, 0, boost::math::constants::pi<double>());
      if (!(o.feature_angle > 0 && o.feature_angle < boost::math::constants::pi<double>()))
        throw Usage_error("option --feature-angle needs an angle strictly between 0 and pi (180deg), not '" + text +
                          "'");
    } else if (a == "--samples-per-quad") {
      o.samples_per_quad = static_cast<int>(parse_integer(a, value(), 1, 1000));
    } else if (a == "--threads") {
      o.threads = static_cast<int>(parse_integer(a, value(), 1, 4096));
    } else if (a == "--exact-deviation") {
      o.exact_deviation = true;
    } else if (a == "--html") {  // the HTML viewer hook
      o.html = value();
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      throw Usage_error("unknown option " + a);
    } else if (o.input.empty()) {
      o.input = a;
    } else {
      throw Usage_error("more than one input file: " + o.input + " and " + a);
    }
  }
  if (o.input.empty()) throw Usage_error("qmp fit needs an input file");
  if (partition.tolerance && !o.watertight)
    throw Usage_error("option --tolerance bounds the deviation of the watertight surfaces, not of --surface uniform");
  if (std::find(partition.given.begin(), partition.given.end(), "--stages") != partition.given.end() && o.html.empty())
    throw Usage_error("option --stages adds the stages before the method to the page, and needs --html here");
#ifndef QMP_WITH_OCCT
  if (!o.step.empty() || !o.iges.empty())
    throw Usage_error("--step and --iges need OpenCASCADE, and this qmp was built without it");
#endif
  // Two outputs on one file, or an output on the input, would silently lose a file (files are
  // compared, not names; read-only files and missing folders are refused before computing).
  if (o.quiet && o.report == "-")
    throw Usage_error("option --quiet does nothing with --report -, which prints the report instead of the summary");
  check_outputs(o.input, {o.report, o.surfaces, o.sampled, o.step, o.iges, o.html});
  return o;
}

Json point_json(const qmp::bspline::Point_3& p) { return Json::array({p.x(), p.y(), p.z()}); }

Json continuity_json(const qmp::bspline::Continuity_report& c) {
  return {{"samples_per_edge", c.samples_per_edge},
          {"samples", c.samples},
          {"chains", {{"smooth", c.smooth_chains}, {"feature", c.feature_chains}, {"border", c.border_chains}}},
          {"max_gap", c.max_gap},
          {"max_gap_relative", c.max_gap_relative},
          {"max_curve_gap", c.max_curve_gap},
          {"worst_smooth", {{"chain", c.worst_smooth_chain}, {"parameter", c.worst_smooth_parameter}}},
          {"smooth",
           {{"max_normal_jump_degrees", c.max_normal_jump_smooth},
            {"max_normal_jump_away_from_feature_corners_degrees", c.max_normal_jump_smooth_interior},
            {"max_normal_jump_at_vertices_degrees", c.max_normal_jump_smooth_at_vertices},
            {"p99_normal_jump_degrees", c.p99_normal_jump_smooth},
            {"share_under_0.1_degree", c.share_smooth_under_tenth_degree},
            {"mean_normal_jump_degrees", c.mean_normal_jump_smooth}}},
          {"feature",
           {{"max_normal_jump_degrees", c.max_normal_jump_feature},
            {"mean_normal_jump_degrees", c.mean_normal_jump_feature}}}};
}

Json face_creases_json(const qmp::bspline::Face_crease_report& f) {
  return {{"lines", f.lines},
          {"lines_over_0.5_degree", f.lines_over_half_degree},
          {"lines_over_1_degree", f.lines_over_one_degree},
          {"max_normal_jump_degrees", f.max_normal_jump},
          {"worst_patch", f.worst_patch}};
}

#ifdef QMP_WITH_OCCT
Json joins_json(const qmp::bspline::Step_joins_report& s) {
  return {{"faces", s.faces},
          {"shared_edges", s.shared_edges},
          {"smooth_joins", s.smooth_joins},
          {"feature_joins", s.feature_joins},
          {"smooth_joins_over_1_degree", s.smooth_joins_over_one_degree},
          {"smooth_joins_over_20_degrees", s.smooth_joins_over_twenty_degrees},
          {"max_degrees", s.max},
          {"p90_degrees", s.p90},
          {"p99_degrees", s.p99},
          {"mean_degrees", s.mean},
          {"share_under_0.1_degree", s.share_under_tenth_degree},
          {"crease_lines", s.crease_lines},
          {"crease_lines_over_1_degree", s.crease_lines_over_one_degree},
          {"max_crease_degrees", s.max_crease}};
}

Json brep_json(const qmp::bspline::Brep_summary& b, double ms) {
  return {{"solids", b.solids},
          {"shells", b.shells},
          {"faces", b.faces},
          {"edges", b.edges},
          {"vertices", b.vertices},
          {"valid", b.valid},
          {"free_edges", b.free_edges},
          {"border_chains", b.border_chains},
          {"ms", ms}};
}
#endif

Json report_json(const Fit_options& o, const Partition_options& partition, const Partition_outcome& r,
                 const qmp::bspline::Deviation_report& d, const qmp::bspline::Continuity_report& c,
                 const std::vector<std::pair<std::string, double>>& timings, const Json& cad) {
  Json j;
  j["mesh"] = {{"file", o.input},
               {"vertices", num_vertices(r.mesh)},
               {"faces", num_faces(r.mesh)},
               {"bbox_diagonal", d.bbox_diagonal}};
  j["method"] = partition.method;
  j["partition"] = {{"patches", r.statistics.patches},
                    {"t_junctions", r.statistics.t_junctions},
                    {"cut_paths", r.statistics.cut_paths}};
  if (o.watertight)
    j["fitting"] = {{"surface", "watertight: clamped bicubic B-splines sharing one cubic curve per boundary chain"},
                    {"feature_angle", o.feature_angle},
                    {"samples_per_quad", d.samples_per_quad},
                    {"samples", d.samples}};
  else
    j["fitting"] = {{"surface", "uniform bicubic B-spline, interpolating the patch grid"},
                    {"end_condition", "free end (C_0 = C_1, C_{m+2} = C_{m+1})"},
                    {"samples_per_quad", d.samples_per_quad},
                    {"samples", d.samples}};
  j["deviation"] = {{"max", d.max}, {"rms", d.rms}, {"max_relative", d.max_relative}, {"rms_relative", d.rms_relative}};
  j["continuity"] = continuity_json(c);
  if (!cad.empty()) j["cad"] = cad;
  if (r.tolerance) j["tolerance"] = tolerance_json(*r.tolerance);
  Json patches = Json::array();
  for (const qmp::bspline::Patch_deviation& p : d.patches)
    patches.push_back({{"id", p.patch},
                       {"rows", p.rows},
                       {"cols", p.cols},
                       {"max", p.max},
                       {"rms", p.rms},
                       {"max_relative", d.bbox_diagonal > 0 ? p.max / d.bbox_diagonal : 0.0},
                       {"rms_relative", d.bbox_diagonal > 0 ? p.rms / d.bbox_diagonal : 0.0},
                       {"samples", p.samples}});
  j["patches"] = std::move(patches);
  Json t = Json::object();
  for (const auto& s : timings) t[s.first] = s.second;
  j["timings_ms"] = std::move(t);
  return j;
}

Json surfaces_json(const Fit_options& o, const std::vector<Patch_surface>& surfaces,
                   const std::vector<qmp::Patch_grid<Mesh>>& grids) {
  Json j;
  j["format"] = "qmp-bspline-surfaces";
  j["version"] = 1;
  j["mesh"] = o.input;
  Json all = Json::array();
  for (std::size_t k = 0; k < surfaces.size(); ++k) {
    const qmp::bspline::Uniform_bicubic_surface& s = surfaces[k].surface;
    const qmp::Patch_grid<Mesh>& g = grids[k];
    const int m = s.spans_u(), n = s.spans_v();
    Json control = Json::array();
    for (const qmp::bspline::Point_3& p : s.control_points()) control.push_back(point_json(p));
    Json corners = Json::array();
    for (auto v : {g.vertex(0, 0), g.vertex(m, 0), g.vertex(m, n), g.vertex(0, n)})
      corners.push_back(static_cast<std::size_t>(v));
    all.push_back({{"patch", surfaces[k].patch},
                   {"rows", n},
                   {"cols", m},
                   {"degree_u", qmp::bspline::Uniform_bicubic_surface::degree},
                   {"degree_v", qmp::bspline::Uniform_bicubic_surface::degree},
                   {"rational", false},
                   {"periodic", false},
                   {"clamped", false},
                   {"knots_u", s.knots_u()},
                   {"knots_v", s.knots_v()},
                   {"domain_u", {0, m}},
                   {"domain_v", {0, n}},
                   {"control_points_u", s.number_of_control_points_u()},
                   {"control_points_v", s.number_of_control_points_v()},
                   {"control_points", std::move(control)},
                   {"corner_vertices", std::move(corners)}});
  }
  j["surfaces"] = std::move(all);
  return j;
}

Json watertight_json(const Fit_options& o, const qmp::bspline::Watertight_model& model) {
  Json j;
  j["format"] = "qmp-bspline-watertight";
  j["version"] = 1;
  j["mesh"] = o.input;
  Json chains = Json::array();
  for (const qmp::bspline::Model_chain& c : model.chains) {
    Json poles = Json::array();
    for (const qmp::bspline::Point_3& p : c.curve.poles()) poles.push_back(point_json(p));
    chains.push_back({{"vertices", c.vertices},
                      {"left_patch", c.left_patch},
                      {"right_patch", c.right_patch},
                      {"feature", c.feature},
                      {"degree", 3},
                      {"knots", c.curve.knots()},
                      {"control_points", std::move(poles)}});
  }
  Json all = Json::array();
  for (const qmp::bspline::Model_patch& p : model.patches) {
    Json control = Json::array();
    for (const qmp::bspline::Point_3& q : p.surface.poles()) control.push_back(point_json(q));
    Json sides = Json::array();
    for (const auto& side : p.sides) {
      Json pieces = Json::array();
      for (const qmp::bspline::Model_side_piece& piece : side)
        pieces.push_back({{"chain", piece.chain}, {"reversed", piece.reversed}, {"first", piece.first}});
      sides.push_back(std::move(pieces));
    }
    all.push_back({{"patch", p.patch},
                   {"rows", p.surface.spans_v()},
                   {"cols", p.surface.spans_u()},
                   {"degree_u", 3},
                   {"degree_v", 3},
                   {"rational", false},
                   {"clamped", true},
                   {"knots_u", p.surface.knots_u()},
                   {"knots_v", p.surface.knots_v()},
                   {"control_points_u", p.surface.poles_u()},
                   {"control_points_v", p.surface.poles_v()},
                   {"control_points", std::move(control)},
                   {"corner_vertices", p.corners},
                   {"sides", std::move(sides)}});
  }
  j["chains"] = std::move(chains);
  j["surfaces"] = std::move(all);
  return j;
}

// Blue (0) -> cyan -> green -> yellow -> red (max).
void deviation_colour(double t, int rgb[3]) {
  t = std::min(std::max(t, 0.0), 1.0) * 4;
  const int band = std::min(static_cast<int>(t), 3);
  const double f = t - band;
  double r = 0, g = 0, b = 0;
  switch (band) {
    case 0:
      r = 0, g = f, b = 1;
      break;
    case 1:
      r = 0, g = 1, b = 1 - f;
      break;
    case 2:
      r = f, g = 1, b = 0;
      break;
    default:
      r = 1, g = 1 - f, b = 0;
      break;
  }
  rgb[0] = static_cast<int>(std::lround(255 * r));
  rgb[1] = static_cast<int>(std::lround(255 * g));
  rgb[2] = static_cast<int>(std::lround(255 * b));
}

// Binary PLY: the colour map of a large mesh has millions of samples.
template <typename T>
void put(std::ostream& out, T value) {
  static_assert(std::is_arithmetic<T>::value, "PLY scalars only");
  // PLY's binary_little_endian; qmp targets little-endian hosts (x86-64, AArch64).
  out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

void write_sampled_ply(std::ostream& out, const qmp::bspline::Deviation_report& d) {
  std::size_t vertices = 0, faces = 0;
  for (const qmp::bspline::Surface_samples& s : d.surface_samples) {
    vertices += s.points.size();
    faces += static_cast<std::size_t>(s.columns - 1) * (s.rows - 1);
  }
  std::ostringstream max;
  max.precision(17);
  max << d.max;
  out << "ply\nformat binary_little_endian 1.0\n"
      << "comment qmp fit: sampled B-spline surfaces, " << d.samples_per_quad << " x " << d.samples_per_quad
      << " samples per quad\n"
      << "comment colour: blue = 0, red = max deviation = " << max.str() << "\n"
      << "element vertex " << vertices << "\nproperty double x\nproperty double y\nproperty double z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty double deviation\n"
      << "element face " << faces << "\nproperty list uchar int vertex_indices\nproperty int patch\nend_header\n";
  int rgb[3];
  for (const qmp::bspline::Surface_samples& s : d.surface_samples)
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      deviation_colour(d.max > 0 ? s.distances[i] / d.max : 0.0, rgb);
      for (int k = 0; k < 3; ++k) put<double>(out, s.points[i][k]);
      for (int k = 0; k < 3; ++k) put<unsigned char>(out, static_cast<unsigned char>(rgb[k]));
      put<double>(out, s.distances[i]);
    }
  std::size_t base = 0;
  for (const qmp::bspline::Surface_samples& s : d.surface_samples) {
    for (int t = 0; t + 1 < s.rows; ++t)
      for (int r = 0; r + 1 < s.columns; ++r) {
        const std::size_t a = base + static_cast<std::size_t>(t) * s.columns + r;
        put<unsigned char>(out, 4);
        for (std::size_t v : {a, a + 1, a + 1 + s.columns, a + s.columns})
          put<std::int32_t>(out, static_cast<std::int32_t>(v));
        put<std::int32_t>(out, static_cast<std::int32_t>(s.patch));
      }
    base += s.points.size();
  }
}

template <typename Write>
void stage(std::vector<Staged_file>& staged, const std::string& target, Write write) {
  if (target.empty()) return;
  staged.emplace_back(target);
  const std::string& temporary = staged.back().temporary();
  try {
    write(temporary);
  } catch (const std::runtime_error& e) {
    // Name the file the user asked for, not the temporary.
    std::string message = e.what();
    for (std::size_t at; (at = message.find(temporary)) != std::string::npos;)
      message.replace(at, temporary.size(), target);
    throw Output_error(message);
  }
}

}  // namespace

int run_fit(const std::vector<std::string>& args) {
  Partition_options partition;
  const Fit_options o = parse(args, partition);
  std::optional<tbb::global_control> threads;
  if (o.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, o.threads);

  partition.fit_samples_per_quad = o.samples_per_quad;  // what the tolerance layout checks is what is exported
  partition.fit_feature_angle = o.feature_angle;
  partition.fit_exact_deviation = o.exact_deviation;
  Partition_outcome r = compute_partition(o.input, partition);
  std::cerr << zigzag_warning(o.input, r);
  std::vector<std::pair<std::string, double>> timings = r.timings_ms;
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&](const char* what) {
    timings.emplace_back(what, ms_since(clock));
    clock = std::chrono::steady_clock::now();
  };
  const auto face_patch = boost::make_function_property_map<Mesh::Face_index>(
      [&r](Mesh::Face_index f) { return r.face_patch[static_cast<std::size_t>(f)]; });
  // Inverted quads are valid input, but the user must know of them: a warning, and the report.
  Json inverted = Json::array();
  for (Mesh::Face_index f : qmp::find_inverted_quads(r.mesh)) inverted.push_back(static_cast<std::size_t>(f));
  if (!inverted.empty()) {
    std::cerr << "qmp: warning: " << o.input << " has " << inverted.size()
              << " inverted quads (normal against all their neighbours'), faces";
    for (std::size_t i = 0; i < inverted.size() && i < 20; ++i) std::cerr << " " << inverted[i].get<std::size_t>();
    std::cerr << (inverted.size() > 20 ? " ..." : "") << " (0-based, in the file's order)\n";
  }
  namespace bp = qmp::bspline::parameters;
  std::vector<Patch_surface> surfaces;   // uniform
  qmp::bspline::Watertight_model model;  // watertight; the topology only for uniform
  if (r.tolerance) {                     // the tolerance layout fitted and measured its result, as below
    model = std::move(r.tolerance->layout.model);
  } else if (o.watertight) {
    model = qmp::bspline::fit_watertight(r.mesh, face_patch, bp::feature_angle(o.feature_angle));
  } else {
    surfaces = qmp::bspline::fit_patches(r.mesh, face_patch);
    model = qmp::bspline::model_topology(r.mesh, face_patch, bp::feature_angle(o.feature_angle));
  }
  lap("fit");
  const auto deviation_np = bp::samples_per_quad(
      o.samples_per_quad, bp::keep_samples(!o.sampled.empty() || !o.html.empty(),
                                           bp::exact_deviation(o.exact_deviation).face_patch_map(face_patch)));
  const bool keep_samples = !o.sampled.empty() || !o.html.empty();
  const qmp::bspline::Deviation_report d = r.tolerance && !keep_samples ? std::move(r.tolerance->layout.deviation)
                                           : o.watertight
                                               ? qmp::bspline::measure_deviation(r.mesh, model.patches, deviation_np)
                                               : qmp::bspline::measure_deviation(r.mesh, surfaces, deviation_np);
  lap("deviation");
  const qmp::bspline::Continuity_report c =
      r.tolerance    ? std::move(r.tolerance->layout.joins)  // measured by its joins check, on this model
      : o.watertight ? qmp::bspline::measure_continuity(model, d.bbox_diagonal)
                     : qmp::bspline::measure_continuity(
                           model,
                           [&surfaces](std::size_t p) -> const qmp::bspline::Uniform_bicubic_surface& {
                             return surfaces[p].surface;
                           },
                           d.bbox_diagonal);
  lap("continuity");
  const std::size_t patch_count = o.watertight ? model.patches.size() : surfaces.size();

  // the summary, printed once the outputs are in place
  std::ostringstream summary;
  if (!o.quiet) {
    if (r.tolerance) summary << tolerance_summary(*r.tolerance);
    summary << o.input << ": " << num_vertices(r.mesh) << " vertices, " << num_faces(r.mesh) << " quads; method "
            << partition.method << ": " << patch_count << " patches, one bicubic B-spline surface each ("
            << (o.watertight ? "watertight" : "uniform, each fitted alone") << ")\n"
            << "deviation from the mesh (" << d.samples << " samples, " << d.samples_per_quad << " x "
            << d.samples_per_quad << " per quad): max " << d.max << " (" << d.max_relative
            << " of the bounding-box diagonal), rms " << d.rms << " (" << d.rms_relative << ")\n"
            << "across boundaries (" << c.smooth_chains << " smooth, " << c.feature_chains << " feature, "
            << c.border_chains << " border chains): max gap " << c.max_gap << " (" << c.max_gap_relative
            << "), max normal jump on smooth ones " << c.max_normal_jump_smooth << " deg (away from feature corners "
            << c.max_normal_jump_smooth_interior << ", at vertices " << c.max_normal_jump_smooth_at_vertices << ", p99 "
            << c.p99_normal_jump_smooth << ", " << 100 * c.share_smooth_under_tenth_degree
            << " % of samples under 0.1, mean " << c.mean_normal_jump_smooth << "), on feature curves "
            << c.max_normal_jump_feature << " (mean " << c.mean_normal_jump_feature << ")\n";
  }

  std::vector<Staged_file> staged;
  auto json_file = [](const std::string& target, const Json& j) {
    return [&target, &j](const std::string& path) {
      std::ofstream out(path);
      out << j.dump(1) << "\n";
      if (!out) throw std::runtime_error("cannot write " + target);
    };
  };
  Json surfaces_j;
  if (!o.surfaces.empty()) {
    surfaces_j = o.watertight ? watertight_json(o, model)
                              : surfaces_json(o, surfaces, qmp::extract_patch_grids(r.mesh, face_patch));
    stage(staged, o.surfaces, json_file(o.surfaces, surfaces_j));
  }
  stage(staged, o.sampled, [&](const std::string& path) {
    std::ofstream out(path, std::ios::binary);
    write_sampled_ply(out, d);
    if (!out) throw std::runtime_error("cannot write " + o.sampled);
  });
  // the HTML viewer hook (html_view.h)
  stage(staged, o.html, [&](const std::string& path) {
    std::ofstream out(path, std::ios::binary);
    write_fit_html(out, o.input, partition.method, r, d);
    if (!out) throw std::runtime_error("cannot write " + o.html);
  });
  Json cad = Json::object();
#ifdef QMP_WITH_OCCT
  const std::string model_name = std::filesystem::path(o.input).stem().string();  // STEP product and face names
  auto cad_file = [&](const std::string& target, const char* key, auto write_model, auto write_surfaces) {
    stage(staged, target, [&](const std::string& path) {
      const auto start = std::chrono::steady_clock::now();
      if (o.watertight) {
        const qmp::bspline::Brep_summary b = write_model(path);
        cad[key] = brep_json(b, ms_since(start));
        // Reading the file back costs more than writing it (~25 s at 1M quads): only for the report.
        if (std::string(key) == "step" && !o.report.empty())
          cad[key]["joins_read_back"] = joins_json(qmp::bspline::measure_STEP_joins(path));
        if (!o.quiet)
          summary << target << ": " << b.solids << " solids, " << b.shells << " shells, " << b.faces << " faces, "
                  << b.edges << " edges, valid: " << (b.valid ? "yes" : "no") << ", free edges: " << b.free_edges
                  << " (mesh border: " << b.border_chains << " chains)\n";
      } else {
        write_surfaces(path);
        cad[key] = {{"faces", surfaces.size()}, {"shells", 0}, {"ms", ms_since(start)}};
        if (!o.quiet)
          summary << target << ": " << surfaces.size()
                  << " faces, one per patch (uniform: separate faces, no shell, no shared edge)\n";
      }
    });
  };
  cad_file(
      o.step, "step", [&](const std::string& p) { return qmp::bspline::write_STEP(p, model, model_name); },
      [&](const std::string& p) { qmp::bspline::write_STEP(p, surfaces, model_name); });
  cad_file(
      o.iges, "iges", [&](const std::string& p) { return qmp::bspline::write_IGES(p, model); },
      [&](const std::string& p) { qmp::bspline::write_IGES(p, surfaces); });
#endif
  std::string report_text;  // with --report -: printed instead of the summary
  if (!o.report.empty()) {
    Json j = report_json(o, partition, r, d, c, timings, cad);
    if (o.watertight)
      j["continuity"]["face_creases"] = face_creases_json(qmp::bspline::measure_face_creases(model.patches));
    j["inverted_quads"] = {{"count", inverted.size()}, {"faces", inverted}};
    if (o.report == "-")
      report_text = j.dump(1) + "\n";
    else
      stage(staged, o.report, json_file(o.report, j));
  }
  for (Staged_file& f : staged) f.commit();
  std::cout << (o.report == "-" ? report_text : summary.str()) << std::flush;
  if (!std::cout) throw Output_error("cannot write to standard output");
  return 0;
}

}  // namespace qmp_cli
