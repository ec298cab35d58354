// Property tests on random meshes (random polygon meshes made pure quad by one Catmull-Clark step,
// grids with extraordinary vertices; with and without border; 1 to 100 components):
//  - every method returns a partition that passes the checker (one-call and staged, paths included);
//  - the motorcycle graph does not change under relabelling of vertices and faces and rotation of
//    face corners;
//  - refinement keeps the motorcycle graph's patches and T-junctions;
//  - scaling by 1e-12 or 1e12 and translating by 1e6 give the same partition (same paths) for every
//    method;
//  - reentrancy: two partitions in two threads give the results of one after the other.
// Under the sanitizers (QMP_SANITIZED) fewer cases run.
#include "test_support.h"

#include "fuzz/fuzz_partition.h"
#include "random_meshes.h"

#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Polygon_mesh_processing/connected_components.h>

#include <algorithm>
#include <sstream>
#include <thread>

using namespace qmp_test;

namespace {

#ifdef QMP_SANITIZED
constexpr int kScale = 1;  // cases per property under the sanitizers
#else
constexpr int kScale = 4;
#endif

struct Named_mesh {
  std::string name;
  Mesh mesh;
};

// The random meshes of the properties: `n` of each family, components from 1 to 100.
std::vector<Named_mesh> random_meshes(int n, bool with_100_components) {
  std::vector<Named_mesh> result;
  for (int i = 0; i < n; ++i)
    for (bool border : {false, true}) {
      const unsigned seed = 1000u + 17u * static_cast<unsigned>(i) + (border ? 1u : 0u);
      const int components = i == 0 ? 1 : (i % 2 == 1 ? 3 : 5 * i);
      std::ostringstream name;
      name << "catmull_clark(components " << components << ", border " << border << ", seed " << seed << ")";
      result.push_back({name.str(), Mesh()});
      make_catmull_clark_mesh(result.back().mesh, components, border, seed);
      std::ostringstream gname;
      gname << "grid_with_extraordinary_vertices(border " << border << ", seed " << seed << ")";
      result.push_back({gname.str(), Mesh()});
      make_grid_with_extraordinary_vertices(result.back().mesh, 10 + 2 * i, 9 + i, 1 + i, border, seed);
    }
  if (with_100_components) {
    Mesh one;
    make_catmull_clark_mesh(one, 1, false, 4242);
    result.push_back({"100 copies of a closed Catmull-Clark mesh", Mesh()});
    make_copies(result.back().mesh, one, 100, 12.0);
#ifndef QMP_SANITIZED  // about 4 CPU minutes under ASan + UBSan for the two
    result.push_back({"catmull_clark(components 100, border 1, seed 4343)", Mesh()});
    make_catmull_clark_mesh(result.back().mesh, 100, true, 4343);
#endif
  }
  return result;
}

// A partition by one method through the staged class: patch labels by face index, paths as
// vertex index sequences (sorted), the statistics.
struct Result {
  std::vector<int> labels;
  std::vector<std::vector<std::size_t>> paths;
  qmp::Partition_statistics stats;
};

const qmp_fuzz::internal::Method_case (&methods())[5] { return qmp_fuzz::internal::method_cases(); }

Result run(const Mesh& m, const qmp_fuzz::internal::Method_case& c) {
  qmp::Motorcycle_graph<Mesh> mg(m);
  qmp::run_partition_stages(mg, qmp::parameters::method(c.method).remove_flat_paths(c.remove_flat));
  Result r;
  mg.patch_labels(r.labels);
  for (const auto& p : mg.paths()) {
    r.paths.emplace_back();
    for (Mesh::Vertex_index v : p.vertices) r.paths.back().push_back(v);
  }
  std::sort(r.paths.begin(), r.paths.end());
  r.stats = mg.statistics();
  return r;
}

bool same(const Result& a, const Result& b) { return a.labels == b.labels && a.paths == b.paths; }

// The points of the T-junctions of the motorcycle graph of `m` (regular interior vertices with
// three path edges), and the traced edges, as point pairs.
struct Mcg_shape {
  std::set<Point> t_junctions;
  std::set<std::pair<Point, Point>> edges;
  qmp::Partition_statistics stats;
};

Mcg_shape mcg_shape(const Mesh& m, bool cut) {
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace();
  if (cut) mg.cut_non_disk_regions();
  Mcg_shape s;
  s.stats = mg.statistics();
  std::map<Mesh::Vertex_index, std::set<Mesh::Vertex_index>> path_neighbours;
  for (const auto& p : mg.paths())
    for (std::size_t k = 1; k < p.vertices.size(); ++k) {
      path_neighbours[p.vertices[k - 1]].insert(p.vertices[k]);
      path_neighbours[p.vertices[k]].insert(p.vertices[k - 1]);
      Point a = m.point(p.vertices[k - 1]), b = m.point(p.vertices[k]);
      if (b < a) std::swap(a, b);
      s.edges.emplace(a, b);
    }
  for (const auto& [v, n] : path_neighbours)
    if (n.size() == 3 && !is_border(v, m) && degree(v, m) == 4) s.t_junctions.insert(m.point(v));
  return s;
}

}  // namespace

