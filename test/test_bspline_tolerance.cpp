// The tolerance layout (qmp/bspline/tolerance_layout.h): every result a structured partition, its
// exported (watertight) fit within the tolerance, no more patches than the paper's layout; bad
// tolerances refused.
#include "test_paths.h"
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/Motorcycle_graph.h>
#include <qmp/bspline/deviation.h>
#include <qmp/bspline/fit_watertight.h>
#include <qmp/bspline/tolerance_layout.h>
#include <qmp/partition_quad_mesh.h>

#include <boost/property_map/function_property_map.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>

#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace qmp_test;
namespace bp = qmp::bspline::parameters;
using Graph = qmp::Motorcycle_graph<Mesh>;

const auto paper = qmp::parameters::method(qmp::Method::fc).remove_flat_paths(true);

struct Exported_fit {
  double max_deviation;
  double max_smooth_jump;  // degrees
};

// The max deviation and the largest normal jump across smooth joins of the watertight fit of
// `labels` (by face index), measured as `qmp fit` does.
Exported_fit measure_exported_fit(const Mesh& mesh, const std::vector<int>& labels) {
  const auto face_patch = boost::make_function_property_map<Mesh::Face_index>(
      [&labels](Mesh::Face_index f) { return labels[static_cast<std::size_t>(f)]; });
  const qmp::bspline::Watertight_model model = qmp::bspline::fit_watertight(mesh, face_patch);
  const qmp::bspline::Deviation_report d =
      qmp::bspline::measure_deviation(mesh, model.patches, bp::samples_per_quad(8).face_patch_map(face_patch));
  return {d.max, qmp::bspline::measure_continuity(model, d.bbox_diagonal).max_normal_jump_smooth};
}

double exported_max_deviation(const Mesh& mesh, const std::vector<int>& labels) {
  return measure_exported_fit(mesh, labels).max_deviation;
}

class Tolerance_on_shared_mesh : public ::testing::TestWithParam<const char*> {};

// With the tolerance at the max deviation of the paper's layout, as the issue states the goal.
TEST_P(Tolerance_on_shared_mesh, ValidWithinToleranceAndNoMorePatches) {
  if (shared_meshes().empty()) GTEST_SKIP() << "../shared/meshes is not there";
  Mesh mesh;
  qmp::IO::read_quad_mesh((shared_meshes() / GetParam()).string(), mesh);
  Graph mg(mesh);
  qmp::run_partition_stages(mg, paper);
  std::vector<int> paper_labels;
  const std::size_t paper_patches = mg.patch_labels(paper_labels);
  const Exported_fit paper_fit = measure_exported_fit(mesh, paper_labels);
  const double paper_max = paper_fit.max_deviation;

  const qmp::bspline::Tolerance_layout t =
      qmp::bspline::reduce_to_tolerance(mesh, mg, bp::absolute_tolerance(paper_max, paper));
  EXPECT_TRUE(is_valid(mg, mesh));
  EXPECT_TRUE(t.within_tolerance);
  EXPECT_LE(t.deviation.max, paper_max);
  EXPECT_EQ(t.paper_joins.max_normal_jump_smooth, paper_fit.max_smooth_jump);
  EXPECT_LE(t.joins.max_normal_jump_smooth, paper_fit.max_smooth_jump);
  EXPECT_EQ(t.patches_before, paper_patches);
  EXPECT_LE(t.patches, paper_patches);
  std::vector<int> labels;
  EXPECT_EQ(mg.patch_labels(labels), t.patches);
  EXPECT_EQ(labels, t.face_patch);
  // the model handed back is the fit of the result, measured again from scratch (the figures of a
  // later round reuse the unchanged surfaces' of the round before: the same, bit for bit)
  const Exported_fit result_fit = measure_exported_fit(mesh, labels);
  EXPECT_EQ(result_fit.max_deviation, t.deviation.max);
  EXPECT_LE(result_fit.max_deviation, paper_max);
  EXPECT_LE(result_fit.max_smooth_jump, paper_fit.max_smooth_jump);
}

INSTANTIATE_TEST_SUITE_P(Meshes, Tolerance_on_shared_mesh,
                         ::testing::Values("paper/fandisk.off", "paper/drillhole.off", "cad/part_qf.obj",
                                           "cad/spool_qf.obj", "cad/rotor_qf.obj"));

