/// \file partition_types.h
/// \ingroup PkgQmpTypes
/// The public types of the partitioning pipeline and the defaults of its parameters: the bottom of
/// the include graph. This header includes nothing of qmp; every other header of the partition,
/// the engines of `internal/` included, reads its types from here (see doc/architecture.md).
/// \defgroup PkgQmpTypes Types and defaults
/// The types that the steps hand out, and the default of every parameter, each written once
/// (partition_types.h, parameters.h, exceptions.h).

/// \defgroup PkgQmpPipeline The pipeline
/// `partition_quad_mesh()`, `run_partition_stages()`, the staged class `Motorcycle_graph`, the
/// visitor concept and `Partition_recorder`.

/// \defgroup PkgQmpDihedral Dihedral angles
/// theta(e) and the feature-edge predicate (dihedral_angles.h).

/// \defgroup PkgQmpTracing Seeds, tracing and speed control
/// The motorcycle graph and its speed policies (motorcycle_tracing.h, speed_control.h).

/// \defgroup PkgQmpFeatures Feature curves
/// Extraction, tagging and integration of feature curves (feature_curves.h).

/// \defgroup PkgQmpCut Cuts of non-disk regions
/// The cuts that make every region a grid disk (cut_non_disk_regions.h).

/// \defgroup PkgQmpCost The path cost
/// F(W) and G_W (path_cost.h).

/// \defgroup PkgQmpFlipping Path flipping
/// The PF operation and its searches (path_flipping.h).

/// \defgroup PkgQmpRemoval Flat path removal
/// The removal of flat paths with the smoothness criterion (remove_flat_paths.h).

/// \defgroup PkgQmpCheck The checker
/// Whether a partition is structured (is_structured_partition.h).

/// \defgroup PkgQmpOutput Patch grids, layout and generators
/// What is built from a partition, and the meshes the library generates (patch_grids.h,
/// partition_layout.h, generators.h).

