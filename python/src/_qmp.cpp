// The compiled core of the Python package qmp (python/qmp): a thin pybind11 layer over the public
// API of the library, as the tool uses it. The pure-Python layer (python/qmp/*.py) checks shapes,
// dtypes and parameter ranges, documents every argument and gives the results their Python form;
// this file converts, computes without the GIL and converts back.
//
// One translation unit (it includes CGAL, the fitting module and the viewer's header): one
// ~30 s compile. That is why it is over 600 lines: split over several files, each would cost a
// CGAL compile of its own.
#include "html_view.h"  // the tool's viewer library: write_partition_html, view_report (src/tool)

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/Partition_recorder.h>
#include <qmp/exceptions.h>
#include <qmp/is_structured_partition.h>
#include <qmp/partition_layout.h>
#include <qmp/partition_quad_mesh.h>

#ifdef QMP_WITH_BSPLINE
#include <qmp/bspline/deviation.h>
#include <qmp/bspline/fit_patches.h>
#include <qmp/bspline/fit_watertight.h>
#endif
#ifdef QMP_WITH_OCCT
#include <qmp/bspline/step_export.h>
#endif

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <boost/property_map/function_property_map.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace py = pybind11;
using qmp_cli::Mesh;

namespace {

using Graph = qmp::Motorcycle_graph<Mesh>;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// A validated quad mesh, shared by the partitions and models made from it.
struct Quad_mesh {
  Mesh mesh;
  std::string source;  // the file it was read from, or "" for arrays
};

// The rows of an (m, 4) C-contiguous index buffer, as `validate_quad_soup()` reads a polygon range:
// the caller's array is read in place.
template <typename Index>
struct Face_rows {
  const Index* data;
  std::size_t count;
  struct Row {
    const Index* p;
    std::size_t size() const { return 4; }
    Index operator[](std::size_t i) const { return p[i]; }
  };
  struct iterator {
    using iterator_category = std::forward_iterator_tag;
    using value_type = Row;
    using difference_type = std::ptrdiff_t;
    using pointer = const Row*;
    using reference = Row;
    const Index* p;
    Row operator*() const { return {p}; }
    iterator& operator++() {
      p += 4;
      return *this;
    }
    bool operator==(const iterator& o) const { return p == o.p; }
    bool operator!=(const iterator& o) const { return p != o.p; }
  };
  iterator begin() const { return {data}; }
  iterator end() const { return {data + 4 * count}; }
};

// The mesh of (V, F): V an (n, 3) C-contiguous float64 array, F an (m, 4) C-contiguous int32 or
// int64 array with non-negative entries (python/qmp/_arrays.py sees to both). Validated as a file
// is (`validate_quad_soup()`), with the same messages.
template <typename Index>
std::shared_ptr<Quad_mesh> mesh_from_arrays(py::array_t<double, py::array::c_style> V,
                                            py::array_t<Index, py::array::c_style> F) {
  if (V.ndim() != 2 || V.shape(1) != 3) throw std::invalid_argument("V must be an (n, 3) array");
  if (F.ndim() != 2 || F.shape(1) != 4) throw std::invalid_argument("F must be an (m, 4) array");
  auto result = std::make_shared<Quad_mesh>();
  const double* xyz = V.data();
  const std::size_t nv = static_cast<std::size_t>(V.shape(0));
  const Face_rows<Index> rows{F.data(), static_cast<std::size_t>(F.shape(0))};
  {
    py::gil_scoped_release release;
    std::vector<Mesh::Point> points;
    points.reserve(nv);
    for (std::size_t v = 0; v < nv; ++v) points.emplace_back(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
    qmp::IO::quad_soup_to_mesh(points, rows, result->mesh);
  }
  return result;
}

std::shared_ptr<Quad_mesh> mesh_from_file(const std::string& path) {
  auto result = std::make_shared<Quad_mesh>();
  result->source = path;
  py::gil_scoped_release release;
  qmp::IO::read_quad_mesh(path, result->mesh);
  return result;
}

py::array_t<double> vertex_array(const Quad_mesh& m) {
  py::array_t<double> V({static_cast<py::ssize_t>(num_vertices(m.mesh)), py::ssize_t(3)});
  double* out = V.mutable_data();
  for (Mesh::Vertex_index v : vertices(m.mesh)) {
    const Mesh::Point& p = m.mesh.point(v);
    for (int k = 0; k < 3; ++k) *out++ = p[k];
  }
  return V;
}

py::array_t<std::int64_t> face_array(const Quad_mesh& m) {
  py::array_t<std::int64_t> F({static_cast<py::ssize_t>(num_faces(m.mesh)), py::ssize_t(4)});
  std::int64_t* out = F.mutable_data();
  for (Mesh::Face_index f : faces(m.mesh))
    for (Mesh::Vertex_index v : vertices_around_face(m.mesh.halfedge(f), m.mesh))
      *out++ = static_cast<std::int64_t>(static_cast<std::size_t>(v));
  return F;
}

// A vector handed to numpy without a copy: the array owns it.
template <typename T>
py::array_t<T> to_numpy(std::vector<T>&& v) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule free(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(owned->size())}, {sizeof(T)}, owned->data(), free);
}

