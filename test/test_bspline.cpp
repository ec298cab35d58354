// Tests of the B-spline fitting module (include/qmp/bspline, doc/bspline.md): interpolation of the
// patch grids, thin strips, derivatives, the deviation measure, the `qmp fit` tool and, when built
// with OpenCASCADE, the STEP/IGES round trip.
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/bspline/Uniform_bicubic_surface.h>
#include <qmp/bspline/deviation.h>
#include <qmp/bspline/fit_patches.h>
#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>
#include <qmp/patch_grids.h>

#include <CGAL/Polygon_mesh_processing/bbox.h>

#include <boost/property_map/property_map.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#ifdef QMP_WITH_OCCT
#include <qmp/bspline/step_export.h>

#include <BRep_Tool.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <IGESControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#endif

#include <unistd.h>

using namespace qmp_test;
using qmp::bspline::Patch_surface;
using qmp::bspline::Point_3;
using qmp::bspline::Uniform_bicubic_surface;
namespace fs = std::filesystem;

namespace {

Point_3 to_eigen(const Point& p) { return Point_3(p.x(), p.y(), p.z()); }

double bbox_diagonal(const Mesh& m) {
  const CGAL::Bbox_3 b = CGAL::Polygon_mesh_processing::bbox(m);
  return std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                   CGAL::square(b.zmax() - b.zmin()));
}

struct Partitioned {
  Mesh mesh;
  std::vector<int> patch;  // by face index
  auto map() const { return boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, mesh)); }
};

void partition(Partitioned& p) {
  p.patch.assign(num_faces(p.mesh), -1);
  qmp::partition_quad_mesh(p.mesh, boost::make_iterator_property_map(p.patch.begin(), get(CGAL::face_index, p.mesh)));
}

// The largest |S(i, j) - P(i, j)| over all grid points of all patches, relative to the diagonal.
double interpolation_error(const Partitioned& p, const std::vector<Patch_surface>& surfaces) {
  const auto grids = qmp::extract_patch_grids(p.mesh, p.map());
  EXPECT_EQ(grids.size(), surfaces.size());
  double worst = 0;
  for (std::size_t k = 0; k < std::min(grids.size(), surfaces.size()); ++k) {
    const auto& g = grids[k];
    const Uniform_bicubic_surface& s = surfaces[k].surface;
    EXPECT_EQ(surfaces[k].patch, g.patch);
    EXPECT_EQ(s.spans_u(), g.cols);
    EXPECT_EQ(s.spans_v(), g.rows);
    EXPECT_EQ(s.control_points().size(), static_cast<std::size_t>(g.cols + 3) * (g.rows + 3));
    for (int j = 0; j <= g.rows; ++j)
      for (int i = 0; i <= g.cols; ++i)
        worst = std::max(worst, (s.point(i, j) - to_eigen(p.mesh.point(g.vertex(i, j)))).norm());
  }
  return worst / bbox_diagonal(p.mesh);
}

// A grid of (m+1) x (n+1) points on a wavy, non-planar sheet, jittered.
std::vector<Point_3> wavy_grid(int m, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  std::vector<Point_3> p;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= m; ++i)
      p.emplace_back(i + jitter(rng), j + jitter(rng), std::sin(0.7 * i) * std::cos(0.4 * j) + jitter(rng));
  return p;
}

