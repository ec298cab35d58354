// Speed control, the path cost, and path flipping (paper, sections 3.4, 4.1, 4.2).
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/generators.h>
#include <qmp/internal/Path_flipper.h>
#include <qmp/internal/Touched_region_check.h>
#include <qmp/partition_quad_mesh.h>

#include <map>
#include <random>

using namespace qmp_test;

namespace {

// The staircase of cells (0..2, 0), (0..1, 1), (0, 2), k x k quads per cell, folded by
// `fold` radians along the line y = 1 (the part y > 1 rises): the line from (2,1) to (0,1) is a
// sharp crease. The reentrant corners (2,1) and (1,2) send particles that reach (1,1) together
// under constant speed; the right-hand rule lets the one from (1,2) (flat, going down) through.
Mesh folded_staircase(int k, double fold) {
  Mesh m;
  make_planar_cells(m, {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {0, 2}}, k);
  for (Mesh::Vertex_index v : m.vertices()) {
    const Point p = m.point(v);
    if (p.y() > 1) m.point(v) = Point(p.x(), 1 + (p.y() - 1) * std::cos(fold), (p.y() - 1) * std::sin(fold));
  }
  return m;
}

template <typename MG>
const qmp::internal::Path_record* path_from(const MG& mg, double x, double y) {
  for (const auto& p : mg.tracing_state().paths) {
    const Point s = mg.point(p.vertices[0]);
    if (s.x() == x && s.y() == y && p.vertices.size() > 1) {
      const Point t = mg.point(p.vertices[1]);
      // the particle of interest moves along the crease line or down the x = 1 line
      if ((y == 1 && t.y() == 1 && t.x() < x) || (x == 1 && t.x() == 1 && t.y() < y)) return &p;
    }
  }
  return nullptr;
}

std::vector<std::vector<int>> path_vertex_lists(const qmp::internal::Tracing_state& s) {
  std::vector<std::vector<int>> r;
  for (const auto& p : s.paths) r.push_back(p.vertices);
  std::sort(r.begin(), r.end());
  return r;
}

}  // namespace

TEST(SpeedControl, AFastParticleClaimsTheCrease) {
  const int k = 3;
  const Mesh m = folded_staircase(k, 1.0);
  qmp::Motorcycle_graph<Mesh> mcg(m), sc(m);
  for (auto* mg : {&mcg, &sc}) mg->add_extraordinary_seeds();
  mcg.trace();
  sc.trace(qmp::Dihedral_speed());
  EXPECT_TRUE(is_valid(mcg, m));
  EXPECT_TRUE(is_valid(sc, m));
  // constant speed: the crease particle yields at (1,1)
  const auto* crease_mcg = path_from(mcg, 2, 1);
  ASSERT_NE(crease_mcg, nullptr);
  EXPECT_EQ(crease_mcg->end, qmp::Path_end::t_junction);
  EXPECT_EQ(mcg.point(crease_mcg->last()).x(), 1);
  // speed control: it runs at speed 1.0 instead of 0.01 and passes (1,1) first, to the border
  const auto* crease_sc = path_from(sc, 2, 1);
  ASSERT_NE(crease_sc, nullptr);
  EXPECT_EQ(crease_sc->end, qmp::Path_end::boundary);
  EXPECT_EQ(sc.point(crease_sc->last()).x(), 0);
  EXPECT_EQ(crease_sc->number_of_edges(), static_cast<std::size_t>(2 * k));
  // the whole crease is on a path now: full feature coverage, and a lower cost
  EXPECT_DOUBLE_EQ(sc.feature_coverage(qmp::parameters::rho(0.4)).covered, 1.0);
  EXPECT_LT(mcg.feature_coverage(qmp::parameters::rho(0.4)).covered, 1.0);
  EXPECT_LT(sc.cost(), mcg.cost());
  EXPECT_EQ(sc.tracing_state().paths.size(), mcg.tracing_state().paths.size());
}

