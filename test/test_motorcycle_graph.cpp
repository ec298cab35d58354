// The motorcycle graph: hand-checked counts, the tracing rules, canonicity, refinement invariance,
// cuts of regions that are not disks.
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>

#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Aff_transformation_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>
#include <boost/property_map/function_property_map.hpp>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <type_traits>

using namespace qmp_test;

namespace {

// The end reason and length of the path from `seed` whose second vertex is at `towards`.
template <typename MG>
const qmp::internal::Path_record* path_from(const MG& mg, const Point& seed, const Point& towards) {
  for (const auto& p : mg.tracing_state().paths)
    if (p.vertices.size() > 1 && mg.point(p.vertices[0]) == seed && mg.point(p.vertices[1]) == towards) return &p;
  return nullptr;
}

// A copy of `m` with vertices and faces in a random order and each face starting at a random corner.
Mesh shuffled(const Mesh& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::size_t> order(num_vertices(m)), position(num_vertices(m));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<Point> points;
  for (std::size_t i = 0; i < order.size(); ++i) {
    position[order[i]] = i;
    points.push_back(m.point(Mesh::Vertex_index(static_cast<Mesh::size_type>(order[i]))));
  }
  std::vector<std::vector<std::size_t>> quads;
  for (Mesh::Face_index f : m.faces()) {
    quads.emplace_back();
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) quads.back().push_back(position[v]);
    std::rotate(quads.back().begin(), quads.back().begin() + static_cast<long>(rng() % 4), quads.back().end());
  }
  std::shuffle(quads.begin(), quads.end(), rng);
  Mesh out;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, quads, out);
  return out;
}

std::vector<std::array<int, 3>> l_voxels() { return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}; }

// Two runs of the same stages on graphs numbered alike gave the same partition: counts, G_W and
// every path vertex by vertex.
template <typename MG1, typename MG2>
void expect_same_paths(const qmp::Partition_statistics& a, const MG1& mg_a, const qmp::Partition_statistics& b,
                       const MG2& mg_b) {
  EXPECT_EQ(a.patches, b.patches);
  EXPECT_EQ(a.t_junctions, b.t_junctions);
  EXPECT_EQ(a.traced_edges, b.traced_edges);
  EXPECT_EQ(mg_a.cost(), mg_b.cost());
  ASSERT_EQ(mg_a.number_of_paths(), mg_b.number_of_paths());
  for (std::size_t i = 0; i < mg_a.number_of_paths(); ++i)
    EXPECT_EQ(mg_a.tracing_state().paths[i].vertices, mg_b.tracing_state().paths[i].vertices);
}

}  // namespace

TEST(MotorcycleGraph, SubdividedCubeHasSixPatches) {
  for (int k : {1, 2, 3, 4, 7}) {
    Mesh m;
    qmp::make_polycube(m, {{0, 0, 0}}, k);
    const qmp::Partition_statistics s = run_mcg(m);
    EXPECT_EQ(s.patches, 6u) << "k = " << k;
    EXPECT_EQ(s.t_junctions, 0u);
    EXPECT_EQ(s.plus_junctions, 0u);
    EXPECT_EQ(s.extraordinary_vertices, 8u);
    EXPECT_EQ(s.traced_edges, static_cast<std::size_t>(12 * k)) << "every cube edge, once";
    EXPECT_EQ(s.cut_paths, 0u);
  }
}

TEST(MotorcycleGraph, HeadOnMeetingInsideAnEdgeGivesTheEdgeToOnePath) {
  // k = 3: the particles from the two ends of each cube edge meet inside its middle edge
  Mesh m;
  qmp::make_polycube(m, {{0, 0, 0}}, 3);
  qmp::Motorcycle_graph<Mesh> mg(m);
  EXPECT_EQ(mg.add_extraordinary_seeds(), 24u);
  mg.trace();
  EXPECT_TRUE(is_valid(mg, m));
  ASSERT_EQ(mg.number_of_paths(), 24u);
  std::size_t lengths[3] = {0, 0, 0};
  for (const auto& p : mg.tracing_state().paths) {
    EXPECT_EQ(p.end, qmp::Path_end::collision);
    ASSERT_GE(p.number_of_edges(), 1u);
    ASSERT_LE(p.number_of_edges(), 2u);
    ++lengths[p.number_of_edges()];
  }
  EXPECT_EQ(lengths[1], 12u);  // one per cube edge lost the middle edge
  EXPECT_EQ(lengths[2], 12u);  // and the other kept it
}