template <typename T, typename U>
py::array_t<T> copy_to_numpy(const std::vector<U>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  T* out = a.mutable_data();
  for (const U& x : v) *out++ = static_cast<T>(x);
  return a;
}

// The options of a partition, as the Python layer passed them (checked there).
struct Options {
  qmp_cli::Partition_options tool;  // the tool's named parameters (with_named_parameters)
  double min_speed = qmp::defaults::min_speed;
  std::size_t number_of_iterations = std::numeric_limits<std::size_t>::max();
};

qmp::Method method_of(const std::string& name) {
  if (name == "mcg") return qmp::Method::mcg;
  if (name == "sc") return qmp::Method::sc;
  if (name == "pf") return qmp::Method::pf;
  if (name == "fc") return qmp::Method::fc;
  throw std::invalid_argument("unknown method '" + name + "' (available: mcg, sc, pf, fc)");
}

template <typename F>
decltype(auto) with_parameters(const Options& o, qmp::Method method, F&& f) {
  return qmp_cli::with_named_parameters(o.tool, method, [&](const auto& np) {
    return f(np.min_speed(o.min_speed).number_of_iterations(o.number_of_iterations));
  });
}

// The checker the tool runs on its result, on any labels and paths of `mg`'s mesh.
template <typename PathRange>
void check(const Mesh& mesh, const std::vector<int>& face_patch, const PathRange& paths, const std::string& what) {
  std::vector<std::vector<Mesh::Vertex_index>> vertices;
  for (const auto& p : paths) {
    vertices.emplace_back();
    for (const auto v : p.vertices) vertices.back().emplace_back(static_cast<Mesh::size_type>(v));
  }
  const qmp::Partition_check c = qmp::check_structured_partition(
      mesh, boost::make_iterator_property_map(face_patch.begin(), get(CGAL::face_index, mesh)), vertices);
  if (!c.valid) throw qmp::Partition_failure(what + ": the partition is not structured: " + c.message);
}

// A partition, as the tool's `compute_partition()` makes it (`Partition_outcome` without the
// mesh, which `mesh` holds), with the statistics the benchmark reports.
struct Partition_result {
  std::shared_ptr<Quad_mesh> mesh;
  std::string method;
  qmp_cli::Partition_outcome outcome;
  std::vector<qmp::Partition_statistics> stage_statistics;  // by stage, beside outcome.stages
  std::vector<std::size_t> stage_feature_edges;
  double ms = 0;  // the library's time: the stages, labels, check and costs
};

using qmp_cli::stage_result;

// The partition of `mg` in its current state into `out`, checked as the tool checks its result.
void read_partition(const Graph& mg, const Options& options, const std::string& what, qmp_cli::Partition_outcome& out) {
  mg.patch_labels(out.face_patch);
  out.statistics = mg.statistics();
  out.coverage = mg.feature_coverage(qmp::parameters::rho(options.tool.rho));
  out.feature_edges = mg.feature_edge_vertices(options.tool.rho);
  out.paths = mg.indexed_paths();
  out.feature_curves = mg.feature_curve_records();
  out.extraordinary_vertices = mg.extraordinary_vertices();
  const qmp::Partition_check c = mg.check();
  if (!c.valid) throw qmp::Partition_failure(what + ": the partition is not structured: " + c.message);
  const auto cost = qmp::parameters::alpha(options.tool.alpha).epsilon(options.tool.epsilon);
  for (std::size_t i = 0; i < out.paths.size(); ++i) {
    out.path_costs.push_back(mg.path_cost(i, cost));
    out.cost += out.path_costs.back();
  }
}

std::string name_of(const Quad_mesh& mesh) { return mesh.source.empty() ? "the mesh" : mesh.source; }

