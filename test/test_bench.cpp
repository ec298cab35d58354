// The benchmark: the tool, the benchmark and the library give the same partition; shards of a
// suite merge into the table of one run; the viewer's pages of a suite and the fitting's gaps;
// the sweep of the layouts by tolerance.
#include "test_support.h"
#include "viewer_support.h"

#include <qmp/Motorcycle_graph.h>
#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>

#if __has_include(<Eigen/Sparse>)
#include <qmp/bspline/tolerance_layout.h>
#endif

#include <boost/property_map/function_property_map.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <utility>
#include <vector>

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
    if (m["mesh"].get<std::string>().find("bracket") != std::string::npos) {
      EXPECT_NE(html.find("\"feature_edges\":320"), std::string::npos) << page;
    }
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

// --sweep tolerance: its values read as qmp's --tolerance, bad ones refused before any run.
TEST(Bench, SweepToleranceRefusesBadValues) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--sweep tolerance=2", "would be the whole part or more; write 2% "},
      {"--sweep tolerance=0.2%,abc", "needs a tolerance: a fraction of the bounding-box diagonal (0.002)"},
      {"--sweep tolerance=-1%", "needs a tolerance above 0, not '-1%'"},
      {"--sweep tolerance=100%", "below 100"},
      {"--sweep tolerance=", "needs at least one tolerance"},
      {"--sweep tolerance=0.1%,,1%", "an empty tolerance in '0.1%,,1%'"},
      {"--sweep tolerance=0.7%,0.007", "'0.007' is the tolerance '0.7%' again"},  // 0.7 / 100 != 0.007
      {"--sweep tolerance=1% --sweep tolerance=2%", "given twice"},
      {"--sweep tolerence=1%", "unknown sweep 'tolerence'"},
      {"--sweep fc=1", "--sweep fc takes no values"},
      {"--sweep tolerance --no-fit", "not with --no-fit"},
      {"--sweep fc --sweep tolerance --format csv", "--format csv holds the rows of one sweep"},
  };
  for (const auto& [arguments, message] : bad) {
    SCOPED_TRACE(arguments);
    const Command_run r = run_bench("builtin:cylinder --methods mcg " + arguments);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

// A small sweep on the torus (4 patches, its default layout's fit 0.25 % from the mesh): a row per
// tolerance, in every form, each within its T whenever the default is, and each the library's
// layout; then the CSV and the Markdown of the same results.
TEST(Bench, SweepToleranceGivesTheLayoutPerTolerance) {
  const auto d = bench_dir();
  const Command_run r =
      run_bench("builtin:torus --methods mcg --sweep tolerance=0.1%,0.005,0.2units --format json -o " +
                (d / "tolerance.json").string());
  if (r.status == 2 && r.err.find("built without the B-spline module") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(slurp(d / "tolerance.json"));
  ASSERT_EQ(doc["meshes"].size(), 1u);
  const nlohmann::json& m = doc["meshes"][0];
  EXPECT_FALSE(m.contains("sweep"));  // the grid of fc is --sweep or --sweep fc
  ASSERT_TRUE(m.contains("tolerance_sweep")) << m.dump().substr(0, 400);
  const nlohmann::json& def = m["tolerance_sweep"]["default"];
  ASSERT_FALSE(def.contains("error")) << def.dump();
  const double diagonal = def["bbox_diagonal"].get<double>();
  const double default_max = def["max_deviation"].get<double>();
  EXPECT_GT(default_max, 0.001 * diagonal);  // so that the first T is below it
  EXPECT_LT(default_max, 0.005 * diagonal);
  const nlohmann::json& rows = m["tolerance_sweep"]["rows"];
  ASSERT_EQ(rows.size(), 3u);
  const std::vector<std::string> labels = {"0.1%", "0.005", "0.2units"};
  const std::vector<double> bounds = {0.001 * diagonal, 0.005 * diagonal, 0.2};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const nlohmann::json& row = rows[i];
    SCOPED_TRACE(row.dump());
    ASSERT_FALSE(row.contains("error"));
    EXPECT_EQ(row["tolerance"], labels[i]);
    EXPECT_NEAR(row["tolerance_absolute"].get<double>(), bounds[i], 1e-12 * diagonal);
    EXPECT_NEAR(row["tolerance_relative"].get<double>() * diagonal, bounds[i], 1e-12 * diagonal);
    EXPECT_TRUE(row["valid"].get<bool>());
    EXPECT_EQ(row["patches_before"], def["patches"]);
    EXPECT_LE(row["patches"].get<std::size_t>(), def["patches"].get<std::size_t>());
    const double max = row["max_deviation"].get<double>();
    EXPECT_EQ(row["within_tolerance"].get<bool>(), max <= bounds[i]);
    if (default_max <= bounds[i]) {
      EXPECT_LE(max, bounds[i]);  // within T whenever the default is
    }
    for (const char* key : {"rounds", "removed", "max_deviation_relative", "ms", "cpu_ms"})
      EXPECT_TRUE(row[key].is_number()) << key;
  }
  EXPECT_FALSE(rows[0]["within_tolerance"].get<bool>());  // 0.1 % is below the default's own deviation
  EXPECT_TRUE(rows[1]["within_tolerance"].get<bool>());
#if __has_include(<Eigen/Sparse>)
  {  // the library's layout at 0.5 %
    Mesh mesh;
    ASSERT_TRUE(qmp::make_example("torus", mesh));
    std::vector<int> labels_of(num_faces(mesh));
    const auto face_patch = boost::make_function_property_map<Mesh::Face_index, int&>(
        [&labels_of](Mesh::Face_index f) -> int& { return labels_of[static_cast<std::size_t>(f)]; });
    const auto np = qmp::parameters::method(qmp::Method::fc).remove_flat_paths(true);
    const qmp::bspline::Tolerance_layout t =
        qmp::bspline::partition_to_tolerance(mesh, face_patch, qmp::bspline::parameters::tolerance(0.005, np));
    EXPECT_EQ(rows[1]["patches"], t.patches);
    EXPECT_EQ(rows[1]["rounds"], t.rounds);
    EXPECT_DOUBLE_EQ(rows[1]["max_deviation"].get<double>(), t.deviation.max);
  }
#endif
  // the CSV: the default's row, then one per tolerance
  const Command_run csv = run_bench("--from-json " + (d / "tolerance.json").string() + " --format csv");
  ASSERT_EQ(csv.status, 0) << csv.err;
  std::istringstream in(csv.out);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u) << csv.out;
  EXPECT_EQ(lines[0].rfind("mesh,row,tolerance,tolerance_relative,", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("\"builtin:torus\",\"default\",,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("\"builtin:torus\",\"tolerance\",\"0.1%\",0.001,", 0), 0u) << lines[2];
  // the Markdown: a column per tolerance, "below" where T is below the default's own deviation
  const Command_run md = run_bench("--from-json " + (d / "tolerance.json").string());
  ASSERT_EQ(md.status, 0) << md.err;
  EXPECT_NE(md.out.find("| mesh | default: patches (max deviation) | T = 0.1% | T = 0.005 | T = 0.2units |"),
            std::string::npos)
      << md.out;
  std::ostringstream torus;
  torus << "| builtin:torus | " << def["patches"].get<int>() << " (" << std::setprecision(3)
        << 100 * def["max_deviation_relative"].get<double>() << " %) | below | " << rows[1]["patches"].get<int>()
        << " |";
  EXPECT_NE(md.out.find(torus.str()), std::string::npos) << torus.str() << "\n" << md.out;
}

// --sweep without a key stays the grid of fc, and the argument after it a suite.
TEST(Bench, SweepAloneIsTheGridOfFc) {
  const Command_run r = run_bench("--methods mcg --no-fit --sweep builtin:cylinder --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["meshes"].size(), 1u);
  EXPECT_EQ(doc["meshes"][0]["mesh"], "builtin:cylinder");
  EXPECT_TRUE(doc["meshes"][0].contains("sweep"));
  EXPECT_FALSE(doc["meshes"][0].contains("tolerance_sweep"));
}