#ifndef QMP_PARTITION_TYPES_H
#define QMP_PARTITION_TYPES_H

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace qmp {

/// The default values of the named parameters (radians for angles).
namespace defaults {
inline constexpr double alpha = 0.4;              ///< weight of flat edges in F(W) (the paper: 0.4 for every model)
inline constexpr double epsilon = 1.0;            ///< an edge with theta <= epsilon is flat (1.0 CAD, 0.2 smooth)
inline constexpr double min_speed = 0.01;         ///< lower bound of the speed-control speed
inline constexpr double rho = 0.4;                ///< feature edges have theta > rho
inline constexpr double feature_length = 0.1;     ///< shortest kept feature curve, share of the diagonal
inline constexpr double tagging_distance = 0.02;  ///< reach of tagging, share of the diagonal
inline constexpr std::size_t tau = 15;            ///< shortest kept feature curve in edges (the paper's reading)
inline constexpr double eta = 0;                  ///< flat path removal removes paths with F(W) > eta
/// the angle P of the smoothness criterion: 25 degrees
inline constexpr double smooth_angle = 25 * 3.14159265358979323846 / 180;
inline constexpr bool tagging = true;               ///< drop the sharp edges alongside a kept feature curve
inline constexpr bool cut_non_disk_regions = true;  ///< cut the regions that are not grid disks
inline constexpr bool remove_flat_paths = false;    ///< flat path removal after `Method::fc`
inline constexpr bool smoothness = true;            ///< the smoothness criterion of flat path removal
inline constexpr bool removal_variant = false;      ///< the removal with the other smoothness setting too
inline constexpr bool validate_input = true;        ///< `Motorcycle_graph` validates its mesh
// the defaults of the enumerated parameters follow their enums: `method`, `flip_search`
}  // namespace defaults

/// The name of enumerator `e` in `names`, which lists the names of the enumerators of `Enum` in
/// their order (0, 1, ...): the one way the `to_string()` functions below name an enumerator.
template <typename Enum, std::size_t N>
const char* enum_name(Enum e, const char* const (&names)[N]) {
  const auto i = static_cast<std::size_t>(e);
  return i < N ? names[i] : "?";
}

/// The partitioning methods of the paper (section 3 and 4).
enum class Method {
  mcg,  ///< plain motorcycle graph (Eppstein et al. 2008): equal speeds, canonical
  sc,   ///< speed control: particles move at the dihedral angle of their next edge (section 4.1)
  pf,   ///< speed control, then greedy (or random) path flipping (section 4.2)
  fc    ///< feature curves as extra seeds, speed control, path flipping (section 4.3): the paper's
        ///< full method; with `remove_flat_paths(true)`, flat path removal after it (section 5)
};

inline const char* to_string(Method m) {
  static constexpr const char* names[] = {"mcg", "sc", "pf", "fc"};
  static_assert(std::size(names) == static_cast<std::size_t>(Method::fc) + 1, "a name for every enumerator");
  return enum_name(m, names);
}

namespace defaults {
inline constexpr Method method = Method::mcg;  ///< the method of `partition_quad_mesh()`
}  // namespace defaults

/// The method named `name` ("mcg", "sc", "pf" or "fc", as `to_string(Method)` writes it).
/// \throws std::invalid_argument for any other name.
inline Method to_method(const std::string& name) {
  for (const Method m : {Method::mcg, Method::sc, Method::pf, Method::fc})
    if (name == to_string(m)) return m;
  throw std::invalid_argument("qmp: no method '" + name + "' (mcg, sc, pf or fc)");
}

/// The stages of `partition_quad_mesh()`, as its visitor sees them.
enum class Partition_stage {
  validation,       ///< the input is validated and its connectivity copied (`Motorcycle_graph`'s constructor)
  dihedral_angles,  ///< theta of every edge (methods sc, pf, fc), and for fc the feature edges
  seeds,            ///< particles on the edges of extraordinary vertices
  feature_curves,   ///< feature curves extracted and added as paths (fc)
  trace,            ///< motorcycle tracing, constant speed (mcg) or speed control
  cut,              ///< cuts of the regions that are not grid disks
  flip,             ///< path flipping (pf, fc)
  removal           ///< flat path removal (fc with `remove_flat_paths(true)`)
};

inline const char* to_string(Partition_stage s) {
  static constexpr const char* names[] = {"validation", "dihedral_angles", "seeds", "feature_curves", "trace", "cut",
                                          "flip",       "removal"};
  static_assert(std::size(names) == static_cast<std::size_t>(Partition_stage::removal) + 1,
                "a name for every enumerator");
  return enum_name(s, names);
}

/// The stages that `run_partition_stages()` runs for `method`, in order, when the regions are cut
/// (`cut_non_disk_regions(true)`, the default) and, for `Method::fc`, with flat path removal
/// (`remove_flat_paths(true)`); `validation` is `partition_quad_mesh()`'s and not listed. The
/// one table of methods and stages: the pipeline runs it, the tool and the benchmark read it.
///
/// | method | stages, in order |
/// |---|---|
/// | mcg | seeds, trace (constant speed), cut |
/// | sc | dihedral_angles, seeds, trace (speed control), cut |
/// | pf | dihedral_angles, seeds, trace (speed control), cut, flip |
/// | fc | dihedral_angles, seeds, feature_curves, trace (speed control), cut, flip, removal |
inline std::vector<Partition_stage> stages_of(Method method) {
  using S = Partition_stage;
  switch (method) {
    case Method::mcg:
      return {S::seeds, S::trace, S::cut};
    case Method::sc:
      return {S::dihedral_angles, S::seeds, S::trace, S::cut};
    case Method::pf:
      return {S::dihedral_angles, S::seeds, S::trace, S::cut, S::flip};
    case Method::fc:
      break;
  }
  return {S::dihedral_angles, S::seeds, S::feature_curves, S::trace, S::cut, S::flip, S::removal};
}

/// The stages whose times make the paper's t_SC (speed control: the angles, the seeds, the trace
/// and the cuts); t_FC is `feature_curves`, t_PF `flip`, t_R `removal`.
inline std::vector<Partition_stage> speed_control_stages() {
  using S = Partition_stage;
  return {S::dihedral_angles, S::seeds, S::trace, S::cut};
}

/// What a path traces: the motorcycle graph proper (from an extraordinary vertex), a feature curve
/// of one of the paper's types (section 4.3) with the tracing that continues it, or a cut added to
/// make every patch a disk.
enum class Path_kind { extraordinary, cut, feature_type1, feature_type2, feature_type3, feature_closed };

/// How a path ended.
enum class Path_end {
  running,       ///< not traced yet
  boundary,      ///< reached the border of the mesh
  t_junction,    ///< reached a vertex already on a path (its own included)
  collision,     ///< met another particle head-on (inside an edge or at a vertex), or three or more met
  extraordinary  ///< reached an extraordinary vertex
};

inline const char* to_string(Path_kind k) {
  static constexpr const char* names[] = {"extraordinary", "cut",           "feature_type1",
                                          "feature_type2", "feature_type3", "feature_closed"};
  static_assert(std::size(names) == static_cast<std::size_t>(Path_kind::feature_closed) + 1,
                "a name for every enumerator");
  return enum_name(k, names);
}

inline const char* to_string(Path_end e) {
  static constexpr const char* names[] = {"running", "boundary", "t_junction", "collision", "extraordinary"};
  static_assert(std::size(names) == static_cast<std::size_t>(Path_end::extraordinary) + 1,
                "a name for every enumerator");
  return enum_name(e, names);
}

/// A path by vertex indices (of the graph's vertex index map), from its seed to its end vertex.
struct Indexed_path {
  std::vector<int> vertices;
  Path_kind kind = Path_kind::extraordinary;
  Path_end end = Path_end::running;
  int seed() const { return vertices.front(); }
};

/// A path as a snapshot of a stage holds it: vertex indices, and its cost.
struct Path_snapshot {
  std::vector<std::size_t> vertices;
  Path_kind kind;
  Path_end end;
  double cost;  ///< F(W)
};

/// Feature curves by their ends (paper, section 4.3): type 1, both ends extraordinary; type 2, one;
/// type 3, none; closed, a loop.
enum class Feature_curve_type { type1, type2, type3, closed };

inline const char* to_string(Feature_curve_type t) {
  static constexpr const char* names[] = {"type1", "type2", "type3", "closed"};
  static_assert(std::size(names) == static_cast<std::size_t>(Feature_curve_type::closed) + 1,
                "a name for every enumerator");
  return enum_name(t, names);
}

/// A feature curve by vertex indices: for type 2 the extraordinary end first; a closed curve repeats
/// its first vertex at the end.
struct Indexed_feature_curve {
  std::vector<int> vertices;
  Feature_curve_type type = Feature_curve_type::type3;
};

/// A path by its vertices (`Motorcycle_graph::Path`): a straight chain of mesh edges, from its seed
/// vertex to its end vertex; a range of vertices, as `check_structured_partition()` reads it.
template <typename Vertex>
struct Vertex_path {
  std::vector<Vertex> vertices;
  Path_kind kind;
  Path_end end_reason;
  Vertex seed() const { return vertices.front(); }
  typename std::vector<Vertex>::const_iterator begin() const { return vertices.begin(); }
  typename std::vector<Vertex>::const_iterator end() const { return vertices.end(); }
};

/// A feature curve by its vertices (`Motorcycle_graph::Feature_curve`), in the order of
/// `Indexed_feature_curve`.
template <typename Vertex>
struct Vertex_feature_curve {
  std::vector<Vertex> vertices;
  Feature_curve_type type;
};

/// Speed policy of the motorcycle graph: every edge takes one unit of exact integer time.
/// A speed policy provides `Time` (an ordered arithmetic type) and `Time travel_time(int h) const`,
/// the time to cross halfedge `h` of the engine's numbering, >= 0.
struct Constant_speed {
  using Time = std::int64_t;
  Time travel_time(int /*halfedge*/) const { return 1; }
};

/// The speed of the paper's SC algorithm: f = theta(next edge), at least `min_speed`.
struct Dihedral_speed {
  double min_speed = defaults::min_speed;
};

enum class Flip_search { greedy, random };

namespace defaults {
inline constexpr Flip_search flip_search = Flip_search::greedy;  ///< the search of path flipping
}  // namespace defaults

/// One applied PF operation, as the `flip_applied()` callback of a partition visitor sees it.
struct Flip_step {
  std::size_t iteration;  ///< 1 for the first applied operation
  double cost;            ///< G_W after it
  int path;               ///< the truncated path
  int vertex;             ///< the vertex index where it was truncated
};

/// What path flipping did.
struct Flip_statistics {
  std::size_t iterations = 0;            ///< operations applied
  std::size_t candidates_evaluated = 0;  ///< operations applied and undone to measure them
  double cost_before = 0, cost_after = 0;
};

/// What flat path removal did.
struct Removal_statistics {
  std::size_t removed = 0;             ///< paths removed
  std::size_t tried = 0;               ///< removals applied and measured
  std::size_t rejected_cost = 0;       ///< undone because G_W rose
  std::size_t rejected_kink = 0;       ///< undone by the smoothness criterion
  std::size_t rejected_structure = 0;  ///< undone because a region was no longer a grid disk
  double cost_before = 0, cost_after = 0;
};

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

/// The verdict of `check_structured_partition()`.
struct Partition_check {
  bool valid = true;
  std::string message;  ///< why not, naming the first offending patch, path, vertex or face
  std::size_t patches = 0;
  explicit operator bool() const { return valid; }
};

}  // namespace qmp

#endif  // QMP_PARTITION_TYPES_H