std::shared_ptr<Partition_result> partition(std::shared_ptr<Quad_mesh> mesh, const std::string& method_name,
                                            const Options& options, bool stages) {
  const qmp::Method method = method_of(method_name);
  auto result = std::make_shared<Partition_result>();
  result->mesh = mesh;
  result->method = method_name;
  qmp_cli::Partition_outcome& out = result->outcome;
  const std::string what = name_of(*mesh);
  py::gil_scoped_release release;
  const Clock::time_point start = Clock::now();
  Graph mg(mesh->mesh, qmp::parameters::validate_input(false));  // validated when it was made
  auto add_stage = [&](qmp_cli::Stage_result s, const qmp::Stage_record& r, std::vector<int> labels) {
    check(mesh->mesh, labels, s.paths, what + ", stage " + s.name);
    s.face_patch = std::move(labels);
    out.stages.push_back(std::move(s));
    result->stage_statistics.push_back(r.statistics);
    result->stage_feature_edges.push_back(r.coverage.feature_edges);
  };
  const bool removal = method == qmp::Method::fc && options.tool.remove_flat;
  if (stages) {
    for (qmp::Method before : {qmp::Method::mcg, qmp::Method::sc, qmp::Method::pf}) {
      if (static_cast<int>(before) >= static_cast<int>(method)) break;
      with_parameters(options, before, [&](const auto& np) {
        qmp::Partition_recorder recorder;
        recorder.keep_paths(true);
        qmp::run_partition_stages(mg, np.visitor(std::ref(recorder)));
        std::vector<int> labels;
        mg.patch_labels(labels);
        add_stage(stage_result(qmp::to_string(before), *recorder.result(), recorder.total_ms()), *recorder.result(),
                  std::move(labels));
      });
    }
  }
  with_parameters(options, method, [&](const auto& np) {
    qmp::Partition_recorder recorder;
    recorder.keep_paths(stages);
    qmp::run_partition_stages(mg, np.visitor(std::ref(recorder)));
    for (const qmp::Stage_record& r : recorder.records()) out.timings_ms.emplace_back(qmp::to_string(r.stage), r.ms);
    if (stages && removal) {
      // the stage before removal, labelled from its paths
      const qmp::Stage_record& fc = *recorder.find(qmp::Partition_stage::flip);
      double fc_ms = 0;
      for (const qmp::Stage_record& r : recorder.records())
        if (r.stage != qmp::Partition_stage::removal) fc_ms += r.ms;
      add_stage(stage_result("fc", fc, fc_ms), fc, mg.patch_labels(fc.paths));
    }
    if (stages) {
      const qmp::Stage_record& last = *recorder.result();
      std::vector<int> labels;
      mg.patch_labels(labels);
      add_stage(stage_result(removal ? "removal" : method_name, last,
                             removal ? recorder.find(qmp::Partition_stage::removal)->ms : recorder.total_ms()),
                last, std::move(labels));
    }
    if (method == qmp::Method::pf || method == qmp::Method::fc) out.flips = mg.last_flip_statistics();
    if (removal) {
      out.has_removal = true;
      out.removal = mg.last_removal_statistics();
    }
  });
  read_partition(mg, options, what, out);
  result->ms = ms_since(start);
  return result;
}

// The staged algorithm (`qmp::Motorcycle_graph`), stage by stage; python/qmp/staged.py keeps the
// stages in their order. The stages run without the GIL, one at a time on one object.
struct Staged_graph {
  std::shared_ptr<Quad_mesh> mesh;
  std::unique_ptr<Graph> mg;
  std::mutex busy;
  explicit Staged_graph(std::shared_ptr<Quad_mesh> m)
      : mesh(std::move(m)), mg(std::make_unique<Graph>(mesh->mesh, qmp::parameters::validate_input(false))) {}

  // `f(mg)` without the GIL, alone on this object.
  template <typename F>
  decltype(auto) run(F&& f) {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(busy);
    return f(*mg);
  }
  // `f(mg, np)`, `np` the named parameters of `o` (those of method fc: all of them).
  template <typename F>
  decltype(auto) run(const Options& o, F&& f) {
    return run([&](Graph& g) -> decltype(auto) {
      return with_parameters(o, qmp::Method::fc, [&](const auto& np) -> decltype(auto) { return f(g, np); });
    });
  }

  std::shared_ptr<Partition_result> result(const Options& o, const std::string& method) {
    auto r = std::make_shared<Partition_result>();
    r->mesh = mesh;
    r->method = method;
    run([&](Graph& g) {
      const Clock::time_point start = Clock::now();
      read_partition(g, o, name_of(*mesh), r->outcome);
      r->ms = ms_since(start);
    });
    return r;
  }
};