TEST(SpeedControl, UserSpeedMapIsASpeedPolicy) {
  // With a speed of 1 everywhere, speed control is the motorcycle graph up to edge lengths: on a
  // mesh of equal edges the same graph.
  Mesh m;
  qmp::make_bracket(m);
  auto one = m.add_property_map<Mesh::Edge_index, double>("e:speed", 1.0).first;
  qmp::Motorcycle_graph<Mesh> a(m), b(m);
  a.add_extraordinary_seeds();
  b.add_extraordinary_seeds();
  a.trace();
  b.trace(qmp::speed_from_map(one));
  EXPECT_EQ(traced_edges(a), traced_edges(b));
  auto zero = m.add_property_map<Mesh::Edge_index, double>("e:zero", 0.0).first;
  qmp::Motorcycle_graph<Mesh> c(m);
  c.add_extraordinary_seeds();
  EXPECT_THROW(c.trace(qmp::speed_from_map(zero)), std::invalid_argument);
  // through the one-call function
  auto patch = m.add_property_map<Mesh::Face_index, int>("f:patch", 0).first;
  qmp::partition_quad_mesh(m, patch, qmp::parameters::method(qmp::Method::sc).speed_map(one));
  EXPECT_TRUE(qmp::is_structured_partition(m, patch));
}

TEST(SpeedControl, IndependentOfTheOrderOfVerticesAndFaces) {
  // no exactly equal arrival times on this mesh: the traced edges must not depend on the order
  Mesh m = folded_staircase(4, 0.7);
  qmp::Motorcycle_graph<Mesh> a(m);
  a.add_extraordinary_seeds();
  a.trace(qmp::Dihedral_speed());
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> quads;
  for (Mesh::Vertex_index v : m.vertices()) points.push_back(m.point(v));
  std::reverse(points.begin(), points.end());
  const std::size_t n = points.size();
  for (Mesh::Face_index f : m.faces()) {
    quads.emplace_back();
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) quads.back().push_back(n - 1 - v);
    std::rotate(quads.back().begin(), quads.back().begin() + 1, quads.back().end());
  }
  std::reverse(quads.begin(), quads.end());
  Mesh r;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, quads, r);
  qmp::Motorcycle_graph<Mesh> b(r);
  b.add_extraordinary_seeds();
  b.trace(qmp::Dihedral_speed());
  EXPECT_EQ(traced_edges(a), traced_edges(b));
}

TEST(PathCost, CostAndCoverageOfTheCube) {
  // 12 cube edges of k edges each, theta = pi/2 > epsilon: F = -k pi/2 per edge, G_W = -12 k pi/2
  const int k = 4;
  Mesh m;
  qmp::make_polycube(m, {{0, 0, 0}}, k);
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace();
  EXPECT_NEAR(mg.cost(), -12 * k * 1.5707963267948966, 1e-9);
  const qmp::Feature_coverage c = mg.feature_coverage(qmp::parameters::rho(0.4));
  EXPECT_EQ(c.feature_edges, static_cast<std::size_t>(12 * k));
  EXPECT_EQ(c.covered_edges, c.feature_edges);
  EXPECT_DOUBLE_EQ(c.covered, 1.0);
  // The cuts of a 12-sided cylinder: two lines of 4 edges along it, each with theta = 2 pi / 12,
  // flat for epsilon = 1 (F = -theta + alpha per edge), sharp for epsilon = 0.5 (F = -theta).
  Mesh cyl;
  qmp::make_cylinder(cyl, 12, 4);
  qmp::Motorcycle_graph<Mesh> cg(cyl);
  cg.trace();
  cg.cut_non_disk_regions();
  const double theta = 6.283185307179586 / 12;
  EXPECT_NEAR(cg.cost(), 8 * (-theta + 0.4), 1e-9) << "default alpha 0.4, epsilon 1.0: every edge is flat";
  EXPECT_NEAR(cg.cost(qmp::parameters::epsilon(0.5)), -8 * theta, 1e-9);
  EXPECT_NEAR(cg.cost(qmp::parameters::alpha(1.0)), 8 * (-theta + 1.0), 1e-9);
}