// A planar m x n grid mesh, in the plane through `origin` spanned by `eu`, `ev`.
void make_plane_grid(Mesh& mesh, int m, int n, const Point_3& origin, const Point_3& eu, const Point_3& ev) {
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 4>> quads;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= m; ++i) {
      const Point_3 q = origin + i * eu + j * ev;
      points.emplace_back(q.x(), q.y(), q.z());
    }
  auto id = [&](int i, int j) { return static_cast<std::size_t>(j * (m + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, quads, mesh);
}

// The files of the CLI tests, in a directory of their own.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name) {
    dir = fs::temp_directory_path() / ("qmp_test_bspline_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string operator()(const std::string& file) const { return (dir / file).string(); }
  bool empty() const { return fs::is_empty(dir); }
};

int run(const std::string& command) {
  const int status = std::system((command + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json read_json(const std::string& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

}  // namespace

// ---- the surface and the two-stage blending ----------------------------------------------------

TEST(BsplineSurface, InterpolatesGridsOfEveryWidthIncludingStrips) {
  // 1 and 2 quads wide (motorcycle strips), in both directions, and larger grids.
  const int sizes[][2] = {{1, 1}, {1, 2}, {1, 9}, {9, 1}, {2, 2}, {2, 7}, {7, 2}, {5, 4}, {16, 11}};
  qmp::bspline::internal::Free_end_solver solver;  // shared, as fit_patches() does
  for (const auto& mn : sizes) {
    const int m = mn[0], n = mn[1];
    const std::vector<Point_3> p = wavy_grid(m, n, 17u * m + n);
    const Uniform_bicubic_surface s = qmp::bspline::interpolate_grid(m, n, p, solver);
    ASSERT_EQ(s.number_of_control_points_u(), m + 3);
    ASSERT_EQ(s.number_of_control_points_v(), n + 3);
    double worst = 0;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= m; ++i) worst = std::max(worst, (s.point(i, j) - p[j * (m + 1) + i]).norm());
    EXPECT_LT(worst, 1e-12 * std::max(m, n)) << m << " x " << n;
  }
}

TEST(BsplineSurface, ControlNetSatisfiesThePapersFreeEndRows) {
  const int m = 6, n = 3;
  const Uniform_bicubic_surface s = qmp::bspline::interpolate_grid(m, n, wavy_grid(m, n, 3));
  // First stage: C_0 = C_1 and C_{m+2} = C_{m+1} on every row; second stage: the same on every
  // column, so the net's two outermost rows and columns coincide.
  for (int b = 0; b <= n + 2; ++b) {
    EXPECT_LT((s.control_point(0, b) - s.control_point(1, b)).norm(), 1e-12);
    EXPECT_LT((s.control_point(m + 2, b) - s.control_point(m + 1, b)).norm(), 1e-12);
  }
  for (int a = 0; a <= m + 2; ++a) {
    EXPECT_LT((s.control_point(a, 0) - s.control_point(a, 1)).norm(), 1e-12);
    EXPECT_LT((s.control_point(a, n + 2) - s.control_point(a, n + 1)).norm(), 1e-12);
  }
  // Uniform, unclamped knots -3 .. m+3.
  const auto k = s.knots_u();
  ASSERT_EQ(k.size(), static_cast<std::size_t>(m + 7));
  EXPECT_EQ(k.front(), -3);
  EXPECT_EQ(k.back(), m + 3);
}

TEST(BsplineSurface, DerivativesMatchFiniteDifferences) {
  const int m = 5, n = 4;
  const Uniform_bicubic_surface s = qmp::bspline::interpolate_grid(m, n, wavy_grid(m, n, 11));
  const double h = 1e-4;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uu(0.05, m - 0.05), vv(0.05, n - 0.05);
  for (int trial = 0; trial < 50; ++trial) {
    const double u = uu(rng), v = vv(rng);
    const auto d = s.evaluate(u, v, 2);
    EXPECT_LT((d.point - s.point(u, v)).norm(), 1e-15);
    auto P = [&](double a, double b) { return s.point(a, b); };
    const Point_3 du = (P(u + h, v) - P(u - h, v)) / (2 * h), dv = (P(u, v + h) - P(u, v - h)) / (2 * h);
    const Point_3 duu = (P(u + h, v) - 2 * P(u, v) + P(u - h, v)) / (h * h);
    const Point_3 dvv = (P(u, v + h) - 2 * P(u, v) + P(u, v - h)) / (h * h);
    const Point_3 duv = (P(u + h, v + h) - P(u + h, v - h) - P(u - h, v + h) + P(u - h, v - h)) / (4 * h * h);
    EXPECT_LT((d.du - du).norm(), 1e-6 * (1 + d.du.norm()));
    EXPECT_LT((d.dv - dv).norm(), 1e-6 * (1 + d.dv.norm()));
    EXPECT_LT((d.duu - duu).norm(), 1e-4 * (1 + d.duu.norm()));
    EXPECT_LT((d.dvv - dvv).norm(), 1e-4 * (1 + d.dvv.norm()));
    EXPECT_LT((d.duv - duv).norm(), 1e-4 * (1 + d.duv.norm()));
  }
  // A cubic B-spline is C2 across its knots.
  for (int knot = 1; knot < m; ++knot) {
    const auto a = s.evaluate(knot - 1e-9, 1.3), b = s.evaluate(knot + 1e-9, 1.3);
    EXPECT_LT((a.duu - b.duu).norm(), 1e-6 * (1 + a.duu.norm()));
    EXPECT_LT((a.du - b.du).norm(), 1e-6 * (1 + a.du.norm()));
  }
}

TEST(BsplineSurface, RejectsBadSizes) {
  EXPECT_THROW(qmp::bspline::interpolate_grid(0, 3, std::vector<Point_3>(4)), std::invalid_argument);
  EXPECT_THROW(qmp::bspline::interpolate_grid(2, 2, std::vector<Point_3>(8)), std::invalid_argument);
  EXPECT_THROW(Uniform_bicubic_surface(2, 2, std::vector<Point_3>(24)), std::invalid_argument);
}

// ---- fitting the patches of real partitions ---------------------------------------------------

TEST(BsplineFit, BracketSurfacesInterpolateEveryPatchGrid) {
  Partitioned p;
  qmp::make_bracket(p.mesh);
  partition(p);
  const std::vector<Patch_surface> surfaces = qmp::bspline::fit_patches(p.mesh, p.map());
  ASSERT_FALSE(surfaces.empty());
  EXPECT_EQ(surfaces.size(), static_cast<std::size_t>(*std::max_element(p.patch.begin(), p.patch.end()) + 1));
  EXPECT_LT(interpolation_error(p, surfaces), 1e-9);
}

TEST(BsplineFit, SharedMeshesInterpolateEveryPatchGrid) {
  const fs::path root = shared_meshes();
  if (root.empty()) GTEST_SKIP() << "../shared/meshes is not there";
  int thin = 0;
  for (const char* name : {"paper/fandisk.off", "paper/drillhole.off", "cad/bolt.obj", "cad/part_qf.obj"}) {
    SCOPED_TRACE(name);
    Partitioned p;
    qmp::IO::read_quad_mesh((root / name).string(), p.mesh);
    partition(p);
    const std::vector<Patch_surface> surfaces = qmp::bspline::fit_patches(p.mesh, p.map());
    for (const Patch_surface& s : surfaces) thin += std::min(s.surface.spans_u(), s.surface.spans_v()) <= 2;
    EXPECT_LT(interpolation_error(p, surfaces), 1e-9);
  }
  EXPECT_GT(thin, 0) << "these partitions are expected to hold strips 1 or 2 quads wide";
}

TEST(BsplineFit, OneAndTwoQuadWideStripMeshes) {
  for (const auto& mn : {std::pair<int, int>{1, 6}, {2, 5}, {7, 1}, {1, 1}}) {
    Partitioned p;
    // A strip bent along a circular arc, so that the fit is not trivially planar.
    std::vector<Point> points;
    std::vector<std::array<std::size_t, 4>> quads;
    const int m = mn.first, n = mn.second;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= m; ++i)
        points.emplace_back(std::cos(0.3 * j) * (2 + 0.5 * i), std::sin(0.3 * j) * (2 + 0.5 * i), 0.1 * i * j);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < m; ++i)
        quads.push_back({static_cast<std::size_t>(j * (m + 1) + i), static_cast<std::size_t>(j * (m + 1) + i + 1),
                         static_cast<std::size_t>((j + 1) * (m + 1) + i + 1),
                         static_cast<std::size_t>((j + 1) * (m + 1) + i)});
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, quads, p.mesh);
    p.patch.assign(num_faces(p.mesh), 0);  // the whole strip is one patch
    const std::vector<Patch_surface> surfaces = qmp::bspline::fit_patches(p.mesh, p.map());
    ASSERT_EQ(surfaces.size(), 1u);
    const int a = surfaces[0].surface.spans_u(), b = surfaces[0].surface.spans_v();
    EXPECT_EQ(std::minmax(a, b), std::minmax(m, n));
    EXPECT_LT(interpolation_error(p, surfaces), 1e-9) << m << " x " << n;
  }
}