py::dict statistics_dict(const qmp::Partition_statistics& s, double cost, const qmp::Feature_coverage& c) {
  py::dict d;
  d["patches"] = s.patches;
  d["t_junctions"] = s.t_junctions;
  d["plus_junctions"] = s.plus_junctions;
  d["paths"] = s.paths;
  d["cut_paths"] = s.cut_paths;
  d["traced_edges"] = s.traced_edges;
  d["extraordinary_vertices"] = s.extraordinary_vertices;
  d["cost"] = cost;
  d["feature_coverage"] = c.covered;
  d["feature_edges"] = c.feature_edges;
  d["covered_feature_edges"] = c.covered_edges;
  return d;
}

// Paths as (vertices, kind, end, cost) tuples.
template <typename Path>
py::list path_list(const std::vector<Path>& paths, const std::function<double(std::size_t)>& cost_of,
                   const std::function<qmp::Path_end(const Path&)>& end_of) {
  py::list out;
  for (std::size_t i = 0; i < paths.size(); ++i)
    out.append(py::make_tuple(copy_to_numpy<std::int64_t>(paths[i].vertices), qmp::to_string(paths[i].kind),
                              qmp::to_string(end_of(paths[i])), cost_of(i)));
  return out;
}

py::dict result_dict(Partition_result& r) {
  qmp_cli::Partition_outcome& o = r.outcome;
  py::dict d;
  d["face_patch"] = copy_to_numpy<std::int32_t>(o.face_patch);
  d["statistics"] = statistics_dict(o.statistics, o.cost, o.coverage);
  d["paths"] = path_list<qmp::Indexed_path>(
      o.paths, [&](std::size_t i) { return o.path_costs[i]; }, [](const qmp::Indexed_path& p) { return p.end; });
  py::list curves;
  for (const auto& c : o.feature_curves)
    curves.append(py::make_tuple(copy_to_numpy<std::int64_t>(c.vertices), qmp::to_string(c.type)));
  d["feature_curves"] = curves;
  d["extraordinary_vertices"] = copy_to_numpy<std::int64_t>(o.extraordinary_vertices);
  py::array_t<std::int64_t> edges({static_cast<py::ssize_t>(o.feature_edges.size()), py::ssize_t(2)});
  std::int64_t* e = edges.mutable_data();
  for (const auto& [a, b] : o.feature_edges) *e++ = a, *e++ = b;
  d["feature_edges"] = edges;
  py::dict flips, removal, timings;
  flips["iterations"] = o.flips.iterations;
  flips["candidates_evaluated"] = o.flips.candidates_evaluated;
  d["flips"] = flips;
  if (o.has_removal) {
    removal["removed"] = o.removal.removed;
    removal["tried"] = o.removal.tried;
    removal["rejected_cost"] = o.removal.rejected_cost;
    removal["rejected_kink"] = o.removal.rejected_kink;
    removal["rejected_structure"] = o.removal.rejected_structure;
    d["removal"] = removal;
  }
  for (const auto& [step, ms] : o.timings_ms) timings[py::str(step)] = ms;
  d["timings_ms"] = timings;
  d["ms"] = r.ms;
  py::list stages;
  for (std::size_t i = 0; i < o.stages.size(); ++i) {
    const qmp_cli::Stage_result& s = o.stages[i];
    py::dict st;
    st["name"] = s.name;
    st["face_patch"] = copy_to_numpy<std::int32_t>(s.face_patch);
    st["paths"] = path_list<qmp::Path_snapshot>(
        s.paths, [&](std::size_t k) { return s.paths[k].cost; }, [](const qmp::Path_snapshot& p) { return p.end; });
    st["statistics"] = statistics_dict(r.stage_statistics[i], s.cost, s.coverage);
    st["ms"] = s.ms;
    stages.append(st);
  }
  d["stages"] = stages;
  return d;
}

std::string partition_html(const Partition_result& r) {
  std::ostringstream page;
  const std::string input = r.mesh->source.empty() ? "arrays" : r.mesh->source;
  qmp_cli::write_partition_html(page, r.mesh->mesh, qmp_cli::view_report(input, r.method, r.outcome));
  return page.str();
}

// Calls `f` with the partition's face -> patch labels as a face property map.
template <typename F>
decltype(auto) with_face_patch(const Partition_result& r, F&& f) {
  const std::vector<int>& labels = r.outcome.face_patch;
  return f(boost::make_function_property_map<Mesh::Face_index>(
      [&labels](Mesh::Face_index i) { return labels[static_cast<std::size_t>(i)]; }));
}

