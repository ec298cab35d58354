// Motorcycle tracing: particles moving straight along the edges of a quad mesh (paper, section
// 3.1 and 3.3; Eppstein, Goodrich, Kim, Tamstorf, "Motorcycle graphs: canonical quad mesh
// partitioning", SGP 2008).
//
// One engine, driven by an event queue (`boost::heap::d_ary_heap`), traces every variant: the time a
// particle takes to cross an edge comes from a speed policy. `Constant_speed` crosses every edge in
// one unit of integer time and gives the canonical motorcycle graph; the speed-controlled variant of
// the paper is the same engine with another policy.
//
// Rules, for a particle arriving at vertex v at time T along edge e:
//  - if a particle left v along e before and is still on e (they meet inside e), both stop; e joins
//    the path of the one that entered it first (ties: `Seed_order`), the other path ends before e;
//  - otherwise e joins the particle's path, and the particle stops if v is on the border, or was
//    traced before (extraordinary vertices and path vertices, the particle's own included);
//  - particles reaching an untraced vertex at the same time: two from opposite directions both
//    stop; two from perpendicular directions follow the right-hand rule (below); three or more
//    all stop;
//  - a particle alone at an untraced interior vertex of valence 4 goes on along the straight edge.
// Right-hand rule, exact on the mesh orientation: of the two incoming edges, let f be the face that
// contains both, with its vertices in its own counter-clockwise order (..., x, v, y, ...). The
// particle coming from x goes on, the one coming from y stops.
//
// Events at the same time and vertex are processed together, which makes the result independent of
// the order of vertices, faces and seeds (the queue breaks time ties by vertex index, but groups at
// different vertices do not interact at equal times).
#ifndef QMP_MOTORCYCLE_TRACING_H
#define QMP_MOTORCYCLE_TRACING_H

#include <qmp/internal/Quad_topology.h>

#include <boost/heap/d_ary_heap.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace qmp {

/// What a path traces: the motorcycle graph proper (from an extraordinary vertex), a feature curve
/// of one of the paper's types (section 4.3) with the tracing that continues it, or a cut added to
/// make every patch a disk.
enum class Path_kind { extraordinary, cut, feature_type1, feature_type2, feature_type3, feature_closed };

/// How a path ended.
enum class Path_end {
  running,        ///< not traced yet
  boundary,       ///< reached the border of the mesh
  t_junction,     ///< reached a vertex already on a path (its own included)
  collision,      ///< met another particle head-on (inside an edge or at a vertex), or three or more met
  extraordinary   ///< reached an extraordinary vertex
};

inline const char* to_string(Path_kind k) {
  switch (k) {
    case Path_kind::extraordinary: return "extraordinary";
    case Path_kind::cut: return "cut";
    case Path_kind::feature_type1: return "feature_type1";
    case Path_kind::feature_type2: return "feature_type2";
    case Path_kind::feature_type3: return "feature_type3";
    case Path_kind::feature_closed: return "feature_closed";
  }
  return "?";
}

inline const char* to_string(Path_end e) {
  switch (e) {
    case Path_end::running: return "running";
    case Path_end::boundary: return "boundary";
    case Path_end::t_junction: return "t_junction";
    case Path_end::collision: return "collision";
    case Path_end::extraordinary: return "extraordinary";
  }
  return "?";
}

/// Speed policy of the motorcycle graph: every edge takes one unit of exact integer time.
/// A speed policy provides `Time` (an ordered arithmetic type) and `Time travel_time(int h) const`,
/// the time to cross halfedge `h` of the mesh's `internal::Quad_topology` numbering, >= 0.
struct Constant_speed {
  using Time = std::int64_t;
  Time travel_time(int /*halfedge*/) const { return 1; }
};

namespace internal {

/// One particle's track: the vertices from its seed, with the time it reached each.
struct Path_record {
  std::vector<int> vertices;
  std::vector<double> times;  // exact integers under Constant_speed (below 2^53)
  Path_kind kind = Path_kind::extraordinary;
  Path_end end = Path_end::running;
  int first_halfedge = -1;  // the seed edge, from the seed vertex
  int lost_halfedge = -1;   // for a particle stopped inside an edge kept by the other one: that edge,
                            // from the path's last vertex (path flipping resumes it from there)
  std::size_t fixed_edges = 0;  // leading edges that are a feature curve: never flipped nor removed
  bool free_end = false;        // a feature curve whose particle starts at its last vertex

