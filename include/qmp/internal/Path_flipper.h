// The PF operation and the greedy and random searches of path flipping (path_flipping.h says what
// and why). Over 400 lines because the greedy search's incremental lists, cache and watch chains
// are one piece with the operation they evaluate (each reads and keeps the other's arrays); what
// stands alone is elsewhere: the parameters and the vertex map in Flip_support.h, the grid check of
// the touched regions in Touched_region_check.h.
#ifndef QMP_INTERNAL_PATH_FLIPPER_H
#define QMP_INTERNAL_PATH_FLIPPER_H

#include <qmp/internal/Flip_support.h>
#include <qmp/internal/Patch_grid.h>
#include <qmp/internal/Path_cost.h>
#include <qmp/internal/Touched_region_check.h>
#include <qmp/internal/Tracing_engine.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/parameters.h>
#include <qmp/partition_types.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/assertions.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <vector>

namespace qmp {
namespace internal {

/// The PF operation and the searches. Its edits go through the state's change log: `apply()`
/// opens it, `undo()` and `commit()` close it. Flat path removal uses `index_path_ends()`, `apply()`,
/// `touched_regions_are_grids()`, `undo()` and `commit_keeping_index()` for its own removals.
template <typename SpeedPolicy, typename SeedOrder>
class Path_flipper {
 public:
  using Speed = SpeedPolicy;
  using Time = typename SpeedPolicy::Time;

  struct Candidate {
    int path;
    int position;  // k: truncate after vertices[k]
    double delta = 0;
  };

  Path_flipper(const Quad_topology& mesh, Tracing_state& state, const std::vector<double>& theta,
               const SpeedPolicy& speed, const SeedOrder& prefer, const Path_cost& cost)
      : m_(mesh),
        s_(state),
        theta_(theta),
        speed_(speed),
        prefer_(prefer),
        cost_(cost),
        checker_(mesh, state),
        engine_(mesh, state, speed, prefer) {}

  double total_cost() const { return cost_(m_, s_.paths, theta_); }
  const std::vector<double>& theta() const { return theta_; }