TEST(Tolerance, FewerPatchesOnFandisk) {
  if (shared_meshes().empty()) GTEST_SKIP() << "../shared/meshes is not there";
  Mesh mesh;
  qmp::IO::read_quad_mesh((shared_meshes() / "paper/fandisk.off").string(), mesh);
  std::vector<int> labels(num_faces(mesh));
  const auto face_patch = boost::make_function_property_map<Mesh::Face_index, int&>(
      [&labels](Mesh::Face_index f) -> int& { return labels[static_cast<std::size_t>(f)]; });
  const qmp::bspline::Tolerance_layout t =
      qmp::bspline::partition_to_tolerance(mesh, face_patch, bp::tolerance(0.005, paper));
  EXPECT_TRUE(t.within_tolerance);
  EXPECT_LT(t.patches, t.patches_before);
  EXPECT_LE(t.deviation.max, 0.005 * t.bbox_diagonal);
  EXPECT_EQ(labels, t.face_patch);
}

TEST(Tolerance, BelowThePaperLayoutGivesItBackNotWithin) {
  if (shared_meshes().empty()) GTEST_SKIP() << "../shared/meshes is not there";
  Mesh mesh;
  qmp::IO::read_quad_mesh((shared_meshes() / "paper/fandisk.off").string(), mesh);
  Graph mg(mesh);
  qmp::run_partition_stages(mg, paper);
  std::vector<int> paper_labels;
  mg.patch_labels(paper_labels);
  const double paper_max = exported_max_deviation(mesh, paper_labels);
  const qmp::bspline::Tolerance_layout t =
      qmp::bspline::reduce_to_tolerance(mesh, mg, bp::absolute_tolerance(0.5 * paper_max, paper));
  EXPECT_FALSE(t.within_tolerance);
  EXPECT_EQ(t.face_patch, paper_labels);  // every face frozen: the paper's layout
  EXPECT_TRUE(is_valid(mg, mesh));
}

TEST(Tolerance, RefusesBadTolerances) {
  Mesh mesh;
  make_planar_cells(mesh, {{0, 0}, {1, 0}, {0, 1}, {1, 1}}, 1);
  Graph mg(mesh);
  qmp::run_partition_stages(mg, paper);
  auto message = [&](const auto& np) -> std::string {
    try {
      qmp::bspline::reduce_to_tolerance(mesh, mg, np);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(bp::tolerance(0.0, paper)).find("fraction of the bounding-box diagonal in (0, 1)"),
            std::string::npos);
  EXPECT_NE(message(bp::tolerance(1.5, paper)).find("not 1.5"), std::string::npos);
  EXPECT_NE(message(bp::absolute_tolerance(-1.0, paper)).find("length > 0"), std::string::npos);
  EXPECT_NE(message(bp::absolute_tolerance(0.1, bp::tolerance(0.01, paper))).find("not both"), std::string::npos);
  EXPECT_NE(message(paper).find("needs tolerance or absolute_tolerance"), std::string::npos);
}

TEST(Tolerance, ToolRefusesAmbiguousAndUnreachableTolerances) {
  if (shared_meshes().empty()) GTEST_SKIP() << "../shared/meshes is not there";
  const std::filesystem::path scratch = scratch_dir("tolerance_cli");
  const std::string fandisk = (shared_meshes() / "paper/fandisk.off").string();
  const std::string report = (scratch / "r.json").string();
  Command_run r = run_command(std::string(QMP_CLI) + " fit " + fandisk + " --tolerance 2 --report " + report, scratch);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("write 2% for a percentage of the diagonal or 2units"), std::string::npos) << r.err;
  r = run_command(std::string(QMP_CLI) + " fit " + fandisk + " --tolerance 0% --report " + report, scratch);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("above 0"), std::string::npos) << r.err;
  r = run_command(std::string(QMP_CLI) + " fit " + fandisk + " --tolerance 0.5mm --report " + report, scratch);
  EXPECT_EQ(r.status, 2);
  r = run_command(std::string(QMP_CLI) + " fit " + fandisk + " --tolerance 0.1% --report " + report, scratch);
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("the paper's layout itself deviates by"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(report));  // no file
  r = run_command(std::string(QMP_CLI) + " fit " + fandisk + " --tolerance 0.5% --report " + report, scratch);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(report));
  EXPECT_TRUE(j["tolerance"]["within_tolerance"].get<bool>());
  EXPECT_LE(j["deviation"]["max_relative"].get<double>(), 0.005);
  EXPECT_LE(j["partition"]["patches"].get<int>(), j["tolerance"]["patches_before"].get<int>());
}

}  // namespace
