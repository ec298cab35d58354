// The offline HTML viewer: the page is viewer_template.html with three.js, OrbitControls and the
// data inlined. The data is one JSON object; the large arrays (positions, quads, face patches,
// path vertices) are little-endian typed arrays in base64, which the page decodes into the
// buffers of one merged BufferGeometry per layer.
#include "html_view.h"

#include <html_escape.h>

#include <qmp/IO/read_quad_mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace qmp_cli {

// Generated at build time from viewer_template.html, three.min.js, OrbitControls.js and the fat
// lines of three.js's examples
// (src/tool/embed_assets.cmake).
namespace viewer_assets {
extern const unsigned char viewer_template[];
extern const std::size_t viewer_template_size;
extern const unsigned char three_js[];
extern const std::size_t three_js_size;
extern const unsigned char orbit_controls_js[];
extern const std::size_t orbit_controls_js_size;
extern const unsigned char line_segments_geometry_js[];
extern const std::size_t line_segments_geometry_js_size;
extern const unsigned char line_material_js[];
extern const std::size_t line_material_js_size;
extern const unsigned char line_segments2_js[];
extern const std::size_t line_segments2_js_size;
}  // namespace viewer_assets

namespace {

using Json = nlohmann::ordered_json;

std::string asset(const unsigned char* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

std::string base64(const void* data, std::size_t size) {
  static const char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const std::uint32_t v = (std::uint32_t(p[i]) << 16) | (std::uint32_t(p[i + 1]) << 8) | p[i + 2];
    out += table[v >> 18];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < size) {
    const std::uint32_t v = (std::uint32_t(p[i]) << 16) | (i + 1 < size ? std::uint32_t(p[i + 1]) << 8 : 0);
    out += table[v >> 18];
    out += table[(v >> 12) & 63];
    out += i + 1 < size ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// Typed arrays for the page (x86-64 and AArch64 are little-endian, as the page's typed arrays).
Json f32_array(const std::vector<float>& v) { return {{"type", "f32"}, {"data", base64(v.data(), v.size() * 4)}}; }

// Unsigned integers in the narrowest of 8, 16 and 32 bits that holds them all.
Json uint_array(const std::vector<std::uint32_t>& v) {
  const std::uint32_t max = v.empty() ? 0 : *std::max_element(v.begin(), v.end());
  if (max < 256) {
    std::vector<std::uint8_t> n(v.begin(), v.end());
    return {{"type", "u8"}, {"data", base64(n.data(), n.size())}};
  }
  if (max < 65536) {
    std::vector<std::uint16_t> n(v.begin(), v.end());
    return {{"type", "u16"}, {"data", base64(n.data(), n.size() * 2)}};
  }
  return {{"type", "u32"}, {"data", base64(v.data(), v.size() * 4)}};
}

struct Mesh_arrays {
  std::vector<float> positions;        // 3 per vertex
  std::vector<std::uint32_t> quads;    // 4 per face
  std::vector<bool> border;            // by vertex
  std::vector<std::uint32_t> valence;  // by vertex
};

Mesh_arrays mesh_arrays(const Mesh& mesh) {
  Mesh_arrays a;
  a.positions.reserve(3 * mesh.number_of_vertices());
  a.border.assign(mesh.number_of_vertices(), false);
  a.valence.assign(mesh.number_of_vertices(), 0);
  for (Mesh::Vertex_index v : vertices(mesh)) {
    const auto& p = mesh.point(v);
    for (int k = 0; k < 3; ++k) a.positions.push_back(static_cast<float>(p[k]));
    a.border[v] = mesh.is_border(v);
    a.valence[v] = static_cast<std::uint32_t>(mesh.degree(v));
  }
  a.quads.reserve(4 * mesh.number_of_faces());
  for (Mesh::Face_index f : faces(mesh))
    for (Mesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh))
      a.quads.push_back(static_cast<std::uint32_t>(v));
  return a;
}

// The mesh.extraordinary_vertices of doc/report.md: interior valence != 4, border valence >= 4.
std::vector<std::uint32_t> extraordinary_vertices(const Mesh_arrays& a) {
  std::vector<std::uint32_t> out;
  for (std::size_t v = 0; v < a.valence.size(); ++v)
    if (a.valence[v] > 0 && (a.border[v] ? a.valence[v] >= 4 : a.valence[v] != 4))
      out.push_back(static_cast<std::uint32_t>(v));
  return out;
}

const Json& required(const Json& j, const char* key, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end()) throw Invalid_report_error(where + " has no '" + key + "'");
  return *it;
}

std::vector<std::uint32_t> vertex_list(const Json& j, std::size_t n_vertices, const std::string& where) {
  if (!j.is_array()) throw Invalid_report_error(where + ": 'vertices' is not an array");
  std::vector<std::uint32_t> out;
  out.reserve(j.size());
  for (const Json& v : j) {
    if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() >= static_cast<long long>(n_vertices))
      throw Invalid_report_error(where + ": vertex " + v.dump() + " is not a vertex of the mesh (" +
                                 std::to_string(n_vertices) + " vertices)");
    out.push_back(v.get<std::uint32_t>());
  }
  return out;
}