TEST(Properties, EveryMethodGivesAStructuredPartitionOfRandomMeshes) {
  const std::vector<Named_mesh> meshes = random_meshes(kScale, true);
  std::size_t quads = 0, extraordinary = 0;
  for (const Named_mesh& m : meshes) {
    EXPECT_EQ(qmp_fuzz::internal::partition_all(const_cast<Mesh&>(m.mesh)), "")
        << m.name << ", " << num_faces(m.mesh) << " quads";
    quads += num_faces(m.mesh);
    extraordinary += run(m.mesh, methods()[0]).stats.extraordinary_vertices;
  }
  // The checker is not vacuous on these meshes: one face moved into a neighbouring patch fails it.
  {
    const Mesh& m = meshes.front().mesh;
    std::vector<int> labels = run(m, methods()[0]).labels;
    bool moved = false;
    for (Mesh::Halfedge_index h : m.halfedges()) {
      if (m.is_border(h) || m.is_border(m.opposite(h))) continue;
      const int a = labels[m.face(h)], b = labels[m.face(m.opposite(h))];
      if (a != b) {
        labels[m.face(h)] = b;
        moved = true;
        break;
      }
    }
    ASSERT_TRUE(moved);
    auto patch = boost::make_function_property_map<Mesh::Face_index>([&](Mesh::Face_index f) { return labels[f]; });
    EXPECT_FALSE(qmp::check_structured_partition(m, patch).valid) << "a face moved to another patch";
  }
  // The generators make what they promise: extraordinary vertices, on meshes of some size.
  EXPECT_GT(extraordinary, meshes.size());
  EXPECT_GT(quads, 5000u);
}

TEST(Properties, RandomMeshesHaveBordersAndComponentsAsAsked) {
  Mesh closed, open, grid_closed, grid_open, many;
  make_catmull_clark_mesh(closed, 2, false, 5);
  make_catmull_clark_mesh(open, 1, true, 6);
  make_grid_with_extraordinary_vertices(grid_closed, 12, 12, 3, false, 7);
  make_grid_with_extraordinary_vertices(grid_open, 12, 12, 3, true, 8);
  make_catmull_clark_mesh(many, 100, true, 9);
  auto border_edges = [](const Mesh& m) {
    std::size_t n = 0;
    for (Mesh::Edge_index e : m.edges()) n += is_border(e, m) ? 1 : 0;
    return n;
  };
  auto components = [](const Mesh& m) {
    auto map = const_cast<Mesh&>(m).add_property_map<Mesh::Face_index, std::size_t>("f:cc", 0).first;
    const std::size_t n = CGAL::Polygon_mesh_processing::connected_components(m, map);
    const_cast<Mesh&>(m).remove_property_map(map);
    return n;
  };
  EXPECT_EQ(border_edges(closed), 0u);
  EXPECT_GT(border_edges(open), 0u);
  EXPECT_EQ(border_edges(grid_closed), 0u);
  EXPECT_GT(border_edges(grid_open), 0u);
  EXPECT_EQ(components(closed), 2u);
  EXPECT_EQ(components(many), 100u);
  // Three collapses: three vertices of valence 6 and six of valence 3.
  std::map<std::size_t, int> valences;
  for (Mesh::Vertex_index v : grid_closed.vertices()) ++valences[degree(v, grid_closed)];
  EXPECT_EQ(valences[6], 3);
  EXPECT_EQ(valences[3], 6);
}

TEST(Properties, MotorcycleGraphDoesNotChangeUnderRelabellingAndCornerRotation) {
  std::vector<Named_mesh> meshes = random_meshes(kScale, false);
  for (const Named_mesh& m : meshes) {
    const Mcg_shape expected = mcg_shape(m.mesh, false);
    for (unsigned seed = 1; seed <= 2; ++seed) {
      const Mesh r = relabelled(m.mesh, seed);
      const Mcg_shape got = mcg_shape(r, false);
      EXPECT_EQ(got.edges, expected.edges) << m.name << ", relabelling " << seed;
      EXPECT_EQ(got.t_junctions, expected.t_junctions) << m.name << ", relabelling " << seed;
      EXPECT_EQ(got.stats.patches, expected.stats.patches) << m.name << ", relabelling " << seed;
      EXPECT_EQ(got.stats.t_junctions, expected.stats.t_junctions) << m.name << ", relabelling " << seed;
      qmp::Motorcycle_graph<Mesh> mg(r);
      mg.add_extraordinary_seeds();
      mg.trace();
      mg.cut_non_disk_regions();
      EXPECT_TRUE(is_valid(mg, r)) << m.name << ", relabelling " << seed;
    }
  }
  // The comparison sees a change of the graph: one more extraordinary vertex changes it.
  Mesh a, b;
  make_grid_with_extraordinary_vertices(a, 12, 12, 1, true, 5);
  make_grid_with_extraordinary_vertices(b, 12, 12, 2, true, 5);
  EXPECT_NE(mcg_shape(relabelled(a, 1), false).edges, mcg_shape(b, false).edges);
}