TEST(MotorcycleGraph, BorderExtraordinaryVertexOfAnLShapedPlate) {
  // the reentrant corner is a border vertex of valence 4: two particles, straight to the border
  Mesh m;
  make_planar_cells(m, {{0, 0}, {1, 0}, {0, 1}}, 4);
  qmp::Motorcycle_graph<Mesh> mg(m);
  EXPECT_EQ(mg.add_extraordinary_seeds(), 2u);
  mg.trace();
  mg.cut_non_disk_regions();
  EXPECT_TRUE(is_valid(mg, m));
  const qmp::Partition_statistics s = mg.statistics();
  EXPECT_EQ(s.extraordinary_vertices, 1u);
  EXPECT_EQ(s.patches, 3u);
  EXPECT_EQ(s.t_junctions, 0u);
  for (const auto& p : mg.tracing_state().paths) {
    EXPECT_EQ(p.end, qmp::Path_end::boundary);
    EXPECT_EQ(p.number_of_edges(), 4u);
  }
}

TEST(MotorcycleGraph, RightHandRuleDecidesPerpendicularArrivals) {
  // A staircase: cells (0..2, 0), (0..1, 1), (0, 2). The reentrant corners (2,1) and (1,2) send
  // particles that reach (1,1) at the same time, from the east and from the north. In the face
  // north-east of (1,1), counter-clockwise, the north neighbour precedes (1,1) and the east one
  // follows: the particle from the north goes on, the one from the east stops.
  const int k = 3;
  Mesh m;
  make_planar_cells(m, {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {0, 2}}, k);
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace();
  EXPECT_TRUE(is_valid(mg, m));
  const double d = 1.0 / k;
  const auto* from_east = path_from(mg, Point(2, 1, 0), Point(2 - d, 1, 0));
  const auto* from_north = path_from(mg, Point(1, 2, 0), Point(1, 2 - d, 0));
  ASSERT_NE(from_east, nullptr);
  ASSERT_NE(from_north, nullptr);
  EXPECT_EQ(from_east->end, qmp::Path_end::t_junction);
  EXPECT_EQ(mg.point(from_east->last()), Point(1, 1, 0));
  EXPECT_EQ(from_north->end, qmp::Path_end::boundary);
  EXPECT_EQ(mg.point(from_north->last()), Point(1, 0, 0));
  const qmp::Partition_statistics s = mg.statistics();
  EXPECT_EQ(s.patches, 5u);
  EXPECT_EQ(s.t_junctions, 1u);

  // The mirror image (x -> -x, faces reversed to keep them consistent) swaps the roles: there the
  // image of the eastern particle precedes the vertex in the shared face and goes on.
  Mesh mirrored;
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> quads;
  for (Mesh::Vertex_index v : m.vertices()) points.emplace_back(-m.point(v).x(), m.point(v).y(), 0);
  for (Mesh::Face_index f : m.faces()) {
    quads.emplace_back();
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) quads.back().push_back(v);
    std::reverse(quads.back().begin(), quads.back().end());
  }
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, quads, mirrored);
  qmp::Motorcycle_graph<Mesh> mm(mirrored);
  mm.add_extraordinary_seeds();
  mm.trace();
  EXPECT_TRUE(is_valid(mm, mirrored));
  const auto* image_of_east = path_from(mm, Point(-2, 1, 0), Point(-2 + d, 1, 0));
  const auto* image_of_north = path_from(mm, Point(-1, 2, 0), Point(-1, 2 - d, 0));
  ASSERT_NE(image_of_east, nullptr);
  ASSERT_NE(image_of_north, nullptr);
  // In the mirror, the face at (-1,1) containing both edges lists them the other way round.
  EXPECT_EQ(image_of_east->end, qmp::Path_end::boundary);
  EXPECT_EQ(mm.point(image_of_east->last()), Point(0, 1, 0));
  EXPECT_EQ(image_of_north->end, qmp::Path_end::t_junction);
  EXPECT_EQ(mm.statistics().patches, 5u);
}

