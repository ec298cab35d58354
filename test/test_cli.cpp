// The command-line tool: outputs, report schema, errors and exit codes, no partial output.
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Surface_mesh/IO/OFF.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

using namespace qmp_test;

namespace {

using Cli_run = Command_run;

std::filesystem::path scratch_dir() { return qmp_test::scratch_dir("cli"); }

Cli_run run_qmp(const std::string& arguments) {
  return run_command(std::string(QMP_CLI) + " " + arguments, scratch_dir());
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
    EXPECT_TRUE(p["end"] == "boundary" || p["end"] == "t_junction" || p["end"] == "collision" ||
                p["end"] == "extraordinary");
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
  const Cli_run r = run_qmp("partition " + off.string() + " --method pf --stages --alpha 0.3 --epsilon 0.9 --report " +
                            json.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(report["method"], "pf");
  EXPECT_DOUBLE_EQ(report["parameters"]["alpha"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(report["parameters"]["epsilon"].get<double>(), 0.9);
  ASSERT_EQ(report["stages"].size(), 3u);
  std::vector<std::string> names;
  for (const auto& st : report["stages"]) {
    names.push_back(st["name"]);
    for (const char* key : {"cost", "patches", "t_junctions", "feature_coverage", "ms"})
      EXPECT_TRUE(st.contains(key)) << key;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"mcg", "sc", "pf"}));
  EXPECT_LE(report["stages"][2]["cost"].get<double>(), report["stages"][1]["cost"].get<double>() + 1e-9);
  EXPECT_NEAR(report["stages"][2]["cost"].get<double>(), report["cost"].get<double>(), 1e-6);
  EXPECT_TRUE(report["path_flipping"].contains("iterations"));
  EXPECT_GE(report["path_flipping"]["candidates_evaluated"].get<int>(),
            report["path_flipping"]["iterations"].get<int>());
  EXPECT_TRUE(report["feature_coverage"].contains("weight"));
  // the feature edges the coverage counts, by their vertices: as many as it counts, each once, and
  // as many of them on the paths as it says are covered
  const nlohmann::json& feature = report["feature_coverage"]["edges"];
  ASSERT_EQ(feature.size(), report["feature_coverage"]["feature_edges"].get<std::size_t>());
  ASSERT_GT(feature.size(), 0u);
  std::set<std::pair<int, int>> listed, on_paths;
  for (const auto& e : feature) {
    ASSERT_EQ(e.size(), 2u);
    EXPECT_NE(e[0], e[1]);
    const int a = e[0], b = e[1];
    EXPECT_TRUE(listed.emplace(std::min(a, b), std::max(a, b)).second) << e.dump();
  }
  for (const auto& p : report["paths"])
    for (std::size_t k = 1; k < p["vertices"].size(); ++k) {
      const int a = p["vertices"][k - 1], b = p["vertices"][k];
      on_paths.emplace(std::min(a, b), std::max(a, b));
    }
  std::size_t covered = 0;
  for (const auto& e : listed) covered += on_paths.count(e);
  EXPECT_EQ(covered, report["feature_coverage"]["covered_edges"].get<std::size_t>());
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
  for (const char* key :
       {"N_t1", "N_s1", "N_t2", "N_s2", "N_t3", "N_s3", "t_FC_ms", "t_SC_ms", "t_PF_ms", "t_R_ms", "t_T_ms"})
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
  for (const char* step : {"trace_mcg", "stage_mcg", "removal_variant"})
    EXPECT_FALSE(report["timings_ms"].contains(step)) << step;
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
      ASSERT_EQ(
          run_qmp("partition " + input.string() + " --quiet --method " + method + " --report " + json.string()).status,
          0);
      const nlohmann::json report = nlohmann::json::parse(slurp(json));
      const qmp::Method m_enum = std::string(method) == "mcg"  ? qmp::Method::mcg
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
  const Cli_run unwritable = run_qmp("partition " + good.string() + " --report " + json.string() + " -o " +
                                     (d / "no" / "such" / "dir.ply").string());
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
  for (const char* f :
       {"triangle_face.off", "nonmanifold_edge.off", "nonmanifold_vertex.off", "flipped_face.off", "nan_coordinate.off",
        "index_out_of_range.off", "empty.off", "truncated.off", "not_a_mesh.off", "one_based_indices.off"}) {
    const auto out = d / "out.ply";
    const Cli_run r = run_qmp("partition " + (dir / "bad" / f).string() + " -o " + out.string());
    EXPECT_EQ(r.status, 1) << f;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << f;
  }
}

namespace {

// A scratch folder of its own for one test, with the bracket example in it.
std::filesystem::path bracket_folder(const std::string& name) {
  const auto d = scratch_dir() / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  EXPECT_EQ(run_qmp("example bracket -o " + (d / "bracket.off").string()).status, 0);
  return d;
}

std::vector<int> report_face_patch(const std::filesystem::path& report) {
  return nlohmann::json::parse(slurp(report))["face_patch"].get<std::vector<int>>();
}

}  // namespace

TEST(Cli, RefusesAnOutputThatIsTheInputOrAnotherOutput) {
  const auto d = bracket_folder("same_file");
  const auto off = d / "bracket.off", ply = d / "bracket.ply";
  ASSERT_EQ(run_qmp("partition " + off.string() + " --quiet -o " + ply.string()).status, 0);
  const std::string off_text = slurp(off), ply_text = slurp(ply);
  std::filesystem::create_hard_link(off, d / "link.off");
  std::filesystem::create_directories(d / "sub");
  for (const std::string& args :
       {"partition " + ply.string() + " -o " + ply.string(), "partition " + off.string() + " --report " + off.string(),
        "partition " + off.string() + " --report " + (d / "sub" / ".." / "bracket.off").string(),
        "partition " + off.string() + " -o " + (d / "link.off").string()}) {
    const Cli_run r = run_qmp(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("is the input file"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(off), off_text) << args;
    EXPECT_EQ(slurp(ply), ply_text) << args;
  }
  // two outputs on one file: refused before anything is computed, nothing written
  const auto x = d / "x.ply";
  const Cli_run both = run_qmp("partition " + off.string() + " -o " + x.string() + " --report " + x.string());
  EXPECT_EQ(both.status, 2) << both.err;
  EXPECT_NE(both.err.find("are the same file"), std::string::npos) << both.err;
  EXPECT_FALSE(std::filesystem::exists(x));
  for (const auto& entry : std::filesystem::directory_iterator(d))
    EXPECT_EQ(entry.path().string().find(".partial-"), std::string::npos) << "left behind: " << entry.path();
}

// As `cp` (without -f) does: a read-only file is not replaced; the run fails before computing.
TEST(Cli, ReadOnlyOutputIsNotReplaced) {
  const auto d = bracket_folder("read_only");
  const auto off = d / "bracket.off", kept = d / "kept.json", report = d / "report.json";
  std::ofstream(kept) << "keep me\n";
  std::filesystem::permissions(kept, std::filesystem::perms::owner_read | std::filesystem::perms::group_read |
                                         std::filesystem::perms::others_read);
  const Cli_run r =
      run_qmp("partition " + off.string() + " --report " + kept.string() + " -o " + (d / "a.ply").string());
  EXPECT_EQ(r.status, 4) << r.err;
  EXPECT_NE(r.err.find("read-only"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "") << "no summary for a failed run";
  EXPECT_EQ(slurp(kept), "keep me\n");
  EXPECT_FALSE(std::filesystem::exists(d / "a.ply"));
  // a writable existing file is replaced
  std::ofstream(report) << "old\n";
  ASSERT_EQ(run_qmp("partition " + off.string() + " --quiet --report " + report.string()).status, 0);
  EXPECT_EQ(report_face_patch(report).size(), 1312u);
}

TEST(Cli, WritesTheFormatTheExtensionNames) {
  const auto d = bracket_folder("formats");
  const auto off = d / "bracket.off", json = d / "r.json";
  ASSERT_EQ(run_qmp("partition " + off.string() + " --quiet --report " + json.string()).status, 0);
  const std::vector<int> patch = report_face_patch(json);
  const std::size_t patches = std::set<int>(patch.begin(), patch.end()).size();

  // OFF: a colour per face, one per patch; qmp reads it back
  ASSERT_EQ(run_qmp("partition " + off.string() + " --quiet -o " + (d / "out.off").string()).status, 0);
  {
    std::ifstream in(d / "out.off");
    std::string magic;
    std::size_t nv = 0, nf = 0, ne = 0;
    in >> magic >> nv >> nf >> ne;
    ASSERT_EQ(magic, "OFF");
    ASSERT_EQ(nf, 1312u);
    std::string line;
    for (std::size_t i = 0; i <= nv; ++i) std::getline(in, line);
    std::map<int, std::array<int, 3>> colour_of;
    std::set<std::array<int, 3>> colours;
    for (std::size_t f = 0; f < nf; ++f) {
      int k = 0, v = 0;
      std::array<int, 3> c{};
      in >> k;
      for (int j = 0; j < k; ++j) in >> v;
      in >> c[0] >> c[1] >> c[2];
      ASSERT_TRUE(in) << "face " << f << " has no colour";
      auto [it, inserted] = colour_of.emplace(patch[f], c);
      EXPECT_EQ(it->second, c) << "face " << f;
      colours.insert(c);
    }
    EXPECT_EQ(colours.size(), patches);
  }
  Mesh m;
  EXPECT_NO_THROW(qmp::IO::read_quad_mesh((d / "out.off").string(), m));
  EXPECT_EQ(num_faces(m), 1312u);

  // OBJ: one group patch_N per patch, face for face
  ASSERT_EQ(run_qmp("partition " + off.string() + " --quiet -o " + (d / "out.obj").string()).status, 0);
  {
    std::ifstream in(d / "out.obj");
    std::vector<int> group_of_face;
    int group = -1;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("g patch_", 0) == 0) group = std::stoi(line.substr(8));
      if (line.rfind("f ", 0) == 0) group_of_face.push_back(group);
    }
    EXPECT_EQ(group_of_face, patch);
  }
  Mesh o;
  EXPECT_NO_THROW(qmp::IO::read_quad_mesh((d / "out.obj").string(), o));
  EXPECT_EQ(num_faces(o), 1312u);

  // PLY, whatever the case of the extension
  ASSERT_EQ(run_qmp("partition " + off.string() + " --quiet -o " + (d / "OUT.PLY").string()).status, 0);
  EXPECT_EQ(slurp(d / "OUT.PLY").rfind("ply\n", 0), 0u);

  const Cli_run stl = run_qmp("partition " + off.string() + " -o " + (d / "out.stl").string());
  EXPECT_EQ(stl.status, 2);
  EXPECT_NE(stl.err.find("unknown mesh format '.stl'"), std::string::npos) << stl.err;
  EXPECT_FALSE(std::filesystem::exists(d / "out.stl"));
}

TEST(Cli, OptionsThatDoNothingAndAnglesOutOfRangeAreRefused) {
  const auto d = bracket_folder("options");
  const std::string off = (d / "bracket.off").string();
  for (const char* args : {"--method mcg --tau 4",
                           "--method pf --no-tagging",
                           "--method sc --remove-flat",
                           "--method pf --no-remove-flat",
                           "--method mcg --eta 1",
                           "--method sc --smooth-angle 30",
                           "--method pf --no-smoothness",
                           "--no-remove-flat --smooth-angle 30",
                           "--no-remove-flat --eta 1",
                           "--no-smoothness --smooth-angle 30",
                           "--smooth-angle -25",
                           "--smooth-angle 200",
                           "--rho 100",
                           "--rho -1",
                           "--epsilon 4",
                           "--method mcg --feature-length 0.1",
                           "--method sc --tagging-distance 0.1",
                           "--tau 8 --feature-length 0.1",
                           "--tau 8 --tagging-distance 0.05",
                           "--no-tagging --tagging-distance 0.05",
                           "--feature-length 2",
                           "--feature-length -0.1",
                           "--tagging-distance x"}) {
    const Cli_run r = run_qmp("partition " + off + " --quiet " + std::string(args));
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << "one line and the hint: " << r.err;
  }
  EXPECT_EQ(run_qmp("partition " + off + " --quiet --smooth-angle 180 --rho 3.14").status, 0);

  // --opt=value is --opt value
  const auto a = d / "a.json", b = d / "b.json";
  ASSERT_EQ(run_qmp("partition " + off + " --quiet --method=pf --alpha=0.3 --report=" + a.string()).status, 0);
  ASSERT_EQ(run_qmp("partition " + off + " --quiet --method pf --alpha 0.3 --report " + b.string()).status, 0);
  const nlohmann::json ra = nlohmann::json::parse(slurp(a)), rb = nlohmann::json::parse(slurp(b));
  EXPECT_EQ(ra["method"], "pf");
  EXPECT_DOUBLE_EQ(ra["parameters"]["alpha"].get<double>(), 0.3);
  EXPECT_EQ(ra["face_patch"], rb["face_patch"]);

  // --report - writes the report to standard output, and no file named -
  const Cli_run r = run_qmp("partition " + off + " --report -");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\n", 0), 0u) << "the report instead of the summary";
  EXPECT_EQ(nlohmann::json::parse(r.out)["face_patch"].size(), 1312u);
  EXPECT_FALSE(std::filesystem::exists(d / "-"));
  EXPECT_FALSE(std::filesystem::exists("-"));
}

// Every status that `qmp --help` lists, and what produces it.
TEST(Cli, ExitStatusesAreTheDocumentedOnes) {
  const Cli_run help = run_qmp("--help");
  for (const char* line :
       {"  0  success", "  1  unreadable or invalid input", "  2  bad command line", "  3  the computation failed",
        "  4  an output cannot be written", "  5  out of memory", "  6  internal error"})
    EXPECT_NE(help.out.find(line), std::string::npos) << line;
  EXPECT_NE(help.out.find("qmp fit INPUT"), std::string::npos) << "the Usage block names fit";

  const auto d = bracket_folder("statuses");
  const std::string off = (d / "bracket.off").string();
  EXPECT_EQ(run_qmp("partition " + (d / "missing.off").string()).status, 1);
  EXPECT_EQ(run_qmp("partition " + off + " --frobnicate").status, 2);
  EXPECT_EQ(run_qmp("partition " + off + " -o " + (d / "no" / "dir.ply").string()).status, 4);

#ifndef QMP_SANITIZED  // AddressSanitizer reserves far more address space than this limit
  // 5: out of memory, under a 60 MB address-space limit
  if (!shared_meshes().empty()) {
    const std::string command = "ulimit -v 60000; " + std::string(QMP_CLI) + " partition " +
                                (shared_meshes() / "stress" / "neptune.obj").string() + " --quiet -o " +
                                (d / "oom.ply").string() + " 2>" + (d / "oom.err").string();
    const int raw = std::system(("sh -c '" + command + "'").c_str());
    EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 5) << slurp(d / "oom.err");
    EXPECT_EQ(slurp(d / "oom.err"), "qmp: error: out of memory\n");
    EXPECT_FALSE(std::filesystem::exists(d / "oom.ply"));
  }
#endif

  // 3: a computation that fails on a valid input. Every vertex at one point is a valid quad mesh
  // (zero-area faces are allowed), and it partitions, but no surface can be fitted to it.
  Mesh cylinder;
  ASSERT_TRUE(qmp::make_example("cylinder", cylinder));
  for (Mesh::Vertex_index v : vertices(cylinder)) cylinder.point(v) = Point(0, 0, 0);
  const auto flat = d / "collapsed.off", report = d / "fit.json";
  {
    std::ofstream out(flat);
    ASSERT_TRUE(CGAL::IO::write_OFF(out, cylinder));
  }
  EXPECT_EQ(run_qmp("partition " + flat.string() + " --quiet").status, 0);
  const Cli_run fit = run_qmp("fit " + flat.string() + " --quiet --report " + report.string());
  if (fit.err.find("unknown command") != std::string::npos) GTEST_SKIP() << "built without the B-spline module";
  EXPECT_EQ(fit.status, 3) << fit.err;
  EXPECT_EQ(fit.err, "qmp: error: the computation failed: qmp::bspline: the mesh has no non-degenerate face\n");
  EXPECT_FALSE(std::filesystem::exists(report)) << "a failing run writes nothing";
}
