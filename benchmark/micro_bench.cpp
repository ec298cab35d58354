// Google Benchmark micro-benchmarks of the tracing engine and of path flipping (benchmark/README.md).
//
//   qmp_micro_bench [--benchmark_filter=REGEX] [--benchmark_repetitions=N] ...
//
// Meshes: the built-in bracket refined 0..3 times (1312 to 84k quads), and paper/rockerarm.obj from
// ../shared/meshes when present. Every benchmark reports the edges it traced per second
// (items_per_second) or the PF candidates evaluated per second; time per edge = 1 / items_per_second.
#include <qmp/IO/read_quad_mesh.h>
#include <qmp/Motorcycle_graph.h>
#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <benchmark/benchmark.h>

#include "measure.h"

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Graph = qmp::Motorcycle_graph<Mesh>;

struct Prepared {
  Mesh mesh;
  std::unique_ptr<Graph> mg;
};

const std::string rockerarm = std::string(QMP_SOURCE_DIR) + "/../shared/meshes/paper/rockerarm.obj";

// Meshes by name, made once: "bracket/L" (refined L times) or "rockerarm".
Prepared& prepared(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Prepared>> cache;
  std::unique_ptr<Prepared>& p = cache[name];
  if (!p) {
    p = std::make_unique<Prepared>();
    if (name == "rockerarm") {
      qmp::IO::read_quad_mesh(rockerarm, p->mesh);
    } else {
      qmp::make_bracket(p->mesh);
      qmp::refine_quad_mesh(p->mesh, std::stoi(name.substr(name.find('/') + 1)));
    }
    p->mg = std::make_unique<Graph>(p->mesh);
    p->mg->dihedral_angles();
  }
  return *p;
}

std::size_t traced_edges(const Graph& mg) {
  std::size_t n = 0;
  for (const qmp::Indexed_path& p : mg.indexed_paths()) n += p.vertices.size() - 1;
  return n;
}

void set_rates(benchmark::State& state, const Graph& mg, std::size_t edges) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * edges));
  state.counters["faces"] = mg.topology().number_of_faces();
  state.counters["traced_edges"] = static_cast<double>(edges);
}

// One trace per iteration, `trace(mg)`, the seeds placed outside the timing; `cold`: after evicting
// the caches, as the cold walk below.
template <typename Trace>
void time_trace(benchmark::State& state, const std::string& mesh, bool cold, const Trace& trace) {
  Graph& mg = *prepared(mesh).mg;
  std::size_t edges = 0;
  for (auto _ : state) {
    state.PauseTiming();
    mg.clear_paths();
    mg.add_extraordinary_seeds();
    if (cold) qmp_bench::flush_caches();
    state.ResumeTiming();
    trace(mg);
    state.PauseTiming();
    edges = traced_edges(mg);
    state.ResumeTiming();
  }
  set_rates(state, mg, edges);
}

// The MCG engine alone.
void trace_mcg(benchmark::State& state, std::string mesh, bool cold) {
  time_trace(state, mesh, cold, [](Graph& mg) { mg.trace(); });
}

// Speed control: the crossing-time table (one sqrt per edge of the mesh) and the engine with
// double times.
void trace_sc(benchmark::State& state, std::string mesh) {
  time_trace(state, mesh, false, [](Graph& mg) { mg.trace(qmp::Dihedral_speed()); });
}

// The floor: the same edges walked along straight(), no queue, no checks (as qmp_bench's walk);
// `cold`: each walk after evicting the caches (qmp_bench's cold walk), so that `trace_mcg_cold`
// and `raw_walk_cold` compare the two under the same conditions.
void raw_walk(benchmark::State& state, std::string mesh, bool cold) {
  Graph& mg = *prepared(mesh).mg;
  mg.clear_paths();
  mg.add_extraordinary_seeds();
  mg.trace();
  struct Walk {
    int halfedge, edges;
  };
  std::vector<Walk> walk;
  std::size_t edges = 0;
  for (const auto& p : mg.tracing_state().paths) {
    walk.push_back({p.first_halfedge, static_cast<int>(p.number_of_edges())});
    edges += p.number_of_edges();
  }
  const auto& t = mg.topology();  // the engine's compact connectivity, which the walks read
  std::vector<int> owner(t.number_of_edges(), -1);
  for (auto _ : state) {
    if (cold) {
      state.PauseTiming();
      qmp_bench::flush_caches();
      state.ResumeTiming();
    }
    long long sum = 0;
    for (std::size_t p = 0; p < walk.size(); ++p) {
      int h = walk[p].halfedge;
      for (int k = walk[p].edges; k > 0; --k) {
        owner[h >> 1] = static_cast<int>(p);
        sum += t.target[h];
        h = t.next[t.next[h] ^ 1];
      }
    }
    benchmark::DoNotOptimize(sum);
    benchmark::ClobberMemory();
  }
  set_rates(state, mg, edges);
}