TEST(MotorcycleGraph, LShapedPolycubeHasValenceFiveVertices) {
  // Footprint L of three unit squares, height one. 10 convex corners (valence 3) and, at the ends
  // of the reentrant vertical edge, 2 vertices of valence 5. The particles that cross the top and
  // bottom faces from the valence-5 vertices reach the outer polycube edges at the same time as
  // the two particles running along those edges: three arrivals, all stop (4 T-junctions).
  // Patches: 3 on top, 3 below, one per side of the footprint (6).
  Mesh m;
  qmp::make_polycube(m, l_voxels(), 4);
  int valence5 = 0, valence3 = 0;
  for (Mesh::Vertex_index v : m.vertices()) {
    valence5 += degree(v, m) == 5;
    valence3 += degree(v, m) == 3;
  }
  EXPECT_EQ(valence3, 10);
  EXPECT_EQ(valence5, 2);
  const qmp::Partition_statistics s = run_mcg(m);
  EXPECT_EQ(s.extraordinary_vertices, 12u);
  EXPECT_EQ(s.patches, 12u);
  EXPECT_EQ(s.t_junctions, 4u);
  EXPECT_EQ(s.cut_paths, 0u);
}

TEST(MotorcycleGraph, BracketIsPartitioned) {
  Mesh m;
  qmp::make_bracket(m);
  EXPECT_EQ(num_faces(m), 1312u);
  std::map<std::size_t, int> valences;
  for (Mesh::Vertex_index v : m.vertices())
    if (degree(v, m) != 4) ++valences[degree(v, m)];
  EXPECT_GT(valences[3], 0);
  EXPECT_GT(valences[5], 0);
  const qmp::Partition_statistics s = run_mcg(m);
  EXPECT_EQ(s.extraordinary_vertices, 28u);
  EXPECT_GT(s.patches, 6u);
}

TEST(MotorcycleGraph, CanonicalUnderRelabelling) {
  std::vector<Mesh> meshes(3);
  qmp::make_bracket(meshes[0]);
  qmp::make_polycube(meshes[1], l_voxels(), 3);
  make_planar_cells(meshes[2], {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {0, 2}}, 5);
  if (!shared_meshes().empty()) {
    for (const char* f : {"paper/fandisk.off", "stress/eight.off", "boundary/aquadom.obj"}) {
      meshes.emplace_back();
      qmp::IO::read_quad_mesh((shared_meshes() / f).string(), meshes.back());
    }
  }
  for (const Mesh& m : meshes) {
    qmp::Motorcycle_graph<Mesh> reference(m);
    reference.add_extraordinary_seeds();
    reference.trace();
    const auto expected = traced_edges(reference);
    const qmp::Partition_statistics expected_stats = reference.statistics();
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Mesh s = shuffled(m, seed);
      qmp::Motorcycle_graph<Mesh> mg(s);
      mg.add_extraordinary_seeds();
      mg.trace();
      EXPECT_EQ(traced_edges(mg), expected) << "seed " << seed << ", " << num_faces(m) << " faces";
      EXPECT_EQ(mg.statistics().patches, expected_stats.patches);
      EXPECT_EQ(mg.statistics().t_junctions, expected_stats.t_junctions);
      mg.cut_non_disk_regions();
      EXPECT_TRUE(is_valid(mg, s));
    }
  }
}

// Under `Constant_speed` the engine queues its events by time step; a speed map that crosses every
// edge in exactly one unit of double time (the speed of an edge is its own length) goes through
// the general heap. Both must move the particles in the same order: the same paths, vertex by
// vertex, with the same times and ends, from extraordinary seeds and from feature curves, whose
// particles leave at time 0 as well.
TEST(MotorcycleGraph, TimeStepsAndTheHeapTraceTheSamePaths) {
  std::vector<Mesh> meshes(2);
  qmp::make_bracket(meshes[0]);
  qmp::make_polycube(meshes[1], l_voxels(), 3);
  if (!shared_meshes().empty()) {
    for (const char* f : {"paper/rockerarm.obj", "stress/dragon.obj", "stress/two_spheres.obj", "cad/casting.obj",
                          "boundary/aquadom.obj"}) {
      meshes.emplace_back();
      qmp::IO::read_quad_mesh((shared_meshes() / f).string(), meshes.back());
    }
  }
  for (Mesh& m : meshes) {
    for (const bool with_features : {false, true}) {
      qmp::Motorcycle_graph<Mesh> steps(m), heap(m);
      std::vector<Point> points(m.points().begin(), m.points().end());
      const std::vector<double> length = qmp::internal::edge_lengths(heap.topology(), points);
      auto unit_time = m.add_property_map<Mesh::Edge_index, double>("e:unit_time", 1.0).first;
      for (Mesh::Edge_index e : edges(m)) unit_time[e] = length[static_cast<std::size_t>(e)];
      for (qmp::Motorcycle_graph<Mesh>* mg : {&steps, &heap}) {
        mg->add_extraordinary_seeds();
        if (with_features) mg->add_feature_curves();
      }
      steps.trace();
      heap.trace(qmp::speed_from_map(unit_time));
      m.remove_property_map(unit_time);
      const auto &a = steps.tracing_state().paths, &b = heap.tracing_state().paths;
      ASSERT_EQ(a.size(), b.size()) << num_faces(m) << " faces";
      std::size_t vertices_on_paths = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].vertices, b[i].vertices) << "path " << i << " of " << num_faces(m) << " faces";
        EXPECT_EQ(a[i].times, b[i].times) << "path " << i;
        EXPECT_EQ(a[i].end, b[i].end) << "path " << i;
        vertices_on_paths += a[i].vertices.size();
      }
      EXPECT_GT(vertices_on_paths, a.size()) << "particles moved";
      EXPECT_EQ(steps.statistics().patches, heap.statistics().patches);
    }
  }
}