TEST(PathFlipping, TJunctionFlipLetsTheBlockedPathThrough) {
  // On the flat staircase, constant speed: the right-hand rule gives (1,1) to the path coming
  // down x = 1; flipping that path at (1,1) truncates it there and frees the crease path, which
  // then runs on to the border: the configuration of the speed control above.
  const int k = 3;
  const Mesh m = folded_staircase(k, 0.0);
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace();
  const auto& paths = mg.tracing_state().paths;
  int down = -1;
  for (std::size_t i = 0; i < paths.size(); ++i)
    if (mg.point(paths[i].vertices[0]) == Point(1, 2, 0) && mg.point(paths[i].last()) == Point(1, 0, 0))
      down = static_cast<int>(i);
  ASSERT_NE(down, -1);
  ASSERT_EQ(mg.point(paths[down].vertices[k]), Point(1, 1, 0));
  EXPECT_FALSE(mg.flip(down, 0)) << "the seed vertex is no PF position";
  ASSERT_TRUE(mg.flip(down, k));
  EXPECT_TRUE(is_valid(mg, m));
  EXPECT_EQ(paths[down].number_of_edges(), static_cast<std::size_t>(k));
  EXPECT_EQ(mg.point(paths[down].last()), Point(1, 1, 0));
  const auto* crease = path_from(mg, 2, 1);
  ASSERT_NE(crease, nullptr);
  EXPECT_EQ(crease->end, qmp::Path_end::boundary);
  EXPECT_EQ(mg.point(crease->last()), Point(0, 1, 0));
  EXPECT_EQ(mg.statistics().patches, 5u);
  EXPECT_EQ(mg.statistics().t_junctions, 1u);
}

TEST(PathFlipping, CoincidentJunctionsAtTheEndVertex) {
  // L-shaped polycube: at the outer top edge, three particles arrive together and all stop (a
  // coincident T). Flipping the crossing particle at its end vertex frees the two that run along
  // the edge: they meet head-on again and stop again, a no-op. Flipping one of those instead frees
  // the other two, which meet perpendicularly: the right-hand rule lets one through, if it can.
  Mesh m;
  qmp::make_polycube(m, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 4);
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace();
  const auto before = path_vertex_lists(mg.tracing_state());
  std::map<int, std::vector<int>> ending;
  for (std::size_t i = 0; i < mg.number_of_paths(); ++i)
    ending[mg.tracing_state().paths[i].last()].push_back(static_cast<int>(i));
  int coincident = 0;
  for (const auto& [v, ps] : ending) {
    if (ps.size() != 3 || mg.topology().is_extraordinary(v)) continue;
    ++coincident;
    for (int p : ps) {
      qmp::Motorcycle_graph<Mesh> copy(m);
      copy.add_extraordinary_seeds();
      copy.trace();
      const auto& r = copy.tracing_state().paths[p];
      if (copy.flip(p, r.vertices.size() - 1))
        EXPECT_TRUE(is_valid(copy, m));
      else
        EXPECT_EQ(path_vertex_lists(copy.tracing_state()), before) << "a refused flip changes nothing";
    }
    // the crossing particle: the one whose seed is extraordinary of valence 5
    for (int p : ps) {
      if (mg.topology().valence[mg.tracing_state().paths[p].seed()] != 5) continue;
      const std::size_t end = mg.tracing_state().paths[p].vertices.size() - 1;
      qmp::Motorcycle_graph<Mesh> copy(m);
      copy.add_extraordinary_seeds();
      copy.trace();
      ASSERT_TRUE(copy.flip(p, end));
      EXPECT_EQ(path_vertex_lists(copy.tracing_state()), before) << "the head-on pair stops again";
    }
  }
  EXPECT_EQ(coincident, 4);
}

