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

// Points (x, y, z, x, y, z, ...) quantized to 16 bits a coordinate over their bounding box, which
// the page decodes as origin + q * step: half the bytes of floats, and a step of 1/65535 of the
// box, far below a pixel at any zoom that shows the whole model.
Json q16_points(const std::vector<double>& xyz) {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    const int k = static_cast<int>(i % 3);
    if (i < 3 || xyz[i] < lo[k]) lo[k] = xyz[i];
    if (i < 3 || xyz[i] > hi[k]) hi[k] = xyz[i];
  }
  double step[3];
  for (int k = 0; k < 3; ++k) step[k] = (hi[k] - lo[k]) / 65535;
  std::vector<std::uint16_t> q(xyz.size());
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    const int k = static_cast<int>(i % 3);
    const double t = step[k] > 0 ? std::round((xyz[i] - lo[k]) / step[k]) : 0;
    q[i] = static_cast<std::uint16_t>(std::min(std::max(t, 0.0), 65535.0));
  }
  return {{"type", "q16"},
          {"origin", {lo[0], lo[1], lo[2]}},
          {"step", {step[0], step[1], step[2]}},
          {"data", base64(q.data(), q.size() * 2)}};
}

struct Mesh_arrays {
  std::vector<double> positions;       // 3 per vertex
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
    for (int k = 0; k < 3; ++k) a.positions.push_back(CGAL::to_double(p[k]));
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
      const double d = a.positions[3 * vs[i] + k] - a.positions[3 * vs[i - 1] + k];
      s += d * d;
    }
    length += std::sqrt(s);
  }
  return length;
}

using Vertex_pair = std::pair<std::uint32_t, std::uint32_t>;  // an edge, the smaller vertex first

