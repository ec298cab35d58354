// `qmp fit`: partition, fit one uniform bicubic B-spline surface per patch (paper, section 5),
// measure the deviation from the input mesh, write the report, the surfaces, a colour map and
// STEP/IGES files. Every output goes through a Staged_file and is committed only once all of them
// have been written.
#include "fit_command.h"

#include "cli_common.h"

#include <qmp/bspline/deviation.h>
#include <qmp/bspline/fit_patches.h>
#include <qmp/patch_grids.h>
#ifdef QMP_WITH_OCCT
#include <qmp/bspline/step_export.h>
#endif

#include <boost/property_map/function_property_map.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <type_traits>

namespace qmp_cli {

const char* const fit_usage =
    R"(
qmp fit INPUT [partition options] [--samples-per-quad K] [--report FIT.json] [--surfaces S.json]
        [--sampled S.ply] [--step OUT.step] [--iges OUT.igs] [--quiet]
  Partitions INPUT as `qmp partition` does, fits a uniform bicubic B-spline surface through the
  grid of every patch (two-stage curve blending, free-end condition; paper section 5), samples
  each surface K x K times per quad and measures the distance to INPUT. Prints the deviation;
  writes only the files asked for (schemas in doc/bspline.md):
    --samples-per-quad K  samples per quad along u and along v for the deviation (default 8)
    --report FILE        JSON: deviation (max, rms, absolute and relative to the bounding-box
                         diagonal) overall and per patch
    --surfaces FILE      JSON: degree, knot vectors and control net of every surface
    --sampled FILE       PLY: the sampled surfaces, coloured by deviation (blue 0 .. red max),
                         per-vertex property `deviation`, per-face property `patch`
    --step FILE          the surfaces as B-spline faces in a STEP (AP214) file)"
#ifndef QMP_WITH_OCCT
    R"( (not in this build:
                         it was built without OpenCASCADE))"
#endif
    R"(
    --iges FILE          the same in an IGES file
    --quiet              no summary on standard output
  Exit status as for `qmp partition`.
)";

namespace {

using Json = nlohmann::ordered_json;
using qmp::bspline::Patch_surface;

struct Fit_options {
  std::string input, report, surfaces, sampled, step, iges;
  int samples_per_quad = 8;
  bool quiet = false;
};

Fit_options parse(const std::vector<std::string>& args, Partition_options& partition) {
  Fit_options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw Usage_error("option " + a + " needs a value");
      return args[++i];
    };
    if (parse_partition_option(args, i, partition)) continue;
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
    } else if (a == "--samples-per-quad") {
      o.samples_per_quad = static_cast<int>(parse_integer(a, value(), 1, 1000));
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
#ifndef QMP_WITH_OCCT
  if (!o.step.empty() || !o.iges.empty())
    throw Usage_error("--step and --iges need OpenCASCADE, and this qmp was built without it");
#endif
  // Two outputs on one path, or an output on the input, would silently lose a file.
  std::set<std::string> paths;
  for (const std::string* f : {&o.report, &o.surfaces, &o.sampled, &o.step, &o.iges}) {
    if (f->empty()) continue;
    const std::string p = std::filesystem::absolute(*f).lexically_normal().string();
    if (p == std::filesystem::absolute(o.input).lexically_normal().string())
      throw Usage_error("output " + *f + " would overwrite the input");
    if (!paths.insert(p).second) throw Usage_error("two outputs are the same file: " + *f);
  }
  return o;
}

Json point_json(const qmp::bspline::Point_3& p) { return Json::array({p.x(), p.y(), p.z()}); }

