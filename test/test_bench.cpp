// The benchmark: the tool, the benchmark and the library give the same partition; shards of a
// suite merge into the table of one run; the viewer's pages of a suite and the fitting's gaps.
#include "test_support.h"
#include "viewer_support.h"

#include <qmp/Motorcycle_graph.h>
#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

using namespace qmp_test;

namespace {

std::filesystem::path bench_dir() { return scratch_dir("bench"); }

Command_run run_bench(const std::string& arguments) {
  return run_command(std::string(QMP_BENCH) + " " + arguments + " --quiet", bench_dir());
}

qmp::Method method_of(const std::string& name) {
  return name == "mcg"  ? qmp::Method::mcg
         : name == "sc" ? qmp::Method::sc
         : name == "pf" ? qmp::Method::pf
                        : qmp::Method::fc;
}

}  // namespace

TEST(Bench, GivesTheLibrarysPartition) {
  const Command_run r = run_bench("builtin:bracket --format json --no-fit");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["meshes"].size(), 1u);
  const nlohmann::json& m = doc["meshes"][0];
  ASSERT_FALSE(m.contains("error")) << m["error"];
  Mesh mesh;
  ASSERT_TRUE(qmp::make_example("bracket", mesh));
  EXPECT_EQ(m["faces"], num_faces(mesh));
  for (const char* name : {"mcg", "sc", "pf", "fc"}) {
    SCOPED_TRACE(name);
    const auto np = qmp::parameters::method(method_of(name)).remove_flat_paths(true);
    std::vector<std::size_t> patch(num_faces(mesh));
    const qmp::Partition_statistics s = qmp::partition_quad_mesh(
        mesh, boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, mesh)), np);
    qmp::Motorcycle_graph<Mesh> mg(mesh);
    qmp::run_partition_stages(mg, np);
    const nlohmann::json& res = m["methods"][name];
    EXPECT_EQ(res["patches"], s.patches);
    EXPECT_EQ(res["t_junctions"], s.t_junctions);
    EXPECT_EQ(res["plus_junctions"], s.plus_junctions);
    EXPECT_DOUBLE_EQ(res["cost"].get<double>(), mg.cost());
    EXPECT_TRUE(res["valid"].get<bool>());
  }
  // the paper's columns of fc: N_t3/N_s3 are the result of fc with removal
  EXPECT_EQ(m["paper"]["N_t3"], m["methods"]["fc"]["t_junctions"]);
  EXPECT_EQ(m["paper"]["N_s3"], m["methods"]["fc"]["patches"]);
  EXPECT_FALSE(m["paper"]["N_t2"].is_null());
}