// The same walk through the Surface_mesh's own connectivity (its public `next()`, `opposite()` and
// `target()`) instead of the compact copy: what the stages would pay per step without the copy.
void raw_walk_surface_mesh(benchmark::State& state, std::string mesh) {
  Prepared& prep = prepared(mesh);
  Graph& mg = *prep.mg;
  const Mesh& g = prep.mesh;
  mg.clear_paths();
  mg.add_extraordinary_seeds();
  mg.trace();
  const auto& t = mg.topology();  // the engine's compact connectivity, which the walks read
  // the graph numbers halfedges by the mesh's own indices here (a Surface_mesh without garbage)
  for (int h = 0; h < t.number_of_halfedges(); ++h)
    if (static_cast<int>(g.target(Mesh::Halfedge_index(h)).idx()) != t.target[h]) {
      state.SkipWithError("the graph does not number halfedges as the mesh");
      return;
    }
  struct Walk {
    Mesh::Halfedge_index halfedge;
    int edges;
  };
  std::vector<Walk> walk;
  std::size_t edges = 0;
  for (const auto& p : mg.tracing_state().paths) {
    walk.push_back({Mesh::Halfedge_index(p.first_halfedge), static_cast<int>(p.number_of_edges())});
    edges += p.number_of_edges();
  }
  std::vector<int> owner(t.number_of_edges(), -1);
  for (auto _ : state) {
    long long sum = 0;
    for (std::size_t p = 0; p < walk.size(); ++p) {
      Mesh::Halfedge_index h = walk[p].halfedge;
      for (int k = walk[p].edges; k > 0; --k) {
        owner[h.idx() >> 1] = static_cast<int>(p);
        sum += g.target(h).idx();
        h = g.next(g.opposite(g.next(h)));
      }
    }
    benchmark::DoNotOptimize(sum);
    benchmark::ClobberMemory();
  }
  set_rates(state, mg, edges);
}

// The seeds: one scan of all vertices (proportional to the mesh, not to the traced edges).
void seeds(benchmark::State& state, std::string mesh) {
  Graph& mg = *prepared(mesh).mg;
  for (auto _ : state) {
    state.PauseTiming();
    mg.clear_paths();
    state.ResumeTiming();
    benchmark::DoNotOptimize(mg.add_extraordinary_seeds());
  }
  state.counters["faces"] = mg.topology().number_of_faces();
}

// PF candidate evaluation: the first greedy iteration evaluates every candidate (apply, re-trace,
// re-cost, undo) and applies the best; counters: candidates evaluated per second.
void pf_first_iteration(benchmark::State& state, std::string mesh) {
  Graph& mg = *prepared(mesh).mg;
  std::size_t candidates = 0;
  for (auto _ : state) {
    state.PauseTiming();
    qmp::run_partition_stages(mg, qmp::parameters::method(qmp::Method::sc));  // pf before its flip
    state.ResumeTiming();
    candidates += mg.flip_paths(qmp::parameters::number_of_iterations(std::size_t(1))).candidates_evaluated;
  }
  state.counters["candidates"] = benchmark::Counter(static_cast<double>(candidates) / state.iterations());
  state.counters["candidates_per_s"] = benchmark::Counter(static_cast<double>(candidates), benchmark::Counter::kIsRate);
}

// The whole greedy PF, as the pf method runs it (with its candidate cache across iterations).
void pf_full(benchmark::State& state, std::string mesh) {
  Graph& mg = *prepared(mesh).mg;
  std::size_t candidates = 0, iterations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    qmp::run_partition_stages(mg, qmp::parameters::method(qmp::Method::sc));  // pf before its flip
    state.ResumeTiming();
    const qmp::Flip_statistics s = mg.flip_paths();
    candidates += s.candidates_evaluated;
    iterations += s.iterations;
  }
  state.counters["iterations"] = benchmark::Counter(static_cast<double>(iterations) / state.iterations());
  state.counters["candidates"] = benchmark::Counter(static_cast<double>(candidates) / state.iterations());
  state.counters["candidates_per_s"] = benchmark::Counter(static_cast<double>(candidates), benchmark::Counter::kIsRate);
}

// The dihedral angles through the FaceGraph interface (qmp::compute_dihedral_angles) and through the
// compact topology (what Motorcycle_graph::dihedral_angles() does, on a fresh graph each time).
void dihedral_facegraph(benchmark::State& state, std::string mesh) {
  Mesh& m = prepared(mesh).mesh;
  auto theta = m.add_property_map<Mesh::Edge_index, double>("e:bench_theta", 0.).first;
  for (auto _ : state) {
    qmp::compute_dihedral_angles(m, theta);
    benchmark::ClobberMemory();
  }
  m.remove_property_map(theta);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * num_edges(m)));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes{"bracket/0", "bracket/1", "bracket/2", "bracket/3"};
  if (std::filesystem::exists(rockerarm)) meshes.push_back("rockerarm");
  for (const std::string& m : meshes) {
    benchmark::RegisterBenchmark(("trace_mcg/" + m).c_str(), trace_mcg, m, false)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("raw_walk/" + m).c_str(), raw_walk, m, false)->Unit(benchmark::kMicrosecond);
    // a fixed count: each iteration evicts the caches (64 MB written, outside the timing), which
    // Google Benchmark's own count, chosen for 0.5 s of timed runs, would repeat for minutes
    for (const bool trace : {true, false})
      benchmark::RegisterBenchmark(((trace ? "trace_mcg_cold/" : "raw_walk_cold/") + m).c_str(),
                                   trace ? trace_mcg : raw_walk, m, true)
          ->Unit(benchmark::kMicrosecond)
          ->Iterations(25);
    benchmark::RegisterBenchmark(("raw_walk_surface_mesh/" + m).c_str(), raw_walk_surface_mesh, m)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("trace_sc/" + m).c_str(), trace_sc, m)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("seeds/" + m).c_str(), seeds, m)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("dihedral_facegraph/" + m).c_str(), dihedral_facegraph, m)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("pf_first_iteration/" + m).c_str(), pf_first_iteration, m)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("pf_full/" + m).c_str(), pf_full, m)->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