double polyline_length(const Mesh_arrays& a, const std::vector<std::uint32_t>& vs) {
  double length = 0;
  for (std::size_t i = 1; i < vs.size(); ++i) {
    double s = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = double(a.positions[3 * vs[i] + k]) - a.positions[3 * vs[i - 1] + k];
      s += d * d;
    }
    length += std::sqrt(s);
  }
  return length;
}

using Vertex_pair = std::pair<std::uint32_t, std::uint32_t>;  // an edge, the smaller vertex first

// The report's `feature_coverage.edges` (the feature edges, theta > rho), each checked to be an
// edge of the mesh; none if the report has no such list.
std::vector<Vertex_pair> feature_edges(const Mesh& mesh, const Json& report) {
  std::vector<Vertex_pair> out;
  auto coverage = report.find("feature_coverage");
  if (coverage == report.end() || !coverage->is_object() || !coverage->contains("edges")) return out;
  const Json& edges = (*coverage)["edges"];
  if (!edges.is_array()) throw Invalid_report_error("the report's 'feature_coverage.edges' is not an array");
  out.reserve(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::string w = "the report's feature edge " + std::to_string(i);
    if (!edges[i].is_array() || edges[i].size() != 2) throw Invalid_report_error(w + " is not a pair of vertices");
    const std::vector<std::uint32_t> vs = vertex_list(edges[i], mesh.number_of_vertices(), w);
    const Vertex_pair e(std::min(vs[0], vs[1]), std::max(vs[0], vs[1]));
    if (mesh.halfedge(Mesh::Vertex_index(vs[0]), Mesh::Vertex_index(vs[1])) == Mesh::null_halfedge())
      throw Invalid_report_error(w + ": " + std::to_string(vs[0]) + "-" + std::to_string(vs[1]) +
                                 " is not an edge of the mesh");
    out.push_back(e);
  }
  return out;
}

