// What `Motorcycle_graph` holds: the mesh's compact connectivity and numbering, the tracing state,
// the particles waiting for a trace, the caches of the geometry and of the patches, and the runs of
// the engines on them (Motorcycle_graph.h says what each stage does).
#ifndef QMP_INTERNAL_PARTITION_STATE_H
#define QMP_INTERNAL_PARTITION_STATE_H

#include <qmp/internal/Dihedral_angles.h>
#include <qmp/internal/Partition_counts.h>
#include <qmp/internal/Path_cost.h>
#include <qmp/internal/Path_flipper.h>
#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Seeds.h>
#include <qmp/internal/Speed_tables.h>
#include <qmp/internal/Tracing_engine.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/parameters.h>
#include <qmp/partition_types.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

namespace qmp {
namespace internal {

template <typename FaceGraph, typename VertexPointMap, typename GeomTraits>
struct Partition_state {
  using vertex_descriptor = typename boost::graph_traits<FaceGraph>::vertex_descriptor;
  // a const reference to the point in the mesh when the vertex point map gives references (as
  // `CGAL::Surface_mesh`'s does), else the point by value
  using Point_reference = std::conditional_t<
      std::is_reference_v<decltype(get(std::declval<const VertexPointMap&>(), std::declval<vertex_descriptor>()))>,
      const typename boost::property_traits<VertexPointMap>::value_type&,
      typename boost::property_traits<VertexPointMap>::value_type>;

  // The points by vertex index, read from the mesh (`points[v]`): what the geometric steps take,
  // in place of a copy of every point.
  struct Vertex_points {
    const Partition_state* s;
    Point_reference operator[](int i) const { return s->point(i); }
  };
  using Seed_order = internal::Seed_order<Vertex_points, GeomTraits>;

  /// The state of the (valid) quad mesh `g`, numbered by its default index maps.
  template <typename NamedParameters>
  Partition_state(const FaceGraph& g, const NamedParameters& np)
      : graph(g),
        vpm(CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                               get_const_property_map(CGAL::vertex_point, g))),
        traits(CGAL::parameters::choose_parameter<GeomTraits>(
            CGAL::parameters::get_parameter(np, CGAL::internal_np::geom_traits))),
        vim(CGAL::get_initialized_vertex_index_map(g)),
        topology(numbering.build(g, vim, CGAL::get_initialized_face_index_map(g),
                                 CGAL::get_initialized_halfedge_index_map(g))),
        tracing(topology) {}

  vertex_descriptor vertex(int i) const { return numbering.vertex(i); }
  std::vector<vertex_descriptor> vertices(const std::vector<int>& indices) const {
    std::vector<vertex_descriptor> result;
    result.reserve(indices.size());
    for (int v : indices) result.push_back(vertex(v));
    return result;
  }
  Point_reference point(int i) const { return get(vpm, vertex(i)); }
  Vertex_points vertex_points() const { return Vertex_points{this}; }
  Seed_order seed_order() const { return Seed_order{&topology, &tracing, vertex_points(), &traits}; }
  const std::vector<double>& theta() const { return angles.theta(topology, vertex_points(), traits); }

  const std::vector<std::size_t>& extraordinary_vertices() const {
    if (!extraordinary) extraordinary = internal::extraordinary_vertices(topology);
    return *extraordinary;
  }

  Partition_statistics statistics() const {
    Partition_statistics s;
    s.patches = patches.count(topology, tracing);
    count_paths_and_junctions(topology, tracing, s);
    s.extraordinary_vertices = extraordinary_vertices().size();
    return s;
  }

  // Runs the tracing engine with `speed` on the placed particles.
  template <typename SpeedPolicy>
  void run_engine(const SpeedPolicy& speed) {
    patches.invalidate();
    Tracing_engine<SpeedPolicy, Seed_order> engine(topology, tracing, speed, seed_order());
    engine.reserve(pending.size());
    for (const Pending_particle& p : pending) engine.launch(p.path, p.halfedge, typename SpeedPolicy::Time(0));
    pending.clear();
    engine.run();
    drop_empty_paths();
  }

  // Calls f with the speed policy of the last trace, which the re-tracing of path flipping and
  // flat path removal must use.
  template <typename F>
  auto with_speed_policy(F&& f) {
    if (travel_time.empty()) return f(Constant_speed());
    return f(Time_table_speed{&travel_time});
  }

  // Calls f with a path flipper of the current paths (path flipping, flat path removal), then
  // drops the paths it left without edges.
  template <typename F>
  auto with_flipper(const Path_cost& cost, F&& f) {
    patches.invalidate();
    auto result = with_speed_policy([&](const auto& speed) {
      Path_flipper<std::decay_t<decltype(speed)>, Seed_order> flipper(topology, tracing, theta(), speed, seed_order(),
                                                                      cost);
      return f(flipper);
    });
    drop_empty_paths();
    return result;
  }

  // Euclidean edge lengths, by edge index, computed on first use: the feature curves measure
  // with them, then the speed-controlled trace turns them into its crossing times
  // (`take_edge_lengths()`), so that they are not kept beside the times for the rest of the run.
  const std::vector<double>& edge_lengths() const {
    if (length.empty() && topology.number_of_edges() > 0) length = internal::edge_lengths(topology, vertex_points());
    return length;
  }
  std::vector<double> take_edge_lengths() {
    edge_lengths();
    return std::move(length);
  }

  void drop_empty_paths() {
    patches.invalidate();
    internal::drop_empty_paths(tracing);
  }

  const FaceGraph& graph;
  VertexPointMap vpm;
  GeomTraits traits;
  Mesh_numbering<FaceGraph> numbering;  // numbers -> descriptors
  typename CGAL::GetInitializedVertexIndexMap<FaceGraph>::const_type vim;
  Quad_topology topology;
  Tracing_state tracing;
  std::vector<Pending_particle> pending;
  std::vector<double> travel_time;     // per edge, of the last trace; empty for Constant_speed
  mutable std::vector<double> length;  // edge lengths, from first use to the next trace
  Edge_angles<GeomTraits> angles;      // theta and the feature edges, on first use
  Patch_cache patches;                 // the patches of the current paths
  mutable std::optional<std::vector<std::size_t>> extraordinary;  // the extraordinary vertices, on first use
  std::vector<Indexed_feature_curve> feature_curves;
  bool seeded = false;  // extraordinary vertices marked traced, which clearing the paths must undo
  Flip_statistics last_flip;
  Removal_statistics last_removal;
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_PARTITION_STATE_H
