// Path flipping (paper, section 4.2): local changes of the blocking relations at junctions.
//
// The PF operation at the k-th vertex v_k (k >= 1) of a path W = <v_0, ..., v_m> whose end vertex is
// not extraordinary truncates W to <v_0, ..., v_k> and resumes the particles of the paths that had
// stopped on the removed part {v_k, ..., v_m}, under the same rules and speeds, until they stop
// again. The truncated end does not block (the paper's "infinitesimally truncated" end, Fig. 6):
// a path that had stopped at v_k may now pass through it, and W then ends on it.
//
// Resuming a particle replays its last step: a particle that stopped at a vertex crosses its last
// edge again, arriving at the same time, so that simultaneous arrivals, head-on meetings and the
// right-hand rule are decided again among the freed particles; a particle that stopped inside an
// edge the other particle kept re-enters that edge. The paths that are not freed are complete and
// block wherever they are. This covers every junction of the paper: a T or + junction at an
// intermediate vertex (two freed paths colliding head-on at v_k collide again and stay), the
// coincident T at the end vertex (k = m: the others meet again without W), and four paths meeting at
// the end vertex, where the three others all stop again: a no-op.
//
// Greedy search (the paper's choice) enumerates every PF operation at every junction, evaluates
// each by applying it locally (only the truncated tail and the freed paths change, and only they are
// re-traced and re-costed) and undoing it, applies the one that lowers G_W most, and repeats until
// none lowers it. Random search tries operations in a seeded random order and keeps the first that
// lowers G_W. Either way G_W never rises, and an operation whose result would not be a structured
// partition (checked on the regions it touched) is not applied.
#ifndef QMP_PATH_FLIPPING_H
#define QMP_PATH_FLIPPING_H

#include <qmp/cut_non_disk_regions.h>
#include <qmp/motorcycle_tracing.h>
#include <qmp/path_cost.h>

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <functional>
#include <limits>
#include <random>
#include <vector>

namespace qmp {

enum class Flip_search { greedy, random };

/// One applied PF operation, as the visitor of `Flip_options` sees it.
struct Flip_step {
  std::size_t iteration;  ///< 1 for the first applied operation
  double cost;            ///< G_W after it
  int path;               ///< the truncated path
  int vertex;             ///< the vertex index where it was truncated
};

struct Flip_options {
  Path_cost_parameters cost;
  Flip_search search = Flip_search::greedy;
  unsigned random_seed = 0;
  std::size_t max_iterations = std::numeric_limits<std::size_t>::max();
  std::function<void(const Flip_step&)> visitor;  ///< called after each applied operation
};

struct Flip_statistics {
  std::size_t iterations = 0;            ///< operations applied
  std::size_t candidates_evaluated = 0;  ///< operations applied and undone to measure them
  double cost_before = 0, cost_after = 0;
};

namespace internal {

/// The cost F(W) of the path `p`, from the dihedral angle of each edge (by edge index).
inline double path_cost(const Quad_topology& m, const Path_record& p, const std::vector<double>& theta,
                        const Path_cost_parameters& c) {
  double sum = 0;
  int flat = 0;
  for (std::size_t k = 1; k < p.vertices.size(); ++k) {
    int h = m.out[p.vertices[k - 1]];
    while (m.target[h] != p.vertices[k]) h = m.next_around_source(h);
    const double t = theta[h >> 1];
    sum += t;
    flat += t <= c.epsilon;
  }
  return -sum + c.alpha * flat;
}

template <typename SpeedPolicy, typename SeedOrder>
class Path_flipper {
 public:
  using Time = typename SpeedPolicy::Time;

  Path_flipper(const Quad_topology& mesh, Tracing_state& state, const std::vector<double>& theta,
               const SpeedPolicy& speed, const SeedOrder& prefer, const Path_cost_parameters& cost)
      : m_(mesh), s_(state), theta_(theta), speed_(speed), prefer_(prefer), cost_(cost), cutter_(mesh, state) {}

  double total_cost() const {
    double g = 0;
    for (const Path_record& p : s_.paths) g += path_cost(m_, p, theta_, cost_);
    return g;
  }