// The geometry of one stage: patches, paths, T-junctions (regular interior vertices with exactly
// three path edges, as the report's `t_junctions`), and the feature edges off its paths.
Json stage_geometry(const Mesh_arrays& a, const Json& paths, const Json& face_patch,
                    const std::vector<Vertex_pair>& feature, const std::string& where) {
  const std::size_t n_faces = a.quads.size() / 4, n_vertices = a.valence.size();
  if (!face_patch.is_array() || face_patch.size() != n_faces)
    throw Invalid_report_error(where + ": 'face_patch' must hold one patch per face (" + std::to_string(n_faces) + ")");
  std::vector<std::uint32_t> patch;
  patch.reserve(n_faces);
  std::uint32_t patches = 0;
  for (const Json& p : face_patch) {
    if (!p.is_number_integer() || p.get<long long>() < 0 || p.get<long long>() > 0x7fffffff)
      throw Invalid_report_error(where + ": 'face_patch' holds " + p.dump() + ", not a patch number");
    patch.push_back(p.get<std::uint32_t>());
    patches = std::max(patches, patch.back() + 1);
  }
  if (!paths.is_array()) throw Invalid_report_error(where + ": 'paths' is not an array");
  Json meta = Json::array();
  std::vector<std::uint32_t> all, offsets{0};
  std::set<Vertex_pair> path_edges;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const std::string w = where + ": path " + std::to_string(i);
    const Json& p = paths[i];
    const std::vector<std::uint32_t> vs = vertex_list(required(p, "vertices", w), n_vertices, w);
    for (std::size_t k = 1; k < vs.size(); ++k)
      path_edges.emplace(std::min(vs[k - 1], vs[k]), std::max(vs[k - 1], vs[k]));
    all.insert(all.end(), vs.begin(), vs.end());
    offsets.push_back(static_cast<std::uint32_t>(all.size()));
    const Json& cost = required(p, "cost", w);
    if (!cost.is_number()) throw Invalid_report_error(w + ": 'cost' is not a number");
    meta.push_back({{"kind", p.value("kind", std::string("?"))},
                    {"end", p.value("end", std::string("?"))},
                    {"cost", cost.get<double>()},
                    {"length", polyline_length(a, vs)},
                    {"edges", vs.empty() ? 0 : vs.size() - 1}});
  }
  std::vector<std::uint32_t> incident(n_vertices, 0);
  for (const auto& e : path_edges) ++incident[e.first], ++incident[e.second];
  std::vector<std::uint32_t> t_junctions;
  for (std::size_t v = 0; v < n_vertices; ++v)
    if (!a.border[v] && a.valence[v] == 4 && incident[v] == 3) t_junctions.push_back(static_cast<std::uint32_t>(v));
  std::vector<std::uint32_t> seeds;
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
    if (offsets[i + 1] > offsets[i]) seeds.push_back(all[offsets[i]]);
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  std::vector<std::uint32_t> uncovered;  // vertex pairs
  for (const Vertex_pair& e : feature)
    if (!path_edges.count(e)) uncovered.insert(uncovered.end(), {e.first, e.second});
  return {{"patches", patches},
          {"face_patch", uint_array(patch)},
          {"paths", std::move(meta)},
          {"path_vertices", uint_array(all)},
          {"path_offsets", uint_array(offsets)},
          {"seeds", uint_array(seeds)},
          {"t_junctions", uint_array(t_junctions)},
          {"uncovered_edges", uint_array(uncovered)}};
}

Json mesh_json(const Mesh_arrays& a) {
  return {{"vertices", a.valence.size()},
          {"faces", a.quads.size() / 4},
          {"positions", f32_array(a.positions)},
          {"quads", uint_array(a.quads)},
          {"extraordinary", uint_array(extraordinary_vertices(a))}};
}

Json feature_curves_json(const Mesh_arrays& a, const Json& report) {
  Json curves = Json::array();
  std::vector<std::uint32_t> all, offsets{0};
  auto it = report.find("feature_curves");
  if (it != report.end()) {
    if (!it->is_array()) throw Invalid_report_error("the report's 'feature_curves' is not an array");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string w = "feature curve " + std::to_string(i);
      const std::vector<std::uint32_t> vs = vertex_list(required((*it)[i], "vertices", w), a.valence.size(), w);
      all.insert(all.end(), vs.begin(), vs.end());
      offsets.push_back(static_cast<std::uint32_t>(all.size()));
      curves.push_back({{"type", (*it)[i].value("type", std::string("?"))},
                        {"length", polyline_length(a, vs)},
                        {"edges", vs.empty() ? 0 : vs.size() - 1}});
    }
  }
  return {{"curves", std::move(curves)}, {"vertices", uint_array(all)}, {"offsets", uint_array(offsets)}};
}

