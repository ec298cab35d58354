// The cut stage's choice of the regions to analyse (`qi::regions_to_analyse()`, from the
// boundary loops of the paths): checked against labelling and analysing every region. The
// statistics count patches on the same loops and junctions on the path steps: checked against a
// flood and a pass over every vertex. The editing stages' grid check (`build_grid()` alone):
// checked against the region analysis on regions of every shape.
#include "random_meshes.h"
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>

#include <qmp/Motorcycle_graph.h>
#include <qmp/generators.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

using namespace qmp_test;
namespace qi = qmp::internal;

namespace {

// Every region of the current paths, numbered as `label_regions()` does, faces in increasing order.
std::vector<std::vector<int>> all_regions(const qi::Quad_topology& m, const qi::Tracing_state& s) {
  std::vector<int> label;
  const int n = qi::label_regions(
      m, [&](int e) { return m.is_border_edge(e) || s.edge_path[e] != -1; }, label);
  std::vector<std::vector<int>> regions(n);
  for (int f = 0; f < m.number_of_faces(); ++f) regions[label[f]].push_back(f);
  return regions;
}

// Checks the selection on the paths of `mg`: either it declines (false), or it returns actual
// regions, in label order, among them every region that is not a grid disk. Returns whether it
// selected (true) and, in `selected`, how many regions. The count of the regions from the same
// loops (`count_regions()`, the patches of the statistics) is the number of regions, or -1 when the
// selection declines.
template <typename MG>
::testing::AssertionResult selection_is_sound(const MG& mg, bool& decided, std::size_t& selected) {
  const qi::Quad_topology& m = mg.topology();
  const qi::Tracing_state& s = mg.tracing_state();
  qi::Region_checker checker(m, s);
  std::vector<std::vector<int>> chosen;
  decided = qi::regions_to_analyse(m, s, checker, chosen);
  selected = chosen.size();
  const std::vector<std::vector<int>> regions = all_regions(m, s);
  const int counted = qi::count_regions(m, s);
  if (counted != (decided ? static_cast<int>(regions.size()) : -1))
    return ::testing::AssertionFailure() << "count_regions() gives " << counted << " for " << regions.size()
                                         << " regions (selection " << (decided ? "made" : "declined") << ")";
  if (mg.statistics().patches != regions.size())
    return ::testing::AssertionFailure() << "the statistics count " << mg.statistics().patches << " patches for "
                                         << regions.size() << " regions";
  if (!decided) return ::testing::AssertionSuccess();
  std::vector<std::vector<int>> defective;
  qi::Region_checker full(m, s);
  for (const std::vector<int>& r : regions)
    if (full.shape(r).defect() > 0) defective.push_back(r);
  std::size_t next = 0;  // chosen regions are regions, in order
  for (const std::vector<int>& c : chosen) {
    while (next < regions.size() && regions[next] != c) ++next;
    if (next == regions.size())
      return ::testing::AssertionFailure()
             << "a selected region of face " << c.front() << " is not a region, or out of order";
    ++next;
  }
  for (const std::vector<int>& d : defective)
    if (std::find(chosen.begin(), chosen.end(), d) == chosen.end())
      return ::testing::AssertionFailure() << "the region of face " << d.front() << " (" << d.size()
                                           << " faces) is not a grid disk and was not selected";
  return ::testing::AssertionSuccess();
}

// The junctions of the statistics (counted on the path steps) against a pass over every vertex.
template <typename MG>
::testing::AssertionResult junctions_match_every_vertex(const MG& mg) {
  const qi::Quad_topology& m = mg.topology();
  const qi::Tracing_state& s = mg.tracing_state();
  std::size_t t_junctions = 0, plus_junctions = 0, extraordinary = 0;
  for (int v = 0; v < m.number_of_vertices(); ++v) {
    extraordinary += m.is_extraordinary(v);
    if (!m.is_regular_interior(v)) continue;
    int traced = 0, h = m.out[v];
    for (int k = 0; k < 4; ++k, h = m.next_around_source(h)) traced += s.edge_path[h >> 1] != -1;
    t_junctions += traced == 3;
    plus_junctions += traced == 4;
  }
  const qmp::Partition_statistics st = mg.statistics();
  if (st.t_junctions == t_junctions && st.plus_junctions == plus_junctions &&
      st.extraordinary_vertices == extraordinary)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "statistics: " << st.t_junctions << " T, " << st.plus_junctions << " +, "
                                       << st.extraordinary_vertices << " extraordinary; every vertex: " << t_junctions
                                       << ", " << plus_junctions << ", " << extraordinary;
}

}  // namespace