TEST(MotorcycleGraph, RefinementGivesTheRefinedGraph) {
  std::vector<Mesh> meshes(3);
  qmp::make_bracket(meshes[0], 2);
  qmp::make_polycube(meshes[1], l_voxels(), 3);
  qmp::make_polycube(meshes[2], {{0, 0, 0}}, 3);
  if (!shared_meshes().empty()) {
    for (const char* f : {"paper/fandisk.off", "paper/botijo.obj", "cad/part_qf.obj"}) {
      meshes.emplace_back();
      qmp::IO::read_quad_mesh((shared_meshes() / f).string(), meshes.back());
    }
  }
  for (Mesh& m : meshes) {
    const qmp::Partition_statistics coarse = run_mcg(m, false);
    qmp::refine_quad_mesh(m, 1);
    const qmp::Partition_statistics fine = run_mcg(m, false);
    EXPECT_EQ(fine.patches, coarse.patches) << num_faces(m) << " faces after refinement";
    EXPECT_EQ(fine.t_junctions, coarse.t_junctions);
    EXPECT_EQ(fine.traced_edges, 2 * coarse.traced_edges);
  }
}

TEST(MotorcycleGraph, TorusWithoutExtraordinaryVertexIsCutIntoRectangles) {
  // A loop leaves an annulus; a patch must not touch itself, so the greedy cuts end with two loops
  // around and a line across each of the two annuli: four rectangles.
  Mesh m;
  qmp::make_torus(m, 24, 10);
  qmp::Motorcycle_graph<Mesh> mg(m);
  EXPECT_EQ(mg.add_extraordinary_seeds(), 0u);
  mg.trace();
  EXPECT_FALSE(is_valid(mg, m)) << "a closed torus is no disk";
  mg.cut_non_disk_regions();
  EXPECT_TRUE(is_valid(mg, m));
  const qmp::Partition_statistics s = mg.statistics();
  EXPECT_EQ(s.patches, 4u);
  EXPECT_EQ(s.traced_edges, 2 * 24u + 2 * 10u);
  EXPECT_EQ(s.cut_paths, s.paths);
  for (const auto& p : mg.tracing_state().paths) EXPECT_EQ(p.kind, qmp::Path_kind::cut);
}

TEST(MotorcycleGraph, CylinderWithoutExtraordinaryVertexIsCutTwice) {
  // One line across leaves a patch touching itself along the line: two lines make two rectangles.
  Mesh m;
  qmp::make_cylinder(m, 16, 5);
  qmp::Motorcycle_graph<Mesh> mg(m);
  EXPECT_EQ(mg.add_extraordinary_seeds(), 0u);
  mg.trace();
  mg.cut_non_disk_regions();
  EXPECT_TRUE(is_valid(mg, m));
  const qmp::Partition_statistics s = mg.statistics();
  EXPECT_EQ(s.patches, 2u);
  EXPECT_EQ(s.traced_edges, 10u) << "two lines from border to border";
  // the second line is the first one's parallel farthest from it: two halves, not a strip of
  // width one beside the first line
  auto patch = m.add_property_map<Mesh::Face_index, int>("f:patch", -1).first;
  mg.output_partition(patch);
  std::map<int, int> quads;
  for (Mesh::Face_index f : faces(m)) ++quads[patch[f]];
  ASSERT_EQ(quads.size(), 2u);
  for (const auto& [p, n] : quads) EXPECT_EQ(n, 8 * 5) << "patch " << p;
}

TEST(MotorcycleGraph, PlanarGridIsOnePatch) {
  Mesh m;
  CGAL::make_grid(7, 4, m, false);
  const qmp::Partition_statistics s = run_mcg(m);
  EXPECT_EQ(s.patches, 1u);
  EXPECT_EQ(s.paths, 0u);
}