TEST(BsplineFit, NotAGridThrows) {
  Partitioned p;
  qmp::make_polycube(p.mesh, {{0, 0, 0}}, 2);
  p.patch.assign(num_faces(p.mesh), 0);  // a closed cube is not a grid disk
  EXPECT_THROW(qmp::bspline::fit_patches(p.mesh, p.map()), qmp::Partition_failure);
}

// ---- deviation -------------------------------------------------------------------------------

TEST(BsplineDeviation, FlatGridFitsWithoutDeviation) {
  Partitioned p;
  const Point_3 eu(0.3, 0.1, 0.2), ev(-0.1, 0.25, 0.05);
  make_plane_grid(p.mesh, 9, 5, Point_3(1, 2, 3), eu, ev);
  p.patch.assign(num_faces(p.mesh), 0);
  const auto surfaces = qmp::bspline::fit_patches(p.mesh, p.map());
  const auto d = qmp::bspline::measure_deviation(p.mesh, surfaces, qmp::bspline::parameters::samples_per_quad(6));
  EXPECT_EQ(d.samples, static_cast<std::size_t>(6 * 9 + 1) * (6 * 5 + 1));
  EXPECT_LT(d.max_relative, 1e-12);
  EXPECT_NEAR(d.bbox_diagonal, bbox_diagonal(p.mesh), 1e-12);
}