  /// Greedy or random search; `on_flip(const Flip_step&)` is called after each applied operation.
  template <typename OnFlip = Ignore_flips>
  Flip_statistics run(const Flip_parameters& options, const OnFlip& on_flip = OnFlip()) {
    Flip_statistics stats;
    double g = total_cost();
    stats.cost_before = g;
    std::mt19937 rng(options.random_seed);
    if (options.search == Flip_search::greedy) {
      greedy_search(options, on_flip, stats, g);
    } else {
      while (stats.iterations < options.max_iterations) {
        std::vector<Candidate> candidates = enumerate();
        std::shuffle(candidates.begin(), candidates.end(), rng);
        bool applied = false;
        for (const Candidate& c : candidates) {
          const double delta = apply(c);
          ++stats.candidates_evaluated;
          if (delta < -improvement && touched_regions_are_grids()) {
            keep(on_flip, stats, g, delta, c);
            applied = true;
            break;
          }
          undo();
        }
        if (!applied) break;
      }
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
    index_path_ends();
    apply(Candidate{path, position});
    if (!touched_regions_are_grids()) {
      undo();
      return false;
    }
    commit();
    return true;
  }

  // The paths ending at each vertex, as lists in increasing order of path, which `apply()` reads:
  // what `enumerate()` does first, and all that an operation other than a search needs. Only the
  // vertices set by the last call are cleared, so that a call costs the paths, not the mesh.
  void index_path_ends() {
    if (ending_head_.size() != static_cast<std::size_t>(m_.number_of_vertices()))
      ending_head_.assign(m_.number_of_vertices(), -1);
    for (int v : ending_vertices_) ending_head_[v] = -1;
    ending_vertices_.clear();
    ending_next_.assign(s_.paths.size(), -1);
    indexed_end_.resize(s_.paths.size());
    for (std::size_t p = s_.paths.size(); p-- > 0;) {
      const int v = s_.paths[p].last();
      if (ending_head_[v] == -1) ending_vertices_.push_back(v);
      ending_next_[p] = ending_head_[v];
      ending_head_[v] = static_cast<int>(p);
      indexed_end_[p] = v;
    }
  }

  /// `commit()`, and the index of path ends kept as `index_path_ends()` would make it again: the
  /// paths whose end the edit moved are moved in it (for edits applied after `index_path_ends()`).
  void commit_keeping_index() {
    const std::size_t indexed = indexed_end_.size();
    collect_moved_ends();
    const bool added = s_.paths.size() != indexed;
    commit();
    if (added) {
      index_path_ends();
      return;
    }
    for (int p : moved_ends_) move_end(p);
    CGAL_assertion(index_is_current());
  }

  // Every (path, k) where k >= 1, the path's end is not extraordinary, and another path ends at v_k.
  std::vector<Candidate> enumerate() {
    index_path_ends();
    std::vector<Candidate> result;
    for (std::size_t p = 0; p < s_.paths.size(); ++p) {
      const Path_record& w = s_.paths[p];
      // cuts keep every region a disk; a path that is all feature curve is fixed
      if (w.kind == Path_kind::cut || w.fixed_edges == w.number_of_edges() || m_.is_extraordinary(w.last())) continue;
      for (std::size_t k = std::max<std::size_t>(1, w.fixed_edges); k < w.vertices.size(); ++k) {
        bool other = false;
        for (int q = ending_head_[w.vertices[k]]; q != -1 && !other; q = ending_next_[q])
          other = q != static_cast<int>(p);
        if (other) result.push_back(Candidate{static_cast<int>(p), static_cast<int>(k)});
      }
    }
    return result;
  }

  // Applies the PF operation; returns the change of G_W. `undo()` or `commit()` must follow.
  double apply(const Candidate& c) {
    s_.begin_changes();
    touched_edges_.clear();
    Path_record& w = s_.path_to_change(c.path);
    // the arrays of an operation are members, kept from one evaluation to the next
    std::vector<int>& tail = tail_;  // v_k .. v_m
    tail.assign(w.vertices.begin() + c.position, w.vertices.end());
    footprint_ = tail;
    std::vector<int>& freed = freed_;
    freed.clear();
    for (int v : tail)
      for (int q = ending_head_[v]; q != -1; q = ending_next_[q])
        if (q != c.path && std::find(freed.begin(), freed.end(), q) == freed.end()) freed.push_back(q);
    // G_W changes on W and the freed paths only. Each is unchanged up to a vertex (W's v_k, a freed
    // path's second to last vertex): the sums of that prefix are kept for the cost after.
    std::vector<std::size_t>& resumed_from = resumed_from_;
    resumed_from.clear();
    freed_prefix_.clear();
    Path_cost::Sums kept;
    double before = cost_.with_prefix(m_, w, static_cast<std::size_t>(c.position), theta_, kept);
    for (int q : freed) {
      const Path_record& r = s_.paths[q];
      resumed_from.push_back(r.vertices.size() >= 2 ? r.vertices.size() - 2 : 0);
      freed_prefix_.emplace_back();
      before += cost_.with_prefix(m_, r, resumed_from.back(), theta_, freed_prefix_.back());
    }

    // truncate W
    for (std::size_t j = tail.size() - 1; j >= 1; --j) {
      const int e = Quad_topology::edge(m_.halfedge(tail[j - 1], tail[j]));
      s_.set_edge_path(e, -1);
      touched_edges_.push_back(e);
    }
    w.vertices.resize(static_cast<std::size_t>(c.position) + 1);
    w.times.resize(w.vertices.size());
    w.end = Path_end::t_junction;
    w.lost_halfedge = -1;
    // take back the last step of each freed particle
    std::vector<Launch>& launches = launches_;
    launches.clear();
    for (int q : freed) {
      Path_record& r = s_.path_to_change(q);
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
          const int h = m_.straight(m_.halfedge(r.vertices[r.vertices.size() - 2], v));
          if (s_.edge_path[h >> 1] == -1) launches.push_back({q, h, r.times.back()});
        }
      } else if (r.vertices.size() >= 2) {
        const int h = m_.halfedge(r.vertices[r.vertices.size() - 2], r.vertices.back());
        s_.set_edge_path(h >> 1, -1);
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
      if (time != s_.vertex_time[v]) s_.set_vertex_time(v, time);
    }
    engine_.clear();
    for (const Launch& l : launches) engine_.launch(l.path, l.halfedge, static_cast<Time>(l.departure));
    engine_.run();
    double after = cost_.value(kept);  // W is its first k edges now
    for (std::size_t i = 0; i < freed.size(); ++i) {
      const Path_record& r = s_.paths[freed[i]];
      Path_cost::Sums sums = freed_prefix_[i];
      cost_.add_edges(sums, m_, r, resumed_from[i], r.number_of_edges(), theta_);
      after += cost_.value(sums);
      // what the freed particle went through, and where it stopped
      footprint_.insert(footprint_.end(), r.vertices.begin() + static_cast<std::ptrdiff_t>(resumed_from[i]),
                        r.vertices.end());
    }
    return after - before;
  }

