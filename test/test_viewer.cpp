// The HTML viewer (`qmp partition --html`, `qmp view`): the page is opened in headless Chromium,
// which renders it with SwiftShader; the page computes pixel statistics of its first frame (share
// of non-background pixels, which patch colours are on the screen) and writes them with any error
// into #qmp-status, which the test reads from `--dump-dom`. Skipped only where Chromium cannot start.
#include "test_support.h"
#include "viewer_support.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <unistd.h>

namespace {

using qmp_test::slurp;
using namespace qmp_test::viewer;

using Json = nlohmann::json;

std::filesystem::path scratch() {
  const auto d = std::filesystem::temp_directory_path() / ("qmp_viewer_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

int run(const std::string& command) {
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

int run_qmp(const std::string& arguments) {
  const auto d = scratch();
  return run(std::string(QMP_CLI) + " " + arguments + " >" + (d / "qmp.out").string() + " 2>" +
             (d / "qmp.err").string());
}

}  // namespace

// One run of fc with --html: the page opens offline and shows the patches.
TEST(Viewer, PartitionPageRendersThePatches) {
  const auto d = scratch();
  const auto off = d / "bracket.off", page = d / "bracket.html", report = d / "bracket.json";
  ASSERT_EQ(run_qmp("example bracket -o " + off.string()), 0);
  ASSERT_EQ(
      run_qmp("partition " + off.string() + " --method fc --report " + report.string() + " --html " + page.string()), 0)
      << slurp(d / "qmp.err");
  const std::string html = slurp(page);
  ASSERT_FALSE(html.empty());
  // self-contained: no script, style or image is fetched
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_NE(html.find("OrbitControls"), std::string::npos);
  const Json fc = Json::parse(slurp(report));

  const Page_run r = open_page(page, "selftest");
  SKIP_WITHOUT_CHROMIUM(r);
  expect_rendered(r, "removal", fc["patches"].get<std::size_t>(), fc["t_junctions"].get<long>());
  EXPECT_EQ(r.status.value("extraordinary", -1L), fc["mesh"]["extraordinary_vertices"].get<long>());
  // Without --stages the stage fc (before removal) holds no paths: its numbers are listed, not
  // selectable, and the page says what would show it.
  EXPECT_NE(r.dom.find("<tr class=\"nogeometry\""), std::string::npos);
  EXPECT_NE(r.dom.find("run with --stages to show every stage"), std::string::npos);
  // one line per edge: the feature curves of the bracket all lie on paths, which draw them
  EXPECT_EQ(r.status.value("edges_drawn_twice", -1), 0) << r.status.dump();
  EXPECT_GT(r.status["edges_left_to_higher_layers"].value("features", 0), 0) << r.status.dump();
  // no patch colour near the path costs' yellow to red
  EXPECT_EQ(r.status.value("patch_colours_near_costs", -1), 0) << r.status.dump();
}

// The default view frames the model and looks at it three-quarter: on the bracket and on the
// paper's meshes (when ../shared is there), at 1400 x 900, the model covers at least half the
// canvas, the view is 30 to 75 degrees from each of the model's principal axes (never along one
// nor across it: no face-on or edge-on view); hovering 2 pixels beside the 20 longest paths in sight picks at least 18
// of them.
TEST(Viewer, FramesTheModelAndPicksItsPaths) {
  const auto d = scratch();
  const auto off = d / "bracket.off";
  ASSERT_EQ(run_qmp("example bracket -o " + off.string()), 0);
  std::vector<std::filesystem::path> meshes{off};
  const auto shared = qmp_test::shared_meshes();
  if (!shared.empty())
    for (const char* m : {"paper/rockerarm.obj", "paper/fandisk.off", "paper/drillhole.off", "paper/botijo.obj"})
      meshes.push_back(shared / m);
  for (const auto& mesh : meshes) {
    SCOPED_TRACE(mesh.string());
    const auto page = d / (mesh.stem().string() + "-framed.html");
    ASSERT_EQ(run_qmp("partition " + mesh.string() + " --html " + page.string()), 0) << slurp(d / "qmp.err");
    const Page_run r = open_page(page, "selftest", "1400,900");
    SKIP_WITHOUT_CHROMIUM(r);
    ASSERT_TRUE(r.status.is_object()) << r.log;
    EXPECT_EQ(r.status.value("status", ""), "ok") << r.status.dump();
    EXPECT_GE(r.status.value("foreground", 0.0), 0.5) << r.status.dump();
    ASSERT_TRUE(r.status["view_axis_angles"].is_array()) << r.status.dump();
    for (const Json& angle : r.status["view_axis_angles"]) {
      EXPECT_GE(angle.get<double>(), 30) << r.status.dump();
      EXPECT_LE(angle.get<double>(), 75) << r.status.dump();
    }
    EXPECT_EQ(r.status.value("pick_tested", 0), 20) << r.status.dump();
    EXPECT_GE(r.status.value("pick_hits", 0), 18) << r.status.dump();
    EXPECT_EQ(r.status.value("edges_drawn_twice", -1), 0) << r.status.dump();
  }
}

// A report with the paths of every stage (--stages): the stage switch shows each of them, with its
// own patches.
TEST(Viewer, SwitchesBetweenStages) {
  const auto d = scratch();
  const auto off = d / "bracket.off";
  ASSERT_EQ(run_qmp("example bracket -o " + off.string()), 0);
  // the tool's own report with every stage's paths and patches
  const auto report = d / "stages.json", page = d / "stages.html";
  ASSERT_EQ(run_qmp("partition " + off.string() + " --stages --report " + report.string()), 0) << slurp(d / "qmp.err");
  std::map<std::string, Json> runs;
  const Json staged = Json::parse(slurp(report));
  for (const Json& stage : staged["stages"]) runs[stage["name"].get<std::string>()] = stage;
  ASSERT_EQ(runs.size(), 5u);
  ASSERT_EQ(run_qmp("view " + off.string() + " " + report.string() + " -o " + page.string()), 0)
      << slurp(d / "qmp.err");

  const Page_run mcg = open_page(page, "selftest&stage=mcg");
  SKIP_WITHOUT_CHROMIUM(mcg);
  expect_rendered(mcg, "mcg", runs["mcg"]["patches"].get<std::size_t>(), runs["mcg"]["t_junctions"].get<long>());
  EXPECT_EQ(mcg.dom.find("<tr class=\"nogeometry\""), std::string::npos);  // every stage has its geometry
  // sc, without patch colours (nor lines, whose antialiased edges on grey look like pastel
  // colours): the check of the colours must fail on the grey surface
  const Page_run grey = open_page(page, "selftest&stage=sc&layers=surface");
  ASSERT_TRUE(grey.status.is_object());
  EXPECT_EQ(grey.status.value("stage", ""), "sc");
  EXPECT_EQ(grey.status.value("patches", 0u), runs["sc"]["patches"].get<std::size_t>());
  EXPECT_EQ(grey.status.value("patch_colours_seen", -1), 0) << grey.status.dump();
}

// The feature edges (theta > rho) that no path of the stage shown holds: as many as the report's
// feature edges off that stage's paths, and drawn (in their colour) only when their layer is on.
TEST(Viewer, ShowsTheFeatureEdgesOffThePaths) {
  const auto d = scratch();
  const auto off = d / "bracket.off", report = d / "stages.json", page = d / "stages.html";
  ASSERT_EQ(run_qmp("example bracket -o " + off.string()), 0);
  ASSERT_EQ(run_qmp("partition " + off.string() + " --stages --report " + report.string()), 0) << slurp(d / "qmp.err");
  ASSERT_EQ(run_qmp("view " + off.string() + " " + report.string() + " -o " + page.string()), 0)
      << slurp(d / "qmp.err");
  const Json j = Json::parse(slurp(report));
  std::set<std::pair<int, int>> feature;
  for (const Json& e : j["feature_coverage"]["edges"]) {
    const int a = e[0], b = e[1];
    feature.emplace(std::min(a, b), std::max(a, b));
  }
  auto off_paths = [&feature](const Json& paths) {
    std::set<std::pair<int, int>> rest = feature;
    for (const Json& p : paths)
      for (std::size_t k = 1; k < p["vertices"].size(); ++k) {
        const int a = p["vertices"][k - 1], b = p["vertices"][k];
        rest.erase({std::min(a, b), std::max(a, b)});
      }
    return static_cast<long>(rest.size());
  };
  long mcg_off = -1;
  for (const Json& s : j["stages"])
    if (s["name"] == "mcg") mcg_off = off_paths(s["paths"]);
  ASSERT_GT(mcg_off, 0);  // the motorcycle graph misses features of the bracket
  EXPECT_EQ(off_paths(j["paths"]),
            j["feature_coverage"]["feature_edges"].get<long>() - j["feature_coverage"]["covered_edges"].get<long>());

  const Page_run shown = open_page(page, "selftest&stage=mcg&layers=surface,uncovered");
  SKIP_WITHOUT_CHROMIUM(shown);
  ASSERT_TRUE(shown.status.is_object());
  EXPECT_EQ(shown.status.value("status", ""), "ok") << shown.status.dump();
  EXPECT_EQ(shown.status.value("feature_edges", -1L), static_cast<long>(feature.size()));
  EXPECT_EQ(shown.status.value("uncovered_edges", -1L), mcg_off);
  EXPECT_GT(shown.status.value("uncovered_pixels", 0L), 0) << shown.status.dump();
  const Page_run hidden = open_page(page, "selftest&stage=mcg&layers=surface");
  ASSERT_TRUE(hidden.status.is_object());
  EXPECT_EQ(hidden.status.value("uncovered_pixels", -1L), 0) << hidden.status.dump();

  // a feature edge that is not an edge of the mesh (a vertex paired with itself)
  Json bad = j;
  bad["feature_coverage"]["edges"][0] = Json::array({0, 0});
  std::ofstream(d / "bad.json") << bad.dump();
  EXPECT_EQ(run_qmp("view " + off.string() + " " + (d / "bad.json").string() + " -o " + (d / "bad.html").string()), 1);
  EXPECT_NE(slurp(d / "qmp.err").find("feature edge 0: 0-0 is not an edge of the mesh"), std::string::npos)
      << slurp(d / "qmp.err");
  EXPECT_FALSE(std::filesystem::exists(d / "bad.html"));
}

// The layer "feature edges on no straight chain": on a sheet of 24 x 24 quads folded by 60 degrees
// along its diagonal, the crease is a staircase across the quads, every feature edge is on the
// layer, shown by default, and the page warns as the tool does; folded along a grid line, the sheet
// has no such edge and the page no such layer.
TEST(Viewer, ShowsTheFeatureEdgesOnNoStraightChain) {
  const auto d = scratch();
  for (const bool diagonal : {true, false}) {
    const std::string name = diagonal ? "diagonal_fold" : "aligned_fold";
    const auto off = d / (name + ".off"), report = d / (name + ".json"), page = d / (name + ".html");
    {
      const int n = 24;
      std::ofstream out(off);
      out << "OFF\n" << (n + 1) * (n + 1) << " " << n * n << " 0\n";
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          const double x = double(i) / n, y = double(j) / n, across = diagonal ? (x + y - 1) / std::sqrt(2.0) : x - 0.5;
          out << x << " " << y << " " << std::sqrt(3.0) * std::max(0.0, across) << "\n";
        }
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int a = j * (n + 1) + i;
          out << "4 " << a << " " << a + 1 << " " << a + n + 2 << " " << a + n + 1 << "\n";
        }
    }
    ASSERT_EQ(run_qmp("partition " + off.string() + " --report " + report.string() + " --html " + page.string()), 0)
        << slurp(d / "qmp.err");
    const Json j = Json::parse(slurp(report));
    const long listed = static_cast<long>(j["feature_coverage"]["off_straight_chains"]["edges"].size());
    const Page_run shown = open_page(page, "selftest");
    SKIP_WITHOUT_CHROMIUM(shown);
    ASSERT_TRUE(shown.status.is_object());
    EXPECT_EQ(shown.status.value("status", ""), "ok") << shown.status.dump();
    EXPECT_EQ(shown.status.value("off_chain_edges", -1L), listed);
    EXPECT_EQ(shown.status.value("zigzag_warning", !diagonal), diagonal) << shown.status.dump();
    EXPECT_EQ(shown.dom.find("data-layer=\"offchains\"") != std::string::npos, diagonal);
    if (diagonal) {
      EXPECT_EQ(listed, j["feature_coverage"]["feature_edges"].get<long>());
      EXPECT_EQ(shown.status.value("off_chain_edges_drawn", -1L), listed) << shown.status.dump();  // no path here
      const Page_run hidden = open_page(page, "selftest&layers=surface,uncovered");
      ASSERT_TRUE(hidden.status.is_object());
      EXPECT_EQ(hidden.status.value("off_chain_edges_drawn", -1L), 0) << hidden.status.dump();
      EXPECT_EQ(hidden.status.value("uncovered_edges", -1L), listed) << hidden.status.dump();
    } else {
      EXPECT_EQ(listed, 0);
    }
  }
  // an edge on the layer that is not an edge of the mesh
  Json bad = Json::parse(slurp(d / "diagonal_fold.json"));
  bad["feature_coverage"]["off_straight_chains"]["edges"][0] = Json::array({0, 0});
  std::ofstream(d / "bad_fold.json") << bad.dump();
  EXPECT_EQ(run_qmp("view " + (d / "diagonal_fold.off").string() + " " + (d / "bad_fold.json").string() + " -o " +
                    (d / "bad_fold.html").string()),
            1);
  EXPECT_NE(slurp(d / "qmp.err").find("feature edge off the chains 0: 0-0 is not an edge of the mesh"),
            std::string::npos)
      << slurp(d / "qmp.err");
  EXPECT_FALSE(std::filesystem::exists(d / "bad_fold.html"));
}

// A report that does not belong to the mesh: a clear message, exit status 1, no page.
TEST(Viewer, RefusesAReportOfAnotherMesh) {
  const auto d = scratch();
  const auto bracket = d / "bracket.off", torus = d / "torus.off", report = d / "torus.json", page = d / "wrong.html";
  ASSERT_EQ(run_qmp("example bracket -o " + bracket.string()), 0);
  ASSERT_EQ(run_qmp("example torus -o " + torus.string()), 0);
  ASSERT_EQ(run_qmp("partition " + torus.string() + " --report " + report.string()), 0);
  EXPECT_EQ(run_qmp("view " + bracket.string() + " " + report.string() + " -o " + page.string()), 1);
  EXPECT_NE(slurp(d / "qmp.err").find("faces"), std::string::npos) << slurp(d / "qmp.err");
  EXPECT_FALSE(std::filesystem::exists(page));

  // a path through a vertex the mesh does not have
  Json j = Json::parse(slurp(report));
  j["mesh"].erase("faces");
  j["paths"][0]["vertices"].push_back(1000000);
  std::ofstream(d / "bad.json") << j.dump();
  EXPECT_EQ(run_qmp("view " + torus.string() + " " + (d / "bad.json").string() + " -o " + page.string()), 1);
  EXPECT_NE(slurp(d / "qmp.err").find("1000000"), std::string::npos) << slurp(d / "qmp.err");
  EXPECT_FALSE(std::filesystem::exists(page));

  EXPECT_EQ(run_qmp("view " + torus.string() + " " + (d / "missing.json").string() + " -o " + page.string()), 1);
  EXPECT_EQ(run_qmp("view " + torus.string() + " -o " + page.string()), 2);
}

// `qmp fit --html` (when the tool has the fitting module): the surfaces coloured by deviation.
TEST(Viewer, FitPageShowsTheDeviation) {
  const auto d = scratch();
  if (run_qmp("--help") != 0 || slurp(d / "qmp.out").find("qmp fit") == std::string::npos)
    GTEST_SKIP() << "this qmp has no fit command (built without the B-spline module)";
  const auto off = d / "bracket.off", page = d / "fit.html";
  ASSERT_EQ(run_qmp("example bracket -o " + off.string()), 0);
  ASSERT_EQ(run_qmp("fit " + off.string() + " --method pf --samples-per-quad 2 --html " + page.string()), 0)
      << slurp(d / "qmp.err");
  const Page_run r = open_page(page, "selftest");
  SKIP_WITHOUT_CHROMIUM(r);
  ASSERT_TRUE(r.status.is_object()) << r.log;
  EXPECT_EQ(r.status.value("status", ""), "ok") << r.status.dump();
  EXPECT_GT(r.status.value("foreground", 0.0), 0.05) << r.status.dump();
  EXPECT_NE(r.dom.find("<h2>Deviation</h2>"), std::string::npos);  // the legend
  EXPECT_NE(r.dom.find("% of diag.</span>"), std::string::npos);
  EXPECT_EQ(r.status.value("fit_colour", ""), "deviation");
  EXPECT_LT(r.status.value("zebra_dark", 1.0), 0.01) << r.status.dump();

  // reflection lines: black and white stripes over the (curved) surfaces of the torus
  const auto torus = d / "torus.off", torus_page = d / "torus.html";
  ASSERT_EQ(run_qmp("example torus -o " + torus.string()), 0);
  ASSERT_EQ(run_qmp("fit " + torus.string() + " --samples-per-quad 2 --html " + torus_page.string()), 0)
      << slurp(d / "qmp.err");
  const Page_run zebra = open_page(torus_page, "selftest&zebra=12");
  ASSERT_TRUE(zebra.status.is_object()) << zebra.log;
  EXPECT_EQ(zebra.status.value("status", ""), "ok") << zebra.status.dump();
  EXPECT_EQ(zebra.status.value("fit_colour", ""), "zebra");
  EXPECT_GT(zebra.status.value("zebra_dark", 0.0), 0.1) << zebra.status.dump();
  EXPECT_GT(zebra.status.value("zebra_light", 0.0), 0.1) << zebra.status.dump();

  // a lattice thinned for the page says which samples it shows, in English
  const auto dense = d / "dense.html";
  ASSERT_EQ(run_qmp("fit " + off.string() + " --method pf --samples-per-quad 16 --html " + dense.string()), 0)
      << slurp(d / "qmp.err");
  const Page_run thinned = open_page(dense, "selftest");
  ASSERT_TRUE(thinned.status.is_object()) << thinned.log;
  EXPECT_NE(thinned.dom.find("every 2nd sample along u and v shown"), std::string::npos);
  EXPECT_LE(thinned.status.value("fit_points", 1L << 30), 130000) << thinned.status.dump();
}
