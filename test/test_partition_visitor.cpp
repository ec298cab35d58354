// The visitor of the pipeline (Partition_visitor.h): the calls and their order, the results each
// stage hands it, and the removal variant that the pipeline runs for it on a copy.
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/Partition_recorder.h>
#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

using qmp_test::Mesh;

namespace {

using Graph = qmp::Motorcycle_graph<Mesh>;

// Logs every call, and what the results of each stage say of the stage's own work.
struct Logging_visitor : qmp::Default_partition_visitor {
  std::vector<std::string> calls;
  std::size_t flips = 0, curves = 0, flip_iterations = 0, removed = 0;

  void start_stage(qmp::Partition_stage s) { calls.push_back(std::string("start ") + qmp::to_string(s)); }
  void end_stage(qmp::Partition_stage s, const qmp::Stage_results& r) {
    calls.push_back(std::string("end ") + qmp::to_string(s));
    if (s == qmp::Partition_stage::feature_curves) curves = r.feature_curves().size();
    if (s == qmp::Partition_stage::flip) flip_iterations = r.flip_statistics().iterations;
    if (s == qmp::Partition_stage::removal) removed = r.removal_statistics().removed;
  }
  void flip_applied(const qmp::Flip_step&) { ++flips; }
  void start_removal_variant() { calls.push_back("start variant"); }
  void end_removal_variant(const qmp::Stage_results&) { calls.push_back("end variant"); }
};

Mesh bracket() {
  Mesh mesh;
  qmp::make_bracket(mesh);
  return mesh;
}

}  // namespace

TEST(PartitionVisitor, CallsComeInTheOrderOfTheStagesWithEachStagesCounts) {
  Mesh mesh = bracket();
  for (const bool variant : {false, true}) {
    Logging_visitor visitor;
    auto patch = mesh.add_property_map<Mesh::Face_index, int>("f:patch", -1).first;
    qmp::partition_quad_mesh(mesh, patch,
                             qmp::parameters::method(qmp::Method::fc)
                                 .remove_flat_paths(true)
                                 .removal_variant(variant)
                                 .visitor(std::ref(visitor)));
    std::vector<std::string> expected{"start validation", "end validation"};
    for (const qmp::Partition_stage s : qmp::stages_of(qmp::Method::fc)) {
      expected.push_back(std::string("start ") + qmp::to_string(s));
      expected.push_back(std::string("end ") + qmp::to_string(s));
      if (variant && s == qmp::Partition_stage::flip) expected.insert(expected.end(), {"start variant", "end variant"});
    }
    EXPECT_EQ(visitor.calls, expected);

    Graph mg(mesh);
    qmp::run_partition_stages(mg, qmp::parameters::method(qmp::Method::fc).remove_flat_paths(true));
    EXPECT_EQ(visitor.curves, mg.feature_curve_records().size());
    EXPECT_GT(visitor.curves, 0u);
    EXPECT_EQ(visitor.flip_iterations, mg.last_flip_statistics().iterations);
    EXPECT_EQ(visitor.flips, mg.last_flip_statistics().iterations);
    EXPECT_EQ(visitor.removed, mg.last_removal_statistics().removed);
  }
}

TEST(PartitionVisitor, NoVariantWithoutRemoval) {
  const Mesh mesh = bracket();
  for (const qmp::Method m : {qmp::Method::pf, qmp::Method::fc}) {
    Logging_visitor visitor;
    Graph mg(mesh);
    qmp::run_partition_stages(mg, qmp::parameters::method(m).removal_variant(true).visitor(std::ref(visitor)));
    for (const std::string& c : visitor.calls) EXPECT_EQ(c.find("variant"), std::string::npos) << qmp::to_string(m);
  }
}

// The recorder keeps what the stages hand it; the variant is the removal with the other
// smoothness setting, and the run's own result does not change when it is asked for. On the
// bracket both settings give one partition; on enneper (../shared/meshes) they differ.
TEST(PartitionVisitor, RecorderVariantIsTheRemovalWithTheOtherSmoothness) {
  std::vector<std::pair<std::string, Mesh>> meshes{{"bracket", bracket()}};
  if (!qmp_test::shared_meshes().empty()) {
    meshes.emplace_back("enneper", Mesh());
    qmp::IO::read_quad_mesh((qmp_test::shared_meshes() / "boundary" / "enneper.obj").string(), meshes.back().second);
  }
  for (const auto& [name, mesh] : meshes) {
    for (const bool smoothness : {true, false}) {
      SCOPED_TRACE(name + (smoothness ? ", smoothness" : ", no smoothness"));
      const auto np = qmp::parameters::method(qmp::Method::fc).remove_flat_paths(true).alpha(0.3);
      qmp::Partition_recorder recorder;
      recorder.keep_paths(true);
      Graph mg(mesh);
      qmp::run_partition_stages(mg, np.smoothness(smoothness).removal_variant(true).visitor(std::ref(recorder)));
      ASSERT_TRUE(recorder.variant().has_value());
      ASSERT_NE(recorder.find(qmp::Partition_stage::removal), nullptr);

      Graph alone(mesh), other(mesh);
      qmp::run_partition_stages(alone, np.smoothness(smoothness));
      qmp::run_partition_stages(other, np.smoothness(!smoothness));
      const qmp::Stage_record& kept = *recorder.result();
      EXPECT_EQ(kept.stage, qmp::Partition_stage::removal);
      EXPECT_EQ(kept.statistics.patches, alone.statistics().patches);
      EXPECT_EQ(kept.statistics.t_junctions, alone.statistics().t_junctions);
      EXPECT_DOUBLE_EQ(kept.cost, alone.cost(np));
      EXPECT_EQ(mg.indexed_paths().size(), alone.indexed_paths().size());
      EXPECT_EQ(mg.statistics().patches, alone.statistics().patches);

      const qmp::Stage_record& variant = *recorder.variant();
      EXPECT_EQ(variant.statistics.patches, other.statistics().patches);
      EXPECT_EQ(variant.statistics.t_junctions, other.statistics().t_junctions);
      EXPECT_DOUBLE_EQ(variant.cost, other.cost(np));  // alpha 0.3: the run's parameters, not the defaults
      const std::vector<qmp::Indexed_path> paths = other.indexed_paths();
      ASSERT_EQ(variant.paths.size(), paths.size());
      for (std::size_t i = 0; i < paths.size(); ++i) {
        EXPECT_EQ(variant.paths[i].vertices,
                  std::vector<std::size_t>(paths[i].vertices.begin(), paths[i].vertices.end()));
        EXPECT_DOUBLE_EQ(variant.paths[i].cost, other.path_cost(i, np));
      }
      if (name == "enneper") EXPECT_NE(variant.statistics.patches, kept.statistics.patches);
      EXPECT_TRUE(mg.check().valid) << mg.check().message;
    }
  }
}
