// The command-line tool: outputs, report schema, errors and exit codes, no partial output.
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Surface_mesh/IO/PLY.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace qmp_test;

namespace {

struct Cli_run {
  int status;
  std::string out, err;
};

std::filesystem::path scratch_dir() {
  const auto d = std::filesystem::temp_directory_path() / ("qmp_cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Cli_run run_qmp(const std::string& arguments) {
  const auto d = scratch_dir();
  const std::string command = std::string(QMP_CLI) + " " + arguments + " >" + (d / "stdout").string() + " 2>" +
                              (d / "stderr").string();
  const int raw = std::system(command.c_str());
  return Cli_run{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(d / "stdout"), slurp(d / "stderr")};
}

}  // namespace

TEST(Cli, PartitionsTheBuiltInExample) {
  const auto d = scratch_dir();
  const auto off = d / "bracket.off", ply = d / "bracket.ply", json = d / "bracket.json";
  ASSERT_EQ(run_qmp("example bracket -o " + off.string()).status, 0);
  const Cli_run r =
      run_qmp("partition " + off.string() + " --method mcg -o " + ply.string() + " --report " + json.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("patches"), std::string::npos);

  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(report["mesh"]["faces"], 1312);
  EXPECT_EQ(report["mesh"]["boundary_edges"], 0);
  EXPECT_EQ(report["method"], "mcg");
  EXPECT_TRUE(report["valid"].get<bool>());
  ASSERT_EQ(report["face_patch"].size(), 1312u);
  const std::size_t patches = report["patches"];
  std::set<int> ids(report["face_patch"].begin(), report["face_patch"].end());
  EXPECT_EQ(ids.size(), patches);
  EXPECT_EQ(*ids.rbegin() + 1, static_cast<int>(patches));
  double total = 0;
  std::size_t edges = 0;
  for (const auto& p : report["paths"]) {
    EXPECT_EQ(p["seed"], p["vertices"][0]);
    EXPECT_TRUE(p["kind"] == "extraordinary" || p["kind"] == "cut");
    EXPECT_TRUE(p["end"] == "boundary" || p["end"] == "t_junction" || p["end"] == "collision" || p["end"] == "extraordinary");
    total += p["cost"].get<double>();
    edges += p["vertices"].size() - 1;
  }
  EXPECT_NEAR(total, report["cost"].get<double>(), 1e-9);
  EXPECT_EQ(edges, report["traced_edges"].get<std::size_t>());
  for (const char* step : {"read", "validate", "seeds", "trace", "cut", "check", "cost"})
    EXPECT_TRUE(report["timings_ms"].contains(step)) << step;
  ASSERT_EQ(report["stages"].size(), 1u);
  EXPECT_EQ(report["stages"][0]["name"], "mcg");
  EXPECT_NEAR(report["stages"][0]["cost"].get<double>(), report["cost"].get<double>(), 1e-9);

  // The paths of the report, in the file's numbering, are a valid partition of the file's mesh.
  Mesh m;
  std::ifstream in(off);
  ASSERT_TRUE(CGAL::IO::read_OFF(in, m));
  std::vector<std::vector<Mesh::Vertex_index>> paths;
  for (const auto& p : report["paths"]) {
    paths.emplace_back();
    for (int v : p["vertices"]) paths.back().push_back(Mesh::Vertex_index(v));
  }
  std::vector<int> labels = report["face_patch"];
  auto patch = boost::make_function_property_map<Mesh::Face_index>([&](Mesh::Face_index f) { return labels[f]; });
  const qmp::Partition_check c = qmp::check_structured_partition(m, patch, paths);
  EXPECT_TRUE(c.valid) << c.message;

  // The PLY has the per-face patch property.
  Mesh out;
  std::ifstream ply_in(ply);
  ASSERT_TRUE(CGAL::IO::read_PLY(ply_in, out));
  auto read_patch = out.property_map<Mesh::Face_index, int>("f:patch");
  ASSERT_TRUE(read_patch.second);
  ASSERT_EQ(num_faces(out), 1312u);
  for (Mesh::Face_index f : out.faces()) EXPECT_EQ(read_patch.first[f], labels[f]);
  const bool has_colour = out.property_map<Mesh::Face_index, CGAL::IO::Color>("f:color").second;
  EXPECT_TRUE(has_colour);
}

TEST(Cli, SpeedControlAndPathFlippingStages) {
  const auto d = scratch_dir();
  const auto off = d / "bracket.off", json = d / "pf.json";
  ASSERT_EQ(run_qmp("example bracket -o " + off.string()).status, 0);
  const Cli_run r =
      run_qmp("partition " + off.string() + " --method pf --stages --alpha 0.3 --epsilon 0.9 --report " + json.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(report["method"], "pf");
  EXPECT_DOUBLE_EQ(report["parameters"]["alpha"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(report["parameters"]["epsilon"].get<double>(), 0.9);
  ASSERT_EQ(report["stages"].size(), 3u);
  std::vector<std::string> names;
  for (const auto& st : report["stages"]) {
    names.push_back(st["name"]);
    for (const char* key : {"cost", "patches", "t_junctions", "feature_coverage", "ms"}) EXPECT_TRUE(st.contains(key)) << key;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"mcg", "sc", "pf"}));
  EXPECT_LE(report["stages"][2]["cost"].get<double>(), report["stages"][1]["cost"].get<double>() + 1e-9);
  EXPECT_NEAR(report["stages"][2]["cost"].get<double>(), report["cost"].get<double>(), 1e-6);
  EXPECT_TRUE(report["path_flipping"].contains("iterations"));
  EXPECT_GE(report["path_flipping"]["candidates_evaluated"].get<int>(), report["path_flipping"]["iterations"].get<int>());
  EXPECT_TRUE(report["feature_coverage"].contains("weight"));
  EXPECT_EQ(run_qmp("partition " + off.string() + " --method pf --search sideways").status, 2);
  EXPECT_EQ(run_qmp("partition " + off.string() + " --alpha x").status, 2);
  EXPECT_EQ(run_qmp("partition " + off.string() + " --method sc --search random --seed 3 --quiet").status, 0);
}

TEST(Cli, FeatureCurvesAndFlatPathRemoval) {
  const auto d = scratch_dir();
  const auto off = d / "bracket.off", json = d / "fc.json";
  ASSERT_EQ(run_qmp("example bracket -o " + off.string()).status, 0);
  const Cli_run r = run_qmp("partition " + off.string() +
                            " --method fc --stages --tau 4 --remove-flat --smooth-angle 30 --report " + json.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  std::vector<std::string> names;
  for (const auto& st : report["stages"]) names.push_back(st["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"mcg", "sc", "pf", "fc", "removal"}));
  ASSERT_FALSE(report["feature_curves"].empty());
  std::set<std::string> kinds;
  for (const auto& p : report["paths"]) kinds.insert(p["kind"]);
  for (const auto& c : report["feature_curves"]) {
    EXPECT_GE(c["vertices"].size(), 5u);
    const std::string type = c["type"];
    EXPECT_TRUE(kinds.count("feature_" + type)) << type;
  }
  for (const char* key : {"N_t1", "N_s1", "N_t2", "N_s2", "N_t3", "N_s3", "t_FC_ms", "t_SC_ms", "t_PF_ms", "t_R_ms", "t_T_ms"})
    EXPECT_TRUE(report["paper_table"].contains(key)) << key;
  EXPECT_EQ(report["paper_table"]["N_s3"], report["patches"]);
  EXPECT_LE(report["paper_table"]["N_s2"].get<int>(), report["paper_table"]["N_s1"].get<int>());
  EXPECT_NEAR(report["parameters"]["smooth_angle_degrees"].get<double>(), 30, 1e-9);
  EXPECT_TRUE(report["flat_path_removal"].contains("removed"));
  EXPECT_EQ(run_qmp("partition " + off.string() + " --method fc --tau 0").status, 2);
}

TEST(Cli, DefaultIsTheFeatureAwareMethodWithoutIntermediateStages) {
  const auto d = scratch_dir();
  const auto off = d / "bracket.off", json = d / "default.json";
  ASSERT_EQ(run_qmp("example bracket -o " + off.string()).status, 0);
  const Cli_run r = run_qmp("partition " + off.string() + " --report " + json.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(report["method"], "fc");
  EXPECT_TRUE(report["parameters"]["remove_flat"].get<bool>());
  EXPECT_TRUE(report.contains("flat_path_removal"));
  std::vector<std::string> names;
  for (const auto& st : report["stages"]) {
    names.push_back(st["name"]);
    EXPECT_FALSE(st.contains("paths")) << "paths per stage only with --stages";
  }
  EXPECT_EQ(names, (std::vector<std::string>{"fc", "removal"})) << "mcg, sc, pf only with --stages";
  for (const char* step : {"trace_mcg", "stage_mcg", "removal_variant"}) EXPECT_FALSE(report["timings_ms"].contains(step)) << step;
  EXPECT_FALSE(report["paper_table"].contains("N_t2")) << "the removal without smoothness runs only with --stages";
  EXPECT_EQ(report["paper_table"]["N_s3"], report["patches"]);

  // --stages: every stage with its paths and patches; the last is the result
  const auto staged = d / "staged.json";
  ASSERT_EQ(run_qmp("partition " + off.string() + " --stages --quiet --report " + staged.string()).status, 0);
  const nlohmann::json all = nlohmann::json::parse(slurp(staged));
  ASSERT_EQ(all["stages"].size(), 5u);
  for (const auto& st : all["stages"]) {
    ASSERT_TRUE(st.contains("paths")) << st["name"];
    ASSERT_EQ(st["face_patch"].size(), 1312u) << st["name"];
    std::set<int> ids(st["face_patch"].begin(), st["face_patch"].end());
    EXPECT_EQ(ids.size(), st["patches"].get<std::size_t>()) << st["name"];
  }
  EXPECT_EQ(all["stages"][4]["face_patch"], all["face_patch"]);
  EXPECT_EQ(all["face_patch"], report["face_patch"]) << "--stages does not change the result";
  EXPECT_TRUE(all["paper_table"].contains("N_t2"));
}

// The tool runs the library's one pipeline: its partition is the library's, face for face.
TEST(Cli, ToolAndLibraryGiveTheSamePartition) {
  const auto d = scratch_dir();
  std::vector<std::filesystem::path> inputs{d / "bracket.off"};
  ASSERT_EQ(run_qmp("example bracket -o " + inputs[0].string()).status, 0);
  if (!shared_meshes().empty()) inputs.push_back(shared_meshes() / "paper" / "fandisk.off");
  for (const auto& input : inputs) {
    Mesh m;
    qmp::IO::read_quad_mesh(input.string(), m);
    for (const char* method : {"mcg", "sc", "pf", "fc"}) {
      const auto json = d / "same.json";
      ASSERT_EQ(run_qmp("partition " + input.string() + " --quiet --method " + method + " --report " + json.string()).status, 0);
      const nlohmann::json report = nlohmann::json::parse(slurp(json));
      const qmp::Method m_enum = std::string(method) == "mcg" ? qmp::Method::mcg
                                 : std::string(method) == "sc" ? qmp::Method::sc
                                 : std::string(method) == "pf" ? qmp::Method::pf
                                                               : qmp::Method::fc;
      std::vector<int> patch(num_faces(m));
      qmp::partition_quad_mesh(m, boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, m)),
                               qmp::parameters::method(m_enum).remove_flat_paths(true));
      EXPECT_EQ(report["face_patch"].get<std::vector<int>>(), patch) << input << " " << method;
    }
  }
}

TEST(Cli, InvalidInputFailsAndWritesNothing) {
  const auto d = scratch_dir();
  const auto bad = d / "triangle.off";
  std::ofstream(bad) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const auto ply = d / "never.ply", json = d / "never.json";
  const Cli_run r = run_qmp("partition " + bad.string() + " -o " + ply.string() + " --report " + json.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "qmp: error: " + bad.string() + ": face 0 has 3 vertices; qmp needs a pure quad mesh\n");
  EXPECT_FALSE(std::filesystem::exists(ply));
  EXPECT_FALSE(std::filesystem::exists(json));
  for (const auto& entry : std::filesystem::directory_iterator(d))
    EXPECT_EQ(entry.path().string().find(".partial-"), std::string::npos) << "left behind: " << entry.path();

  EXPECT_EQ(run_qmp("partition " + (d / "missing.obj").string()).status, 1);
  // an output that cannot be written: status 4, and the other output is not left behind either
  const auto good = d / "good.off";
  ASSERT_EQ(run_qmp("example cylinder -o " + good.string()).status, 0);
  const Cli_run unwritable =
      run_qmp("partition " + good.string() + " --report " + json.string() + " -o " + (d / "no" / "such" / "dir.ply").string());
  EXPECT_EQ(unwritable.status, 4) << unwritable.err;
  EXPECT_FALSE(std::filesystem::exists(json));
  EXPECT_EQ(run_qmp("partition").status, 2);
  EXPECT_EQ(run_qmp("partition x.off --method nonsense").status, 2);
  EXPECT_EQ(run_qmp("frobnicate").status, 2);
  const Cli_run help = run_qmp("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("qmp partition INPUT"), std::string::npos);
}

TEST(Cli, SharedBadMeshesFail) {
  const auto dir = shared_meshes();
  if (dir.empty()) GTEST_SKIP() << "../shared/meshes not present";
  const auto d = scratch_dir();
  for (const char* f : {"triangle_face.off", "nonmanifold_edge.off", "nonmanifold_vertex.off", "flipped_face.off",
                        "nan_coordinate.off", "index_out_of_range.off", "empty.off", "truncated.off", "not_a_mesh.off",
                        "one_based_indices.off"}) {
    const auto out = d / "out.ply";
    const Cli_run r = run_qmp("partition " + (dir / "bad" / f).string() + " -o " + out.string());
    EXPECT_EQ(r.status, 1) << f;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << f;
  }
}