TEST(RegionSelection, GridDisksAreNotSelected) {
  Mesh m;
  qmp::make_bracket(m, 4);
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace();
  bool decided = false;
  std::size_t selected = 0;
  EXPECT_TRUE(selection_is_sound(mg, decided, selected));
  EXPECT_TRUE(decided);
  EXPECT_EQ(selected, 0u);  // the motorcycle graph of a polycube leaves grid disks only
}

TEST(RegionSelection, AnnuliAreSelected) {
  Mesh m;
  qmp::make_cylinder(m, 16, 6);  // no extraordinary vertex: one annulus, bounded by two border loops
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace();
  bool decided = false;
  std::size_t selected = 0;
  EXPECT_TRUE(selection_is_sound(mg, decided, selected));
  EXPECT_TRUE(decided);
  EXPECT_EQ(selected, 1u);
  EXPECT_GT(mg.cut_non_disk_regions(), 0u);
  EXPECT_TRUE(is_valid(mg, m));
  EXPECT_EQ(mg.statistics().patches, 2u);  // two lines across
  EXPECT_TRUE(selection_is_sound(mg, decided, selected));
  EXPECT_TRUE(decided);
  EXPECT_EQ(selected, 0u);
}

TEST(RegionSelection, AClosedRegionWithoutBoundaryIsLeftToTheFullAnalysis) {
  Mesh m;
  qmp::make_torus(m, 24, 8);  // no path, no border: no loop accounts for its faces
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace();
  bool decided = true;
  std::size_t selected = 0;
  EXPECT_TRUE(selection_is_sound(mg, decided, selected));
  EXPECT_FALSE(decided);
  EXPECT_GT(mg.cut_non_disk_regions(), 0u);
  EXPECT_TRUE(is_valid(mg, m));
}

TEST(RegionSelection, SharedMeshesAfterEachTracing) {
  const std::filesystem::path root = shared_meshes();
  if (root.empty()) GTEST_SKIP() << "../shared/meshes not found";
  std::size_t meshes = 0, decided_count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (!entry.is_regular_file() || (ext != ".obj" && ext != ".off" && ext != ".ply")) continue;
    if (entry.path().parent_path().filename() == "bad") continue;
    Mesh m;
    try {
      qmp::IO::read_quad_mesh(entry.path().string(), m);
    } catch (const std::exception&) {
      continue;
    }
    if (num_faces(m) > 60000) continue;
    ++meshes;
    for (int variant = 0; variant < 2; ++variant) {
      qmp::Motorcycle_graph<Mesh> mg(m);
      mg.add_extraordinary_seeds();
      if (variant == 1) {  // feature curves turn and end inside regions: loops with concave fans
        mg.add_feature_curves();
        mg.trace(qmp::Dihedral_speed());
      } else {
        mg.trace();
      }
      bool decided = false;
      std::size_t selected = 0;
      EXPECT_TRUE(selection_is_sound(mg, decided, selected)) << entry.path() << " variant " << variant;
      EXPECT_TRUE(junctions_match_every_vertex(mg)) << entry.path() << " variant " << variant;
      decided_count += decided;
      mg.cut_non_disk_regions();
      EXPECT_TRUE(selection_is_sound(mg, decided, selected)) << entry.path() << " after the cuts";
      EXPECT_TRUE(junctions_match_every_vertex(mg)) << entry.path() << " variant " << variant << " after the cuts";
      EXPECT_TRUE(decided && selected == 0) << entry.path() << ": after the cuts, every region is a grid disk";
    }
  }
  EXPECT_GT(meshes, 0u);
  EXPECT_GT(decided_count, 0u);
}