// Stages with their numbers, and a geometry index where the report gives one (see the header).
void add_stages(Json& data, const Mesh& mesh, const Mesh_arrays& a, const Json& report) {
  const std::vector<Vertex_pair> feature = feature_edges(mesh, report);
  data["feature_edges"] = feature.size();
  Json stages = Json::array(), geometries = Json::array();
  const Json empty = Json::array();
  const Json& listed = report.contains("stages") && report["stages"].is_array() ? report["stages"] : empty;
  const bool top_level = report.contains("paths") && report.contains("face_patch");
  auto number = [](const Json& j, const char* key) -> Json {
    auto it = j.find(key);
    return it != j.end() && it->is_number() ? *it : Json();
  };
  for (std::size_t i = 0; i < listed.size(); ++i) {
    const Json& s = listed[i];
    const std::string name = s.value("name", "stage " + std::to_string(i + 1));
    Json entry = {{"name", name},
                  {"cost", number(s, "cost")},
                  {"patches", number(s, "patches")},
                  {"t_junctions", number(s, "t_junctions")},
                  {"feature_coverage", number(s, "feature_coverage")},
                  {"ms", number(s, "ms")},
                  {"geometry", -1}};
    if (s.contains("paths") && s.contains("face_patch")) {
      entry["geometry"] = geometries.size();
      geometries.push_back(stage_geometry(a, s["paths"], s["face_patch"], feature, "stage " + name));
    } else if (i + 1 == listed.size() && top_level) {
      entry["geometry"] = geometries.size();
      geometries.push_back(stage_geometry(a, report["paths"], report["face_patch"], feature, "the report"));
    }
    stages.push_back(std::move(entry));
  }
  if (listed.empty()) {  // a report without stages: its result alone
    if (!top_level) throw Invalid_report_error("the report has neither 'paths' and 'face_patch' nor 'stages'");
    stages.push_back({{"name", report.value("method", std::string("result"))},
                      {"cost", number(report, "cost")},
                      {"patches", number(report, "patches")},
                      {"t_junctions", number(report, "t_junctions")},
                      {"feature_coverage", report.contains("feature_coverage") && report["feature_coverage"].is_object()
                                               ? number(report["feature_coverage"], "weight")
                                               : Json()},
                      {"ms", Json()},
                      {"geometry", 0}});
    geometries.push_back(stage_geometry(a, report["paths"], report["face_patch"], feature, "the report"));
  }
  data["stages"] = std::move(stages);
  data["geometries"] = std::move(geometries);
}

void replace_once(std::string& text, const std::string& marker, const std::string& by) {
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) throw std::logic_error("viewer template without " + marker);
  text.replace(at, marker.size(), by);
}

// The page: the template with the scripts and the data put in. The data is JSON inside a
// <script type="application/json">, so that "</" is escaped ("<\/" is the same JSON string).
void write_page(std::ostream& out, const Json& data) {
  std::string json = data.dump();
  for (std::size_t at = 0; (at = json.find("</", at)) != std::string::npos; at += 3) json.replace(at, 2, "<\\/");
  std::string page = asset(viewer_assets::viewer_template, viewer_assets::viewer_template_size);
  replace_once(page, "@@TITLE@@", qmp_common::html_escape(data.value("title", std::string("qmp"))));
  // The scripts are put in by position, so that no marker inside them is ever replaced.
  using namespace viewer_assets;
  const std::string markers[] = {"@@THREE_JS@@", "@@ORBIT_CONTROLS_JS@@", "@@LINES_JS@@", "@@DATA@@"};
  const std::string parts[] = {asset(three_js, three_js_size), asset(orbit_controls_js, orbit_controls_js_size),
                               asset(line_segments_geometry_js, line_segments_geometry_js_size) + "\n" +
                                   asset(line_material_js, line_material_js_size) + "\n" +
                                   asset(line_segments2_js, line_segments2_js_size),
                               json};
  std::size_t from = 0;
  for (int k = 0; k < 4; ++k) {
    const std::size_t at = page.find(markers[k], from);
    if (at == std::string::npos) throw std::logic_error("viewer template without " + markers[k]);
    out.write(page.data() + from, static_cast<std::streamsize>(at - from));
    out << parts[k];
    from = at + markers[k].size();
  }
  out.write(page.data() + from, static_cast<std::streamsize>(page.size() - from));
}

