// The command-line tool: outputs, report schema, errors and exit codes, no partial output.
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/feature_curves.h>
#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Surface_mesh/IO/OFF.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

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
  EXPECT_EQ(run_qmp("partition " + off.string() + " --method pf --search random --seed 3 --quiet").status, 0);
}

TEST(Cli, FeatureCurvesAndFlatPathRemoval) {
  const auto d = scratch_dir();
  const auto off = d / "bracket.off", json = d / "fc.json";
  ASSERT_EQ(run_qmp("example bracket -o " + off.string()).status, 0);
  const Cli_run r =
      run_qmp("partition " + off.string() +
              " --method fc --stages --tau 4 --remove-flat --smooth-angle 30deg --report " + json.string());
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

  // OBJ: one group patch_N per patch, once, with its faces; each face in the group of its patch
  ASSERT_EQ(run_qmp("partition " + off.string() + " --quiet -o " + (d / "out.obj").string()).status, 0);
  {
    Mesh input;
    qmp::IO::read_quad_mesh(off.string(), input);
    std::map<std::vector<int>, int> patch_of_face;  // by its corners, 1-based as in OBJ
    for (Mesh::Face_index f : faces(input)) {
      std::vector<int> corners;
      for (Mesh::Vertex_index v : vertices_around_face(input.halfedge(f), input))
        corners.push_back(static_cast<int>(v) + 1);
      patch_of_face[corners] = patch[f];
    }
    std::ifstream in(d / "out.obj");
    std::set<int> groups;
    int group = -1;
    std::size_t faces_read = 0;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("g ", 0) == 0) {
        ASSERT_EQ(line.rfind("g patch_", 0), 0u) << line;
        group = std::stoi(line.substr(8));
        EXPECT_TRUE(groups.insert(group).second) << "group " << group << " opened twice";
      }
      if (line.rfind("f ", 0) == 0) {
        std::istringstream corners_in(line.substr(2));
        std::vector<int> corners{std::istream_iterator<int>(corners_in), std::istream_iterator<int>()};
        ASSERT_TRUE(patch_of_face.count(corners)) << line;
        EXPECT_EQ(patch_of_face[corners], group) << line;
        ++faces_read;
      }
    }
    EXPECT_EQ(groups.size(), patches);
    EXPECT_EQ(faces_read, patch.size());
  }
  Mesh o;
  EXPECT_NO_THROW(qmp::IO::read_quad_mesh((d / "out.obj").string(), o));
  EXPECT_EQ(num_faces(o), 1312u);

  // VTU: VTK XML (meshio reads it back in MeshioReadsTheVtuWithThePatchOfEveryFace)
  ASSERT_EQ(run_qmp("partition " + off.string() + " --quiet -o " + (d / "out.vtu").string()).status, 0);
  const std::string vtu = slurp(d / "out.vtu");
  EXPECT_EQ(vtu.rfind("<?xml", 0), 0u);
  EXPECT_NE(vtu.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(vtu.find("NumberOfCells=\"1312\""), std::string::npos);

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
  // each with the option the message must name
  for (const auto& [args, named] : std::vector<std::pair<std::string, std::string>>{
           {"--method mcg --tau 4", "--tau"},
           {"--method pf --no-tagging", "--no-tagging"},
           {"--method sc --remove-flat", "--remove-flat"},
           {"--method pf --no-remove-flat", "--no-remove-flat"},
           {"--method mcg --eta 1", "--eta"},
           {"--method sc --smooth-angle 0.5", "--smooth-angle"},
           {"--method pf --no-smoothness", "--no-smoothness"},
           {"--no-remove-flat --smooth-angle 0.5", "--smooth-angle"},
           {"--no-remove-flat --eta 1", "--eta"},
           {"--no-smoothness --smooth-angle 0.5", "--smooth-angle"},
           {"--smooth-angle -25deg", "--smooth-angle"},
           {"--smooth-angle 200", "--smooth-angle"},
           {"--rho 100", "--rho"},
           {"--rho -1", "--rho"},
           {"--epsilon 4", "--epsilon"},
           {"--method mcg --feature-length 0.1", "--feature-length"},
           {"--method sc --tagging-distance 0.1", "--tagging-distance"},
           {"--tau 8 --feature-length 0.1", "--feature-length"},
           {"--tau 8 --tagging-distance 0.05", "--tagging-distance"},
           {"--no-tagging --tagging-distance 0.05", "--tagging-distance"},
           {"--feature-length 2", "--feature-length"},
           {"--feature-length -0.1", "--feature-length"},
           {"--tagging-distance x", "--tagging-distance"},
           // what does nothing or means nothing: no stage before mcg, no flipping in mcg and sc, a
           // seed for the greedy search, a negative weight, an option given twice
           {"--stages --method mcg", "--stages"},
           {"--method mcg --search greedy", "--search"},
           {"--method sc --search random", "--search"},
           {"--seed 3", "--seed"},
           {"--method pf --search greedy --seed 3", "--seed"},
           {"--alpha -5", "--alpha"},
           {"--alpha 0.3 --alpha 0.5", "--alpha"},
           {"--method pf --method fc", "--method"},
           {"--remove-flat --no-remove-flat", "--no-remove-flat"},
           {"--report - ", "--quiet"},
           {"--quiet", "--quiet"},
           {"--html a.html --html b.html", "--html"}}) {
    const Cli_run r = run_qmp("partition " + off + " --quiet " + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << "one line and the hint: " << r.err;
    EXPECT_NE(r.err.find("option " + named), std::string::npos) << args << ": " << r.err;
    EXPECT_NE(r.err.find("(qmp partition --help shows its options)"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run_qmp("partition " + off + " --quiet --smooth-angle 180deg --rho 3.14").status, 0);
  EXPECT_EQ(run_qmp("partition " + off + " --quiet --alpha 0 --stages --method sc").status, 0);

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

// One rule for every angle option: radians bare, or the unit deg or rad; a bare number that is
// surely in degrees is refused and the message says so.
TEST(Cli, EveryAngleOptionTakesRadiansOrAUnit) {
  const auto d = bracket_folder("angles");
  const std::string off = (d / "bracket.off").string();
  auto report = [&](const std::string& args) {
    const auto json = d / "angles.json";
    const Cli_run r = run_qmp("partition " + off + " --quiet --report " + json.string() + " " + args);
    EXPECT_EQ(r.status, 0) << args << ": " << r.err;
    return r.status == 0 ? nlohmann::json::parse(slurp(json)) : nlohmann::json();
  };
  // the README's radian value, the same in degrees and with its unit, and the default (25 degrees)
  const nlohmann::json radians = report("--smooth-angle 0.436"), degrees = report("--smooth-angle 25deg"),
                       with_unit = report("--smooth-angle 0.436rad"), by_default = report("");
  EXPECT_NEAR(radians["parameters"]["smooth_angle_degrees"].get<double>(), 24.98, 0.01);
  EXPECT_NEAR(degrees["parameters"]["smooth_angle_degrees"].get<double>(), 25, 1e-12);
  EXPECT_EQ(with_unit["parameters"]["smooth_angle_degrees"], radians["parameters"]["smooth_angle_degrees"]);
  EXPECT_EQ(radians["face_patch"], by_default["face_patch"]);
  EXPECT_EQ(degrees["face_patch"], by_default["face_patch"]);
  // --rho and --epsilon the same way
  EXPECT_DOUBLE_EQ(report("--rho 0.4rad")["parameters"]["rho"].get<double>(), 0.4);
  EXPECT_NEAR(report("--rho 30deg")["parameters"]["rho"].get<double>(), 0.5235987755982988, 1e-15);
  EXPECT_NEAR(report("--epsilon 180deg")["parameters"]["epsilon"].get<double>(), 3.141592653589793, 1e-15);

  for (const char* option : {"--smooth-angle", "--rho", "--epsilon"}) {
    const Cli_run surely = run_qmp("partition " + off + " --quiet " + option + " 25");
    EXPECT_EQ(surely.status, 2) << option;
    EXPECT_NE(
        surely.err.find("option " + std::string(option) + " takes radians: '25' is surely in degrees; write 25deg"),
        std::string::npos)
        << surely.err;
    for (const char* bad : {"200deg", "-1deg", "4rad", "deg", "25 deg", "25degrees", "0.4radx"}) {
      const Cli_run r = run_qmp("partition " + off + " --quiet " + option + " '" + bad + "'");
      EXPECT_EQ(r.status, 2) << option << " " << bad;
      EXPECT_NE(r.err.find("option " + std::string(option)), std::string::npos) << r.err;
    }
  }
  const Cli_run range = run_qmp("partition " + off + " --quiet --rho 200deg");
  EXPECT_NE(range.err.find("needs an angle from 0 (0deg) to pi (180deg), not '200deg'"), std::string::npos)
      << range.err;

  // qmp fit's --feature-angle, by the same rule
  const Cli_run fit = run_qmp("fit " + off + " --quiet --feature-angle 23deg");
  if (fit.err.find("unknown command") != std::string::npos) GTEST_SKIP() << "built without the B-spline module";
  EXPECT_EQ(fit.status, 0) << fit.err;
  const Cli_run fit_degrees = run_qmp("fit " + off + " --quiet --feature-angle 23");
  EXPECT_EQ(fit_degrees.status, 2);
  EXPECT_NE(fit_degrees.err.find("surely in degrees; write 23deg"), std::string::npos) << fit_degrees.err;
  EXPECT_EQ(run_qmp("fit " + off + " --quiet --feature-angle 180deg").status, 2);
  // and a partition option that does nothing in qmp fit
  const Cli_run stages = run_qmp("fit " + off + " --quiet --stages");
  EXPECT_EQ(stages.status, 2) << "the fit report has no stages: --stages only feeds the page";
  EXPECT_NE(stages.err.find("option --stages"), std::string::npos) << stages.err;

  // qmp fit --report - as qmp partition's: the report instead of the summary, no file named -
  const Cli_run fit_report = run_qmp("fit " + off + " --report -");
  ASSERT_EQ(fit_report.status, 0) << fit_report.err;
  EXPECT_EQ(fit_report.out.rfind("{\n", 0), 0u) << "the report instead of the summary";
  EXPECT_GT(nlohmann::json::parse(fit_report.out)["deviation"]["max"].get<double>(), 0);
  EXPECT_FALSE(std::filesystem::exists("-"));
  const Cli_run quiet_report = run_qmp("fit " + off + " --quiet --report -");
  EXPECT_EQ(quiet_report.status, 2);
  EXPECT_NE(quiet_report.err.find("option --quiet"), std::string::npos) << quiet_report.err;
}

// `qmp COMMAND --help` prints that command's own help; `qmp` alone a short usage.
TEST(Cli, EveryCommandHasItsOwnHelp) {
  const Cli_run bare = run_qmp("");
  EXPECT_EQ(bare.status, 2);
  EXPECT_LE(std::count(bare.err.begin(), bare.err.end(), '\n'), 12) << bare.err;
  EXPECT_NE(bare.err.find("qmp partition INPUT"), std::string::npos) << bare.err;
  EXPECT_NE(bare.err.find("qmp COMMAND --help"), std::string::npos) << bare.err;

  const bool fit = run_qmp("fit --help").status == 0;
  std::vector<std::string> commands{"partition", "view", "example"};
  if (fit) commands.push_back("fit");
  std::set<std::string> texts;
  for (const std::string& command : commands) {
    const Cli_run help = run_qmp(command + " --help");
    EXPECT_EQ(help.status, 0) << command;
    EXPECT_EQ(help.out.rfind("qmp " + command + " ", 0), 0u) << command << " help starts with its synopsis:\n"
                                                             << help.out;
    EXPECT_NE(help.out.find("Exit status"), std::string::npos) << command;
    EXPECT_EQ(run_qmp("help " + command).out, help.out) << command;
    EXPECT_EQ(run_qmp(command + " x.off -h").out, help.out) << command;
    texts.insert(help.out);
  }
  EXPECT_EQ(texts.size(), commands.size()) << "every command's help is its own";
  const std::string partition = run_qmp("partition --help").out, example = run_qmp("example --help").out;
  EXPECT_NE(partition.find("--smooth-angle"), std::string::npos);
  EXPECT_EQ(partition.find("--samples-per-quad"), std::string::npos) << "fit's options are not partition's";
  EXPECT_EQ(example.find("--method"), std::string::npos);
  EXPECT_NE(example.find("bracket"), std::string::npos);
  EXPECT_EQ(run_qmp("help frobnicate").status, 2);

  if (!fit) return;
  const std::string help = run_qmp("fit --help").out;
  const std::string synopsis = help.substr(0, help.find("\n  Partitions"));
  EXPECT_NE(synopsis.find("--html FIT.html"), std::string::npos) << synopsis;
  const std::size_t report = help.find("    --report FILE");
  ASSERT_NE(report, std::string::npos);
  const std::string described = help.substr(report, help.find("\n    --", report + 1) - report);
  for (const char* part : {"deviation", "continuity", "CAD summary"})
    EXPECT_NE(described.find(part), std::string::npos) << part << " in: " << described;
  EXPECT_NE(help.find("--smooth-angle"), std::string::npos) << "fit takes the partition options";
}

// SIGINT, SIGTERM or SIGHUP in the output stage: every temporary is removed, and the process ends
// by the signal. The mesh output's temporary is made a FIFO before qmp starts (`exec` keeps the
// shell's pid, which names the temporary): qmp blocks writing it, after its other outputs went to
// their temporaries.
TEST(Cli, AnInterruptedRunLeavesNoFile) {
  const auto d = bracket_folder("interrupted");
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
    const std::string script =
        "mkfifo \"$0/out.off.partial-$$\" && exec \"$1\" partition \"$0/bracket.off\" --quiet --report \"$0/r.json\" "
        "--html \"$0/v.html\" --layout \"$0/l.obj\" -o \"$0/out.off\"";
    const std::string folder = d.string(), tool = QMP_CLI;
    std::vector<char*> argv{const_cast<char*>("sh"),           const_cast<char*>("-c"),
                            const_cast<char*>(script.c_str()), const_cast<char*>(folder.c_str()),
                            const_cast<char*>(tool.c_str()),   nullptr};
    posix_spawnattr_t attributes;  // the three signals at their default action, whatever the test's are
    posix_spawnattr_init(&attributes);
    sigset_t defaults;
    sigemptyset(&defaults);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&defaults, s);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF);
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, &attributes, argv.data(), environ), 0);
    posix_spawnattr_destroy(&attributes);
    const std::string suffix = ".partial-" + std::to_string(pid);
    const auto fifo = d / ("out.off" + suffix);
    for (int k = 0; k < 6000 && !std::filesystem::exists(fifo); ++k) ::usleep(10000);
    ASSERT_TRUE(std::filesystem::exists(fifo));
    // A reader lets qmp open the FIFO; with a pipe of one page, the mesh does not fit in it.
    const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(fd, 0);
    ::fcntl(fd, F_SETPIPE_SZ, 4096);
    pollfd ready{fd, POLLIN, 0};
    ASSERT_EQ(::poll(&ready, 1, 60000), 1) << "qmp does not write its mesh";
    char first = 0;
    ASSERT_EQ(::read(fd, &first, 1), 1);
    EXPECT_EQ(first, 'O');  // OFF: qmp is writing the mesh, its other outputs are written
    for (const char* other : {"r.json", "v.html", "l.obj"})
      EXPECT_TRUE(std::filesystem::exists(d / (other + suffix))) << other;
    ASSERT_EQ(::kill(pid, signal), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ::close(fd);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal) << "signal " << signal << ", status " << status;
    std::vector<std::string> left;
    for (const auto& entry : std::filesystem::directory_iterator(d)) left.push_back(entry.path().filename().string());
    EXPECT_EQ(left, std::vector<std::string>{"bracket.off"}) << "signal " << signal;
  }
}