TEST(PathFlipping, FourPathsMeetingIsANoOp) {
  // A pinwheel of four unit holes around the origin: one particle from a corner of each hole
  // reaches the origin at the same time, from the four directions, and all stop. Flipping any of
  // them at the origin frees the other three, which meet again and all stop again.
  std::vector<std::array<int, 2>> cells;
  const std::set<std::array<int, 2>> holes = {{0, 2}, {2, -1}, {-1, -3}, {-3, 0}};
  for (int x = -6; x < 6; ++x)
    for (int y = -6; y < 6; ++y)
      if (!holes.count({x, y})) cells.push_back({x, y});
  Mesh m;
  make_planar_cells(m, cells, 1);
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace();
  std::vector<int> at_origin;
  for (std::size_t i = 0; i < mg.number_of_paths(); ++i)
    if (mg.point(mg.tracing_state().paths[i].last()) == Point(0, 0, 0)) at_origin.push_back(static_cast<int>(i));
  ASSERT_EQ(at_origin.size(), 4u);
  const auto before = path_vertex_lists(mg.tracing_state());
  for (int p : at_origin) {
    qmp::Motorcycle_graph<Mesh> copy(m);
    copy.add_extraordinary_seeds();
    copy.trace();
    ASSERT_TRUE(copy.flip(p, copy.tracing_state().paths[p].vertices.size() - 1));
    EXPECT_EQ(path_vertex_lists(copy.tracing_state()), before);
  }
}

TEST(PathFlipping, GreedyNeverRaisesTheCostAndKeepsEveryStepValid) {
  std::vector<Mesh> meshes(2);
  qmp::make_bracket(meshes[0]);
  meshes[1] = folded_staircase(5, 0.8);
  if (!shared_meshes().empty())
    for (const char* f : {"paper/botijo.obj", "paper/fandisk.off", "cad/part_qf.obj", "boundary/aquadom.obj"}) {
      meshes.emplace_back();
      qmp::IO::read_quad_mesh((shared_meshes() / f).string(), meshes.back());
    }
  for (const Mesh& m : meshes) {
    for (const qmp::Flip_search search : {qmp::Flip_search::greedy, qmp::Flip_search::random}) {
      qmp::Motorcycle_graph<Mesh> mg(m);
      mg.add_extraordinary_seeds();
      mg.trace(qmp::Dihedral_speed());
      mg.cut_non_disk_regions();
      const double sc_cost = mg.cost();
      double last = sc_cost;
      std::size_t steps = 0;
      auto on_flip = [&](const qmp::Flip_step& step) {
        ++steps;
        EXPECT_LE(step.cost, last + 1e-9);
        EXPECT_NEAR(step.cost, mg.cost(), 1e-6) << "the reported cost is the cost of the paths";
        EXPECT_TRUE(is_valid(mg, m)) << "after flip " << step.iteration;
        last = step.cost;
      };
      const qmp::Flip_statistics s = mg.flip_paths(qmp::parameters::flip_search(search).random_seed(7u), on_flip);
      EXPECT_EQ(s.iterations, steps);
      EXPECT_NEAR(s.cost_before, sc_cost, 1e-9);
      EXPECT_NEAR(s.cost_after, mg.cost(), 1e-6);
      EXPECT_LE(s.cost_after, s.cost_before);
      EXPECT_GE(s.candidates_evaluated, s.iterations);
      EXPECT_TRUE(is_valid(mg, m));
    }
  }
}