  Flip_statistics run(const Flip_options& options) {
    Flip_statistics stats;
    double g = total_cost();
    stats.cost_before = g;
    std::mt19937 rng(options.random_seed);
    while (stats.iterations < options.max_iterations) {
      std::vector<Candidate> candidates = enumerate();
      bool applied = false;
      if (options.search == Flip_search::greedy) {
        // An operation changes only what its re-tracing touched; a candidate whose footprint the
        // last applied operation did not touch would be evaluated to the same result: reuse it.
        for (Candidate& c : candidates) {
          auto it = cache_.find(key(c));
          if (it == cache_.end() || it->second.vertex != s_.paths[c.path].vertices[c.position]) {
            Cached entry;
            entry.delta = apply(c);
            entry.vertex = s_.paths[c.path].vertices[c.position];
            entry.footprint = footprint_;
            undo();
            ++stats.candidates_evaluated;
            it = cache_.insert_or_assign(key(c), std::move(entry)).first;
          }
          c.delta = it->second.rejected ? 0. : it->second.delta;
        }
        std::stable_sort(candidates.begin(), candidates.end(),
                         [](const Candidate& a, const Candidate& b) { return a.delta < b.delta; });
        for (const Candidate& c : candidates) {
          if (!(c.delta < -improvement)) break;
          const double delta = apply(c);
          if (touched_regions_are_grids()) {
            forget_touched_candidates();
            keep(options, stats, g, delta, c);
            applied = true;
            break;
          }
          undo();
          cache_[key(c)].rejected = true;  // until something near it changes
        }
      } else {
        std::shuffle(candidates.begin(), candidates.end(), rng);
        for (const Candidate& c : candidates) {
          const double delta = apply(c);
          ++stats.candidates_evaluated;
          if (delta < -improvement && touched_regions_are_grids()) {
            keep(options, stats, g, delta, c);
            applied = true;
            break;
          }
          undo();
        }
      }
      if (!applied) break;
    }
    stats.cost_after = g;
    return stats;
  }

  /// Applies the PF operation at vertex `position` of path `path` alone, whatever its cost, if it is
  /// an operation (position >= 1, the path's end not extraordinary) and keeps the partition
  /// structured. Returns whether it was applied.
  bool flip(int path, int position) {
    if (path < 0 || static_cast<std::size_t>(path) >= s_.paths.size()) return false;
    const Path_record& w = s_.paths[path];
    if (position < 1 || static_cast<std::size_t>(position) >= w.vertices.size() ||
        static_cast<std::size_t>(position) < w.fixed_edges || w.fixed_edges == w.number_of_edges() ||
        m_.is_extraordinary(w.last()))
      return false;
    enumerate();
    apply(Candidate{path, position});
    if (!touched_regions_are_grids()) {
      undo();
      return false;
    }
    commit();
    return true;
  }

 protected:
  struct Candidate {
    int path;
    int position;  // k: truncate after vertices[k]
    double delta = 0;
  };
  struct Cached {
    double delta = 0;
    int vertex = -1;        // v_k when evaluated
    bool rejected = false;  // applying it broke a region
    std::vector<int> footprint;
  };
  static std::uint64_t key(const Candidate& c) {
    return (static_cast<std::uint64_t>(c.path) << 32) | static_cast<std::uint32_t>(c.position);
  }

  // After an operation is applied, before its logs are cleared: drop the cached candidates whose
  // footprint contains a vertex whose status, or an incident edge's owner, the operation changed.
  void forget_touched_candidates() {
    if (changed_stamp_.size() != static_cast<std::size_t>(m_.number_of_vertices()))
      changed_stamp_.assign(m_.number_of_vertices(), 0);
    ++stamp_;
    for (const auto& e : edge_log_) changed_stamp_[m_.target[2 * e.first]] = changed_stamp_[m_.target[2 * e.first + 1]] = stamp_;
    for (int e : engine_claimed_) changed_stamp_[m_.target[2 * e]] = changed_stamp_[m_.target[2 * e + 1]] = stamp_;
    for (const auto& v : vertex_log_) changed_stamp_[v.first] = stamp_;
    for (int v : engine_traced_) changed_stamp_[v] = stamp_;
    for (auto it = cache_.begin(); it != cache_.end();) {
      const std::vector<int>& f = it->second.footprint;
      if (std::any_of(f.begin(), f.end(), [&](int v) { return changed_stamp_[v] == stamp_; }))
        it = cache_.erase(it);
      else
        ++it;
    }
  }
  // A change is: G_W must drop by more than rounding noise.
  static constexpr double improvement = 1e-9;