TEST(BsplineDeviation, MeasuresAKnownOffset) {
  // Surfaces fitted to the grid moved off the plane by delta: every sample is delta away.
  Mesh plane;
  const Point_3 eu(0.5, 0, 0), ev(0, 0.4, 0);
  make_plane_grid(plane, 6, 4, Point_3(0, 0, 0), eu, ev);
  const double delta = 0.0375;
  std::vector<Point_3> lifted;
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 6; ++i) lifted.push_back(i * eu + j * ev + Point_3(0, 0, delta));
  const std::vector<Patch_surface> surfaces{{7, qmp::bspline::interpolate_grid(6, 4, lifted)}};
  const auto d = qmp::bspline::measure_deviation(plane, surfaces, qmp::bspline::parameters::samples_per_quad(5));
  ASSERT_EQ(d.patches.size(), 1u);
  EXPECT_EQ(d.patches[0].patch, 7);
  EXPECT_NEAR(d.max, delta, 1e-12);
  EXPECT_NEAR(d.rms, delta, 1e-12);
  EXPECT_NEAR(d.max_relative, delta / bbox_diagonal(plane), 1e-12);
}

TEST(BsplineDeviation, CylinderDeviatesByAboutTheSagitta) {
  // A smooth surface through points of a circle leaves the polygon's chords by up to about the
  // sagitta r (1 - cos(pi / N)), and never by much more.
  Partitioned p;
  const int around = 32;
  qmp::make_cylinder(p.mesh, around, 12);
  partition(p);
  const auto surfaces = qmp::bspline::fit_patches(p.mesh, p.map());
  const auto d = qmp::bspline::measure_deviation(p.mesh, surfaces);
  const double sagitta = 1 - std::cos(3.141592653589793 / around);
  EXPECT_GT(d.max, 0.5 * sagitta);
  EXPECT_LT(d.max, 3 * sagitta);
  EXPECT_GT(d.rms, 0.1 * sagitta);
}

TEST(BsplineDeviation, BracketIsReportedPerPatch) {
  Partitioned p;
  qmp::make_bracket(p.mesh);
  partition(p);
  const auto surfaces = qmp::bspline::fit_patches(p.mesh, p.map());
  namespace bp = qmp::bspline::parameters;
  const auto d = qmp::bspline::measure_deviation(p.mesh, surfaces, bp::samples_per_quad(4, bp::keep_samples(true)));
  ASSERT_EQ(d.patches.size(), surfaces.size());
  ASSERT_EQ(d.surface_samples.size(), surfaces.size());
  EXPECT_TRUE(std::isfinite(d.max) && std::isfinite(d.rms));
  double max = 0, min_rms = 1e300, max_rms = 0;
  std::size_t samples = 0;
  for (std::size_t k = 0; k < surfaces.size(); ++k) {
    const auto& q = d.patches[k];
    EXPECT_EQ(q.patch, surfaces[k].patch);
    EXPECT_EQ(q.cols, surfaces[k].surface.spans_u());
    EXPECT_EQ(q.rows, surfaces[k].surface.spans_v());
    EXPECT_EQ(q.samples, static_cast<std::size_t>(4 * q.cols + 1) * (4 * q.rows + 1));
    EXPECT_EQ(d.surface_samples[k].distances.size(), q.samples);
    EXPECT_LE(q.rms, q.max + 1e-15);
    EXPECT_GE(q.rms, 0);
    EXPECT_NEAR(*std::max_element(d.surface_samples[k].distances.begin(), d.surface_samples[k].distances.end()), q.max,
                1e-15);
    max = std::max(max, q.max);
    min_rms = std::min(min_rms, q.rms);
    max_rms = std::max(max_rms, q.rms);
    samples += q.samples;
  }
  EXPECT_EQ(d.max, max);
  EXPECT_EQ(d.samples, samples);
  EXPECT_GE(d.rms, min_rms - 1e-15);
  EXPECT_LE(d.rms, max_rms + 1e-15);
  EXPECT_NEAR(d.max_relative, d.max / bbox_diagonal(p.mesh), 1e-15);
  // One sample per quad samples the grid points only, which the surfaces interpolate.
  const auto at_grid = qmp::bspline::measure_deviation(p.mesh, surfaces, bp::samples_per_quad(1));
  EXPECT_LT(at_grid.max_relative, 1e-9);
  EXPECT_THROW(qmp::bspline::measure_deviation(p.mesh, surfaces, bp::samples_per_quad(0)), std::invalid_argument);
}