TEST(Properties, RefinementKeepsMotorcycleGraphPatchesAndTJunctions) {
  std::vector<Named_mesh> meshes = random_meshes(kScale, false);
  for (Named_mesh& m : meshes) {
    const Mcg_shape coarse = mcg_shape(m.mesh, false);
    Mesh fine_mesh = m.mesh;
    qmp::refine_quad_mesh(fine_mesh, 1);
    const Mcg_shape fine = mcg_shape(fine_mesh, false);
    EXPECT_EQ(fine.stats.patches, coarse.stats.patches) << m.name;
    EXPECT_EQ(fine.stats.t_junctions, coarse.stats.t_junctions) << m.name;
    EXPECT_EQ(fine.t_junctions, coarse.t_junctions) << m.name;  // the same points: refinement keeps them
    EXPECT_EQ(fine.stats.traced_edges, 2 * coarse.stats.traced_edges) << m.name;
    // Every coarse traced edge is traced in the refined mesh, as its two halves (refinement puts
    // the new vertex at (a + b) / 2, as CGAL::midpoint does).
    std::size_t found = 0;
    auto traced = [&](Point p, Point q) {
      if (q < p) std::swap(p, q);
      return fine.edges.count({p, q}) == 1;
    };
    for (const auto& [a, b] : coarse.edges) {
      const Point mid = CGAL::midpoint(a, b);
      found += traced(a, mid) && traced(mid, b) ? 1 : 0;
    }
    EXPECT_EQ(found, coarse.edges.size()) << m.name;
  }
}

TEST(Properties, ScalingAndTranslationGiveTheSamePartitionForEveryMethod) {
  std::vector<Named_mesh> meshes = random_meshes(kScale, false);
  if (!shared_meshes().empty()) {
    for (const char* f : {"paper/fandisk.off", "boundary/aquadom.obj"}) {
      meshes.push_back({f, Mesh()});
      qmp::IO::read_quad_mesh((shared_meshes() / f).string(), meshes.back().mesh);
    }
  }
  const struct {
    const char* name;
    double scale;
    Kernel::Vector_3 shift;
  } transforms[] = {{"scaled by 1e-12", 1e-12, {0, 0, 0}},
                    {"scaled by 1e12", 1e12, {0, 0, 0}},
                    {"translated by 1e6", 1.0, {1e6, 1e6, 1e6}}};
  for (const Named_mesh& m : meshes)
    for (const auto& c : methods()) {
      const Result expected = run(m.mesh, c);
      for (const auto& t : transforms) {
        const Result got = run(transformed(m.mesh, t.scale, t.shift), c);
        EXPECT_TRUE(same(got, expected)) << m.name << ", " << c.name << ", " << t.name << ": " << got.paths.size()
                                         << " paths instead of " << expected.paths.size() << ", " << got.stats.patches
                                         << " patches instead of " << expected.stats.patches;
      }
    }
}

TEST(Properties, TwoPartitionsInTwoThreadsGiveTheResultsOfOneAfterTheOther) {
  Mesh a, b;
  make_catmull_clark_mesh(a, 3, false, 77);
  make_grid_with_extraordinary_vertices(b, 16, 14, 4, true, 78);
  if (!shared_meshes().empty()) {
    qmp::IO::read_quad_mesh((shared_meshes() / "paper/fandisk.off").string(), a);
    qmp::IO::read_quad_mesh((shared_meshes() / "boundary/enneper.obj").string(), b);
  }
  // Each thread runs every method on its mesh, several times, the one-call function included.
  auto all_methods = [](const Mesh& m, int repeat) {
    std::vector<Result> results;
    for (int k = 0; k < repeat; ++k)
      for (const auto& c : methods()) {
        results.push_back(run(m, c));
        auto patch =
            const_cast<Mesh&>(m).add_property_map<Mesh::Face_index, int>("f:p" + std::to_string(k) + c.name, -1).first;
        qmp::partition_quad_mesh(m, patch, qmp::parameters::method(c.method).remove_flat_paths(c.remove_flat));
        Result one_call;
        for (Mesh::Face_index f : m.faces()) one_call.labels.push_back(patch[f]);
        results.push_back(one_call);
      }
    return results;
  };
  const int repeat = kScale > 1 ? 2 : 1;
  const std::vector<Result> sequential_a = all_methods(a, repeat), sequential_b = all_methods(b, repeat);
  std::vector<Result> threaded_a, threaded_b;
  std::thread ta([&] { threaded_a = all_methods(a, repeat); });
  std::thread tb([&] { threaded_b = all_methods(b, repeat); });
  ta.join();
  tb.join();
  ASSERT_EQ(threaded_a.size(), sequential_a.size());
  ASSERT_EQ(threaded_b.size(), sequential_b.size());
  for (std::size_t i = 0; i < sequential_a.size(); ++i) {
    EXPECT_TRUE(same(threaded_a[i], sequential_a[i])) << "mesh a, run " << i;
    EXPECT_TRUE(same(threaded_b[i], sequential_b[i])) << "mesh b, run " << i;
  }
  // The two meshes differ, so a shared state would have had something to mix up.
  EXPECT_NE(sequential_a[0].labels.size(), sequential_b[0].labels.size());
}