// The flipper's map from vertex to the first watched evaluation, by open addressing: against
// std::map over a long random sequence of sets and takes, with keys that collide in the table
// (multiples of its size) and a table that grows and empties.
TEST(PathFlipping, VertexHeadsMatchAMap) {
  qmp::internal::Vertex_heads heads;
  std::map<int, int> reference;
  std::mt19937 rng(7);
  for (int step = 0; step < 200000; ++step) {
    const int range = step < 100000 ? 5000 : 300;  // many keys, then few: the table empties
    const int v = (rng() % 2 == 0) ? static_cast<int>(rng() % range) : static_cast<int>(rng() % 64) * 4096;
    if (rng() % 3 != 0) {
      const int value = static_cast<int>(rng() % 1000);
      heads[v] = value;
      reference[v] = value;
    } else {
      auto it = reference.find(v);
      const int expected = it == reference.end() ? -1 : it->second;
      if (it != reference.end()) reference.erase(it);
      ASSERT_EQ(heads.take(v), expected) << "step " << step << ", vertex " << v;
    }
  }
  for (const auto& [v, value] : reference) {
    EXPECT_EQ(heads[v], value) << "vertex " << v;
    EXPECT_EQ(heads.take(v), value);
    EXPECT_EQ(heads.take(v), -1);
  }
}

// The grid check by walks from each face (Touched_region_check.h) gives the flood's answer: on
// every face of meshes after the trace (regions that are not disks among them), after the cut (all
// grids), and with random path edges released (dangling paths, merged regions, closed bands).
TEST(PathFlipping, RegionWalksAnswerAsTheFlood) {
  std::vector<Mesh> meshes(2);
  qmp::make_bracket(meshes[0]);
  meshes[1] = folded_staircase(5, 0.8);
  if (!shared_meshes().empty())
    for (const char* f : {"paper/fandisk.off", "cad/part_qf.obj", "boundary/aquadom.obj", "stress/two_spheres.obj",
                          "stress/polycastle.off", "stress/eight.off"}) {
      meshes.emplace_back();
      qmp::IO::read_quad_mesh((shared_meshes() / f).string(), meshes.back());
    }
  std::mt19937 rng(11);
  std::size_t grids = 0, not_grids = 0;  // answers the walks gave (a closed band is left to the flood)
  for (const Mesh& m : meshes) {
    qmp::Motorcycle_graph<Mesh> mg(m);
    mg.add_extraordinary_seeds();
    mg.trace();
    const qmp::internal::Quad_topology& t = mg.topology();
    for (int state = 0; state < 4; ++state) {
      if (state == 1) mg.cut_non_disk_regions();
      qmp::internal::Tracing_state s = mg.tracing_state();
      if (state >= 2)  // release a share of the path edges
        for (int e = 0; e < t.number_of_edges(); ++e)
          if (s.edge_path[e] != -1 && rng() % (state == 2 ? 8 : 2) == 0) s.set_edge_path(e, -1);
      qmp::internal::Region_checker checker(t, s);
      qmp::internal::Analysis_scratch scratch;
      qmp::internal::Grid grid;
      auto separates = [&](int h) { return checker.separates_edge(qmp::internal::Quad_topology::edge(h)); };
      for (int f = 0; f < t.number_of_faces(); ++f) {
        const std::vector<int> seeds{f};
        const auto answer = qmp::internal::regions_are_grids_by_walks(t, seeds, separates, scratch, grid);
        if (answer == qmp::internal::Region_answer::unknown) continue;
        (answer == qmp::internal::Region_answer::grid ? grids : not_grids) += 1;
        ASSERT_EQ(answer == qmp::internal::Region_answer::grid, checker.regions_are_grids(seeds))
            << "face " << f << " of mesh " << (&m - meshes.data()) << " in state " << state;
      }
      // several seeds at once, some in the same region
      std::vector<int> seeds;
      for (int k = 0; k < 40; ++k) seeds.push_back(static_cast<int>(rng() % t.number_of_faces()));
      const auto answer = qmp::internal::regions_are_grids_by_walks(t, seeds, separates, scratch, grid);
      if (answer != qmp::internal::Region_answer::unknown)
        EXPECT_EQ(answer == qmp::internal::Region_answer::grid, checker.regions_are_grids(seeds));
    }
  }
  EXPECT_GT(grids, 0u);
  EXPECT_GT(not_grids, 0u);
}
