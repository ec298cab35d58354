// The deviation measure's local search against the exhaustive one, and its results against the
// number of threads. The tests named DeviationThreads.* are the ones the ThreadSanitizer preset
// runs (CMakePresets.json, `tsan`).
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/bspline/deviation.h>
#include <qmp/bspline/fit_patches.h>
#include <qmp/bspline/fit_watertight.h>
#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <tbb/task_arena.h>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

using namespace qmp_test;
namespace bp = qmp::bspline::parameters;
using qmp::bspline::Deviation_report;
using qmp::bspline::Point_3;

namespace {

struct Partitioned {
  Mesh mesh;
  std::vector<int> patch;  // by face index
  auto map() const { return boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, mesh)); }
  void partition() {
    patch.assign(num_faces(mesh), -1);
    qmp::partition_quad_mesh(mesh, boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, mesh)));
  }
};

// Every sample of `a` within `tolerance` of the same sample of `b`, and the summaries likewise.
void expect_same_samples(const Deviation_report& a, const Deviation_report& b, double tolerance) {
  EXPECT_NEAR(a.max, b.max, tolerance);
  EXPECT_NEAR(a.rms, b.rms, tolerance);
  EXPECT_EQ(a.samples, b.samples);
  ASSERT_EQ(a.surface_samples.size(), b.surface_samples.size());
  std::size_t differing = 0;
  double worst = 0;
  for (std::size_t k = 0; k < a.surface_samples.size(); ++k) {
    const auto& x = a.surface_samples[k].distances;
    const auto& y = b.surface_samples[k].distances;
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      worst = std::max(worst, std::abs(x[i] - y[i]));
      differing += std::abs(x[i] - y[i]) > tolerance;
    }
  }
  EXPECT_EQ(differing, 0u) << "largest difference " << worst;
}

// Bit for bit: every double compared with ==.
void expect_identical(const Deviation_report& a, const Deviation_report& b) {
  EXPECT_EQ(a.max, b.max);
  EXPECT_EQ(a.rms, b.rms);
  EXPECT_EQ(a.samples, b.samples);
  ASSERT_EQ(a.patches.size(), b.patches.size());
  for (std::size_t k = 0; k < a.patches.size(); ++k) {
    EXPECT_EQ(a.patches[k].patch, b.patches[k].patch);
    EXPECT_EQ(a.patches[k].max, b.patches[k].max);
    EXPECT_EQ(a.patches[k].rms, b.patches[k].rms);
  }
  ASSERT_EQ(a.surface_samples.size(), b.surface_samples.size());
  for (std::size_t k = 0; k < a.surface_samples.size(); ++k) {
    EXPECT_TRUE(a.surface_samples[k].distances == b.surface_samples[k].distances) << "patch " << k;
    EXPECT_TRUE(a.surface_samples[k].points == b.surface_samples[k].points) << "patch " << k;
  }
}

template <typename Surfaces>
Deviation_report measure(const Partitioned& p, const Surfaces& surfaces, bool exact, int threads, int k = 4) {
  tbb::task_arena arena(threads);
  Deviation_report d;
  arena.execute([&] {
    d = qmp::bspline::measure_deviation(
        p.mesh, surfaces,
        bp::samples_per_quad(k, bp::keep_samples(true, bp::exact_deviation(exact).face_patch_map(p.map()))));
  });
  return d;
}

// Two parallel m x m unit grids, at z = 0 and z = gap: the lower one's faces first.
void make_two_sheets(Mesh& mesh, int m, double gap) {
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 4>> quads;
  for (int sheet = 0; sheet < 2; ++sheet) {
    const std::size_t base = points.size();
    for (int j = 0; j <= m; ++j)
      for (int i = 0; i <= m; ++i) points.emplace_back(i, j, sheet * gap);
    auto id = [&](int i, int j) { return base + static_cast<std::size_t>(j * (m + 1) + i); };
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  }
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, quads, mesh);
}

}  // namespace

TEST(DeviationThreads, LocalSearchAgreesWithTheTreeOnSharedMeshes) {
  const auto root = shared_meshes();
  if (root.empty()) GTEST_SKIP() << "../shared/meshes is not there";
#ifdef QMP_SANITIZED
  const std::vector<const char*> names{"paper/fandisk.off"};
#else
  const std::vector<const char*> names{"paper/fandisk.off", "cad/bolt.obj", "cad/part_qf.obj", "organic/bunny.obj"};
#endif
  for (const char* name : names) {
    SCOPED_TRACE(name);
    Partitioned p;
    qmp::IO::read_quad_mesh((root / name).string(), p.mesh);
    p.partition();
    const auto surfaces = qmp::bspline::fit_patches(p.mesh, p.map());
    const Deviation_report local = measure(p, surfaces, false, 2);
    const Deviation_report exact = measure(p, surfaces, true, 2);
    EXPECT_GT(local.max, 0);
    expect_same_samples(local, exact, 1e-12 * local.bbox_diagonal);
  }
}

TEST(DeviationThreads, LocalSearchAgreesWithTheTreeOnWatertightSurfaces) {
  Partitioned p;
  qmp::make_bracket(p.mesh);
  p.partition();
  const qmp::bspline::Watertight_model model = qmp::bspline::fit_watertight(p.mesh, p.map());
  const Deviation_report local = measure(p, model.patches, false, 2, 8);
  const Deviation_report exact = measure(p, model.patches, true, 2, 8);
  EXPECT_GT(local.max, 0);
  expect_same_samples(local, exact, 1e-12 * local.bbox_diagonal);
}

TEST(DeviationThreads, SamplesNearAnotherSheetFindIt) {
  // The surfaces of the lower sheet are fitted 0.25 above it, 0.05 below the upper sheet (another
  // component, beyond any neighbourhood of the sample's quad): the local search cannot certify its
  // own sheet and must find the other one.
  const int m = 6;
  Partitioned p;
  make_two_sheets(p.mesh, m, 0.3);
  p.partition();
  Mesh lifted = p.mesh;
  for (auto v : vertices(lifted))
    if (lifted.point(v).z() == 0) lifted.point(v) = Point(lifted.point(v).x(), lifted.point(v).y(), 0.25);
  auto surfaces = qmp::bspline::fit_patches(
      lifted, boost::make_iterator_property_map(p.patch.begin(), get(CGAL::face_index, lifted)));
  const Deviation_report local = measure(p, surfaces, false, 2);
  const Deviation_report exact = measure(p, surfaces, true, 2);
  expect_same_samples(local, exact, 1e-12);
  EXPECT_NEAR(local.max, 0.05, 1e-9);  // the upper sheet's own surfaces are at 0
}

TEST(DeviationThreads, OneAndTwoThreadsGiveIdenticalResults) {
  Partitioned p;
  const auto root = shared_meshes();
#ifdef QMP_SANITIZED
  const bool small = true;
#else
  const bool small = root.empty();
#endif
  if (small)
    qmp::make_bracket(p.mesh);
  else
    qmp::IO::read_quad_mesh((root / "paper/rockerarm.obj").string(), p.mesh);
  p.partition();
  const auto surfaces = qmp::bspline::fit_patches(p.mesh, p.map());
  for (bool exact : {false, true}) {
    SCOPED_TRACE(exact ? "exact" : "local");
    expect_identical(measure(p, surfaces, exact, 1, exact ? 2 : 8), measure(p, surfaces, exact, 2, exact ? 2 : 8));
  }
  const qmp::bspline::Watertight_model model = qmp::bspline::fit_watertight(p.mesh, p.map());
  expect_identical(measure(p, model.patches, false, 1), measure(p, model.patches, false, 2));
}
