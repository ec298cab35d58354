// The partition pipeline of the qmp tool: read, validate, trace, cut, check, cost.
#include "cli_common.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/dihedral_angles.h>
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
    "    --method mcg         the motorcycle graph of Eppstein et al. (default; the only method so far)\n";

bool parse_partition_option(const std::vector<std::string>& args, std::size_t& i, Partition_options& options) {
  const std::string& a = args[i];
  auto value = [&]() -> const std::string& {
    if (i + 1 >= args.size()) throw Usage_error("option " + a + " needs a value");
    return args[++i];
  };
  if (a == "--method") {
    options.method = value();
    if (options.method != "mcg") throw Usage_error("unknown method '" + options.method + "' (available: mcg)");
    return true;
  }
  return false;
}

Partition_outcome compute_partition(const std::string& input, const Partition_options& options) {
  (void)options;  // one method so far
  Partition_outcome out;
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&](const char* stage) {
    out.timings_ms.emplace_back(stage, ms_since(clock));
    clock = std::chrono::steady_clock::now();
  };
  qmp::IO::read_quad_mesh(input, out.mesh);
  lap("read");
  qmp::Motorcycle_graph<Mesh> mg(out.mesh);
  lap("validate");
  mg.add_extraordinary_seeds();
  mg.trace();
  lap("trace");
  mg.cut_non_disk_regions();
  lap("cut");

  mg.patch_labels(out.face_patch);
  out.statistics = mg.statistics();
  out.paths = mg.tracing_state().paths;
  std::vector<long long> labels(out.face_patch.begin(), out.face_patch.end());
  std::vector<std::vector<int>> path_vertices;
  for (const qmp::internal::Path_record& p : out.paths) path_vertices.push_back(p.vertices);
  const qmp::Partition_check check = qmp::internal::check_partition(mg.topology(), labels, &path_vertices);
  if (!check.valid) throw qmp::Partition_failure(input + ": the partition is not structured: " + check.message);
  lap("check");

  std::vector<double> theta(num_edges(out.mesh));
  qmp::compute_dihedral_angles(out.mesh,
                               boost::make_iterator_property_map(theta.begin(), get(boost::edge_index, out.mesh)));
  std::vector<double> angles;
  for (const std::vector<int>& vs : path_vertices) {
    angles.clear();
    for (std::size_t k = 1; k < vs.size(); ++k) {
      const auto h = halfedge(Mesh::Vertex_index(vs[k - 1]), Mesh::Vertex_index(vs[k]), out.mesh).first;
      angles.push_back(theta[edge(h, out.mesh)]);
    }
    out.path_costs.push_back(qmp::path_cost(angles.begin(), angles.end(), out.cost_parameters));
    out.cost += out.path_costs.back();
  }
  for (Mesh::Edge_index e : edges(out.mesh)) out.border_edges += is_border(e, out.mesh);
  lap("cost");
  return out;
}

}  // namespace qmp_cli