// The layout (qmp/partition_layout.h) as plain Python data.
py::dict layout_dict(const Partition_result& r) {
  qmp::Partition_layout<Mesh> layout;
  {
    py::gil_scoped_release release;
    layout = with_face_patch(
        r, [&](const auto& face_patch) { return qmp::compute_partition_layout(r.mesh->mesh, face_patch); });
  }
  py::list patches, chains;
  for (const qmp::Layout_patch& p : layout.patches) {
    py::list sides;
    for (const auto& side : p.sides) {
      py::list pieces;
      for (const qmp::Layout_side_piece& s : side) pieces.append(py::make_tuple(s.chain, s.reversed, s.first));
      sides.append(pieces);
    }
    py::dict d;
    d["patch"] = p.patch;
    d["cols"] = p.cols;
    d["rows"] = p.rows;
    d["corners"] = copy_to_numpy<std::int64_t>(std::vector<std::size_t>(p.corners.begin(), p.corners.end()));
    d["sides"] = sides;
    d["polygon"] = copy_to_numpy<std::int64_t>(p.polygon);
    patches.append(d);
  }
  for (const qmp::Layout_chain& c : layout.chains) {
    py::dict d;
    d["vertices"] = copy_to_numpy<std::int64_t>(c.vertices);
    d["left_patch"] = c.left_patch;
    d["right_patch"] = c.right_patch;
    chains.append(d);
  }
  std::vector<std::size_t> junctions;
  for (std::size_t v = 0; v < layout.is_junction.size(); ++v)
    if (layout.is_junction[v]) junctions.push_back(v);
  py::dict d;
  d["patches"] = patches;
  d["chains"] = chains;
  d["junctions"] = copy_to_numpy<std::int64_t>(junctions);
  return d;
}

#ifdef QMP_WITH_BSPLINE
// A fitted model: watertight (shared boundary curves) or one surface per patch.
struct Fitted_model {
  std::shared_ptr<Partition_result> partition;
  bool watertight = true;
  int samples_per_quad = qmp::bspline::defaults::samples_per_quad;
  qmp::bspline::Watertight_model model;  // the topology only, when not watertight
  std::vector<qmp::bspline::Patch_surface> surfaces;
  qmp::bspline::Deviation_report deviation;
  qmp::bspline::Continuity_report continuity;
  double ms = 0;
};

template <typename NP>
qmp::bspline::Deviation_report measure(const Fitted_model& m, const NP& np) {
  const Mesh& mesh = m.partition->mesh->mesh;
  return m.watertight ? qmp::bspline::measure_deviation(mesh, m.model.patches, np)
                      : qmp::bspline::measure_deviation(mesh, m.surfaces, np);
}

std::shared_ptr<Fitted_model> fit(std::shared_ptr<Partition_result> p, bool watertight, double feature_angle,
                                  int samples_per_quad, int samples_per_edge) {
  auto m = std::make_shared<Fitted_model>();
  m->partition = p;
  m->watertight = watertight;
  m->samples_per_quad = samples_per_quad;
  py::gil_scoped_release release;
  const Clock::time_point start = Clock::now();
  namespace bp = qmp::bspline::parameters;
  const Mesh& mesh = p->mesh->mesh;
  with_face_patch(*p, [&](const auto& face_patch) {
    if (watertight) {
      m->model = qmp::bspline::fit_watertight(mesh, face_patch, bp::feature_angle(feature_angle));
    } else {
      m->surfaces = qmp::bspline::fit_patches(mesh, face_patch);
      m->model = qmp::bspline::model_topology(mesh, face_patch, bp::feature_angle(feature_angle));
    }
  });
  m->deviation = measure(*m, bp::samples_per_quad(samples_per_quad));
  m->continuity =
      watertight
          ? qmp::bspline::measure_continuity(m->model, m->deviation.bbox_diagonal, samples_per_edge)
          : qmp::bspline::measure_continuity(
                m->model,
                [&m](std::size_t i) -> const qmp::bspline::Uniform_bicubic_surface& { return m->surfaces[i].surface; },
                m->deviation.bbox_diagonal, samples_per_edge);
  m->ms = ms_since(start);
  return m;
}

