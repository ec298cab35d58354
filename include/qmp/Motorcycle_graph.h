/// \file Motorcycle_graph.h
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
/// (the mesh's compact connectivity, the paths; the points are read from the mesh, through its
/// vertex point map, not copied) and calls the steps, each whole in the header named after it:
/// dihedral_angles.h, speed_control.h, feature_curves.h, cut_non_disk_regions.h, path_flipping.h,
/// remove_flat_paths.h, path_cost.h.
#ifndef QMP_MOTORCYCLE_GRAPH_H
#define QMP_MOTORCYCLE_GRAPH_H

#include <qmp/cut_non_disk_regions.h>
#include <qmp/dihedral_angles.h>
#include <qmp/feature_curves.h>
#include <qmp/internal/Flat_path_remover.h>
#include <qmp/internal/Patch_analysis.h>
#include <qmp/internal/Path_flipper.h>
#include <qmp/internal/Quad_topology.h>
#include <qmp/internal/Region_cutter.h>
#include <qmp/internal/Tracing_engine.h>
#include <qmp/internal/Tracing_state.h>
#include <qmp/motorcycle_tracing.h>
#include <qmp/parameters.h>
#include <qmp/path_cost.h>
#include <qmp/path_flipping.h>
#include <qmp/remove_flat_paths.h>
#include <qmp/speed_control.h>
#include <qmp/validate_quad_mesh.h>

#include <CGAL/Bbox_3.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace qmp {

/// Counts describing a partition.
struct Partition_statistics {
  std::size_t patches = 0;
  std::size_t t_junctions = 0;     ///< regular interior vertices with exactly three path edges
  std::size_t plus_junctions = 0;  ///< regular interior vertices with four path edges
  std::size_t paths = 0;
  std::size_t cut_paths = 0;
  std::size_t traced_edges = 0;
  std::size_t extraordinary_vertices = 0;
};

