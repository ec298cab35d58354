/// \file Motorcycle_graph.h
/// \ingroup PkgQmpPipeline
/// The staged partitioning algorithm, in the style of `CGAL::Variational_shape_approximation`:
/// construct on a mesh, run the stages one by one, read the paths and the partition.
///
/// \code
/// qmp::Motorcycle_graph<Mesh> mg(mesh);      // validates the input
/// mg.add_extraordinary_seeds();              // one particle per edge of each extraordinary vertex
/// mg.trace();                                // motorcycle tracing, constant speed (MCG)
///                                            // or mg.trace(qmp::Dihedral_speed()) (SC)
/// mg.cut_non_disk_regions();                 // extra paths where a region is not a grid disk
/// mg.flip_paths();                           // path flipping (PF), greedy by default
/// mg.remove_flat_paths();                    // flat path removal
/// mg.output_partition(face_patch_map);       // face -> patch id
/// \endcode
///
/// `partition_quad_mesh()` runs the stages of each method in one call. The class holds the state
/// (`internal::Partition_state`: the compact connectivity, the paths; the points are read from the
/// mesh, not copied), runs each step from the header named after it, and hands out the public
/// types of partition_types.h (doc/architecture.md draws the layers).
#ifndef QMP_MOTORCYCLE_GRAPH_H
#define QMP_MOTORCYCLE_GRAPH_H

#include <qmp/cut_non_disk_regions.h>
#include <qmp/dihedral_angles.h>
#include <qmp/feature_curves.h>
#include <qmp/internal/Partition_state.h>
#include <qmp/is_structured_partition.h>
#include <qmp/motorcycle_tracing.h>
#include <qmp/parameters.h>
#include <qmp/partition_types.h>
#include <qmp/path_cost.h>
#include <qmp/path_flipping.h>
#include <qmp/remove_flat_paths.h>
#include <qmp/speed_control.h>
#include <qmp/validate_quad_mesh.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <type_traits>
#include <utility>
#include <vector>

namespace qmp {

/// \ingroup PkgQmpPipeline
/// \tparam FaceGraph a model of `FaceGraph` (e.g. `CGAL::Surface_mesh`, `CGAL::Polyhedron_3`)
/// \tparam VertexPointMap a readable vertex property map with a 3D point value type
/// \tparam GeomTraits a model of `Kernel` (default: the kernel of the point type)
template <typename FaceGraph,
          typename VertexPointMap = typename boost::property_map<FaceGraph, CGAL::vertex_point_t>::const_type,
          typename GeomTraits =
              typename CGAL::Kernel_traits<typename boost::property_traits<VertexPointMap>::value_type>::Kernel>
class Motorcycle_graph {
 public:
  using Graph_traits = boost::graph_traits<FaceGraph>;
  using vertex_descriptor = typename Graph_traits::vertex_descriptor;
  using halfedge_descriptor = typename Graph_traits::halfedge_descriptor;
  using edge_descriptor = typename Graph_traits::edge_descriptor;
  using face_descriptor = typename Graph_traits::face_descriptor;
  using Point_3 = typename GeomTraits::Point_3;
  /// What `point()` returns: a reference into the mesh if the point map gives them, else a value.
  using Point_reference = typename internal::Partition_state<FaceGraph, VertexPointMap, GeomTraits>::Point_reference;

  using Feature_curve = Vertex_feature_curve<vertex_descriptor>;  ///< a feature curve by its vertices
  using Path = Vertex_path<vertex_descriptor>;                    ///< a path by its vertices

  /// Validates `g` (see `validate_quad_mesh()`) and copies its connectivity. `g` must outlive this
  /// object and stay unchanged, points included: they are read from `g` when needed, not copied.
  /// Vertices and faces are numbered by the graph's default index maps
  /// (`CGAL::get_initialized_vertex_index_map(g)`...), the numbering used in messages and reports.
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{vertex_point_map} the points of `g` (default: `get(CGAL::vertex_point, g)`) \cgalParamNEnd
  ///   \cgalParamNBegin{geom_traits} an instance of `GeomTraits` \cgalParamNEnd
  ///   \cgalParamNBegin{validate_input} `bool`, default `true`: run `validate_quad_mesh()` on `g`.
  ///     `false` skips it for a mesh the caller has validated already (`qmp::IO::read_quad_mesh()`
  ///     validates what it reads): the result is then the same as with `true`. With `false` and an
  ///     invalid mesh nothing is checked and the behaviour is undefined: that is the caller's
  ///     responsibility. \cgalParamNEnd
  /// \cgalNamedParamsEnd
  /// \throws Invalid_mesh_error if `g` is not a valid quad mesh (and `validate_input` is `true`).
  template <typename NamedParameters = parameters::Default_named_parameters>
  explicit Motorcycle_graph(const FaceGraph& g, const NamedParameters& np = parameters::default_values())
      : s_(validated(g, np), np) {}