py::dict deviation_dict(const qmp::bspline::Deviation_report& d) {
  py::dict out;
  out["max"] = d.max;
  out["rms"] = d.rms;
  out["max_relative"] = d.max_relative;
  out["rms_relative"] = d.rms_relative;
  out["bbox_diagonal"] = d.bbox_diagonal;
  out["samples_per_quad"] = d.samples_per_quad;
  out["samples"] = d.samples;
  py::list patches;
  for (const qmp::bspline::Patch_deviation& p : d.patches) {
    py::dict q;
    q["patch"] = p.patch;
    q["cols"] = p.cols;
    q["rows"] = p.rows;
    q["max"] = p.max;
    q["rms"] = p.rms;
    q["samples"] = p.samples;
    patches.append(q);
  }
  out["patches"] = patches;
  return out;
}

py::dict continuity_dict(const qmp::bspline::Continuity_report& c) {
  py::dict out;
  out["max_gap"] = c.max_gap;
  out["max_gap_relative"] = c.max_gap_relative;
  out["max_curve_gap"] = c.max_curve_gap;
  out["max_normal_jump_smooth"] = c.max_normal_jump_smooth;
  out["mean_normal_jump_smooth"] = c.mean_normal_jump_smooth;
  out["max_normal_jump_smooth_interior"] = c.max_normal_jump_smooth_interior;
  out["max_normal_jump_smooth_at_vertices"] = c.max_normal_jump_smooth_at_vertices;
  out["max_normal_jump_feature"] = c.max_normal_jump_feature;
  out["mean_normal_jump_feature"] = c.mean_normal_jump_feature;
  out["smooth_chains"] = c.smooth_chains;
  out["feature_chains"] = c.feature_chains;
  out["border_chains"] = c.border_chains;
  out["samples"] = c.samples;
  out["samples_per_edge"] = c.samples_per_edge;
  return out;
}

std::string fit_html(const Fitted_model& m) {
  qmp::bspline::Deviation_report samples;
  qmp_cli::Partition_outcome r = m.partition->outcome;  // the page reads the mesh from it
  {
    py::gil_scoped_release release;
    namespace bp = qmp::bspline::parameters;
    samples = measure(m, bp::samples_per_quad(m.samples_per_quad, bp::keep_samples(true)));
    r.mesh = m.partition->mesh->mesh;
  }
  std::ostringstream page;
  const std::string input = m.partition->mesh->source.empty() ? "arrays" : m.partition->mesh->source;
  qmp_cli::write_fit_html(page, input, m.partition->method, r, samples);
  return page.str();
}

#ifdef QMP_WITH_OCCT
py::dict brep_dict(const qmp::bspline::Brep_summary& s) {
  py::dict out;
  out["solids"] = s.solids;
  out["shells"] = s.shells;
  out["faces"] = s.faces;
  out["edges"] = s.edges;
  out["vertices"] = s.vertices;
  out["valid"] = s.valid;
  out["free_edges"] = s.free_edges;
  out["border_chains"] = s.border_chains;
  return out;
}

// Writes the model to `path` with `write_STEP` or `write_IGES`; the B-rep's summary for a watertight
// model, None for separate surfaces.
template <typename WriteModel, typename WriteSurfaces>
py::object export_model(const Fitted_model& f, WriteModel write_model, WriteSurfaces write_surfaces) {
  qmp::bspline::Brep_summary s;
  {
    py::gil_scoped_release release;
    if (!f.watertight) {
      write_surfaces(f.surfaces);
    } else {
      s = write_model(f.model);
    }
  }
  if (!f.watertight) return py::none();
  return brep_dict(s);
}
#endif
#endif

}  // namespace