  // Keeps the applied operation `c`, which changed G_W by `delta`.
  void keep(const Flip_options& o, Flip_statistics& stats, double& g, double delta, const Candidate& c) {
    commit();
    g += delta;
    ++stats.iterations;
    if (o.visitor) o.visitor(Flip_step{stats.iterations, g, c.path, s_.paths[c.path].vertices[c.position]});
  }

  // Every (path, k) where k >= 1, the path's end is not extraordinary, and another path ends at v_k.
  std::vector<Candidate> enumerate() {
    ending_at_.assign(m_.number_of_vertices(), std::vector<int>());
    for (std::size_t p = 0; p < s_.paths.size(); ++p) ending_at_[s_.paths[p].last()].push_back(static_cast<int>(p));
    std::vector<Candidate> result;
    for (std::size_t p = 0; p < s_.paths.size(); ++p) {
      const Path_record& w = s_.paths[p];
      // cuts keep every region a disk; a path that is all feature curve is fixed
      if (w.kind == Path_kind::cut || w.fixed_edges == w.number_of_edges() || m_.is_extraordinary(w.last())) continue;
      for (std::size_t k = std::max<std::size_t>(1, w.fixed_edges); k < w.vertices.size(); ++k) {
        const std::vector<int>& e = ending_at_[w.vertices[k]];
        if (std::any_of(e.begin(), e.end(), [&](int q) { return q != static_cast<int>(p); }))
          result.push_back(Candidate{static_cast<int>(p), static_cast<int>(k)});
      }
    }
    return result;
  }

  int halfedge_between(int a, int b) const {
    int h = m_.out[a];
    while (m_.target[h] != b) h = m_.next_around_source(h);
    return h;
  }

  void set_owner(int e, int owner) {
    edge_log_.push_back({e, s_.edge_path[e]});
    s_.edge_path[e] = owner;
  }
  void save_path(int p) { path_log_.push_back({p, s_.paths[p]}); }

  // Applies the PF operation; returns the change of G_W. `undo()` or `commit()` must follow.
  double apply(const Candidate& c) {
    edge_log_.clear();
    vertex_log_.clear();
    path_log_.clear();
    touched_edges_.clear();
    Path_record& w = s_.paths[c.path];
    const std::vector<int> tail(w.vertices.begin() + c.position, w.vertices.end());  // v_k .. v_m
    footprint_ = tail;
    std::vector<int> freed;
    for (int v : tail)
      for (int q : ending_at_[v])
        if (q != c.path && std::find(freed.begin(), freed.end(), q) == freed.end()) freed.push_back(q);
    double before = path_cost(m_, w, theta_, cost_);
    for (int q : freed) before += path_cost(m_, s_.paths[q], theta_, cost_);

    // truncate W
    save_path(c.path);
    for (std::size_t j = tail.size() - 1; j >= 1; --j) {
      const int e = halfedge_between(tail[j - 1], tail[j]) >> 1;
      set_owner(e, -1);
      touched_edges_.push_back(e);
    }
    w.vertices.resize(static_cast<std::size_t>(c.position) + 1);
    w.times.resize(w.vertices.size());
    w.end = Path_end::t_junction;
    w.lost_halfedge = -1;
    // take back the last step of each freed particle
    struct Launch {
      int path, halfedge;
      double departure;
    };
    std::vector<Launch> launches;
    std::vector<std::size_t> resumed_from;
    for (int q : freed) {
      save_path(q);
      Path_record& r = s_.paths[q];
      resumed_from.push_back(r.vertices.size() >= 2 ? r.vertices.size() - 2 : 0);
      if (r.lost_halfedge != -1) {
        // stopped inside an edge: re-enter it, unless a path that stays holds it
        const int e = r.lost_halfedge >> 1;
        if (s_.edge_path[e] == -1) {
          launches.push_back({q, r.lost_halfedge, r.times.back()});
          touched_edges_.push_back(e);
        }
      } else if (r.number_of_edges() <= r.fixed_edges) {
        // a feature curve whose particle had not left its free end (its first edge was taken):
        // start it again from there
        const int v = r.last();
        if (r.free_end && r.vertices.size() >= 2 && m_.is_regular_interior(v)) {
          const int h = m_.straight(halfedge_between(r.vertices[r.vertices.size() - 2], v));
          if (s_.edge_path[h >> 1] == -1) launches.push_back({q, h, r.times.back()});
        }
      } else if (r.vertices.size() >= 2) {
        const int h = halfedge_between(r.vertices[r.vertices.size() - 2], r.vertices.back());
        set_owner(h >> 1, -1);
        touched_edges_.push_back(h >> 1);
        r.vertices.pop_back();
        r.times.pop_back();
        launches.push_back({q, h, r.times.back()});
      }
    }
    // The tail's vertices are traced only where a remaining path holds an edge (W's truncated end
    // does not count) or where they are extraordinary.
    for (int v : tail) {
      if (m_.is_extraordinary(v) || m_.on_border[v]) continue;
      bool held = false;
      int h = m_.out[v];
      for (int i = 0; i < m_.valence[v]; ++i, h = m_.next_around_source(h)) {
        const int owner = s_.edge_path[h >> 1];
        if (owner != -1 && !(owner == c.path && v == tail.front())) held = true;
      }
      const double time = held ? s_.vertex_time[v] : Tracing_state::untraced;
      if (time != s_.vertex_time[v]) {
        vertex_log_.push_back({v, s_.vertex_time[v]});
        s_.vertex_time[v] = time;
      }
    }
    engine_traced_.clear();
    engine_claimed_.clear();
    {
      Tracing_engine<SpeedPolicy, SeedOrder> engine(m_, s_, speed_, prefer_);
      for (const Launch& l : launches) engine.launch(l.path, l.halfedge, static_cast<Time>(l.departure));
      engine.run();
      engine_traced_ = engine.traced_vertices();
      engine_claimed_ = engine.claimed_edges();
    }
    double after = path_cost(m_, w, theta_, cost_);
    for (std::size_t i = 0; i < freed.size(); ++i) {
      const Path_record& r = s_.paths[freed[i]];
      after += path_cost(m_, r, theta_, cost_);
      // what the freed particle went through, and where it stopped
      footprint_.insert(footprint_.end(), r.vertices.begin() + static_cast<std::ptrdiff_t>(resumed_from[i]), r.vertices.end());
    }
    return after - before;
  }