Json partition_data(const Mesh& mesh, const Mesh_arrays& a, const Json& report) {
  Json data;
  const std::string file =
      report.contains("mesh") && report["mesh"].is_object() ? report["mesh"].value("file", std::string()) : "";
  data["title"] = file.empty() ? std::string("qmp partition") : file;
  data["method"] = report.value("method", std::string());
  data["mesh"] = mesh_json(a);
  data["feature_curves"] = feature_curves_json(a, report);
  add_stages(data, mesh, a, report);
  return data;
}

}  // namespace

void write_partition_html(std::ostream& out, const Mesh& mesh, const nlohmann::ordered_json& report) {
  if (!report.is_object()) throw Invalid_report_error("the report is not a JSON object");
  const Mesh_arrays a = mesh_arrays(mesh);
  Json data = partition_data(mesh, a, report);
  data["kind"] = "partition";
  write_page(out, data);
}

void write_partition_html(const std::string& file, const Mesh& mesh, const nlohmann::ordered_json& report) {
  Staged_file staged(file);
  {
    std::ofstream out(staged.temporary(), std::ios::binary);
    write_partition_html(out, mesh, report);
    if (!out) throw std::runtime_error("cannot write " + file);
  }
  staged.commit();
}

nlohmann::ordered_json view_report(const std::string& input, const std::string& method, const Partition_outcome& r) {
  Json report;
  report["mesh"] = {{"file", input}};
  report["method"] = method;
  Json paths = Json::array();
  for (std::size_t i = 0; i < r.paths.size(); ++i)
    paths.push_back({{"vertices", r.paths[i].vertices},
                     {"kind", qmp::to_string(r.paths[i].kind)},
                     {"end", qmp::to_string(r.paths[i].end)},
                     {"cost", i < r.path_costs.size() ? r.path_costs[i] : 0.0}});
  report["paths"] = std::move(paths);
  Json stages = Json::array();
  for (const Stage_result& s : r.stages)
    stages.push_back({{"name", s.name},
                      {"cost", s.cost},
                      {"patches", s.patches},
                      {"t_junctions", s.t_junctions},
                      {"feature_coverage", s.coverage.covered},
                      {"ms", s.ms}});
  report["stages"] = std::move(stages);
  Json curves = Json::array();
  for (const auto& c : r.feature_curves) curves.push_back({{"vertices", c.vertices}, {"type", qmp::to_string(c.type)}});
  report["feature_curves"] = std::move(curves);
  report["feature_coverage"] = {{"weight", r.coverage.covered}, {"edges", r.feature_edges}};
  report["face_patch"] = r.face_patch;
  return report;
}

const char* const view_usage =
    R"(
qmp view INPUT REPORT.json -o VIEW.html
  Writes the page of a partition made before (REPORT.json from `qmp partition --report`, INPUT its
  mesh): one self-contained HTML file that any browser opens offline. `qmp partition ... --html
  VIEW.html` writes the same page directly. See doc/viewer.md.
)";