// ---- the qmp fit tool ------------------------------------------------------------------------

TEST(BsplineCli, FitWritesReportSurfacesAndSamples) {
  Scratch s("cli");
  ASSERT_EQ(run(std::string(QMP_CLI) + " example bracket -o " + s("bracket.off")), 0);
  // The paper's surfaces (the default is the watertight model: test_cad_watertight.cpp).
  std::string command = std::string(QMP_CLI) + " fit " + s("bracket.off") +
                        " --surface uniform --samples-per-quad 3 --report " + s("fit.json") + " --surfaces " +
                        s("s.json") + " --sampled " + s("s.ply");
#ifdef QMP_WITH_OCCT
  command += " --step " + s("out.step") + " --iges " + s("out.igs");
#endif
  ASSERT_EQ(run(command), 0);

  Mesh mesh;
  qmp::IO::read_quad_mesh(s("bracket.off"), mesh);
  const double diagonal = bbox_diagonal(mesh);
  const nlohmann::json fit = read_json(s("fit.json"));
  const nlohmann::json& dev = fit.at("deviation");
  for (const char* key : {"max", "rms", "max_relative", "rms_relative"}) ASSERT_TRUE(dev.at(key).is_number()) << key;
  EXPECT_NEAR(dev["max_relative"].get<double>(), dev["max"].get<double>() / diagonal, 1e-12);
  EXPECT_NEAR(dev["rms_relative"].get<double>(), dev["rms"].get<double>() / diagonal, 1e-12);
  EXPECT_LE(dev["rms"].get<double>(), dev["max"].get<double>());
  const nlohmann::json& patches = fit.at("patches");
  ASSERT_TRUE(patches.is_array());
  ASSERT_FALSE(patches.empty());
  std::size_t quads = 0;
  double max = 0;
  for (const auto& q : patches) {
    for (const char* key : {"id", "rows", "cols", "max", "rms"}) ASSERT_TRUE(q.contains(key)) << key;
    quads += q["rows"].get<std::size_t>() * q["cols"].get<std::size_t>();
    max = std::max(max, q["max"].get<double>());
  }
  EXPECT_EQ(quads, num_faces(mesh));  // the patches cover the mesh
  EXPECT_DOUBLE_EQ(max, dev["max"].get<double>());

  // S.json: the control nets; rebuilt, the surfaces pass through the mesh's corner vertices.
  const nlohmann::json surfaces = read_json(s("s.json"));
  ASSERT_EQ(surfaces.at("surfaces").size(), patches.size());
  std::size_t samples = 0;
  for (const auto& j : surfaces["surfaces"]) {
    const int m = j.at("cols"), n = j.at("rows");
    EXPECT_EQ(j.at("degree_u"), 3);
    EXPECT_EQ(j.at("degree_v"), 3);
    EXPECT_EQ(j.at("clamped"), false);
    EXPECT_EQ(j.at("knots_u").size(), static_cast<std::size_t>(m + 7));
    EXPECT_EQ(j.at("knots_v").size(), static_cast<std::size_t>(n + 7));
    EXPECT_EQ(j.at("knots_u")[3].get<double>(), 0.0);
    EXPECT_EQ(j.at("knots_u")[m + 3].get<double>(), m);
    ASSERT_EQ(j.at("control_points").size(), static_cast<std::size_t>(m + 3) * (n + 3));
    std::vector<Point_3> control;
    for (const auto& c : j["control_points"]) control.emplace_back(c[0], c[1], c[2]);
    const Uniform_bicubic_surface surface(m, n, control);
    const std::vector<int> corners = j.at("corner_vertices");
    ASSERT_EQ(corners.size(), 4u);
    const double uv[4][2] = {{0, 0}, {double(m), 0}, {double(m), double(n)}, {0, double(n)}};
    for (int c = 0; c < 4; ++c)
      EXPECT_LT((surface.point(uv[c][0], uv[c][1]) - to_eigen(mesh.point(Mesh::Vertex_index(corners[c])))).norm(),
                1e-9 * diagonal);
    samples += static_cast<std::size_t>(3 * m + 1) * (3 * n + 1);
  }
  // S.ply: one vertex per sample.
  std::ifstream ply(s("s.ply"));
  std::string line;
  std::size_t vertices = 0;
  while (std::getline(ply, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) vertices = std::stoul(line.substr(15));
  EXPECT_EQ(vertices, samples);
#ifdef QMP_WITH_OCCT
  STEPControl_Reader reader;
  ASSERT_EQ(reader.ReadFile(s("out.step").c_str()), IFSelect_RetDone);
  reader.TransferRoots();
  std::size_t faces = 0;
  for (TopExp_Explorer e(reader.OneShape(), TopAbs_FACE); e.More(); e.Next()) ++faces;
  EXPECT_EQ(faces, patches.size());
  EXPECT_GT(fs::file_size(s("out.igs")), 0u);
#endif
  for (const auto& f : fs::directory_iterator(s.dir))
    EXPECT_EQ(f.path().string().find(".partial-"), std::string::npos) << f.path();
}

TEST(BsplineCli, ErrorsWriteNothing) {
  Scratch s("errors");
  const std::string outputs = " --report " + s("fit.json") + " --surfaces " + s("s.json") + " --sampled " + s("s.ply");
  const std::string cli = QMP_CLI;
  EXPECT_EQ(run(cli + " fit " + s("missing.off") + outputs), 1);
  {
    std::ofstream bad(s("triangle.off"));
    bad << "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
  }
  EXPECT_EQ(run(cli + " fit " + s("triangle.off") + outputs), 1);
  ASSERT_EQ(run(cli + " example bracket -o " + s("bracket.off")), 0);
  EXPECT_EQ(run(cli + " fit " + s("bracket.off") + outputs + " --samples-per-quad 0"), 2);
  EXPECT_EQ(run(cli + " fit " + s("bracket.off") + outputs + " --samples-per-quad x"), 2);
  EXPECT_EQ(run(cli + " fit " + s("bracket.off") + outputs + " --method nonsense"), 2);
  EXPECT_EQ(run(cli + " fit " + s("bracket.off") + " --report " + s("a.json") + " --surfaces " + s("a.json")), 2);
  EXPECT_EQ(run(cli + " fit " + s("bracket.off") + " --report " + s("bracket.off")), 2);
  EXPECT_EQ(run(cli + " fit " + outputs), 2);
#ifndef QMP_WITH_OCCT
  EXPECT_EQ(run(cli + " fit " + s("bracket.off") + " --step " + s("x.step")), 2);
#endif
  // An output in a directory that does not exist: nothing else may be left behind either.
  EXPECT_NE(run(cli + " fit " + s("bracket.off") + outputs + " --step " + s("no/such/dir/x.step")), 0);
  std::vector<std::string> left;
  for (const auto& f : fs::directory_iterator(s.dir)) left.push_back(f.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"bracket.off", "triangle.off"}));
  const fs::path shared = shared_meshes();
  if (!shared.empty()) {
    for (const char* bad : {"bad/nonmanifold_edge.off", "bad/flipped_face.off", "bad/empty.off"})
      EXPECT_EQ(run(cli + " fit " + (shared / bad).string() + outputs), 1) << bad;
    EXPECT_FALSE(fs::exists(s("fit.json")));
  }
}