  void undo() {
    for (int e : engine_claimed_) s_.edge_path[e] = -1;
    for (int v : engine_traced_) s_.vertex_time[v] = Tracing_state::untraced;
    for (auto it = vertex_log_.rbegin(); it != vertex_log_.rend(); ++it) s_.vertex_time[it->first] = it->second;
    for (auto it = edge_log_.rbegin(); it != edge_log_.rend(); ++it) s_.edge_path[it->first] = it->second;
    for (auto it = path_log_.rbegin(); it != path_log_.rend(); ++it) s_.paths[it->first] = std::move(it->second);
    clear_logs();
  }

  void commit() { clear_logs(); }

  void clear_logs() {
    edge_log_.clear();
    vertex_log_.clear();
    path_log_.clear();
    engine_traced_.clear();
    engine_claimed_.clear();
  }

  // The regions next to the edges the operation changed are m x n grid disks.
  bool touched_regions_are_grids() {
    std::vector<int> seeds;
    for (const std::vector<int>* edges : {&touched_edges_, &engine_claimed_})
      for (int e : *edges)
        for (int h : {2 * e, 2 * e + 1})
          if (m_.face[h] != Quad_topology::null) seeds.push_back(m_.face[h]);
    return cutter_.regions_are_grids(seeds);
  }

  const Quad_topology& m_;
  Tracing_state& s_;
  const std::vector<double>& theta_;
  SpeedPolicy speed_;
  const SeedOrder& prefer_;
  Path_cost_parameters cost_;
  Region_cutter cutter_;
  std::vector<std::vector<int>> ending_at_;
  std::vector<std::pair<int, int>> edge_log_;
  std::vector<std::pair<int, double>> vertex_log_;
  std::vector<std::pair<int, Path_record>> path_log_;
  std::vector<int> touched_edges_, engine_traced_, engine_claimed_;
  std::vector<int> footprint_;  // vertices the last apply() read or changed
  std::unordered_map<std::uint64_t, Cached> cache_;
  std::vector<unsigned> changed_stamp_;
  unsigned stamp_ = 0;
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_PATH_FLIPPING_H