  /// \name Stages
  /// @{

  /// Places one particle on each non-border edge of every extraordinary vertex (interior vertex of
  /// valence != 4, border vertex of valence >= 4); extraordinary vertices count as traced from the
  /// start (motorcycle_tracing.h). Returns the number of particles placed.
  std::size_t add_extraordinary_seeds() {
    s_.patches.invalidate();
    s_.seeded = true;
    return internal::place_extraordinary_seeds(s_.topology, s_.tracing, s_.pending);
  }

  /// Moves every placed particle with the speed policy `speed` until all have stopped:
  /// `Constant_speed` (default) gives the canonical motorcycle graph, `Dihedral_speed` the paper's
  /// speed control, `speed_from_map(m)` a speed per edge of the caller's (see speed_control.h).
  void trace(const Constant_speed& speed = Constant_speed()) {
    s_.travel_time.clear();
    std::vector<double>().swap(s_.length);
    s_.run_engine(speed);
  }
  void trace(const Dihedral_speed& speed) {
    s_.travel_time = internal::dihedral_travel_times(s_.take_edge_lengths(), dihedral_angles(), speed);
    s_.run_engine(internal::Time_table_speed{&s_.travel_time});
  }
  template <typename EdgeSpeedMap>
  void trace(const Edge_speed_map<EdgeSpeedMap>& speed) {
    s_.travel_time = internal::mapped_travel_times(s_.take_edge_lengths(), [&](int e) {
      return static_cast<double>(get(speed.map, edge(s_.numbering.halfedge(2 * e), s_.graph)));
    });
    s_.run_engine(internal::Time_table_speed{&s_.travel_time});
  }

  /// Extracts the feature curves (feature_curves.h) and adds them as paths traced from the start,
  /// with particles placed at their free ends; `trace()` then moves those with the others. Call
  /// after `add_extraordinary_seeds()` (or instead of it) and before `trace()`. Returns the curves.
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{rho} an edge is sharp if its dihedral angle exceeds rho, `double` (radians),
  ///     default 0.4 \cgalParamNEnd
  ///   \cgalParamNBegin{feature_length} curves shorter than this fraction of the bounding-box diagonal are
  ///     discarded, `double` in [0, 1], default 0.1 \cgalParamNEnd
  ///   \cgalParamNBegin{tagging_distance} tagging looks this fraction of the diagonal beside a curve, `double`
  ///     in [0, 1], default 0.02 \cgalParamNEnd
  ///   \cgalParamNBegin{tau} the paper's reading instead, in edges: curves of fewer edges are discarded and
  ///     tagging looks one quad beside a curve, `std::size_t`; excludes `feature_length` and `tagging_distance`
  ///     \cgalParamNEnd
  ///   \cgalParamNBegin{tagging} drop the sharp edges alongside a kept curve, `bool`, default `true` \cgalParamNEnd
  /// \cgalNamedParamsEnd
  template <typename NamedParameters = parameters::Default_named_parameters>
  std::vector<Feature_curve> add_feature_curves(const NamedParameters& np = parameters::default_values()) {
    const internal::Feature_curve_parameters options = internal::Feature_curve_parameters::from(np);
    s_.patches.invalidate();
    const std::vector<internal::Feature_curve_record> curves = internal::extract_feature_curves(
        s_.topology, feature_edges(options.rho), dihedral_angles(), s_.edge_lengths(),
        internal::bounding_box_diagonal(s_.topology.number_of_vertices(), s_.vertex_points(), s_.traits), options);
    internal::add_feature_curve_paths(s_.topology, s_.tracing, curves, s_.pending);
    std::vector<Feature_curve> result;
    for (const internal::Feature_curve_record& c : curves) {
      result.push_back(Feature_curve{s_.vertices(c.vertices), c.type});
      s_.feature_curves.push_back({c.vertices, c.type});
    }
    return result;
  }