namespace {

// For every region of `s`: whether `build_grid()` alone says grid disk exactly when the analysis
// (`analyse_region()`, then the grid built) does, as `Region_checker::regions_are_grids()` relies
// on. Counts the regions of each kind.
::testing::AssertionResult grid_alone_agrees(const qi::Quad_topology& m, const qi::Tracing_state& s, std::size_t& grids,
                                             std::size_t& others) {
  auto separates = [&](int h) { return m.is_border_edge(h >> 1) || s.edge_path[h >> 1] != -1; };
  qi::Analysis_scratch scratch;
  qi::Grid grid;
  std::string why;
  for (const std::vector<int>& r : all_regions(m, s)) {
    const bool analysed = qi::analyse_region(m, r, separates, scratch).is_grid_disk() &&
                          qi::build_grid(m, r, separates, scratch, grid, &why);
    const bool alone = qi::build_grid(m, r, separates, scratch, grid, nullptr);
    if (analysed != alone)
      return ::testing::AssertionFailure()
             << "the region of face " << r.front() << " (" << r.size() << " faces) is " << (analysed ? "" : "not ")
             << "a grid disk, the grid alone says " << (alone ? "it is" : "it is not");
    ++(alone ? grids : others);
  }
  return ::testing::AssertionSuccess();
}

// The paths of `mg` with some dropped and some cut short (dangling ends, regions that are not
// disks, that touch themselves or hold extraordinary vertices), as a state of its own.
template <typename MG>
qi::Tracing_state damaged_paths(const MG& mg, unsigned seed) {
  qi::Tracing_state s = mg.tracing_state();
  const qi::Quad_topology& m = mg.topology();
  std::mt19937 rng(seed);
  for (std::size_t p = 0; p < s.paths.size(); ++p) {
    const std::vector<int>& vs = s.paths[p].vertices;
    const unsigned pick = rng() % 4;
    if (pick >= 2 || vs.size() < 2) continue;
    // 0: drop the path, 1: drop its second half
    const std::size_t from = pick == 0 ? 0 : (vs.size() - 1) / 2;
    for (std::size_t k = from; k + 1 < vs.size(); ++k) s.edge_path[m.halfedge(vs[k], vs[k + 1]) >> 1] = -1;
  }
  return s;
}

}  // namespace

TEST(RegionSelection, TheGridAloneTellsGridDisks) {
  std::vector<Mesh> meshes(4);
  qmp::make_bracket(meshes[0], 3);
  qmp::make_cylinder(meshes[1], 12, 5);
  make_catmull_clark_mesh(meshes[2], 2, true, 7);
  make_grid_with_extraordinary_vertices(meshes[3], 14, 11, 5, false, 3);
  std::size_t grids = 0, others = 0;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    qmp::Motorcycle_graph<Mesh> mg(meshes[i]);
    mg.add_extraordinary_seeds();
    mg.trace();
    EXPECT_TRUE(grid_alone_agrees(mg.topology(), mg.tracing_state(), grids, others)) << "mesh " << i;
    mg.cut_non_disk_regions();
    EXPECT_TRUE(grid_alone_agrees(mg.topology(), mg.tracing_state(), grids, others)) << "mesh " << i << ", cut";
    for (unsigned seed = 0; seed < 6; ++seed)
      EXPECT_TRUE(grid_alone_agrees(mg.topology(), damaged_paths(mg, seed), grids, others))
          << "mesh " << i << ", damaged " << seed;
  }
  // both verdicts were met, many times
  EXPECT_GT(grids, 200u);
  EXPECT_GT(others, 40u);
}