TEST(MotorcycleGraph, PolyhedronGivesTheSameResultAsSurfaceMesh) {
  using Polyhedron = CGAL::Polyhedron_3<Kernel>;
  Mesh m;
  qmp::make_bracket(m);
  Polyhedron p;
  CGAL::copy_face_graph(m, p);
  const qmp::Partition_statistics a = run_mcg(m), b = run_mcg(p);
  EXPECT_EQ(a.patches, b.patches);
  EXPECT_EQ(a.t_junctions, b.t_junctions);
  EXPECT_EQ(a.traced_edges, b.traced_edges);
}

// The graph reads the points through the vertex point map, keeping no copy: a map that gives each
// point by value (computed, not stored in the mesh), and a Polyhedron (descriptor tables instead of
// the mesh's own indices), give the same paths as the Surface_mesh's own map, with every stage of fc
// (normals, lengths, the seed order, the cut's vertex order, the kink test of the removal).
TEST(MotorcycleGraph, PointsByValueAndPolyhedronGiveTheSamePaths) {
  using Polyhedron = CGAL::Polyhedron_3<Kernel>;
  Mesh m;
  qmp::make_bracket(m);
  Polyhedron p;
  CGAL::copy_face_graph(m, p);
  const auto by_value = boost::make_function_property_map<Mesh::Vertex_index>([&m](Mesh::Vertex_index v) {
    const Point& q = m.point(v);
    return Point(q.x(), q.y(), q.z());
  });
  qmp::Motorcycle_graph<Mesh> own(m);
  using By_value = std::decay_t<decltype(by_value)>;
  qmp::Motorcycle_graph<Mesh, By_value> computed(m, CGAL::parameters::vertex_point_map(by_value));
  qmp::Motorcycle_graph<Polyhedron> polyhedron(p);
  static_assert(std::is_same_v<decltype(computed.point(0)), Point>, "a map by value gives points by value");
  static_assert(std::is_same_v<decltype(own.point(0)), const Point&>, "the mesh's map gives references");
  const auto np = qmp::parameters::method(qmp::Method::fc).remove_flat_paths(true);
  const qmp::Partition_statistics a = qmp::run_partition_stages(own, np);
  const qmp::Partition_statistics b = qmp::run_partition_stages(computed, np);
  const qmp::Partition_statistics c = qmp::run_partition_stages(polyhedron, np);
  EXPECT_GT(a.paths, 0u);
  EXPECT_TRUE(is_valid(own, m));
  EXPECT_TRUE(is_valid(computed, m));
  EXPECT_TRUE(is_valid(polyhedron, p));
  EXPECT_EQ(c.patches, a.patches);
  EXPECT_EQ(c.t_junctions, a.t_junctions);
  EXPECT_EQ(c.traced_edges, a.traced_edges);
  expect_same_paths(a, own, b, computed);
  // the Polyhedron numbers vertices and paths its own way: its paths, as point sequences, are the same
  auto point_paths = [](const auto& mg) {
    std::vector<std::vector<Point>> result;
    for (const auto& path : mg.tracing_state().paths) {
      result.emplace_back();
      for (int v : path.vertices) result.back().push_back(mg.point(v));
    }
    std::sort(result.begin(), result.end());
    return result;
  };
  EXPECT_EQ(point_paths(polyhedron), point_paths(own));
  EXPECT_DOUBLE_EQ(polyhedron.cost(), own.cost());  // summed in another order of the paths
}

TEST(MotorcycleGraph, OneCallFunctionWritesTheCallersMaps) {
  Mesh m;
  qmp::make_bracket(m);
  auto patch = m.add_property_map<Mesh::Face_index, std::size_t>("f:patch", 0).first;
  auto constrained = m.add_property_map<Mesh::Edge_index, bool>("e:constrained", false).first;
  const qmp::Partition_statistics s = qmp::partition_quad_mesh(
      m, patch, qmp::parameters::method(qmp::Method::mcg).edge_is_constrained_map(constrained));
  EXPECT_TRUE(qmp::is_structured_partition(m, patch));
  std::size_t max_patch = 0, constrained_edges = 0;
  for (Mesh::Face_index f : m.faces()) max_patch = std::max(max_patch, patch[f]);
  for (Mesh::Edge_index e : m.edges()) constrained_edges += constrained[e];
  EXPECT_EQ(max_patch + 1, s.patches);
  EXPECT_EQ(constrained_edges, s.traced_edges);
  // CGAL's own packs work too
  const qmp::Partition_statistics t = qmp::partition_quad_mesh(m, patch, CGAL::parameters::geom_traits(Kernel()));
  EXPECT_EQ(t.patches, s.patches);
}