  void undo() { s_.undo_changes(); }
  void commit() { s_.commit_changes(); }

  // The regions next to the edges the operation changed are m x n grid disks.
  bool touched_regions_are_grids() {
    std::vector<int>& seeds = seeds_;
    seeds.clear();
    auto add = [&](int e) {
      for (int h : {2 * e, 2 * e + 1})
        if (m_.face[h] != Quad_topology::null) seeds.push_back(m_.face[h]);
    };
    for (int e : touched_edges_) add(e);
    s_.for_each_changed_edge(add);
    // walked from their faces, the regions are not flooded (Touched_region_check.h); the flood
    // decides only what the walks cannot
    auto separates = [this](int h) { return checker_.separates_edge(Quad_topology::edge(h)); };
    const Region_answer answer = regions_are_grids_by_walks(m_, seeds, separates, checker_.scratch(), grid_);
    const bool grids =
        answer == Region_answer::unknown ? checker_.regions_are_grids(seeds) : answer == Region_answer::grid;
    CGAL_assertion(grids == checker_.regions_are_grids(seeds));
    return grids;
  }

 private:
  struct Cached {
    double delta = 0;
    int vertex = -1;               // v_k when evaluated
    bool rejected = false;         // applying it broke a region
    std::uint64_t generation = 0;  // tells this evaluation's entries in `watches_` from older ones
  };
  static std::uint64_t key(const Candidate& c) {
    return (static_cast<std::uint64_t>(c.path) << 32) | static_cast<std::uint32_t>(c.position);
  }

  // The greedy search. Between two applied operations only what the last one changed is looked at
  // again: the candidates of the paths it changed, of the paths through a vertex where the set of
  // paths ending there changed, and of the paths with a cached evaluation it made stale. The other
  // candidates keep their place and their evaluation. The result is that of enumerating and ranking
  // every candidate at each step, as the paper's greedy search does: candidates are ordered on a grid
  // of `improvement` (deltas that differ by rounding only, as on a rescaled or translated copy of the
  // mesh, count as equal), ties in the order of enumeration (by path, then position).
  template <typename OnFlip>
  void greedy_search(const Flip_parameters& options, const OnFlip& on_flip, Flip_statistics& stats, double& g) {
    index_path_ends();
    const std::size_t number_of_paths = s_.paths.size();
    if (cache_.size() < number_of_paths) cache_.resize(number_of_paths);
    listed_.assign(number_of_paths, {});
    improving_.clear();
    relist_mark_.assign(number_of_paths, 0);
    for (std::size_t p = 0; p < number_of_paths; ++p) list_candidates(static_cast<int>(p), stats);

    while (stats.iterations < options.max_iterations) {
      bool applied = false;
      for (auto it = improving_.begin(); it != improving_.end();) {
        const Candidate c{std::get<1>(*it), std::get<2>(*it)};
        if (!(cached(c)->delta < -improvement)) break;  // nothing after it improves
        const double delta = apply(c);
        if (touched_regions_are_grids()) {
          // what must be listed again, read from the log before keep() closes it
          relist_.clear();
          forget_touched_candidates();
          s_.for_each_changed_path([&](int p) { mark_for_listing(p); });
          collect_moved_ends();
          keep(on_flip, stats, g, delta, c);
          if (s_.paths.size() != number_of_paths) {  // an operation never adds paths; if one did, start over
            greedy_search(options, on_flip, stats, g);
            return;
          }
          update_ends_and_relist(stats);
          CGAL_assertion(lists_match_enumeration());
          applied = true;
          break;
        }
        undo();
        slot(c).rejected = true;  // until something near it changes
        set_rank(c, 0);
        it = improving_.erase(it);
      }
      if (!applied) break;
    }
  }