// -o out.vtu: VTK XML that meshio (Debian's python3-meshio), ParaView's reader's peer, reads back
// with every point, every quad and the patch of every face.
TEST(Cli, MeshioReadsTheVtuWithThePatchOfEveryFace) {
  std::string python;
  for (const char* candidate : {"/usr/bin/python3", "python3"})
    if (python.empty() && std::system((std::string(candidate) + " -c 'import meshio' 2>/dev/null").c_str()) == 0)
      python = candidate;
  if (python.empty())
    GTEST_SKIP() << "python3-meshio is not installed (apt-get install python3-meshio): no VTU read back";
  const auto d = bracket_folder("vtu");
  const auto script = d / "read.py";
  std::ofstream(script) << "import meshio, sys\n"
                           "m = meshio.read(sys.argv[1])\n"
                           "print(len(m.points), len(m.cells))\n"
                           "for p in m.points: print(*(repr(float(x)) for x in p))\n"
                           "for block, patch in zip(m.cells, m.cell_data['patch']):\n"
                           "    for cell, k in zip(block.data, patch): print(block.type, *cell, k)\n";
  std::vector<std::filesystem::path> inputs{d / "bracket.off"};
  if (!shared_meshes().empty()) inputs.push_back(shared_meshes() / "paper" / "fandisk.off");
  for (const auto& input : inputs) {
    const auto vtu = d / "out.vtu", json = d / "r.json";
    ASSERT_EQ(
        run_qmp("partition " + input.string() + " --quiet -o " + vtu.string() + " --report " + json.string()).status,
        0);
    const std::vector<int> patch = report_face_patch(json);
    Mesh m;
    qmp::IO::read_quad_mesh(input.string(), m);
    const Cli_run read = run_command(python + " " + script.string() + " " + vtu.string(), d);
    ASSERT_EQ(read.status, 0) << read.err;
    std::istringstream in(read.out);
    std::size_t points = 0, blocks = 0;
    in >> points >> blocks;
    ASSERT_EQ(points, num_vertices(m)) << input;
    EXPECT_EQ(blocks, 1u) << "one block of quads";
    for (Mesh::Vertex_index v : vertices(m)) {
      double x = 0, y = 0, z = 0;
      in >> x >> y >> z;
      EXPECT_EQ(Point(x, y, z), m.point(v)) << "vertex " << v << " exactly";
    }
    for (Mesh::Face_index f : faces(m)) {
      std::string type;
      int k = -1;
      std::vector<std::size_t> corners(4), expected;
      in >> type >> corners[0] >> corners[1] >> corners[2] >> corners[3] >> k;
      ASSERT_TRUE(in) << "face " << f;
      EXPECT_EQ(type, "quad");
      for (Mesh::Vertex_index v : vertices_around_face(m.halfedge(f), m)) expected.push_back(v);
      EXPECT_EQ(corners, expected) << "face " << f;
      EXPECT_EQ(k, patch[f]) << "face " << f;
    }
    std::string rest;
    EXPECT_FALSE(in >> rest) << "more cells than faces: " << rest;
  }
}