TEST(MotorcycleGraph, WithoutCutsTheCheckerReportsTheAnnulus) {
  Mesh m;
  qmp::make_cylinder(m, 12, 4);
  auto patch = m.add_property_map<Mesh::Face_index, int>("f:patch", 0).first;
  qmp::partition_quad_mesh(m, patch, qmp::parameters::cut_non_disk_regions(false));
  const qmp::Partition_check c = qmp::check_structured_partition(m, patch);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.message.find("not a disk"), std::string::npos) << c.message;
}

// validate_input(false): for a mesh validated already (read_quad_mesh() validates what it reads),
// every stage gives what it gives after the validation.
TEST(MotorcycleGraph, WithoutRevalidationTheResultIsTheSame) {
  std::vector<Mesh> meshes(2);
  qmp::make_bracket(meshes[0]);
  const std::filesystem::path fandisk = shared_meshes() / "paper" / "fandisk.off";
  if (!shared_meshes().empty() && std::filesystem::exists(fandisk))
    qmp::IO::read_quad_mesh(fandisk.string(), meshes[1]);
  else
    qmp::make_torus(meshes[1], 16, 12);
  for (const Mesh& m : meshes) {
    for (qmp::Method method : {qmp::Method::mcg, qmp::Method::fc}) {
      qmp::Motorcycle_graph<Mesh> checked(m), trusted(m, qmp::parameters::validate_input(false));
      const auto np = qmp::parameters::method(method).remove_flat_paths(true);
      const qmp::Partition_statistics a = qmp::run_partition_stages(checked, np);
      const qmp::Partition_statistics b = qmp::run_partition_stages(trusted, np);
      expect_same_paths(a, checked, b, trusted);
      std::vector<int> la, lb;
      checked.patch_labels(la);
      trusted.patch_labels(lb);
      EXPECT_EQ(la, lb);
      EXPECT_TRUE(is_valid(trusted, m));
    }
    // the one-call function passes the parameter on
    std::vector<int> a(num_faces(m)), b(num_faces(m));
    qmp::partition_quad_mesh(m, boost::make_iterator_property_map(a.begin(), get(CGAL::face_index, m)));
    qmp::partition_quad_mesh(m, boost::make_iterator_property_map(b.begin(), get(CGAL::face_index, m)),
                             qmp::parameters::validate_input(false));
    EXPECT_EQ(a, b);
  }
}

// An invalid mesh passed with validate_input(false) is the caller's responsibility: nothing is
// checked (the constructor raises no error); with the default it is rejected with its location.
TEST(MotorcycleGraph, WithoutValidationAnInvalidMeshIsNotChecked) {
  Mesh m;
  const Mesh::Vertex_index a = m.add_vertex(Point(0, 0, 0)), b = m.add_vertex(Point(1, 0, 0)),
                           c = m.add_vertex(Point(0, 1, 0));
  m.add_face(a, b, c);
  try {
    qmp::Motorcycle_graph<Mesh> mg(m);
    ADD_FAILURE() << "a triangle was accepted";
  } catch (const qmp::Invalid_mesh_error& e) {
    EXPECT_NE(std::string(e.what()).find("face 0 has 3 vertices"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(qmp::Motorcycle_graph<Mesh> mg(m, qmp::parameters::validate_input(false)));
}

// The feature edges of all edges at once are those of is_feature_edge() one at a time, for each rho.
TEST(MotorcycleGraph, FeatureEdgesOfAllEdgesAreThoseOfEachEdge) {
  Mesh m;
  qmp::make_bracket(m);
  qmp::Motorcycle_graph<Mesh> mg(m);
  for (double rho : {0.0, 0.4, 1.2, 0.4, 3.2}) {
    const std::vector<char>& sharp = mg.feature_edges(rho);
    ASSERT_EQ(sharp.size(), static_cast<std::size_t>(mg.topology().number_of_edges()));
    std::size_t count = 0;
    for (int e = 0; e < mg.topology().number_of_edges(); ++e) {
      EXPECT_EQ(sharp[e] != 0, mg.is_feature_edge(e, rho)) << "edge " << e << ", rho " << rho;
      count += sharp[e] != 0;
    }
    if (rho == 0.4) {
      EXPECT_GT(count, 0u);
    }
  }
}