  /// Flat path removal (remove_flat_paths.h) on the current paths, with the speeds of the last
  /// `trace()` for the paths it resumes.
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{alpha, epsilon} the path cost (see `path_cost()`) \cgalParamNEnd
  ///   \cgalParamNBegin{eta} paths with F(W) > eta are removed, `double`, default 0 \cgalParamNEnd
  ///   \cgalParamNBegin{smoothness} the boundary smoothness criterion, `bool`, default `true` \cgalParamNEnd
  ///   \cgalParamNBegin{smooth_angle} its angle P, `double` in [0, pi] (radians), default 25 degrees \cgalParamNEnd
  /// \cgalNamedParamsEnd
  /// \throws std::invalid_argument if `smooth_angle` is outside [0, pi] (a value in degrees, likely).
  template <typename NamedParameters = parameters::Default_named_parameters>
  Removal_statistics remove_flat_paths(const NamedParameters& np = parameters::default_values()) {
    return run_removal(internal::Removal_parameters::from(np), internal::Removal_judge());
  }

  /// Flat path removal judged by `accept(const Motorcycle_graph&)` instead of G_W and eta: every path
  /// is tried once (by decreasing F(W); cut paths and feature-curve parts never), and each removal
  /// that passes the smoothness criterion and the grid test is kept if `accept` (called with this
  /// graph holding it) returns `true`; as qmp/bspline/tolerance_layout.h judges by the deviation.
  /// Named parameters as for `remove_flat_paths()` (`eta` is not read).
  template <typename Accept, typename NamedParameters = parameters::Default_named_parameters>
  Removal_statistics remove_paths_if(const Accept& accept, const NamedParameters& np = parameters::default_values()) {
    return run_removal(internal::Removal_parameters::from(np), internal::Removal_judge{[&] {
                         s_.patches.invalidate();  // the labels of the applied removal
                         return static_cast<bool>(accept(static_cast<const Motorcycle_graph&>(*this)));
                       }});
  }

  /// Removes every path (and forgets the placed seeds), to trace again, with another speed.
  void clear_paths() {
    s_.patches.invalidate();
    if (s_.tracing.paths.empty() && s_.pending.empty() && s_.feature_curves.empty() && !s_.seeded)
      return;            // nothing to clear
    s_.tracing.reset();  // in place: a new state beside the old one would hold both for a moment
    s_.pending.clear();
    s_.feature_curves.clear();
    s_.seeded = false;
    s_.last_flip = Flip_statistics();
    s_.last_removal = Removal_statistics();
  }

  /// The PF operation alone, at the vertex `position` (>= 1) of path `path`: truncates the path
  /// there and resumes the paths that had stopped on the removed part (path_flipping.h). Returns
  /// false, changing nothing, if it is no PF operation (the path ends at an extraordinary vertex) or
  /// its result would not be a structured partition. Path indices are kept.
  bool flip(std::size_t path, std::size_t position) {
    s_.patches.invalidate();
    return s_.with_speed_policy([&](const auto& speed) {
      internal::Path_flipper<std::decay_t<decltype(speed)>, Seed_order> flipper(
          s_.topology, s_.tracing, dihedral_angles(), speed, s_.seed_order(), internal::Path_cost());
      return flipper.flip(static_cast<int>(path), static_cast<int>(position));
    });
  }

  /// Path flipping (PF) on the current paths, with the speeds of the last `trace()`; see
  /// path_flipping.h. Paths of kind `cut` are never truncated. Returns the iterations, the
  /// candidates evaluated and G_W before and after. `on_flip(const Flip_step&)` is called after each
  /// applied operation.
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{alpha, epsilon} the path cost (see `path_cost()`) \cgalParamNEnd
  ///   \cgalParamNBegin{flip_search} `Flip_search::greedy` (default) or `Flip_search::random` \cgalParamNEnd
  ///   \cgalParamNBegin{random_seed} the seed of the random search, `unsigned`, default 0 \cgalParamNEnd
  ///   \cgalParamNBegin{number_of_iterations} the most operations applied, `std::size_t`, default unbounded
  ///   \cgalParamNEnd
  /// \cgalNamedParamsEnd
  template <typename NamedParameters = parameters::Default_named_parameters, typename OnFlip = internal::Ignore_flips>
  Flip_statistics flip_paths(const NamedParameters& np = parameters::default_values(),
                             const OnFlip& on_flip = OnFlip()) {
    const internal::Flip_parameters options = internal::Flip_parameters::from(np);
    s_.last_flip = s_.with_flipper(options.cost, [&](auto& flipper) {
      // each applied operation changes the paths: labels that `on_flip` asks for are of that step
      return flipper.run(options, [this, &on_flip](const Flip_step& step) {
        s_.patches.invalidate();
        on_flip(step);
      });
    });
    return s_.last_flip;
  }