// ---- STEP and IGES ---------------------------------------------------------------------------

#ifdef QMP_WITH_OCCT
namespace {

// The B-spline surfaces of the faces of a shape read back, in order.
std::vector<Handle(Geom_BSplineSurface)> bspline_faces(const TopoDS_Shape& shape) {
  std::vector<Handle(Geom_BSplineSurface)> result;
  for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) {
    Handle(Geom_Surface) g = BRep_Tool::Surface(TopoDS::Face(e.Current()));
    if (auto t = Handle(Geom_RectangularTrimmedSurface)::DownCast(g)) g = t->BasisSurface();
    result.push_back(Handle(Geom_BSplineSurface)::DownCast(g));
  }
  return result;
}

// Compares the surfaces read back with the fitted ones at random parameters and at the knots.
void expect_same_surfaces(const std::vector<Handle(Geom_BSplineSurface)>& read,
                          const std::vector<Patch_surface>& fitted, double diagonal) {
  ASSERT_EQ(read.size(), fitted.size());
  std::mt19937 rng(1);
  double worst = 0;
  for (std::size_t k = 0; k < read.size(); ++k) {
    ASSERT_FALSE(read[k].IsNull()) << "face " << k << " is not a B-spline surface";
    const Uniform_bicubic_surface& s = fitted[k].surface;
    const int m = s.spans_u(), n = s.spans_v();
    EXPECT_EQ(read[k]->UDegree(), 3);
    EXPECT_EQ(read[k]->VDegree(), 3);
    EXPECT_EQ(read[k]->NbUPoles(), m + 3);
    EXPECT_EQ(read[k]->NbVPoles(), n + 3);
    EXPECT_FALSE(read[k]->IsURational() || read[k]->IsVRational());
    double u0, u1, v0, v1;
    read[k]->Bounds(u0, u1, v0, v1);
    EXPECT_NEAR(u0, 0, 1e-12);
    EXPECT_NEAR(u1, m, 1e-12);
    EXPECT_NEAR(v0, 0, 1e-12);
    EXPECT_NEAR(v1, n, 1e-12);
    std::uniform_real_distribution<double> uu(0, m), vv(0, n);
    for (int t = 0; t < 12; ++t) {
      const double u = t < 4 ? (t % 2) * m : uu(rng), v = t < 4 ? (t / 2) * n : vv(rng);
      const gp_Pnt q = read[k]->Value(u, v);
      worst = std::max(worst, (s.point(u, v) - Point_3(q.X(), q.Y(), q.Z())).norm());
    }
  }
  EXPECT_LT(worst, 1e-9 * diagonal);
}

}  // namespace

