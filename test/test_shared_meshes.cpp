// Every real mesh of ../shared/meshes (but bad/) gives a valid partition.
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>

using namespace qmp_test;

namespace {

std::vector<std::filesystem::path> shared_mesh_files() {
  std::vector<std::filesystem::path> files;
  const auto dir = shared_meshes();
  if (dir.empty()) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::filesystem::path& p = entry.path();
    if (!entry.is_regular_file() || p.parent_path().filename() == "bad") continue;
    if (p.extension() == ".off" || p.extension() == ".obj" || p.extension() == ".ply") files.push_back(p);
  }
  std::sort(files.begin(), files.end());
  return files;
}

class SharedMesh : public ::testing::TestWithParam<std::filesystem::path> {};

}  // namespace

TEST_P(SharedMesh, MotorcycleGraphIsAStructuredPartition) {
  Mesh m;
  qmp::IO::read_quad_mesh(GetParam().string(), m);
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace();
  mg.cut_non_disk_regions();
  EXPECT_TRUE(is_valid(mg, m));
  const qmp::Partition_statistics s = mg.statistics();
  EXPECT_GE(s.patches, 1u);
  for (const auto& p : mg.tracing_state().paths) EXPECT_NE(p.end, qmp::Path_end::running);
}

TEST_P(SharedMesh, SpeedControlAndPathFlippingAreStructuredPartitions) {
  Mesh m;
  qmp::IO::read_quad_mesh(GetParam().string(), m);
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.trace(qmp::Dihedral_speed());
  mg.cut_non_disk_regions();
  EXPECT_TRUE(is_valid(mg, m)) << "after speed control";
  const double sc_cost = mg.cost();
  const qmp::Flip_statistics f = mg.flip_paths();
  EXPECT_TRUE(is_valid(mg, m)) << "after path flipping";
  EXPECT_LE(f.cost_after, sc_cost + 1e-9);
  EXPECT_NEAR(f.cost_after, mg.cost(), 1e-6);
}

TEST_P(SharedMesh, FeatureCurvesAndFlatPathRemovalAreStructuredPartitions) {
  Mesh m;
  qmp::IO::read_quad_mesh(GetParam().string(), m);
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  mg.add_feature_curves();
  mg.trace(qmp::Dihedral_speed());
  mg.cut_non_disk_regions();
  mg.flip_paths();
  EXPECT_TRUE(is_valid(mg, m)) << "after feature curves";
  qmp::Motorcycle_graph<Mesh> without(mg);
  without.remove_flat_paths(qmp::parameters::smoothness(false));
  EXPECT_TRUE(is_valid(without, m)) << "after flat path removal without smoothness";
  mg.remove_flat_paths();
  EXPECT_TRUE(is_valid(mg, m)) << "after flat path removal";
}

INSTANTIATE_TEST_SUITE_P(Meshes, SharedMesh, ::testing::ValuesIn(shared_mesh_files()),
                         [](const ::testing::TestParamInfo<std::filesystem::path>& info) {
                           std::string name =
                               info.param.parent_path().filename().string() + "_" + info.param.stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SharedMesh);