// No sharp edge at all: the report and the summary say there is nothing to cover, not "1 of 0".
TEST(Cli, NothingToCoverIsSaid) {
  const auto d = bracket_folder("no_feature");
  const std::string off = (d / "bracket.off").string();
  const auto json = d / "r.json";
  const Cli_run r = run_qmp("partition " + off + " --rho 180deg --stages --report " + json.string() + " --html " +
                            (d / "v.html").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(report["feature_coverage"]["feature_edges"], 0);
  EXPECT_TRUE(report["feature_coverage"]["weight"].is_null()) << report["feature_coverage"].dump();
  for (const auto& st : report["stages"]) EXPECT_TRUE(st["feature_coverage"].is_null()) << st["name"];
  EXPECT_NE(r.out.find("no feature edge to cover (none sharper than rho = 3.14159)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("feature coverage 1"), std::string::npos) << r.out;
  // with feature edges, the share
  ASSERT_EQ(run_qmp("partition " + off + " --quiet --report " + json.string()).status, 0);
  const double weight = nlohmann::json::parse(slurp(json))["feature_coverage"]["weight"];
  EXPECT_GT(weight, 0);
  EXPECT_LE(weight, 1);
}

// A sheet of 24 x 24 quads folded by 60 degrees along a crease: along a grid line (aligned) or
// across the quads at `degrees` to the grid lines (the crease then follows the quads as a
// staircase, as on a remesh not aligned with the sharp edges). The report gives the share of the
// feature weight on no straight chain and those edges; the tool warns when it is most of it.
TEST(Cli, SharpEdgesAcrossTheQuadsAreReported) {
  const auto d = scratch_dir() / "zigzag";
  std::filesystem::create_directories(d);
  auto folded = [&](double degrees) {
    Mesh m;
    make_planar_cells(m, {{0, 0}}, 24);
    const double c = std::cos(degrees * CGAL_PI / 180), s = std::sin(degrees * CGAL_PI / 180);
    for (Mesh::Vertex_index v : vertices(m)) {
      const Point p = m.point(v);
      m.point(v) = Point(p.x(), p.y(), std::sqrt(3.0) * std::max(0.0, c * (p.x() - 0.5) + s * (p.y() - 0.5)));
    }
    const auto file = d / ("fold_" + std::to_string(static_cast<int>(degrees)) + ".off");
    std::ofstream out(file);
    CGAL::IO::write_OFF(out, m, CGAL::parameters::stream_precision(17));
    return std::make_pair(file, m);
  };
  for (double degrees : {0.0, 35.0, 45.0}) {
    const auto [file, mesh] = folded(degrees);
    const auto json = d / "r.json";
    const Cli_run r = run_qmp("partition " + file.string() + " --quiet --report " + json.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json report = nlohmann::json::parse(slurp(json));
    const nlohmann::json& coverage = report["feature_coverage"];
    const nlohmann::json& off = coverage["off_straight_chains"];
    ASSERT_GT(coverage["feature_edges"].get<int>(), 0) << degrees;
    EXPECT_EQ(off["min_edges"], 3);
    // the figure is the library's, and the edges are feature edges
    const qmp::Motorcycle_graph<Mesh> mg(mesh);
    EXPECT_DOUBLE_EQ(off["weight"].get<double>(), 1 - qmp::straight_chain_coverage(mg, qmp::defaults::rho, 3));
    std::set<std::pair<int, int>> feature;
    for (const auto& e : coverage["edges"]) feature.emplace(std::minmax(e[0].get<int>(), e[1].get<int>()));
    for (const auto& e : off["edges"]) EXPECT_TRUE(feature.count(std::minmax(e[0].get<int>(), e[1].get<int>())));
    if (degrees == 0) {  // one straight crease from border to border: a feature curve, no warning
      EXPECT_EQ(off["weight"].get<double>(), 0);
      EXPECT_TRUE(off["edges"].empty());
      EXPECT_EQ(report["feature_curves"].size(), 1u);
      EXPECT_EQ(r.err, "");
    } else {  // a staircase of single steps: nothing a path can follow, and the tool says so
      EXPECT_GT(off["weight"].get<double>(), 0.9) << degrees;
      EXPECT_EQ(off["edges"].size(), coverage["feature_edges"].get<std::size_t>()) << degrees;
      EXPECT_TRUE(report["feature_curves"].empty()) << degrees;
      EXPECT_EQ(r.err.rfind("qmp: warning: " + file.string() + ": ", 0), 0u) << r.err;
      EXPECT_NE(r.err.find("feature edges) lies on no straight chain of 3 or more feature edges"), std::string::npos)
          << r.err;
      EXPECT_NE(r.err.find("Remesh with the quads aligned to the sharp edges"), std::string::npos) << r.err;
      // qmp fit says it too (when built with the fitting module)
      const Cli_run fit = run_qmp("fit " + file.string() + " --quiet --report " + (d / "fit.json").string());
      if (fit.err.find("unknown command") == std::string::npos) EXPECT_EQ(fit.err, r.err);
    }
  }
}

// qmp fit --surface uniform prints its STEP and IGES lines as the watertight model does.
TEST(Cli, UniformSurfacesPrintTheirCadSummary) {
  const auto d = bracket_folder("uniform");
  const std::string off = (d / "bracket.off").string();
  const std::string step = (d / "b.step").string(), iges = (d / "b.igs").string();
  const auto json = d / "fit.json";
  const Cli_run r =
      run_qmp("fit " + off + " --surface uniform --step " + step + " --iges " + iges + " --report " + json.string());
  if (r.err.find("unknown command") != std::string::npos || r.err.find("OpenCASCADE") != std::string::npos)
    GTEST_SKIP() << "built without the B-spline module or OpenCASCADE";
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t patches = nlohmann::json::parse(slurp(json))["partition"]["patches"];
  for (const std::string& file : {step, iges})
    EXPECT_NE(r.out.find("\n" + file + ": " + std::to_string(patches) + " faces, one per patch"), std::string::npos)
        << r.out;
}