TEST(BsplineOcct, StepAndIgesRoundTrip) {
  Partitioned p;
  qmp::make_bracket(p.mesh, 2);
  partition(p);
  const auto surfaces = qmp::bspline::fit_patches(p.mesh, p.map());
  Scratch s("occt");
  qmp::bspline::write_STEP(s("b.step"), surfaces);
  qmp::bspline::write_IGES(s("b.igs"), surfaces);
  {
    STEPControl_Reader reader;
    ASSERT_EQ(reader.ReadFile(s("b.step").c_str()), IFSelect_RetDone);
    ASSERT_GT(reader.TransferRoots(), 0);
    expect_same_surfaces(bspline_faces(reader.OneShape()), surfaces, bbox_diagonal(p.mesh));
  }
  {
    IGESControl_Reader reader;
    ASSERT_EQ(reader.ReadFile(s("b.igs").c_str()), IFSelect_RetDone);
    ASSERT_GT(reader.TransferRoots(), 0);
    expect_same_surfaces(bspline_faces(reader.OneShape()), surfaces, bbox_diagonal(p.mesh));
  }
  EXPECT_THROW(qmp::bspline::write_STEP(s("no/such/dir/b.step"), surfaces), std::runtime_error);
}

TEST(BsplineOcct, SharedMeshStepRoundTrip) {
  const fs::path root = shared_meshes();
  if (root.empty()) GTEST_SKIP() << "../shared/meshes is not there";
  Partitioned p;
  qmp::IO::read_quad_mesh((root / "paper/fandisk.off").string(), p.mesh);
  partition(p);
  const auto surfaces = qmp::bspline::fit_patches(p.mesh, p.map());
  Scratch s("occt_fandisk");
  qmp::bspline::write_STEP(s("f.step"), surfaces);
  STEPControl_Reader reader;
  ASSERT_EQ(reader.ReadFile(s("f.step").c_str()), IFSelect_RetDone);
  reader.TransferRoots();
  expect_same_surfaces(bspline_faces(reader.OneShape()), surfaces, bbox_diagonal(p.mesh));
}
#endif
