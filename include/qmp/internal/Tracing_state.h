// What the tracing knows of the mesh between runs of the engine: when each vertex was traced, the
// path of each edge, the paths themselves, and one log of changes that the stages which try an
// edit and take it back (path flipping, cuts, flat path removal) share.
#ifndef QMP_INTERNAL_TRACING_STATE_H
#define QMP_INTERNAL_TRACING_STATE_H

#include <qmp/internal/Quad_topology.h>
#include <qmp/partition_types.h>

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

namespace qmp {
namespace internal {

/// One particle's track: the vertices from its seed, with the time it reached each.
struct Path_record {
  std::vector<int> vertices;
  std::vector<double> times;  // exact integers under Constant_speed (below 2^53)
  Path_kind kind = Path_kind::extraordinary;
  Path_end end = Path_end::running;
  int first_halfedge = -1;      // the seed edge, from the seed vertex
  int lost_halfedge = -1;       // for a particle stopped inside an edge kept by the other one: that edge,
                                // from the path's last vertex (path flipping resumes it from there)
  std::size_t fixed_edges = 0;  // leading edges that are a feature curve: never flipped nor removed
  bool free_end = false;        // a feature curve whose particle starts at its last vertex

  int seed() const { return vertices.front(); }
  int last() const { return vertices.back(); }
  std::size_t number_of_edges() const { return vertices.size() - 1; }
};

/// A particle placed on its first edge, waiting for the next trace.
struct Pending_particle {
  int path;
  int halfedge;
};

/// The tracing state. Every write goes through `set_edge_path()`, `set_vertex_time()`,
/// `path_to_change()` and `new_path()`; between `begin_changes()` and `undo_changes()` /
/// `commit_changes()` they are logged, so that an edit of any stage can be taken back exactly.
/// The log also tells which vertices and edges an edit touched (`changed_edges()`,
/// `changed_vertices()`), which is what flipping needs to know which cached evaluations are stale.
class Tracing_state {
 public:
  static constexpr double untraced = std::numeric_limits<double>::infinity();
  static constexpr std::size_t first_capacity = 8;  // vertices a new path has room for

  std::vector<double> vertex_time;  // when a vertex was first traced; +infinity if never
  std::vector<int> edge_path;       // the path an edge belongs to, -1 if none
  std::vector<int> in_flight;       // per halfedge: the particle crossing it, -1 (all -1 between runs)
  std::vector<Path_record> paths;

  explicit Tracing_state(const Quad_topology& mesh)
      : vertex_time(mesh.number_of_vertices(), untraced),
        edge_path(mesh.number_of_edges(), -1),
        in_flight(mesh.number_of_halfedges(), -1),
        path_logged_(0) {}

  /// Back to the state just constructed for the same mesh (nothing traced, no path, no log), in
  /// place: the arrays per vertex, edge and halfedge are refilled, not reallocated; the paths and
  /// the logs are released.
  void reset() {
    std::fill(vertex_time.begin(), vertex_time.end(), untraced);
    std::fill(edge_path.begin(), edge_path.end(), -1);
    std::fill(in_flight.begin(), in_flight.end(), -1);
    paths = std::vector<Path_record>();
    logging_ = false;
    paths_before_ = 0;
    transaction_ = 0;
    path_logged_ = std::vector<unsigned>();
    edge_log_ = std::vector<std::pair<int, int>>();
    vertex_log_ = std::vector<std::pair<int, double>>();
    path_log_ = std::vector<std::pair<int, Path_record>>();
    paths_saved_ = 0;
  }

  bool is_traced(int v) const { return vertex_time[v] != untraced; }

  int new_path(int seed, Path_kind kind, double time) {
    Path_record p;
    // room for a few edges from the start: most paths are short, and growing two arrays one vertex
    // at a time was a good part of a trace's cost on small meshes
    p.vertices.reserve(first_capacity);
    p.times.reserve(first_capacity);
    p.vertices.push_back(seed);
    p.times.push_back(time);
    p.kind = kind;
    paths.push_back(std::move(p));
    return static_cast<int>(paths.size()) - 1;
  }

  void set_edge_path(int e, int path) {
    if (logging_) edge_log_.emplace_back(e, edge_path[e]);
    edge_path[e] = path;
  }