  int seed() const { return vertices.front(); }
  int last() const { return vertices.back(); }
  std::size_t number_of_edges() const { return vertices.size() - 1; }
};

/// What the tracing knows of the mesh between runs of the engine.
struct Tracing_state {
  std::vector<double> vertex_time;  // when a vertex was first traced; +infinity if never
  std::vector<int> edge_path;       // the path an edge belongs to, -1 if none
  std::vector<int> in_flight;       // per halfedge: the particle crossing it, -1 (all -1 between runs)
  std::vector<Path_record> paths;

  static constexpr double untraced = std::numeric_limits<double>::infinity();

  explicit Tracing_state(const Quad_topology& mesh)
      : vertex_time(mesh.number_of_vertices(), untraced),
        edge_path(mesh.number_of_edges(), -1),
        in_flight(mesh.number_of_halfedges(), -1) {}

  bool is_traced(int v) const { return vertex_time[v] != untraced; }

  int new_path(int seed, Path_kind kind, double time) {
    Path_record p;
    p.vertices.push_back(seed);
    p.times.push_back(time);
    p.kind = kind;
    paths.push_back(std::move(p));
    return static_cast<int>(paths.size()) - 1;
  }
};

/// The event-driven tracer. `SeedOrder` is a strict order on path ids, `prefer(a, b)` true when the
/// path a keeps an edge on which it meets b head-on, both having entered the edge at the same time.
template <typename SpeedPolicy, typename SeedOrder>
class Tracing_engine {
 public:
  using Time = typename SpeedPolicy::Time;

  Tracing_engine(const Quad_topology& mesh, Tracing_state& state, const SpeedPolicy& speed, const SeedOrder& prefer)
      : mesh_(mesh), state_(state), speed_(speed), prefer_(prefer) {}

  /// Starts the particle of `path` along halfedge `h` (whose source is the path's last vertex) at
  /// time `departure`. A particle whose first edge is already on a path does not start.
  void launch(int path, int h, Time departure) {
    Path_record& record = state_.paths[path];
    if (record.vertices.size() == 1) record.first_halfedge = h;
    if (state_.edge_path[Quad_topology::edge(h)] != -1) {
      record.end = Path_end::t_junction;
      return;
    }
    record.end = Path_end::running;
    record.lost_halfedge = -1;
    particles_.push_back(Particle{path, h, departure, departure + speed_.travel_time(h), 0, true});
    const int p = static_cast<int>(particles_.size()) - 1;
    state_.in_flight[h] = p;
    queue_.push(Event{particles_[p].arrival, mesh_.target[h], p, 0});
  }

  /// Moves every launched particle until all have stopped.
  void run() {
    while (!queue_.empty()) {
      const Event top = queue_.top();
      queue_.pop();
      if (!is_current(top)) continue;
      group_.clear();
      group_.push_back(top.particle);
      while (!queue_.empty() && queue_.top().time == top.time && queue_.top().vertex == top.vertex) {
        const Event e = queue_.top();
        queue_.pop();
        if (is_current(e)) group_.push_back(e.particle);
      }
      arrive(top.vertex, top.time);
    }
  }

  /// Vertices this engine traced and edges it gave to paths: what an undo must reset.
  const std::vector<int>& traced_vertices() const { return traced_log_; }
  const std::vector<int>& claimed_edges() const { return claimed_log_; }

 private:
  struct Particle {
    int path;
    int halfedge;  // the edge being crossed, from its source
    Time departure, arrival;
    unsigned leg;  // number of edges crossed so far: tells current events from stale ones
    bool active;
  };
  struct Event {
    Time time;
    int vertex;
    int particle;
    unsigned leg;
  };
  struct Later {  // min-heap on (time, vertex, particle)
    bool operator()(const Event& a, const Event& b) const {
      if (a.time != b.time) return a.time > b.time;
      if (a.vertex != b.vertex) return a.vertex > b.vertex;
      return a.particle > b.particle;
    }
  };

  bool is_current(const Event& e) const {
    const Particle& p = particles_[e.particle];
    return p.active && p.leg == e.leg;
  }