  /// Cuts every region that is not an m x n grid disk with extra straight paths (kind
  /// `Path_kind::cut`); see `cut_non_disk_regions.h`. Returns the number of paths added.
  /// \throws Partition_failure if some region cannot be cut (not observed on any test mesh).
  std::size_t cut_non_disk_regions() {
    s_.patches.invalidate();
    const std::size_t added = internal::cut_non_disk_regions_in_point_order(s_.topology, s_.tracing, s_.seed_order(),
                                                                            s_.vertex_points(), s_.traits);
    s_.drop_empty_paths();
    return added;
  }
  /// @}

  /// \name Results
  /// @{
  std::size_t number_of_paths() const { return s_.tracing.paths.size(); }

  Path path(std::size_t i) const {
    const internal::Path_record& r = s_.tracing.paths[i];
    return Path{s_.vertices(r.vertices), r.kind, r.end};
  }

  /// Every path with at least one edge (a single `flip()` can leave a path without edges, which
  /// the stages drop).
  std::vector<Path> paths() const {
    std::vector<Path> result;
    for (std::size_t i = 0; i < number_of_paths(); ++i)
      if (s_.tracing.paths[i].number_of_edges() > 0) result.push_back(path(i));
    return result;
  }

  /// Every path by vertex indices, path `i` at position `i` (as `path_cost(i)` numbers them).
  std::vector<Indexed_path> indexed_paths() const { return internal::indexed_paths(s_.tracing); }

  /// The feature curves added by `add_feature_curves()`, by vertex indices.
  const std::vector<Indexed_feature_curve>& feature_curve_records() const { return s_.feature_curves; }

  /// Writes `true` for the edges on a path, `false` for the others.
  template <typename EdgeIsConstrainedMap>
  void output_constrained_edges(EdgeIsConstrainedMap constrained) const {
    for (int e = 0; e < s_.topology.number_of_edges(); ++e)
      put(constrained, edge(s_.numbering.halfedge(2 * e), s_.graph), s_.tracing.edge_path[e] != -1);
  }

  /// Writes, for each face, the index of its patch (0 to number of patches - 1, numbered in the
  /// order of their first face). Returns the number of patches.
  template <typename FacePatchMap>
  std::size_t output_partition(FacePatchMap face_patch) const {
    using Value = typename boost::property_traits<FacePatchMap>::value_type;
    const std::vector<int>& label = s_.patches.labels(s_.topology, s_.tracing);
    for (int f = 0; f < s_.topology.number_of_faces(); ++f) put(face_patch, face(f), static_cast<Value>(label[f]));
    return s_.patches.count(s_.topology, s_.tracing);
  }

  /// The patch of each face, by face index; returns the number of patches.
  std::size_t patch_labels(std::vector<int>& label) const {
    label = s_.patches.labels(s_.topology, s_.tracing);
    return s_.patches.count(s_.topology, s_.tracing);
  }

  /// The patch of each face, by face index, for the paths `paths` (vertex indices, as a
  /// `Partition_recorder` snapshot holds them) instead of the current ones.
  std::vector<int> patch_labels(const std::vector<Path_snapshot>& paths) const {
    return internal::patch_labels_of(s_.topology, paths);
  }

  Partition_statistics statistics() const { return s_.statistics(); }

  /// The partition checker (is_structured_partition.h) on the current patches and paths.
  Partition_check check() const {
    return internal::check_with_paths(s_.topology, s_.patches.labels(s_.topology, s_.tracing), s_.tracing);
  }

  /// What the last `flip_paths()` and `remove_flat_paths()` did (zero if not run since `clear_paths()`).
  const Flip_statistics& last_flip_statistics() const { return s_.last_flip; }
  const Removal_statistics& last_removal_statistics() const { return s_.last_removal; }

  bool is_extraordinary(vertex_descriptor v) const { return s_.topology.is_extraordinary(index(v)); }

  /// The indices of the extraordinary vertices, increasing (found on first use: the paths do not
  /// change them).
  const std::vector<std::size_t>& extraordinary_vertices() const { return s_.extraordinary_vertices(); }