  // What the incremental lists must equal: the index of path ends and every candidate of
  // `enumerate()`, with the rank of its cached evaluation (checked after each applied operation
  // when assertions are on).
  bool lists_match_enumeration() {
    if (!index_is_current()) return false;
    const std::vector<Candidate> all = enumerate();
    std::size_t i = 0, below_zero = 0;
    for (std::size_t p = 0; p < listed_.size(); ++p)
      for (const Listed& l : listed_[p]) {
        if (i >= all.size() || all[i].path != static_cast<int>(p) || all[i].position != l.position) return false;
        const Cached* e = cached(all[i++]);
        if (e == nullptr || e->vertex != s_.paths[p].vertices[l.position]) return false;
        if (std::llround((e->rejected ? 0. : e->delta) / improvement) != l.rank) return false;
        if ((l.rank < 0) != (improving_.count(Ranked{l.rank, static_cast<int>(p), l.position}) == 1)) return false;
        below_zero += l.rank < 0;
      }
    return i == all.size() && below_zero == improving_.size();
  }

  // Whether the index of path ends is what `index_path_ends()` makes of the paths now (it is, after).
  bool index_is_current() {
    const std::vector<int> head = ending_head_, next = ending_next_;
    index_path_ends();
    return head == ending_head_ && next == ending_next_;
  }

  // The delta of candidate `c` for ranking (0 for one that broke a region), from the cache when the
  // cached evaluation is of the same operation, otherwise evaluated (applied and undone) and cached.
  double ranked_delta(const Candidate& c, Flip_statistics& stats) {
    const int v = s_.paths[c.path].vertices[c.position];
    const Cached* e = cached(c);
    if (e == nullptr || e->vertex != v) {
      Cached entry;
      entry.delta = apply(c);
      entry.vertex = v;
      entry.generation = ++generation_;
      for (int u : footprint_) watch(u, key(c), entry.generation);
      undo();
      ++stats.candidates_evaluated;
      e = &(slot(c) = entry);
    }
    return e->rejected ? 0. : e->delta;
  }

  // Lists the candidates of path `p` again (as `enumerate()` does for it), each with its rank.
  void list_candidates(int p, Flip_statistics& stats) {
    std::vector<Listed>& listed = listed_[p];
    for (const Listed& l : listed)
      if (l.rank < 0) improving_.erase(Ranked{l.rank, p, l.position});
    listed.clear();
    const Path_record& w = s_.paths[p];
    if (w.kind == Path_kind::cut || w.fixed_edges == w.number_of_edges() || m_.is_extraordinary(w.last())) return;
    for (std::size_t k = std::max<std::size_t>(1, w.fixed_edges); k < w.vertices.size(); ++k) {
      bool other = false;
      for (int q = ending_head_[w.vertices[k]]; q != -1 && !other; q = ending_next_[q]) other = q != p;
      if (!other) continue;
      const Candidate c{p, static_cast<int>(k)};
      const long long rank = std::llround(ranked_delta(c, stats) / improvement);
      listed.push_back(Listed{c.position, rank});
      if (rank < 0) improving_.emplace(rank, p, c.position);
    }
  }