int run_view(const std::vector<std::string>& args) {
  std::string input, report_file, output;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-o" || a == "--output") {
      if (i + 1 >= args.size()) throw Usage_error("option " + a + " needs a value");
      output = args[++i];
    } else if (!a.empty() && a[0] == '-') {
      throw Usage_error("unknown option " + a);
    } else if (input.empty()) {
      input = a;
    } else if (report_file.empty()) {
      report_file = a;
    } else {
      throw Usage_error("unexpected argument " + a);
    }
  }
  if (input.empty() || report_file.empty() || output.empty())
    throw Usage_error("qmp view needs INPUT, REPORT.json and -o VIEW.html");
  auto same = [](const std::string& x, const std::string& y) {
    return std::filesystem::absolute(x).lexically_normal() == std::filesystem::absolute(y).lexically_normal();
  };
  if (same(output, input) || same(output, report_file))
    throw Usage_error("the output " + output + " would overwrite an input");
  Mesh mesh;
  qmp::IO::read_quad_mesh(input, mesh);
  Json report;
  {
    std::ifstream in(report_file);
    if (!in) throw Invalid_report_error(report_file + ": cannot be read");
    try {
      report = Json::parse(in);
    } catch (const Json::exception& e) {
      throw Invalid_report_error(report_file + ": not JSON: " + e.what());
    }
  }
  if (report.contains("mesh") && report["mesh"].is_object() && report["mesh"].contains("faces") &&
      report["mesh"]["faces"] != mesh.number_of_faces())
    throw Invalid_report_error(report_file + ": a report of a mesh with " + report["mesh"]["faces"].dump() +
                               " faces, and " + input + " has " + std::to_string(mesh.number_of_faces()));
  try {
    write_partition_html(output, mesh, report);
  } catch (const Invalid_report_error& e) {
    throw Invalid_report_error(report_file + ": " + e.what());
  }
  std::cout << "wrote " << output << "\n";
  return 0;
}

#ifdef QMP_WITH_BSPLINE
void write_fit_html(std::ostream& out, const std::string& input, const std::string& method, const Partition_outcome& r,
                    const qmp::bspline::Deviation_report& d) {
  const Mesh_arrays a = mesh_arrays(r.mesh);
  Json data = partition_data(r.mesh, a, view_report(input, method, r));
  data["kind"] = "fit";
  // Thin the lattices to about two million points: every k-th sample, the last row and column kept.
  std::size_t total = 0;
  for (const auto& s : d.surface_samples) total += s.points.size();
  if (total == 0 && d.samples > 0) throw std::logic_error("write_fit_html needs the samples (keep_samples(true))");
  const int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(total) / 2.0e6))));
  std::vector<float> positions, deviation;
  std::vector<std::uint32_t> quads, patch;
  for (const auto& s : d.surface_samples) {
    std::vector<int> us, vs;
    for (int u = 0; u < s.columns; u += stride) us.push_back(u);
    if (us.back() != s.columns - 1) us.push_back(s.columns - 1);
    for (int v = 0; v < s.rows; v += stride) vs.push_back(v);
    if (vs.back() != s.rows - 1) vs.push_back(s.rows - 1);
    const std::uint32_t base = static_cast<std::uint32_t>(deviation.size());
    for (int v : vs)
      for (int u : us) {
        const std::size_t i = static_cast<std::size_t>(v) * s.columns + u;
        for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(s.points[i][k]));
        deviation.push_back(static_cast<float>(s.distances[i]));
      }
    const std::uint32_t nu = static_cast<std::uint32_t>(us.size());
    for (std::uint32_t j = 0; j + 1 < vs.size(); ++j)
      for (std::uint32_t i = 0; i + 1 < nu; ++i) {
        const std::uint32_t c = base + j * nu + i;
        quads.insert(quads.end(), {c, c + 1, c + 1 + nu, c + nu});
        patch.push_back(static_cast<std::uint32_t>(s.patch));
      }
  }
  data["fit"] = {{"positions", f32_array(positions)},
                 {"quads", uint_array(quads)},
                 {"deviation", f32_array(deviation)},
                 {"max", d.max},
                 {"rms", d.rms},
                 {"max_relative", d.max_relative},
                 {"rms_relative", d.rms_relative},
                 {"bbox_diagonal", d.bbox_diagonal},
                 {"samples_per_quad", d.samples_per_quad},
                 {"samples", d.samples},
                 {"stride", stride}};
  write_page(out, data);
}
#endif

}  // namespace qmp_cli
