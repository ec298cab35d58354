// The event-driven motorcycle tracer (the rules are in motorcycle_tracing.h).
#ifndef QMP_INTERNAL_TRACING_ENGINE_H
#define QMP_INTERNAL_TRACING_ENGINE_H

#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/partition_types.h>

#include <CGAL/assertions.h>
#include <boost/heap/d_ary_heap.hpp>

#include <algorithm>
#include <type_traits>
#include <vector>

namespace qmp {
namespace internal {

/// The event-driven tracer. `SeedOrder` is a strict order on path ids, `prefer(a, b)` true when the
/// path a keeps an edge on which it meets b head-on, both having entered the edge at the same time.
/// The engine holds the speed policy and the order by value: they are small, and the engine may
/// outlive the expressions that made them. Its writes go through the state, so that they are
/// logged when the caller has opened the state's change log.
template <typename SpeedPolicy, typename SeedOrder>
class Tracing_engine {
 public:
  using Time = typename SpeedPolicy::Time;

  Tracing_engine(const Quad_topology& mesh, Tracing_state& state, const SpeedPolicy& speed, const SeedOrder& prefer)
      : mesh_(mesh), state_(state), speed_(speed), prefer_(prefer) {}

  /// Starts the particle of `path` along halfedge `h` (whose source is the path's last vertex) at
  /// time `departure`. A particle whose first edge is already on a path does not start.
  void launch(int path, int h, Time departure) {
    Path_record& record = state_.path_to_change(path);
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
    const Event arrival{particles_[p].arrival, mesh_.target[h], p, 0};
    if constexpr (unit_steps)
      launches_.push_back(arrival);
    else
      queue_.push(arrival);
  }

  /// Room for `n` particles: the number of launches to come, when the caller knows it.
  void reserve(std::size_t n) { particles_.reserve(n); }

  /// Forgets the particles of the last run, keeping the arrays, so that an engine that runs many
  /// small traces (path flipping runs one per candidate) allocates nothing once warm.
  void clear() {
    particles_.clear();
    queue_.clear();
    launches_.clear();
    next_step_.clear();
  }

  /// Moves every launched particle until all have stopped. Every launch comes before.
  void run() {
    if constexpr (unit_steps) {
      std::sort(launches_.begin(), launches_.end(), [](const Event& a, const Event& b) { return Later()(b, a); });
      run_by_time_steps();
    } else {
      while (!queue_.empty()) {
        const Event top = queue_.top();
        step_.clear();
        for (; !queue_.empty() && queue_.top().time == top.time && queue_.top().vertex == top.vertex; queue_.pop())
          step_.push_back(queue_.top());
        arrive_together(step_.data(), step_.data() + step_.size(), top.time);
      }
    }
  }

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

  // Under `Constant_speed` every edge takes one unit of time, so the particles that go on at time t
  // all arrive at t + 1: the queue is a bucket per time step, sorted by (vertex, particle) when its
  // turn comes, which is the order of the heap. The launches, whose times vary, are sorted once in
  // that order and merged in (no heap: all of them come before the run).
  static constexpr bool unit_steps = std::is_same_v<SpeedPolicy, Constant_speed>;

  void run_by_time_steps() {
    std::size_t next_launch = 0;
    while (next_launch != launches_.size() || !next_step_.empty()) {
      Time t = next_step_.empty() ? launches_[next_launch].time : next_step_.front().time;
      if (next_launch != launches_.size() && launches_[next_launch].time < t) t = launches_[next_launch].time;
      step_.clear();
      if (!next_step_.empty() && next_step_.front().time == t) step_.swap(next_step_);
      for (; next_launch != launches_.size() && launches_[next_launch].time == t; ++next_launch)
        step_.push_back(launches_[next_launch]);
      std::sort(step_.begin(), step_.end(), [](const Event& a, const Event& b) {
        return a.vertex != b.vertex ? a.vertex < b.vertex : a.particle < b.particle;
      });
      for (const Event *first = step_.data(), *end = first + step_.size(); first != end;) {
        const Event* last = first;
        while (last != end && last->vertex == first->vertex) ++last;
        arrive_together(first, last, t);
        first = last;
      }
    }
  }

  // The events [first, last), all at one vertex and time t: the particles still on the edges they
  // were queued for arrive there together.
  void arrive_together(const Event* first, const Event* last, Time t) {
    const int v = first->vertex;
    group_.clear();
    for (; first != last; ++first)
      if (is_current(*first)) group_.push_back(first->particle);
    if (!group_.empty()) arrive(v, t);
  }

  void push(const Event& e) {
    if constexpr (unit_steps) {
      CGAL_assertion(next_step_.empty() || e.time == next_step_.front().time);
      next_step_.push_back(e);
    } else {
      queue_.push(e);
    }
  }

  bool is_current(const Event& e) const {
    const Particle& p = particles_[e.particle];
    return p.active && p.leg == e.leg;
  }

  void mark_traced(int v, Time t) {
    if (state_.vertex_time[v] == Tracing_state::untraced) state_.set_vertex_time(v, static_cast<double>(t));
  }

  // The particle completes its edge: the edge and its far vertex join its path.
  void complete_edge(int p, Time t) {
    Particle& particle = particles_[p];
    const int h = particle.halfedge;
    Path_record& record = state_.path_to_change(particle.path);
    record.vertices.push_back(mesh_.target[h]);
    record.times.push_back(static_cast<double>(t));
    state_.set_edge_path(Quad_topology::edge(h), particle.path);
    state_.in_flight[h] = -1;
  }

  void stop(int p, Path_end end) {
    Particle& particle = particles_[p];
    particle.active = false;
    if (state_.in_flight[particle.halfedge] == p) state_.in_flight[particle.halfedge] = -1;
    state_.path_to_change(particle.path).end = end;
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
    push(Event{particle.arrival, mesh_.target[h], p, particle.leg});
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
      const bool p_keeps = pp.departure != pq.departure ? pp.departure < pq.departure : prefer_(pp.path, pq.path);
      const int keeper = p_keeps ? p : q, loser = p_keeps ? q : p;
      complete_edge(keeper, p_keeps ? t : pq.arrival);
      state_.path_to_change(particles_[loser].path).lost_halfedge = particles_[loser].halfedge;
      stop(p, Path_end::collision);
      stop(q, Path_end::collision);
    }
    if (arrivals_.empty()) return;
    for (int p : arrivals_) complete_edge(p, t);

    if (mesh_.on_border[v] || state_.is_traced(v)) {
      // Every trace so far happened at a time <= t, and arrivals at (t, v) are all in this group:
      // a traced vertex was traced before.
      const Path_end end = mesh_.on_border[v]          ? Path_end::boundary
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
  SeedOrder prefer_;
  std::vector<Particle> particles_;
  boost::heap::d_ary_heap<Event, boost::heap::arity<4>, boost::heap::compare<Later>> queue_;  // without unit_steps
  std::vector<Event> launches_;  // unit_steps: the arrivals of the launched particles at their first vertex
  std::vector<int> group_, arrivals_;
  std::vector<Event> step_;       // the events of one (time, vertex), or with unit_steps of one time step
  std::vector<Event> next_step_;  // unit_steps: the events of the next time step
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_TRACING_ENGINE_H