  void set_rank(const Candidate& c, long long rank) {
    std::vector<Listed>& listed = listed_[c.path];
    auto l = std::lower_bound(listed.begin(), listed.end(), c.position,
                              [](const Listed& a, int position) { return a.position < position; });
    l->rank = rank;
  }

  void mark_for_listing(int p) {
    if (static_cast<std::size_t>(p) >= relist_mark_.size() || relist_mark_[p]) return;
    relist_mark_[p] = 1;
    relist_.push_back(p);
  }

  // After an applied operation: moves the paths whose end moved to the list of their new end vertex
  // (lists stay in increasing order of path), marks the paths through both end vertices (a
  // candidate there may have appeared or gone), then lists every marked path again.
  void update_ends_and_relist(Flip_statistics& stats) {
    auto mark_paths_through = [&](int v) {
      int h = m_.out[v];
      for (int i = 0; i < m_.valence[v]; ++i, h = m_.next_around_source(h))
        if (s_.edge_path[h >> 1] != -1) mark_for_listing(s_.edge_path[h >> 1]);
    };
    for (int p : moved_ends_) {
      mark_paths_through(indexed_end_[p]);
      move_end(p);
      mark_paths_through(indexed_end_[p]);
    }
    for (int p : relist_) {
      relist_mark_[p] = 0;
      list_candidates(p, stats);
    }
  }

  // Before the log of an edit is closed: the paths indexed under an end vertex the edit moved.
  void collect_moved_ends() {
    moved_ends_.clear();
    s_.for_each_changed_path([&](int p) {
      if (static_cast<std::size_t>(p) < indexed_end_.size() && indexed_end_[p] != s_.paths[p].last())
        moved_ends_.push_back(p);
    });
  }

  // Moves path `p` from the list of its indexed end vertex to that of its end vertex now, in order.
  void move_end(int p) {
    const int from = indexed_end_[p], to = s_.paths[p].last();
    int* link = &ending_head_[from];
    while (*link != p) link = &ending_next_[*link];
    *link = ending_next_[p];
    if (ending_head_[to] == -1) ending_vertices_.push_back(to);
    link = &ending_head_[to];
    while (*link != -1 && *link < p) link = &ending_next_[*link];
    ending_next_[p] = *link;
    *link = p;
    indexed_end_[p] = to;
  }

  // After an operation is applied, before its log is closed: drop the cached candidates whose
  // footprint contains a vertex whose status, or an incident edge's owner, the operation changed.
  // Each evaluation registered itself with the vertices of its footprint (`watch()`), so this
  // costs what the operation changed, not the cache.
  void forget_touched_candidates() {
    auto forget = [&](int v) {
      const int first = watch_head_.take(v);
      int last = -1;
      for (int i = first; i != -1; last = i, i = watches_[i].next) {
        const Watch& w = watches_[i];
        Cached* e = cached(Candidate{static_cast<int>(w.key >> 32), static_cast<int>(w.key & 0xffffffffu)});
        if (e != nullptr && e->generation == w.generation) {
          *e = Cached();
          mark_for_listing(static_cast<int>(w.key >> 32));  // its candidate, if listed, is evaluated again
        }
      }
      // its entries are all gone (erased now, or replaced before): the chain goes to the free ones
      if (last != -1) {
        watches_[last].next = free_watch_;
        free_watch_ = first;
      }
    };
    s_.for_each_changed_edge([&](int e) {
      forget(m_.target[2 * e]);
      forget(m_.target[2 * e + 1]);
    });
    s_.for_each_changed_vertex(forget);
  }
  // The cached evaluation of `c`, or null if there is none.
  Cached* cached(const Candidate& c) {
    std::vector<Cached>& of_path = cache_[c.path];
    const auto k = static_cast<std::size_t>(c.position);
    return k < of_path.size() && of_path[k].vertex != -1 ? &of_path[k] : nullptr;
  }
  // The entry of `c`, made if there is none.
  Cached& slot(const Candidate& c) {
    std::vector<Cached>& of_path = cache_[c.path];
    const auto k = static_cast<std::size_t>(c.position);
    if (k >= of_path.size()) of_path.resize(std::max(k + 1, s_.paths[c.path].vertices.size()));
    return of_path[k];
  }