/// How much of the feature weight the paths follow: feature edges are those with theta > rho.
struct Feature_coverage {
  double covered = 0;             ///< sum of theta over feature edges on paths / over all feature edges
  std::size_t feature_edges = 0;  ///< number of feature edges
  std::size_t covered_edges = 0;  ///< number of feature edges on paths
};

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
  /// What `point()` returns: a const reference to the point in the mesh when the vertex point map
  /// gives references (as `CGAL::Surface_mesh`'s does), else the point by value.
  using Point_reference = std::conditional_t<
      std::is_reference_v<decltype(get(std::declval<const VertexPointMap&>(), std::declval<vertex_descriptor>()))>,
      const typename boost::property_traits<VertexPointMap>::value_type&,
      typename boost::property_traits<VertexPointMap>::value_type>;

  /// A feature curve: its vertices (for type 2 the extraordinary end first; a closed curve repeats
  /// its first vertex at the end) and its type.
  struct Feature_curve {
    std::vector<vertex_descriptor> vertices;
    Feature_curve_type type;
  };

  /// A path: a straight chain of mesh edges, from its seed vertex to its end vertex.
  struct Path {
    std::vector<vertex_descriptor> vertices;
    Path_kind kind;
    Path_end end_reason;
    vertex_descriptor seed() const { return vertices.front(); }
    // a path is a range of vertices, as `check_structured_partition()` reads it
    typename std::vector<vertex_descriptor>::const_iterator begin() const { return vertices.begin(); }
    typename std::vector<vertex_descriptor>::const_iterator end() const { return vertices.end(); }
  };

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
      : graph_(g),
        vpm_(CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                                get_const_property_map(CGAL::vertex_point, g))),
        traits_(CGAL::parameters::choose_parameter<GeomTraits>(
            CGAL::parameters::get_parameter(np, CGAL::internal_np::geom_traits))),
        state_(internal::Quad_topology()) {
    if (CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, internal_np::validate_input), true))
      validate_quad_mesh(g, np);
    vim_ = CGAL::get_initialized_vertex_index_map(g);
    const auto fim = CGAL::get_initialized_face_index_map(g);
    const auto him = CGAL::get_initialized_halfedge_index_map(g);
    topology_ = internal::build_quad_topology(g, vim_, fim, him, halfedges_);
    // with the mesh's own indices, number i is the element of index i: no tables of descriptors
    own_indices_ = internal::uses_own_indices(g, vim_, fim, him);
    if (!own_indices_) {
      vertices_.assign(num_vertices(g), vertex_descriptor());
      for (vertex_descriptor v : vertices(g)) vertices_[get(vim_, v)] = v;
      faces_.assign(num_faces(g), face_descriptor());
      for (face_descriptor f : faces(g)) faces_[get(fim, f)] = f;
    }
    state_ = internal::Tracing_state(topology_);
  }

  /// \name Stages
  /// @{

  /// Places one particle on each non-border edge of every extraordinary vertex (interior vertex of
  /// valence != 4, border vertex of valence >= 4); extraordinary vertices count as traced from the
  /// start. Returns the number of particles placed.
  std::size_t add_extraordinary_seeds() {
    paths_changed();
    seeded_ = true;
    std::size_t placed = 0;
    for (int v = 0; v < topology_.number_of_vertices(); ++v) {
      if (!topology_.is_extraordinary(v)) continue;
      state_.set_vertex_time(v, 0.);
      int h = topology_.out[v];
      for (int k = 0; k < topology_.valence[v]; ++k, h = topology_.next_around_source(h)) {
        if (topology_.is_border_edge(h >> 1)) continue;
        const int p = state_.new_path(v, Path_kind::extraordinary, 0.);
        pending_.push_back({p, h});
        ++placed;
      }
    }
    return placed;
  }

  /// Moves every placed particle with the speed policy `speed` until all have stopped:
  /// `Constant_speed` (default) gives the canonical motorcycle graph, `Dihedral_speed` the paper's
  /// speed control, `speed_from_map(m)` a speed per edge of the caller's (see speed_control.h).
  void trace(const Constant_speed& speed = Constant_speed()) {
    travel_time_.clear();
    std::vector<double>().swap(length_);
    run_engine(speed);
  }
  void trace(const Dihedral_speed& speed) {
    travel_time_ = internal::dihedral_travel_times(take_edge_lengths(), dihedral_angles(), speed);
    run_engine(internal::Time_table_speed{&travel_time_});
  }
  template <typename EdgeSpeedMap>
  void trace(const Edge_speed_map<EdgeSpeedMap>& speed) {
    travel_time_ = internal::mapped_travel_times(take_edge_lengths(), [&](int e) {
      return static_cast<double>(get(speed.map, edge(halfedge_of(2 * e), graph_)));
    });
    run_engine(internal::Time_table_speed{&travel_time_});
  }

  /// Extracts the feature curves (feature_curves.h) and adds them as paths traced from the start,
  /// with particles placed at their free ends; `trace()` then moves those with the others. Call
  /// after `add_extraordinary_seeds()` (or instead of it) and before `trace()`. Returns the curves.
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{rho} an edge is sharp if its dihedral angle exceeds rho, `double` (radians), default 0.4
  ///   \cgalParamNEnd \cgalParamNBegin{feature_length} curves shorter than this fraction of the bounding-box
  ///   diagonal are discarded, `double` in [0, 1], default 0.1 \cgalParamNEnd
  ///   \cgalParamNBegin{tagging_distance} tagging looks this fraction of the diagonal beside a curve, `double`
  ///   in [0, 1], default 0.02 \cgalParamNEnd
  ///   \cgalParamNBegin{tau} the paper's reading instead, in edges: curves of fewer edges are discarded and tagging
  ///   looks one quad beside a curve, `std::size_t`; excludes `feature_length` and `tagging_distance` \cgalParamNEnd
  ///   \cgalParamNBegin{tagging} drop the sharp edges alongside a kept curve, `bool`, default `true`
  ///   \cgalParamNEnd
  /// \cgalNamedParamsEnd
  template <typename NamedParameters = parameters::Default_named_parameters>
  std::vector<Feature_curve> add_feature_curves(const NamedParameters& np = parameters::default_values()) {
    const internal::Feature_curve_parameters options = internal::Feature_curve_parameters::from(np);
    paths_changed();
    const std::vector<internal::Feature_curve_record> curves = internal::extract_feature_curves(
        topology_, feature_edges(options.rho), dihedral_angles(), edge_lengths(), bounding_box_diagonal(), options);
    internal::add_feature_curve_paths(topology_, state_, curves, pending_);
    std::vector<Feature_curve> result;
    for (const internal::Feature_curve_record& c : curves) {
      Feature_curve fc{{}, c.type};
      for (int v : c.vertices) fc.vertices.push_back(vertex(v));
      result.push_back(std::move(fc));
    }
    feature_curves_.insert(feature_curves_.end(), curves.begin(), curves.end());
    return result;
  }

  /// The feature curves added by `add_feature_curves()`, in the internal numbering.
  const std::vector<internal::Feature_curve_record>& feature_curve_records() const { return feature_curves_; }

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
    const internal::Removal_parameters options = internal::Removal_parameters::from(np);
    paths_changed();
    auto kink = [this, &options](int v, int h) {
      return internal::boundary_kink(topology_, vertex_points(), v, h, options.smooth_angle, traits_);
    };
    const Removal_statistics stats = with_speed_policy([&](const auto& speed) {
      using Flipper = internal::Path_flipper<std::decay_t<decltype(speed)>, Seed_order>;
      Flipper flipper(topology_, state_, dihedral_angles(), speed, Seed_order{this}, options.cost);
      return internal::Flat_path_remover<std::decay_t<decltype(speed)>, Seed_order>(topology_, state_, flipper)
          .run(options, kink);
    });
    drop_empty_paths();
    last_removal_ = stats;
    return stats;
  }

  /// Removes every path (and forgets the placed seeds), to trace again, with another speed.
  void clear_paths() {
    paths_changed();
    if (state_.paths.empty() && pending_.empty() && feature_curves_.empty() && !seeded_) return;  // nothing to clear
    state_.reset();  // in place: a new state beside the old one would hold both for a moment
    pending_.clear();
    feature_curves_.clear();
    seeded_ = false;
    last_flip_ = Flip_statistics();
    last_removal_ = Removal_statistics();
  }

  /// The PF operation alone, at the vertex `position` (>= 1) of path `path`: truncates the path
  /// there and resumes the paths that had stopped on the removed part (path_flipping.h). Returns
  /// false, changing nothing, if it is no PF operation (the path ends at an extraordinary vertex) or
  /// its result would not be a structured partition. Path indices are kept.
  bool flip(std::size_t path, std::size_t position) {
    paths_changed();
    return with_speed_policy([&](const auto& speed) {
      internal::Path_flipper<std::decay_t<decltype(speed)>, Seed_order> flipper(
          topology_, state_, dihedral_angles(), speed, Seed_order{this}, internal::Path_cost());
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
    paths_changed();
    const Flip_statistics stats = with_speed_policy([&](const auto& speed) {
      internal::Path_flipper<std::decay_t<decltype(speed)>, Seed_order> flipper(topology_, state_, dihedral_angles(),
                                                                                speed, Seed_order{this}, options.cost);
      // each applied operation changes the paths: labels that `on_flip` asks for are of that step
      auto seen = [this, &on_flip](const Flip_step& step) {
        paths_changed();
        on_flip(step);
      };
      return flipper.run(options, seen);
    });
    drop_empty_paths();
    last_flip_ = stats;
    return stats;
  }

  /// Cuts every region that is not an m x n grid disk with extra straight paths (kind
  /// `Path_kind::cut`); see `cut_non_disk_regions.h`. Returns the number of paths added.
  /// \throws Partition_failure if some region cannot be cut (not observed on any test mesh).
  std::size_t cut_non_disk_regions() {
    paths_changed();
    const Vertex_points points = vertex_points();
    auto vertex_less = [this, points](int a, int b) {
      const CGAL::Comparison_result c = traits_.compare_xyz_3_object()(points[a], points[b]);
      return c != CGAL::EQUAL ? c == CGAL::SMALLER : a < b;
    };
    auto farther = [this, points, &vertex_less](int origin, int a, int b) {  // a farther from origin than b
      const CGAL::Comparison_result c = traits_.compare_distance_3_object()(points[origin], points[a], points[b]);
      return c != CGAL::EQUAL ? c == CGAL::LARGER : vertex_less(a, b);
    };
    const std::size_t added = internal::cut_non_disk_regions(topology_, state_, Seed_order{this}, vertex_less, farther);
    drop_empty_paths();
    return added;
  }
  /// @}

  /// \name Results
  /// @{
  std::size_t number_of_paths() const { return state_.paths.size(); }

  Path path(std::size_t i) const {
    const internal::Path_record& r = state_.paths[i];
    Path p{{}, r.kind, r.end};
    p.vertices.reserve(r.vertices.size());
    for (int v : r.vertices) p.vertices.push_back(vertex(v));
    return p;
  }

  /// Every path with at least one edge (a single `flip()` can leave a path without edges, which
  /// the stages drop).
  std::vector<Path> paths() const {
    std::vector<Path> result;
    result.reserve(number_of_paths());
    for (std::size_t i = 0; i < number_of_paths(); ++i)
      if (state_.paths[i].number_of_edges() > 0) result.push_back(path(i));
    return result;
  }

  /// Writes, for each edge, the index of its path, or -1 (as `std::size_t(-1)` for unsigned
  /// value types) for an edge on no path.
  template <typename EdgePathMap>
  void output_edge_paths(EdgePathMap edge_path) const {
    using Value = typename boost::property_traits<EdgePathMap>::value_type;
    for (int e = 0; e < topology_.number_of_edges(); ++e)
      put(edge_path, edge(halfedge_of(2 * e), graph_), static_cast<Value>(state_.edge_path[e]));
  }

  /// Writes `true` for the edges on a path, `false` for the others.
  template <typename EdgeIsConstrainedMap>
  void output_constrained_edges(EdgeIsConstrainedMap constrained) const {
    for (int e = 0; e < topology_.number_of_edges(); ++e)
      put(constrained, edge(halfedge_of(2 * e), graph_), state_.edge_path[e] != -1);
  }

  /// Writes, for each face, the index of its patch (0 to number of patches - 1, numbered in the
  /// order of their first face). Returns the number of patches.
  template <typename FacePatchMap>
  std::size_t output_partition(FacePatchMap face_patch) const {
    using Value = typename boost::property_traits<FacePatchMap>::value_type;
    std::vector<int> label;
    const std::size_t n = patch_labels(label);
    for (int f = 0; f < topology_.number_of_faces(); ++f) put(face_patch, face(f), static_cast<Value>(label[f]));
    return n;
  }

  /// The patch of each face, by face index; returns the number of patches.
  std::size_t patch_labels(std::vector<int>& label) const {
    label = cached_labels();
    return patch_count_;
  }

  Partition_statistics statistics() const {
    Partition_statistics s;
    s.patches = patch_count();
    s.paths = number_of_paths();
    for (const internal::Path_record& p : state_.paths) {
      if (p.kind == Path_kind::cut) ++s.cut_paths;
      s.traced_edges += p.number_of_edges();
    }
    s.extraordinary_vertices = extraordinary_vertex_count();
    // A junction has three or four path edges, so it is an end of a path edge: the path steps are
    // walked instead of the mesh's vertices. Each vertex is counted at its smallest path edge, which
    // is a step of one path only (an edge is on at most one path).
    for (const internal::Path_record& p : state_.paths)
      for (std::size_t k = 1; k < p.vertices.size(); ++k)
        for (const int v : {p.vertices[k - 1], p.vertices[k]}) {
          if (!topology_.is_regular_interior(v)) continue;
          int traced = 0, smallest = topology_.number_of_edges(), h = topology_.out[v];
          for (int i = 0; i < 4; ++i, h = topology_.next_around_source(h))
            if (state_.edge_path[h >> 1] != -1) {
              ++traced;
              smallest = std::min(smallest, h >> 1);
            }
          if (traced < 3 || smallest != (topology_.halfedge(p.vertices[k - 1], p.vertices[k]) >> 1)) continue;
          if (traced == 3) ++s.t_junctions;
          if (traced == 4) ++s.plus_junctions;
        }
    return s;
  }

  /// What the last `flip_paths()` and `remove_flat_paths()` did (zero if they did not run since
  /// the last `clear_paths()`).
  const Flip_statistics& last_flip_statistics() const { return last_flip_; }
  const Removal_statistics& last_removal_statistics() const { return last_removal_; }

  bool is_extraordinary(vertex_descriptor v) const { return topology_.is_extraordinary(index(v)); }

  /// theta(e) of every edge, by edge index (computed on first use; see dihedral_angles.h).
  const std::vector<double>& dihedral_angles() const {
    if (theta_.empty() && topology_.number_of_edges() > 0) {
      theta_ = internal::dihedral_angles(topology_, face_normals(), traits_);
      std::vector<typename GeomTraits::Vector_3>().swap(normals_);
    }
    return theta_;
  }

  /// F(W) of path `i` (path_cost.h); named parameters `alpha` and `epsilon` as for `qmp::path_cost()`.
  template <typename NamedParameters = parameters::Default_named_parameters>
  double path_cost(std::size_t i, const NamedParameters& np = parameters::default_values()) const {
    return internal::Path_cost::from(np)(topology_, state_.paths[i], dihedral_angles());
  }

  /// G_W, the sum of F(W) over the paths.
  template <typename NamedParameters = parameters::Default_named_parameters>
  double cost(const NamedParameters& np = parameters::default_values()) const {
    return internal::Path_cost::from(np)(topology_, state_.paths, dihedral_angles());
  }

  /// The share of the feature weight on paths; feature edges have theta > `rho` (named parameter,
  /// default 0.4), decided with `dihedral_angle_exceeds()` on the face normals.
  template <typename NamedParameters = parameters::Default_named_parameters>
  Feature_coverage feature_coverage(const NamedParameters& np = parameters::default_values()) const {
    const double rho = CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, internal_np::rho), 0.4);
    const std::vector<char>& sharp = feature_edges(rho, true);  // first: its normals then serve theta
    const std::vector<double>& theta = dihedral_angles();
    Feature_coverage c;
    double total = 0, on_paths = 0;
    for (int e = 0; e < topology_.number_of_edges(); ++e) {
      if (!sharp[e]) continue;
      ++c.feature_edges;
      total += theta[e];
      if (state_.edge_path[e] != -1) {
        ++c.covered_edges;
        on_paths += theta[e];
      }
    }
    c.covered = total > 0 ? on_paths / total : 1.0;
    return c;
  }

  /// Whether edge `e` (internal index) has a dihedral angle above `rho`, by an exact predicate.
  bool is_feature_edge(int e, double rho) const {
    return internal::is_sharp_edge(topology_, vertex_points(), e, rho, traits_);
  }

  /// `is_feature_edge(e, rho)` of every edge, by edge index (1 for a feature edge); computed on
  /// first use for a given `rho` and kept until it is asked for another. Asked before
  /// `dihedral_angles()`, the face normals they are decided on are kept for the angles: one pass
  /// over the faces serves both.
  const std::vector<char>& feature_edges(double rho) const { return feature_edges(rho, true); }
  /// @}

  /// \name Access to the internal numbering (vertex and face indices of the index maps)
  /// @{
  const internal::Quad_topology& topology() const { return topology_; }
  const internal::Tracing_state& tracing_state() const { return state_; }
  vertex_descriptor vertex(int i) const {
    if constexpr (internal::Is_surface_mesh<FaceGraph>::value)
      if (own_indices_) return vertex_descriptor(static_cast<typename FaceGraph::size_type>(i));
    return vertices_[i];
  }
  face_descriptor face(int i) const {
    if constexpr (internal::Is_surface_mesh<FaceGraph>::value)
      if (own_indices_) return face_descriptor(static_cast<typename FaceGraph::size_type>(i));
    return faces_[i];
  }
  /// The point of vertex `i`, read from the mesh through the vertex point map.
  Point_reference point(int i) const { return get(vpm_, vertex(i)); }
  int index(vertex_descriptor v) const { return static_cast<int>(get(vim_, v)); }
  const GeomTraits& geom_traits() const { return traits_; }
  /// @}

 private:
  // The points by vertex index, read from the mesh (`points[v]`): what the geometric steps take,
  // in place of a copy of every point.
  struct Vertex_points {
    const Motorcycle_graph* mg;
    Point_reference operator[](int i) const { return mg->point(i); }
  };
  Vertex_points vertex_points() const { return Vertex_points{this}; }

  // Which of two particles meeting head-on inside an edge, having entered it at the same time,
  // keeps the edge: the one whose seed comes first in lexicographic order of points (then of the
  // other end of the seed edge), so that the choice does not depend on the numbering.
  struct Seed_order {
    const Motorcycle_graph* mg;
    bool operator()(int a, int b) const {
      const internal::Path_record &pa = mg->state_.paths[a], &pb = mg->state_.paths[b];
      auto cmp = mg->traits_.compare_xyz_3_object();
      CGAL::Comparison_result c = cmp(mg->point(pa.seed()), mg->point(pb.seed()));
      if (c == CGAL::EQUAL)
        c = cmp(mg->point(mg->topology_.target[pa.first_halfedge]), mg->point(mg->topology_.target[pb.first_halfedge]));
      return c != CGAL::EQUAL ? c == CGAL::SMALLER : a < b;
    }
  };

  template <typename SpeedPolicy>
  void run_engine(const SpeedPolicy& speed) {
    paths_changed();
    const Seed_order seed_order{this};
    internal::Tracing_engine<SpeedPolicy, Seed_order> engine(topology_, state_, speed, seed_order);
    engine.reserve(pending_.size());
    for (const internal::Pending_particle& p : pending_)
      engine.launch(p.path, p.halfedge, typename SpeedPolicy::Time(0));
    pending_.clear();
    engine.run();
    drop_empty_paths();
  }

  // Calls f with the speed policy of the last trace(), which the re-tracing of path flipping and
  // flat path removal must use.
  template <typename F>
  auto with_speed_policy(F&& f) {
    if (travel_time_.empty()) return f(Constant_speed());
    return f(internal::Time_table_speed{&travel_time_});
  }

  // The length of the diagonal of the points' bounding box: the model's scale, to which the
  // feature-curve tests measure lengths.
  double bounding_box_diagonal() const {
    if (topology_.number_of_vertices() == 0) return 0;
    auto bbox = traits_.construct_bbox_3_object();
    CGAL::Bbox_3 b = bbox(point(0));
    for (int v = 0; v < topology_.number_of_vertices(); ++v) b += bbox(point(v));
    return std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                     CGAL::square(b.zmax() - b.zmin()));
  }

  // Euclidean edge lengths, by edge index, computed on first use: the feature curves measure
  // with them, then the speed-controlled trace turns them into its crossing times
  // (`take_edge_lengths()`), so that they are not kept beside the times for the rest of the run.
  const std::vector<double>& edge_lengths() const {
    if (length_.empty() && topology_.number_of_edges() > 0)
      length_ = internal::edge_lengths(topology_, vertex_points());
    return length_;
  }
  std::vector<double> take_edge_lengths() {
    edge_lengths();
    return std::move(length_);
  }

  // The patch of each face for the current paths, flooded once per change of the paths and kept
  // (`patch_labels()`, the tool's output; the statistics count the patches without them).
  const std::vector<int>& cached_labels() const {
    if (!labels_valid_) {
      patch_count_ = static_cast<std::size_t>(internal::label_regions(
          topology_, [this](int e) { return topology_.is_border_edge(e) || state_.edge_path[e] != -1; }, labels_));
      labels_valid_ = patch_count_valid_ = true;
    }
    return labels_;
  }

  // The paths changed: the patches are to be counted, and flooded, again.
  void paths_changed() { labels_valid_ = patch_count_valid_ = false; }

  // The number of patches, once per change of the paths: from the labels when they are flooded
  // already, else counted on the boundary loops of the paths (`internal::count_regions()`), which
  // visits the faces of the regions that may not be grid disks only; a flood of the whole mesh when
  // the loops cannot tell. (The recorder's snapshot, the stages' result and the tool all ask.)
  std::size_t patch_count() const {
    if (!patch_count_valid_) {
      const int n = internal::count_regions(topology_, state_);
      if (n >= 0) {
        patch_count_ = static_cast<std::size_t>(n);
        patch_count_valid_ = true;
      } else {
        cached_labels();
      }
    }
    return patch_count_;
  }

  // The extraordinary vertices of the mesh, counted on first use (the paths do not change them).
  std::size_t extraordinary_vertex_count() const {
    if (extraordinary_count_ == std::size_t(-1)) {
      extraordinary_count_ = 0;
      for (int v = 0; v < topology_.number_of_vertices(); ++v) extraordinary_count_ += topology_.is_extraordinary(v);
    }
    return extraordinary_count_;
  }

  // The face normals that the dihedral angles and the feature edges are computed from. They are
  // released once used, except when the feature edges are computed before the dihedral angles
  // (`feature_coverage()`, and the fc pipeline's first stage): then one pass over the faces serves both.
  const std::vector<typename GeomTraits::Vector_3>& face_normals() const {
    if (normals_.empty()) normals_ = internal::face_normals(topology_, vertex_points(), traits_);
    return normals_;
  }
  const std::vector<char>& feature_edges(double rho, bool keep_normals_for_theta) const {
    if (sharp_rho_ != rho || sharp_.size() != static_cast<std::size_t>(topology_.number_of_edges())) {
      sharp_ = internal::sharp_edges(topology_, face_normals(), rho, traits_);
      sharp_rho_ = rho;
    }
    if (!keep_normals_for_theta || !theta_.empty()) std::vector<typename GeomTraits::Vector_3>().swap(normals_);
    return sharp_;
  }

  halfedge_descriptor halfedge_of(int h) const {
    if constexpr (internal::Is_surface_mesh<FaceGraph>::value)
      if (own_indices_) return halfedge_descriptor(static_cast<typename FaceGraph::size_type>(h));
    return halfedges_[h];
  }

  // Paths that never crossed an edge (their first edge went to another path) carry nothing.
  void drop_empty_paths() {
    paths_changed();
    std::vector<int> new_id(state_.paths.size(), -1);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < state_.paths.size(); ++i) {
      if (state_.paths[i].number_of_edges() == 0) continue;
      new_id[i] = static_cast<int>(kept);
      if (kept != i) state_.paths[kept] = std::move(state_.paths[i]);
      ++kept;
    }
    if (kept == state_.paths.size()) return;
    state_.paths.resize(kept);
    for (int& p : state_.edge_path)
      if (p != -1) p = new_id[p];
  }

  const FaceGraph& graph_;
  VertexPointMap vpm_;
  GeomTraits traits_;
  internal::Quad_topology topology_;
  internal::Tracing_state state_;
  std::vector<halfedge_descriptor> halfedges_;  // by halfedge number, vertices_ and faces_ by index,
                                                // all three empty with the mesh's own indices
  bool own_indices_ = false;
  std::vector<vertex_descriptor> vertices_;
  std::vector<face_descriptor> faces_;
  std::vector<internal::Pending_particle> pending_;
  typename CGAL::GetInitializedVertexIndexMap<FaceGraph>::const_type vim_;
  std::vector<double> travel_time_;                             // per edge, of the last trace; empty for Constant_speed
  mutable std::vector<double> theta_;                           // dihedral angles, on first use
  mutable std::vector<double> length_;                          // edge lengths, from first use to the next trace()
  mutable std::vector<char> sharp_;                             // feature edges for sharp_rho_, on first use
  mutable std::vector<typename GeomTraits::Vector_3> normals_;  // face normals, while in use (face_normals())
  mutable double sharp_rho_ = -1;
  mutable std::vector<int> labels_;      // patch of each face, valid while labels_valid_
  mutable std::size_t patch_count_ = 0;  // number of patches, valid while patch_count_valid_
  mutable bool labels_valid_ = false;
  mutable bool patch_count_valid_ = false;
  mutable std::size_t extraordinary_count_ = std::size_t(-1);  // extraordinary_vertex_count(), on first use
  std::vector<internal::Feature_curve_record> feature_curves_;
  bool seeded_ = false;
  Flip_statistics last_flip_;
  Removal_statistics last_removal_;  // extraordinary vertices marked traced, which clear_paths() must undo
};

}  // namespace qmp

#endif  // QMP_MOTORCYCLE_GRAPH_H