// The edges `edges` of the report (its key `key`), each checked to be an edge of the mesh; `item`
// names one in the messages.
std::vector<Vertex_pair> edge_list(const Mesh& mesh, const Json& edges, const std::string& key,
                                   const std::string& item) {
  std::vector<Vertex_pair> out;
  if (!edges.is_array()) throw Invalid_report_error("the report's '" + key + "' is not an array");
  out.reserve(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::string w = "the report's " + item + " " + std::to_string(i);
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

// The report's `feature_coverage.edges` (the feature edges, theta > rho); none if the report has no
// such list.
std::vector<Vertex_pair> feature_edges(const Mesh& mesh, const Json& report) {
  auto coverage = report.find("feature_coverage");
  if (coverage == report.end() || !coverage->is_object() || !coverage->contains("edges")) return {};
  return edge_list(mesh, (*coverage)["edges"], "feature_coverage.edges", "feature edge");
}

// The report's `feature_coverage.off_straight_chains` (the feature edges on no straight chain, the
// share of the feature weight they hold, and whether the tool warned of it) for the viewer's layer;
// null if the report has none.
Json off_chains_json(const Mesh& mesh, const Json& report) {
  auto coverage = report.find("feature_coverage");
  if (coverage == report.end() || !coverage->is_object() || !coverage->contains("off_straight_chains")) return {};
  const Json& off = (*coverage)["off_straight_chains"];
  if (!off.is_object() || !off.contains("edges"))
    throw Invalid_report_error("the report's 'feature_coverage.off_straight_chains' is not an object with 'edges'");
  std::vector<std::uint32_t> pairs;
  for (const Vertex_pair& e :
       edge_list(mesh, off["edges"], "feature_coverage.off_straight_chains.edges", "feature edge off the chains"))
    pairs.insert(pairs.end(), {e.first, e.second});
  const Json weight = off.contains("weight") && off["weight"].is_number() ? off["weight"] : Json();
  return {{"min_edges", off.value("min_edges", 0)},
          {"weight", weight},
          {"warning", weight.is_number() && weight.get<double>() > zigzag_warning_share},
          {"count", pairs.size() / 2},
          {"edges", uint_array(pairs)}};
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
          {"positions", q16_points(a.positions)},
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
  data["off_chains"] = off_chains_json(mesh, report);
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
  for (const Stage_result& s : r.stages) {
    Json stage = {{"name", s.name},
                  {"cost", s.cost},
                  {"patches", s.patches},
                  {"t_junctions", s.t_junctions},
                  {"feature_coverage", s.coverage.covered},
                  {"ms", s.ms}};
    if (!s.paths.empty() && !s.face_patch.empty()) {  // with --stages: the stage can be shown
      Json stage_paths = Json::array();
      for (const qmp::Path_snapshot& p : s.paths)
        stage_paths.push_back({{"vertices", p.vertices},
                               {"kind", qmp::to_string(p.kind)},
                               {"end", qmp::to_string(p.end)},
                               {"cost", p.cost}});
      stage["paths"] = std::move(stage_paths);
      stage["face_patch"] = s.face_patch;
    }
    stages.push_back(std::move(stage));
  }
  report["stages"] = std::move(stages);
  Json curves = Json::array();
  for (const auto& c : r.feature_curves) curves.push_back({{"vertices", c.vertices}, {"type", qmp::to_string(c.type)}});
  report["feature_curves"] = std::move(curves);
  report["feature_coverage"] = {{"weight", r.coverage.covered},
                                {"edges", r.feature_edges},
                                {"off_straight_chains",
                                 {{"min_edges", straight_chain_min_edges},
                                  {"weight", r.off_straight_chains},
                                  {"edges", r.feature_edges_off_chains}}}};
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
namespace {

// The sample lattices thinned for the page to at most about this many points: a few per pixel of
// a full-screen view, so that the page of a 100k-quad mesh stays within 10 MB and is drawn in
// seconds even by a software renderer.
constexpr double fit_display_points = 120000;

// A unit normal in two 16-bit numbers (the octahedral map: the normal divided by its L1 norm,
// the lower half folded over the upper), decoded by the page; the error is about 0.003 degree,
// well below what reflection lines (the zebra mode) show.
void push_octahedral(const qmp::bspline::Point_3& n, std::vector<std::uint16_t>& out) {
  const double l1 = std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2]);
  double x = l1 > 0 ? n[0] / l1 : 0, y = l1 > 0 ? n[1] / l1 : 0;
  if (l1 > 0 && n[2] < 0) {
    const double fx = (1 - std::abs(y)) * (x >= 0 ? 1 : -1), fy = (1 - std::abs(x)) * (y >= 0 ? 1 : -1);
    x = fx;
    y = fy;
  }
  for (double c : {x, y}) out.push_back(static_cast<std::uint16_t>(std::lround((c * 0.5 + 0.5) * 65535)));
}

// The normal of the sampled surface at lattice sample (u, v), from the neighbouring samples of the
// whole lattice (central differences, one-sided on the border): the surfaces' own normals to the
// sampling's accuracy, each patch's own on its border, so that a jump across a join shows. Where
// the lattice collapses (a degenerate corner), the normal of the next sample inwards.
qmp::bspline::Point_3 lattice_normal(const qmp::bspline::Surface_samples& s, int u, int v) {
  for (int inward = 0; inward < 3; ++inward) {
    const int uu = std::min(std::max(u + (u == 0 ? inward : -inward), 0), s.columns - 1);
    const int vv = std::min(std::max(v + (v == 0 ? inward : -inward), 0), s.rows - 1);
    auto at = [&s](int i, int j) { return s.points[static_cast<std::size_t>(j) * s.columns + i]; };
    const int u0 = std::max(uu - 1, 0), u1 = std::min(uu + 1, s.columns - 1);
    const int v0 = std::max(vv - 1, 0), v1 = std::min(vv + 1, s.rows - 1);
    const qmp::bspline::Point_3 du = at(u1, vv) - at(u0, vv), dv = at(uu, v1) - at(uu, v0);
    const qmp::bspline::Point_3 n(du[1] * dv[2] - du[2] * dv[1], du[2] * dv[0] - du[0] * dv[2],
                                  du[0] * dv[1] - du[1] * dv[0]);
    if (n.norm() > 1e-12 * du.norm() * dv.norm() && n.norm() > 0) return n;
  }
  return qmp::bspline::Point_3(0, 0, 0);
}

}  // namespace

void write_fit_html(std::ostream& out, const std::string& input, const std::string& method, const Partition_outcome& r,
                    const qmp::bspline::Deviation_report& d) {
  const Mesh_arrays a = mesh_arrays(r.mesh);
  Json data = partition_data(r.mesh, a, view_report(input, method, r));
  data["kind"] = "fit";
  // Thin the lattices: every k-th sample, the last row and column kept.
  std::size_t total = 0;
  for (const auto& s : d.surface_samples) total += s.points.size();
  if (total == 0 && d.samples > 0) throw std::logic_error("write_fit_html needs the samples (keep_samples(true))");
  const int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(total) / fit_display_points))));
  std::vector<double> positions;
  std::vector<std::uint16_t> normals;
  std::vector<std::uint8_t> deviation;  // 0 .. 255 = 0 .. max
  std::vector<std::uint32_t> lattices;  // columns and rows of each thinned lattice: the page makes its quads
  for (const auto& s : d.surface_samples) {
    std::vector<int> us, vs;
    for (int u = 0; u < s.columns; u += stride) us.push_back(u);
    if (us.back() != s.columns - 1) us.push_back(s.columns - 1);
    for (int v = 0; v < s.rows; v += stride) vs.push_back(v);
    if (vs.back() != s.rows - 1) vs.push_back(s.rows - 1);
    for (int v : vs)
      for (int u : us) {
        const std::size_t i = static_cast<std::size_t>(v) * s.columns + u;
        for (int k = 0; k < 3; ++k) positions.push_back(s.points[i][k]);
        push_octahedral(lattice_normal(s, u, v), normals);
        deviation.push_back(
            d.max > 0 ? static_cast<std::uint8_t>(std::lround(255 * std::min(s.distances[i] / d.max, 1.0))) : 0);
      }
    lattices.insert(lattices.end(), {static_cast<std::uint32_t>(us.size()), static_cast<std::uint32_t>(vs.size())});
  }
  data["fit"] = {{"positions", q16_points(positions)},
                 {"normals", {{"type", "oct16"}, {"data", base64(normals.data(), normals.size() * 2)}}},
                 {"deviation", {{"type", "u8"}, {"data", base64(deviation.data(), deviation.size())}}},
                 {"lattices", uint_array(lattices)},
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