  void mark_traced(int v, Time t) {
    if (state_.vertex_time[v] == Tracing_state::untraced) {
      state_.vertex_time[v] = static_cast<double>(t);
      traced_log_.push_back(v);
    }
  }

  // The particle completes its edge: the edge and its far vertex join its path.
  void complete_edge(int p, Time t) {
    Particle& particle = particles_[p];
    const int h = particle.halfedge;
    Path_record& record = state_.paths[particle.path];
    record.vertices.push_back(mesh_.target[h]);
    record.times.push_back(static_cast<double>(t));
    state_.edge_path[Quad_topology::edge(h)] = particle.path;
    claimed_log_.push_back(Quad_topology::edge(h));
    state_.in_flight[h] = -1;
  }

  void stop(int p, Path_end end) {
    Particle& particle = particles_[p];
    particle.active = false;
    if (state_.in_flight[particle.halfedge] == p) state_.in_flight[particle.halfedge] = -1;
    state_.paths[particle.path].end = end;
  }

  void go_on(int p, Time t) {
    Particle& particle = particles_[p];
    const int h = mesh_.straight(particle.halfedge);
    if (state_.edge_path[Quad_topology::edge(h)] != -1) {  // cannot happen at an untraced vertex
      stop(p, Path_end::t_junction);
      return;
    }
    particle.halfedge = h;
    particle.departure = t;
    particle.arrival = t + speed_.travel_time(h);
    ++particle.leg;
    state_.in_flight[h] = p;
    queue_.push(Event{particle.arrival, mesh_.target[h], p, particle.leg});
  }

  void arrive(int v, Time t) {
    arrivals_.clear();
    for (int p : group_) {
      const int h = particles_[p].halfedge;
      const int q = state_.in_flight[h ^ 1];
      if (q == -1 || q == p) {
        arrivals_.push_back(p);
        continue;
      }
      // p and q meet inside the edge: the one that entered it first keeps it.
      const Particle &pp = particles_[p], &pq = particles_[q];
      const bool p_keeps = pp.departure != pq.departure ? pp.departure < pq.departure
                                                        : prefer_(pp.path, pq.path);
      const int keeper = p_keeps ? p : q, loser = p_keeps ? q : p;
      complete_edge(keeper, p_keeps ? t : pq.arrival);
      state_.paths[particles_[loser].path].lost_halfedge = particles_[loser].halfedge;
      stop(p, Path_end::collision);
      stop(q, Path_end::collision);
    }
    if (arrivals_.empty()) return;
    for (int p : arrivals_) complete_edge(p, t);

    if (mesh_.on_border[v] || state_.is_traced(v)) {
      // Every trace so far happened at a time <= t, and arrivals at (t, v) are all in this group:
      // a traced vertex was traced before.
      const Path_end end = mesh_.on_border[v]         ? Path_end::boundary
                           : mesh_.is_extraordinary(v) ? Path_end::extraordinary
                                                       : Path_end::t_junction;
      mark_traced(v, t);
      for (int p : arrivals_) stop(p, end);
      return;
    }
    mark_traced(v, t);
    if (arrivals_.size() == 1) {
      go_on(arrivals_[0], t);
    } else if (arrivals_.size() == 2) {
      const int a = arrivals_[0], b = arrivals_[1];
      const int ha = particles_[a].halfedge, hb = particles_[b].halfedge;
      if (mesh_.straight(ha) == (hb ^ 1)) {  // head-on at the vertex
        stop(a, Path_end::collision);
        stop(b, Path_end::collision);
      } else {
        // ha = (x -> v) in face f means next(ha) = (v -> y): a comes from x and goes on.
        const bool a_goes_on = mesh_.next[ha] == (hb ^ 1);
        stop(a_goes_on ? b : a, Path_end::t_junction);
        go_on(a_goes_on ? a : b, t);
      }
    } else {
      for (int p : arrivals_) stop(p, Path_end::collision);
    }
  }

  const Quad_topology& mesh_;
  Tracing_state& state_;
  SpeedPolicy speed_;
  const SeedOrder& prefer_;
  std::vector<Particle> particles_;
  boost::heap::d_ary_heap<Event, boost::heap::arity<4>, boost::heap::compare<Later>> queue_;
  std::vector<int> group_, arrivals_, traced_log_, claimed_log_;
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_MOTORCYCLE_TRACING_H