  void set_vertex_time(int v, double time) {
    if (logging_) vertex_log_.emplace_back(v, vertex_time[v]);
    vertex_time[v] = time;
  }

  /// Path `p`, to be changed: while logging, its state before the first change is saved.
  Path_record& path_to_change(int p) {
    if (logging_ && static_cast<std::size_t>(p) < paths_before_) {
      if (path_logged_.size() < paths_before_) path_logged_.resize(paths_before_, 0);
      if (path_logged_[p] != transaction_) {
        path_logged_[p] = transaction_;
        // the log's records are kept from edit to edit, so that saving a path reuses their arrays
        if (paths_saved_ == path_log_.size()) path_log_.emplace_back();
        path_log_[paths_saved_].first = p;
        path_log_[paths_saved_].second = paths[p];
        ++paths_saved_;
      }
    }
    return paths[p];
  }

  /// Starts logging changes (no log may be open).
  void begin_changes() {
    clear_log();
    logging_ = true;
    paths_before_ = paths.size();
    if (++transaction_ == 0) {  // wrapped around: forget every stamp once every 2^32 edits
      std::fill(path_logged_.begin(), path_logged_.end(), 0u);
      transaction_ = 1;
    }
  }
  /// Takes back every change since `begin_changes()`, paths added included, and closes the log.
  void undo_changes() {
    for (auto it = vertex_log_.rbegin(); it != vertex_log_.rend(); ++it) vertex_time[it->first] = it->second;
    for (auto it = edge_log_.rbegin(); it != edge_log_.rend(); ++it) edge_path[it->first] = it->second;
    // swapped back, so that the record saved keeps the changed path's arrays for the next edit
    for (std::size_t i = paths_saved_; i-- > 0;) std::swap(paths[path_log_[i].first], path_log_[i].second);
    paths.resize(paths_before_);
    clear_log();
  }
  /// Keeps the changes and closes the log.
  void commit_changes() { clear_log(); }

  bool is_logging() const { return logging_; }
  /// The edges and vertices written since `begin_changes()` (with repetitions).
  template <typename F>
  void for_each_changed_edge(const F& f) const {
    for (const auto& c : edge_log_) f(c.first);
  }
  template <typename F>
  void for_each_changed_vertex(const F& f) const {
    for (const auto& c : vertex_log_) f(c.first);
  }
  /// The paths that existed at `begin_changes()` and were handed out by `path_to_change()` since
  /// (each once), then the paths added since; every path an edit may have changed.
  template <typename F>
  void for_each_changed_path(const F& f) const {
    for (std::size_t i = 0; i < paths_saved_; ++i) f(path_log_[i].first);
    for (std::size_t p = paths_before_; p < paths.size(); ++p) f(static_cast<int>(p));
  }

 private:
  void clear_log() {
    edge_log_.clear();
    vertex_log_.clear();
    paths_saved_ = 0;
    logging_ = false;
  }

  bool logging_ = false;
  std::size_t paths_before_ = 0;
  unsigned transaction_ = 0;
  std::vector<unsigned> path_logged_;  // per path: the transaction that saved it
  std::vector<std::pair<int, int>> edge_log_;
  std::vector<std::pair<int, double>> vertex_log_;
  std::vector<std::pair<int, Path_record>> path_log_;  // the first `paths_saved_` are this edit's
  std::size_t paths_saved_ = 0;
};

/// Drops the paths that never crossed an edge (their first edge went to another path): they carry
/// nothing. The others keep their order; `edge_path` follows.
inline void drop_empty_paths(Tracing_state& state) {
  std::vector<int> new_id(state.paths.size(), -1);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < state.paths.size(); ++i) {
    if (state.paths[i].number_of_edges() == 0) continue;
    new_id[i] = static_cast<int>(kept);
    if (kept != i) state.paths[kept] = std::move(state.paths[i]);
    ++kept;
  }
  if (kept == state.paths.size()) return;
  state.paths.resize(kept);
  for (int& p : state.edge_path)
    if (p != -1) p = new_id[p];
}

/// The paths of `state` by vertex indices, in their order.
inline std::vector<Indexed_path> indexed_paths(const Tracing_state& state) {
  std::vector<Indexed_path> result;
  result.reserve(state.paths.size());
  for (const Path_record& r : state.paths) result.push_back({r.vertices, r.kind, r.end});
  return result;
}

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_TRACING_STATE_H