Json report_json(const Fit_options& o, const Partition_options& partition, const Partition_outcome& r,
                 const qmp::bspline::Deviation_report& d, const std::vector<std::pair<std::string, double>>& timings) {
  Json j;
  j["mesh"] = {{"file", o.input},
               {"vertices", num_vertices(r.mesh)},
               {"faces", num_faces(r.mesh)},
               {"bbox_diagonal", d.bbox_diagonal}};
  j["method"] = partition.method;
  j["partition"] = {{"patches", r.statistics.patches},
                    {"t_junctions", r.statistics.t_junctions},
                    {"cut_paths", r.statistics.cut_paths}};
  j["fitting"] = {{"surface", "uniform bicubic B-spline, interpolating the patch grid"},
                  {"end_condition", "free end (C_0 = C_1, C_{m+2} = C_{m+1})"},
                  {"samples_per_quad", d.samples_per_quad},
                  {"samples", d.samples}};
  j["deviation"] = {{"max", d.max}, {"rms", d.rms}, {"max_relative", d.max_relative}, {"rms_relative", d.rms_relative}};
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

// Blue (0) -> cyan -> green -> yellow -> red (max).
void deviation_colour(double t, int rgb[3]) {
  t = std::min(std::max(t, 0.0), 1.0) * 4;
  const int band = std::min(static_cast<int>(t), 3);
  const double f = t - band;
  double r = 0, g = 0, b = 0;
  switch (band) {
    case 0: r = 0, g = f, b = 1; break;
    case 1: r = 0, g = 1, b = 1 - f; break;
    case 2: r = f, g = 1, b = 0; break;
    default: r = 1, g = 1 - f, b = 0; break;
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
        for (std::size_t v : {a, a + 1, a + 1 + s.columns, a + s.columns}) put<std::int32_t>(out, static_cast<std::int32_t>(v));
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
    for (std::size_t at; (at = message.find(temporary)) != std::string::npos;) message.replace(at, temporary.size(), target);
    throw Output_error(message);
  }
}

}  // namespace

int run_fit(const std::vector<std::string>& args) {
  Partition_options partition;
  const Fit_options o = parse(args, partition);

  Partition_outcome r = compute_partition(o.input, partition);
  std::vector<std::pair<std::string, double>> timings = r.timings_ms;
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&](const char* what) {
    timings.emplace_back(what, ms_since(clock));
    clock = std::chrono::steady_clock::now();
  };
  const auto face_patch = boost::make_function_property_map<Mesh::Face_index>(
      [&r](Mesh::Face_index f) { return r.face_patch[static_cast<std::size_t>(f)]; });
  const std::vector<Patch_surface> surfaces = qmp::bspline::fit_patches(r.mesh, face_patch);
  lap("fit");
  namespace bp = qmp::bspline::parameters;
  const qmp::bspline::Deviation_report d = qmp::bspline::measure_deviation(
      r.mesh, surfaces, bp::samples_per_quad(o.samples_per_quad, bp::keep_samples(!o.sampled.empty())));
  lap("deviation");

  if (!o.quiet) {
    std::cout << o.input << ": " << num_vertices(r.mesh) << " vertices, " << num_faces(r.mesh) << " quads; method "
              << partition.method << ": " << surfaces.size() << " patches, one bicubic B-spline surface each\n"
              << "deviation from the mesh (" << d.samples << " samples, " << d.samples_per_quad << " x "
              << d.samples_per_quad << " per quad): max " << d.max << " (" << d.max_relative
              << " of the bounding-box diagonal), rms " << d.rms << " (" << d.rms_relative << ")\n";
  }

  std::vector<Staged_file> staged;
  auto json_file = [](const std::string& target, const Json& j) {
    return [&target, &j](const std::string& path) {
      std::ofstream out(path);
      out << j.dump(1) << "\n";
      if (!out) throw std::runtime_error("cannot write " + target);
    };
  };
  if (!o.report.empty()) {
    const Json j = report_json(o, partition, r, d, timings);
    stage(staged, o.report, json_file(o.report, j));
  }
  if (!o.surfaces.empty()) {
    const Json j = surfaces_json(o, surfaces, qmp::extract_patch_grids(r.mesh, face_patch));
    stage(staged, o.surfaces, json_file(o.surfaces, j));
  }
  stage(staged, o.sampled, [&](const std::string& path) {
    std::ofstream out(path, std::ios::binary);
    write_sampled_ply(out, d);
    if (!out) throw std::runtime_error("cannot write " + o.sampled);
  });
#ifdef QMP_WITH_OCCT
  stage(staged, o.step, [&](const std::string& path) { qmp::bspline::write_STEP(path, surfaces); });
  stage(staged, o.iges, [&](const std::string& path) { qmp::bspline::write_IGES(path, surfaces); });
#endif
  for (Staged_file& f : staged) f.commit();
  return 0;
}

}  // namespace qmp_cli