PYBIND11_MODULE(_qmp, m) {
  m.doc() = "The compiled core of qmp; use the package qmp, which checks its arguments.";
  // The library's defaults (qmp::defaults), against which a test checks the keyword defaults that
  // the package writes in its signatures (where help() shows them).
  m.attr("partition_defaults") =
      py::dict(py::arg("alpha") = qmp::defaults::alpha, py::arg("epsilon") = qmp::defaults::epsilon,
               py::arg("rho") = qmp::defaults::rho, py::arg("min_speed") = qmp::defaults::min_speed,
               py::arg("feature_length") = qmp::defaults::feature_length,
               py::arg("tagging_distance") = qmp::defaults::tagging_distance, py::arg("tagging") = qmp::defaults::tagging,
               py::arg("eta") = qmp::defaults::eta, py::arg("smoothness") = qmp::defaults::smoothness,
               py::arg("smooth_angle") = qmp::defaults::smooth_angle);

  // Errors: the Python classes are made in python/qmp/errors.py and registered here.
  static py::object invalid_mesh_error, mesh_file_error, partition_error;
  m.def("_register_errors", [](py::object invalid, py::object file, py::object failure) {
    invalid_mesh_error = invalid;
    mesh_file_error = file;
    partition_error = failure;
  });
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const qmp::Invalid_mesh_error& e) {
      static const char* const names[] = {"mesh", "vertex", "face", "edge", "file"};
      const bool file = e.element() == qmp::Invalid_mesh_error::Element::file;
      py::object cls = file ? mesh_file_error : invalid_mesh_error;
      if (!cls) throw;
      py::object error = cls(e.what(), names[static_cast<int>(e.element())], e.index());
      PyErr_SetObject(cls.ptr(), error.ptr());
    } catch (const qmp::Partition_failure& e) {
      if (!partition_error) throw;
      PyErr_SetString(partition_error.ptr(), e.what());
    } catch (const qmp_cli::Invalid_report_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Quad_mesh, std::shared_ptr<Quad_mesh>>(m, "Mesh")
      .def_property_readonly("number_of_vertices", [](const Quad_mesh& q) { return num_vertices(q.mesh); })
      .def_property_readonly("number_of_faces", [](const Quad_mesh& q) { return num_faces(q.mesh); })
      .def_readonly("source", &Quad_mesh::source)
      .def("vertices", &vertex_array)
      .def("faces", &face_array);
  m.def("mesh_from_arrays", &mesh_from_arrays<std::int64_t>, py::arg("V"), py::arg("F"));
  m.def("mesh_from_arrays", &mesh_from_arrays<std::int32_t>, py::arg("V"), py::arg("F"));
  m.def("read", &mesh_from_file, py::arg("path"));

  py::class_<Options>(m, "Options")
      .def(py::init<>())
      .def_property(
          "method", [](const Options& o) { return o.tool.method; },
          [](Options& o, const std::string& v) { o.tool.method = v; })
      .def_property(
          "alpha", [](const Options& o) { return o.tool.alpha; }, [](Options& o, double v) { o.tool.alpha = v; })
      .def_property(
          "epsilon", [](const Options& o) { return o.tool.epsilon; }, [](Options& o, double v) { o.tool.epsilon = v; })
      .def_property(
          "rho", [](const Options& o) { return o.tool.rho; }, [](Options& o, double v) { o.tool.rho = v; })
      .def_property(
          "random_flip_search", [](const Options& o) { return o.tool.search == qmp::Flip_search::random; },
          [](Options& o, bool v) { o.tool.search = v ? qmp::Flip_search::random : qmp::Flip_search::greedy; })
      .def_property(
          "random_seed", [](const Options& o) { return o.tool.seed; }, [](Options& o, unsigned v) { o.tool.seed = v; })
      .def_property(
          "feature_length", [](const Options& o) { return o.tool.feature_length; },
          [](Options& o, double v) { o.tool.feature_length = v; })
      .def_property(
          "tagging_distance", [](const Options& o) { return o.tool.tagging_distance; },
          [](Options& o, double v) { o.tool.tagging_distance = v; })
      .def_property(
          "tau", [](const Options& o) { return o.tool.counts_edges() ? py::object(py::int_(o.tool.tau)) : py::none(); },
          [](Options& o, py::object v) {
            o.tool.given.clear();
            if (!v.is_none()) {
              o.tool.tau = v.cast<std::size_t>();
              o.tool.given.push_back("--tau");  // the tool's switch to the paper's reading, in edges
            }
          })
      .def_property(
          "tagging", [](const Options& o) { return o.tool.tagging; }, [](Options& o, bool v) { o.tool.tagging = v; })
      .def_property(
          "remove_flat_paths", [](const Options& o) { return o.tool.remove_flat; },
          [](Options& o, bool v) { o.tool.remove_flat = v; })
      .def_property(
          "eta", [](const Options& o) { return o.tool.eta; }, [](Options& o, double v) { o.tool.eta = v; })
      .def_property(
          "smoothness", [](const Options& o) { return o.tool.smoothness; },
          [](Options& o, bool v) { o.tool.smoothness = v; })
      .def_property(
          "smooth_angle", [](const Options& o) { return o.tool.smooth_angle; },
          [](Options& o, double v) { o.tool.smooth_angle = v; })
      .def_readwrite("min_speed", &Options::min_speed)
      .def_readwrite("number_of_iterations", &Options::number_of_iterations);

  py::class_<Partition_result, std::shared_ptr<Partition_result>>(m, "Partition")
      .def_readonly("mesh", &Partition_result::mesh)
      .def_readonly("method", &Partition_result::method)
      .def("data", &result_dict)
      .def("layout", &layout_dict)
      .def("html", &partition_html);
  m.def("partition", &partition, py::arg("mesh"), py::arg("method"), py::arg("options"), py::arg("stages"));

  py::class_<Staged_graph>(m, "MotorcycleGraph")
      .def(py::init<std::shared_ptr<Quad_mesh>>(), py::arg("mesh"))
      .def("add_extraordinary_seeds",
           [](Staged_graph& g) { return g.run([](Graph& mg) { return mg.add_extraordinary_seeds(); }); })
      .def("add_feature_curves",
           [](Staged_graph& g, const Options& o) {
             return g.run(o, [](Graph& mg, const auto& np) { return mg.add_feature_curves(np).size(); });
           })
      .def(
          "trace",
          [](Staged_graph& g, bool speed_control, double min_speed) {
            g.run([&](Graph& mg) {
              if (speed_control)
                mg.trace(qmp::Dihedral_speed{min_speed});
              else
                mg.trace();
            });
          },
          py::arg("speed_control"), py::arg("min_speed"))
      .def("cut_non_disk_regions",
           [](Staged_graph& g) { return g.run([](Graph& mg) { return mg.cut_non_disk_regions(); }); })
      .def("flip_paths",
           [](Staged_graph& g, const Options& o) {
             const qmp::Flip_statistics s = g.run(o, [](Graph& mg, const auto& np) { return mg.flip_paths(np); });
             py::dict d;
             d["iterations"] = s.iterations;
             d["candidates_evaluated"] = s.candidates_evaluated;
             d["cost_before"] = s.cost_before;
             d["cost_after"] = s.cost_after;
             return d;
           })
      .def("remove_flat_paths",
           [](Staged_graph& g, const Options& o) {
             const qmp::Removal_statistics s =
                 g.run(o, [](Graph& mg, const auto& np) { return mg.remove_flat_paths(np); });
             py::dict d;
             d["removed"] = s.removed;
             d["tried"] = s.tried;
             d["rejected_cost"] = s.rejected_cost;
             d["rejected_kink"] = s.rejected_kink;
             d["rejected_structure"] = s.rejected_structure;
             d["cost_before"] = s.cost_before;
             d["cost_after"] = s.cost_after;
             return d;
           })
      .def("clear_paths", [](Staged_graph& g) { g.run([](Graph& mg) { mg.clear_paths(); }); })
      .def("result", &Staged_graph::result, py::arg("options"), py::arg("method"));

#ifdef QMP_WITH_BSPLINE
  m.attr("has_fitting") = true;
  m.attr("fit_defaults") = py::dict(py::arg("feature_angle") = qmp::bspline::defaults::feature_angle,
                                    py::arg("samples_per_quad") = qmp::bspline::defaults::samples_per_quad,
                                    py::arg("samples_per_edge") = qmp::bspline::defaults::samples_per_edge);
  py::class_<Fitted_model, std::shared_ptr<Fitted_model>>(m, "Model")
      .def_readonly("partition", &Fitted_model::partition)
      .def_readonly("watertight", &Fitted_model::watertight)
      .def_readonly("ms", &Fitted_model::ms)
      .def_property_readonly("deviation", [](const Fitted_model& f) { return deviation_dict(f.deviation); })
      .def_property_readonly("continuity", [](const Fitted_model& f) { return continuity_dict(f.continuity); })
      .def_property_readonly(
          "number_of_surfaces",
          [](const Fitted_model& f) { return f.watertight ? f.model.patches.size() : f.surfaces.size(); })
      .def("html", &fit_html)
#ifdef QMP_WITH_OCCT
      .def("write_step",
           [](const Fitted_model& f, const std::string& path) {
             return export_model(
                 f, [&](const auto& model) { return qmp::bspline::write_STEP(path, model); },
                 [&](const auto& surfaces) { qmp::bspline::write_STEP(path, surfaces); });
           })
      .def("write_iges",
           [](const Fitted_model& f, const std::string& path) {
             return export_model(
                 f, [&](const auto& model) { return qmp::bspline::write_IGES(path, model); },
                 [&](const auto& surfaces) { qmp::bspline::write_IGES(path, surfaces); });
           })
#endif
      ;
  m.def("fit", &fit, py::arg("partition"), py::arg("watertight"), py::arg("feature_angle"), py::arg("samples_per_quad"),
        py::arg("samples_per_edge"));
#else
  m.attr("has_fitting") = false;
#endif
#ifdef QMP_WITH_OCCT
  m.attr("has_cad_export") = true;
#else
  m.attr("has_cad_export") = false;
#endif
}