TEST(Bench, ShardsMergeIntoTheTableOfOneRun) {
  const auto d = bench_dir();
  const std::string common = "builtin --methods mcg,sc --no-fit --format json";
  ASSERT_EQ(run_bench(common + " -o " + (d / "all.json").string()).status, 0);
  ASSERT_EQ(run_bench(common + " --shard 0/2 -o " + (d / "s0.json").string()).status, 0);
  ASSERT_EQ(run_bench(common + " --shard 1/2 --jobs 2 -o " + (d / "s1.json").string()).status, 0);
  const Command_run merged =
      run_bench("--from-json " + (d / "s1.json").string() + " " + (d / "s0.json").string() + " --format json");
  ASSERT_EQ(merged.status, 0) << merged.err;
  const nlohmann::json one = nlohmann::json::parse(slurp(d / "all.json")), both = nlohmann::json::parse(merged.out);
  ASSERT_EQ(one["meshes"].size(), 3u);
  ASSERT_EQ(both["meshes"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const nlohmann::json &a = one["meshes"][i], &b = both["meshes"][i];
    EXPECT_EQ(a["mesh"], b["mesh"]);
    for (const char* method : {"mcg", "sc"})
      for (const char* field : {"patches", "t_junctions", "plus_junctions", "cut_paths", "cost", "feature_coverage"})
        EXPECT_EQ(a["methods"][method][field], b["methods"][method][field])
            << a["mesh"] << " " << method << " " << field;
  }
  // the CSV of the merge has the rows of one run, in its order
  const Command_run csv_one = run_bench("--from-json " + (d / "all.json").string() + " --format csv");
  const Command_run csv_merged =
      run_bench("--from-json " + (d / "s0.json").string() + " " + (d / "s1.json").string() + " --format csv");
  ASSERT_EQ(csv_one.status, 0);
  ASSERT_EQ(csv_merged.status, 0);
  auto first_column = [](const std::string& csv) {
    std::vector<std::string> c;
    std::istringstream in(csv);
    for (std::string line; std::getline(in, line);) c.push_back(line.substr(0, line.find(',')));
    return c;
  };
  EXPECT_EQ(first_column(csv_one.out), first_column(csv_merged.out));
}

TEST(Bench, MergeRefusesAMeshTwice) {
  const auto d = bench_dir();
  ASSERT_EQ(run_bench("builtin:bracket --methods mcg --no-fit --format json -o " + (d / "b.json").string()).status, 0);
  const Command_run r = run_bench("--from-json " + (d / "b.json").string() + " " + (d / "b.json").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("builtin:bracket"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("another file"), std::string::npos) << r.err;
}

TEST(Bench, FromJsonOfSomethingElseFailsClearly) {
  const auto d = bench_dir();
  std::ofstream(d / "other.json") << "{\"meshes_missing\": 1}";
  const Command_run r = run_bench("--from-json " + (d / "other.json").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not a qmp_bench --format json output"), std::string::npos) << r.err;
}

// --html-dir: a viewer page per mesh with every method as a stage, an index that links them (also
// rewritten from the JSON outputs, as after shards); and the fitting's gaps and normal jumps.
TEST(Bench, WritesAViewerPagePerMeshAndAnIndex) {
  namespace fs = std::filesystem;
  const fs::path d = bench_dir() / "pages";
  fs::remove_all(d);
  const Command_run r = run_bench("builtin:bracket builtin:cylinder --methods mcg,fc --format json --html-dir " +
                                  d.string() + " -o " + (bench_dir() / "pages.json").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(slurp(bench_dir() / "pages.json"));
  ASSERT_EQ(doc["meshes"].size(), 2u);
  std::string index = slurp(d / "index.html");
  for (const nlohmann::json& m : doc["meshes"]) {
    ASSERT_TRUE(m.contains("html")) << m.dump().substr(0, 400);
    const std::string page = m["html"].get<std::string>();
    EXPECT_NE(index.find("href=\"" + page + "\""), std::string::npos) << page;
    const std::string html = slurp(d / page);
    EXPECT_NE(html.find("OrbitControls"), std::string::npos) << page;
    EXPECT_EQ(html.find("<script src"), std::string::npos) << page;
    // the feature edges, for the layer of those off each method's paths (the bracket has some)
    if (m["mesh"].get<std::string>().find("bracket") != std::string::npos)
      EXPECT_NE(html.find("\"feature_edges\":320"), std::string::npos) << page;
  }
  fs::remove(d / "index.html");
  ASSERT_EQ(run_bench("--from-json " + (bench_dir() / "pages.json").string() + " --html-dir " + d.string()).status, 0);
  EXPECT_EQ(slurp(d / "index.html"), index);

  // the fitting: the watertight surfaces meet (gaps of rounding only), the uniform ones each fitted alone need not
  const nlohmann::json& fc = doc["meshes"][0]["methods"]["fc"];
  ASSERT_TRUE(fc["deviation"].contains("watertight")) << fc["deviation"].dump();
  const nlohmann::json& w = fc["deviation"]["watertight"];
  ASSERT_FALSE(w.contains("error")) << w.dump();
  EXPECT_LT(w["continuity"]["max_gap_relative"].get<double>(), 1e-9);
  EXPECT_GE(fc["deviation"]["continuity"]["max_gap_relative"].get<double>(),
            w["continuity"]["max_gap_relative"].get<double>());
  EXPECT_LT(w["continuity"]["max_normal_jump_smooth_interior"].get<double>(), 1.0);
  EXPECT_GT(w["continuity"]["feature_chains"].get<int>(), 0);

  // the page of the bracket shows each method's own partition
  const fs::path page = d / doc["meshes"][0]["html"].get<std::string>();
  const qmp_test::viewer::Page_run mcg = qmp_test::viewer::open_page(page, "selftest&stage=mcg");
  SKIP_WITHOUT_CHROMIUM(mcg);
  const nlohmann::json& methods = doc["meshes"][0]["methods"];
  qmp_test::viewer::expect_rendered(mcg, "mcg", methods["mcg"]["patches"].get<std::size_t>(),
                                    methods["mcg"]["t_junctions"].get<long>());
  const qmp_test::viewer::Page_run fc_page = qmp_test::viewer::open_page(page, "selftest&stage=fc");
  qmp_test::viewer::expect_rendered(fc_page, "fc", methods["fc"]["patches"].get<std::size_t>(),
                                    methods["fc"]["t_junctions"].get<long>());
}