  /// theta(e) of every edge, by edge index (computed on first use; see dihedral_angles.h).
  const std::vector<double>& dihedral_angles() const { return s_.theta(); }

  /// F(W) of path `i` (path_cost.h); named parameters `alpha` and `epsilon` as for `qmp::path_cost()`.
  template <typename NamedParameters = parameters::Default_named_parameters>
  double path_cost(std::size_t i, const NamedParameters& np = parameters::default_values()) const {
    return internal::Path_cost::from(np)(s_.topology, s_.tracing.paths[i], dihedral_angles());
  }

  /// G_W, the sum of F(W) over the paths.
  template <typename NamedParameters = parameters::Default_named_parameters>
  double cost(const NamedParameters& np = parameters::default_values()) const {
    return internal::Path_cost::from(np)(s_.topology, s_.tracing.paths, dihedral_angles());
  }

  /// The share of the feature weight on paths; feature edges have theta > `rho` (named parameter,
  /// default 0.4), decided with `dihedral_angle_exceeds()` on the face normals.
  template <typename NamedParameters = parameters::Default_named_parameters>
  Feature_coverage feature_coverage(const NamedParameters& np = parameters::default_values()) const {
    const double rho =
        CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, internal_np::rho), defaults::rho);
    const std::vector<char>& sharp = feature_edges(rho);  // first: its normals then serve theta
    return internal::feature_coverage(s_.topology, sharp, dihedral_angles(), s_.tracing.edge_path);
  }

  /// Whether edge `e` (edge index) has a dihedral angle above `rho`, by an exact predicate.
  bool is_feature_edge(int e, double rho) const {
    return internal::is_sharp_edge(s_.topology, s_.vertex_points(), e, rho, s_.traits);
  }

  /// `is_feature_edge(e, rho)` of every edge, by edge index (1 for a feature edge); computed on
  /// first use for a given `rho` and kept until it is asked for another. Asked before
  /// `dihedral_angles()`, the face normals they are decided on are kept for the angles: one pass
  /// over the faces serves both.
  const std::vector<char>& feature_edges(double rho) const {
    return s_.angles.sharp(s_.topology, s_.vertex_points(), rho, s_.traits);
  }

  /// The feature edges for `rho` (`feature_edges()`), each as the indices of its two vertices.
  std::vector<std::pair<int, int>> feature_edge_vertices(double rho) const {
    return internal::edge_vertex_pairs(s_.topology, feature_edges(rho));
  }
  /// @}

  /// \name Access to the numbering (vertex and face indices of the index maps)
  /// @{
  vertex_descriptor vertex(int i) const { return s_.vertex(i); }
  face_descriptor face(int i) const { return s_.numbering.face(i); }
  /// The point of vertex `i`, read from the mesh through the vertex point map.
  Point_reference point(int i) const { return s_.point(i); }
  int index(vertex_descriptor v) const { return static_cast<int>(get(s_.vim, v)); }
  const GeomTraits& geom_traits() const { return s_.traits; }
  /// The engines' compact connectivity and tracing state: for the step headers and the tests of
  /// the engines, not an interface (their types are internal and change without notice).
  const internal::Quad_topology& topology() const { return s_.topology; }
  const internal::Tracing_state& tracing_state() const { return s_.tracing; }
  /// @}

 private:
  using Seed_order = typename internal::Partition_state<FaceGraph, VertexPointMap, GeomTraits>::Seed_order;

  // Flat path removal, by G_W and eta (`judge` empty) or by `judge`.
  Removal_statistics run_removal(const internal::Removal_parameters& options, const internal::Removal_judge& judge) {
    s_.last_removal = s_.with_flipper(options.cost, [&](auto& flipper) {
      using Flipper = std::decay_t<decltype(flipper)>;
      return internal::Flat_path_remover<typename Flipper::Speed, Seed_order>(s_.topology, s_.tracing, flipper)
          .run(options, s_.vertex_points(), s_.traits, judge);
    });
    return s_.last_removal;
  }

  template <typename NamedParameters>
  static const FaceGraph& validated(const FaceGraph& g, const NamedParameters& np) {
    if (CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, internal_np::validate_input),
                                           defaults::validate_input))
      validate_quad_mesh(g, np);
    return g;
  }

  internal::Partition_state<FaceGraph, VertexPointMap, GeomTraits> s_;
};

}  // namespace qmp

#endif  // QMP_MOTORCYCLE_GRAPH_H