  // Registers the cached evaluation `k` of generation `generation` with vertex `u` of its footprint.
  void watch(int u, std::uint64_t k, std::uint64_t generation) {
    int& head = watch_head_[u];
    const Watch w{k, generation, head};
    if (free_watch_ == -1) {
      head = static_cast<int>(watches_.size());
      watches_.push_back(w);
    } else {
      const int i = free_watch_;
      free_watch_ = watches_[i].next;
      watches_[i] = w;
      head = i;
    }
  }

  // A change is: G_W must drop by more than rounding noise.
  static constexpr double improvement = 1e-9;

  // Keeps the applied operation `c`, which changed G_W by `delta`.
  template <typename OnFlip>
  void keep(const OnFlip& on_flip, Flip_statistics& stats, double& g, double delta, const Candidate& c) {
    commit();
    g += delta;
    ++stats.iterations;
    on_flip(Flip_step{stats.iterations, g, c.path, s_.paths[c.path].vertices[c.position]});
  }

  const Quad_topology& m_;
  Tracing_state& s_;
  const std::vector<double>& theta_;
  SpeedPolicy speed_;
  SeedOrder prefer_;
  Path_cost cost_;
  Region_checker checker_;
  Grid grid_;                                      // touched_regions_are_grids(): the last grid walked, its arrays kept
  Tracing_engine<SpeedPolicy, SeedOrder> engine_;  // re-traces the freed particles of each operation
  // set by index_path_ends(): the first path ending at each vertex (-1 if none), the next path ending at
  // the same vertex as each path, the vertices with a first path
  std::vector<int> ending_head_, ending_next_, ending_vertices_;
  std::vector<int> touched_edges_;  // edges the operation released (truncated, or taken back)
  std::vector<int> footprint_;      // vertices the last apply() read or changed
  // apply(): W's truncated tail, the paths it freed, their launches and where each resumed
  struct Launch {
    int path, halfedge;
    double departure;
  };
  std::vector<int> tail_, freed_;
  std::vector<int> seeds_;  // touched_regions_are_grids(): faces beside the changed edges
  std::vector<Launch> launches_;
  std::vector<std::size_t> resumed_from_;
  std::vector<Path_cost::Sums> freed_prefix_;  // per freed path: the sums of its edges before resumed_from_
  // the cached evaluations, by path and position (an entry of vertex -1 is none)
  std::vector<std::vector<Cached>> cache_;
  // greedy search: per path its candidates by position, with their rank (`llround(delta /
  // improvement)`, 0 for a rejected one); the (rank, path, position) of those ranked below 0, in the
  // order they are tried; the end vertex each path is listed under in `ending_head_`; the paths to
  // list again after an applied operation (marked), and those of them whose end moved
  struct Listed {
    int position;
    long long rank;
  };
  using Ranked = std::tuple<long long, int, int>;
  std::vector<std::vector<Listed>> listed_;
  std::set<Ranked> improving_;
  std::vector<int> indexed_end_;
  std::vector<int> relist_, moved_ends_;
  std::vector<char> relist_mark_;
  // per vertex, a chain of the cached evaluations (key, generation) whose footprint holds it: its
  // first entry in `watches_` (-1 if none), each entry linking to the next; the entries of forgotten
  // chains are linked from `free_watch_` and reused (one array, not a container per vertex)
  struct Watch {
    std::uint64_t key, generation;
    int next;
  };
  Vertex_heads watch_head_;
  std::vector<Watch> watches_;
  int free_watch_ = -1;
  std::uint64_t generation_ = 0;
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_PATH_FLIPPER_H
