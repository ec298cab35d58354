// Tests of the coarse layout (qmp/partition_layout.h, qmp/IO/write_layout.h), the watertight fitting
// (qmp/bspline/fit_watertight.h) and, with OpenCASCADE, the B-rep it is exported as: read back from
// the STEP and IGES files with OpenCASCADE, checked valid and without free edges but the border.
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/IO/write_layout.h>
#include <qmp/Motorcycle_graph.h>
#include <qmp/bspline/face_creases.h>
#include <qmp/bspline/fit_patches.h>
#include <qmp/bspline/fit_watertight.h>
#include <qmp/generators.h>
#include <qmp/inverted_quads.h>
#include <qmp/partition_layout.h>
#include <qmp/partition_quad_mesh.h>
#include <qmp/speed_control.h>

#include <CGAL/Polygon_mesh_processing/bbox.h>

#include <tbb/task_arena.h>
#include <boost/property_map/property_map.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#ifdef QMP_WITH_OCCT
#include <qmp/bspline/step_export.h>

#include <BRepCheck_Analyzer.hxx>
#include <IGESControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <ShapeAnalysis_FreeBounds.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shape.hxx>
#endif

#include <unistd.h>

using namespace qmp_test;
using qmp::bspline::Point_3;
namespace fs = std::filesystem;

namespace {

double diagonal(const Mesh& m) {
  const CGAL::Bbox_3 b = CGAL::Polygon_mesh_processing::bbox(m);
  return std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                   CGAL::square(b.zmax() - b.zmin()));
}

Point_3 at(const Mesh& m, std::size_t v) {
  const Point& p = m.point(Mesh::Vertex_index(static_cast<Mesh::size_type>(v)));
  return Point_3(p.x(), p.y(), p.z());
}

// fc with flat path removal (the method of the issue), or the plain motorcycle graph.
std::vector<int> partition(const Mesh& m, bool fc) {
  qmp::Motorcycle_graph<Mesh> mg(m);
  mg.add_extraordinary_seeds();
  if (fc) {
    mg.add_feature_curves();
    mg.trace(qmp::Dihedral_speed());
    mg.cut_non_disk_regions();
    mg.flip_paths();
    mg.remove_flat_paths();
  } else {
    mg.trace();
    mg.cut_non_disk_regions();
  }
  std::vector<int> labels;
  mg.patch_labels(labels);
  return labels;
}

auto patch_map(const Mesh& m, const std::vector<int>& labels) {
  return boost::make_iterator_property_map(labels.begin(), get(CGAL::face_index, m));
}

// Every boundary edge in exactly one chain, chains between junctions, sides covering the grids.
void check_layout(const Mesh& m, const std::vector<int>& labels, const qmp::Partition_layout<Mesh>& layout) {
  std::set<std::pair<std::size_t, std::size_t>> boundary, chained;
  for (Mesh::Edge_index e : edges(m)) {
    const auto h = halfedge(e, m);
    const bool border = is_border(e, m);
    if (border || labels[face(h, m)] != labels[face(opposite(h, m), m)])
      boundary.insert(std::minmax<std::size_t>(source(h, m), target(h, m)));
  }
  for (const qmp::Layout_chain& c : layout.chains) {
    ASSERT_GE(c.vertices.size(), 2u);
    EXPECT_TRUE(layout.is_junction[c.vertices.front()] && layout.is_junction[c.vertices.back()]);
    for (std::size_t k = 1; k + 1 < c.vertices.size(); ++k) EXPECT_FALSE(layout.is_junction[c.vertices[k]]);
    for (std::size_t k = 0; k + 1 < c.vertices.size(); ++k)
      EXPECT_TRUE(chained.insert(std::minmax(c.vertices[k], c.vertices[k + 1])).second) << "edge in two chains";
    EXPECT_TRUE(c.left_patch >= 0 || c.right_patch >= 0);
    EXPECT_NE(c.left_patch, c.right_patch);
  }
  EXPECT_EQ(chained, boundary);
  std::set<int> ids(labels.begin(), labels.end());
  ASSERT_EQ(layout.patches.size(), ids.size());
  for (const qmp::Layout_patch& p : layout.patches) {
    for (int s = 0; s < 4; ++s) {
      int covered = 0;
      for (const qmp::Layout_side_piece& piece : p.sides[s]) {
        EXPECT_EQ(piece.first, covered);
        covered += static_cast<int>(layout.chains[piece.chain].edges());
      }
      EXPECT_EQ(covered, s % 2 == 0 ? p.cols : p.rows);
    }
    ASSERT_GE(p.polygon.size(), 4u);
    EXPECT_EQ(p.polygon[0], p.corners[0]);
    std::size_t sides = 0;
    for (const auto& side : p.sides) sides += side.size();
    EXPECT_EQ(p.polygon.size(), sides);  // one polygon vertex per piece start
    for (std::size_t c : p.corners) EXPECT_NE(std::find(p.polygon.begin(), p.polygon.end(), c), p.polygon.end());
  }
}

// Interpolation, shared boundaries, G1 at the vertices with a prescribed tangent plane.
qmp::bspline::Continuity_report check_watertight(const Mesh& m, const std::vector<int>& labels,
                                                 const qmp::bspline::Watertight_model& model) {
  const double d = diagonal(m);
  const auto grids = qmp::extract_patch_grids(m, patch_map(m, labels));
  EXPECT_EQ(grids.size(), model.patches.size());
  double worst = 0;
  for (std::size_t k = 0; k < std::min(grids.size(), model.patches.size()); ++k) {
    const auto& g = grids[k];
    const auto& s = model.patches[k].surface;
    EXPECT_EQ(s.spans_u(), g.cols);
    EXPECT_EQ(s.spans_v(), g.rows);
    for (int j = 0; j <= g.rows; ++j)
      for (int i = 0; i <= g.cols; ++i) worst = std::max(worst, (s.point(i, j) - at(m, g.vertex(i, j))).norm());
  }
  EXPECT_LT(worst, 1e-10 * d) << "the surfaces interpolate every vertex";
  for (const qmp::bspline::Model_chain& c : model.chains)
    for (std::size_t k = 0; k < c.vertices.size(); ++k)
      EXPECT_LT((c.curve.evaluate(static_cast<double>(k)) - at(m, c.vertices[k])).norm(), 1e-10 * d);
  const qmp::bspline::Continuity_report r = qmp::bspline::measure_continuity(model, d);
  EXPECT_LT(r.max_gap_relative, 1e-12) << "neighbouring surfaces share their boundary curves";
  EXPECT_LT(r.max_curve_gap, 1e-12 * d) << "the boundaries are the chain curves";
  EXPECT_LT(r.max_normal_jump_smooth_at_vertices, 1e-6) << "one tangent plane at the vertices of smooth chains";
  EXPECT_GT(r.samples, 0u);
  return r;
}

struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name) {
    dir = fs::temp_directory_path() / ("qmp_test_cad_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string operator()(const std::string& file) const { return (dir / file).string(); }
};

#ifdef QMP_WITH_OCCT
struct Read_back {
  bool valid = false;
  std::size_t solids = 0, shells = 0, faces = 0, free_edges = 0;
};

Read_back analyse(const TopoDS_Shape& shape) {
  Read_back r;
  r.valid = BRepCheck_Analyzer(shape).IsValid();
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(shape, TopAbs_SOLID, map);
  r.solids = map.Extent();
  map.Clear();
  TopExp::MapShapes(shape, TopAbs_SHELL, map);
  r.shells = map.Extent();
  map.Clear();
  TopExp::MapShapes(shape, TopAbs_FACE, map);
  r.faces = map.Extent();
  ShapeAnalysis_FreeBounds free(shape, Standard_False, Standard_True);
  for (const TopoDS_Compound& c : {free.GetClosedWires(), free.GetOpenWires()}) {
    map.Clear();
    TopExp::MapShapes(c, TopAbs_EDGE, map);
    r.free_edges += map.Extent();
  }
  return r;
}

Read_back read_step(const std::string& file) {
  STEPControl_Reader reader;
  if (reader.ReadFile(file.c_str()) != IFSelect_RetDone) return {};
  reader.TransferRoots();
  return analyse(reader.OneShape());
}

// What `measure_STEP_joins()` must find on the file of `model`, computed on the model itself: the
// normal jump at 17 points of each inner chain (ends included, the chain's parameters as the edge's),
// a join whose median is over 20 degrees a feature, the smooth joins' max, mean and count.
struct Expected_joins {
  std::size_t smooth = 0, feature = 0;
  double max = 0, mean = 0;
};

Expected_joins expected_joins(const qmp::bspline::Watertight_model& model) {
  std::vector<std::vector<std::pair<std::size_t, int>>> sides(model.chains.size());
  std::vector<std::vector<qmp::bspline::Model_side_piece>> pieces(model.chains.size());
  for (std::size_t p = 0; p < model.patches.size(); ++p)
    for (int side = 0; side < 4; ++side)
      for (const auto& piece : model.patches[p].sides[side]) {
        sides[piece.chain].emplace_back(p, side);
        pieces[piece.chain].push_back(piece);
      }
  Expected_joins e;
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    if (sides[c].size() != 2) continue;
    const double edges = static_cast<double>(model.chains[c].vertices.size() - 1);
    std::vector<double> a;
    for (int k = 0; k <= 16; ++k) {
      Point_3 n[2];
      for (int i = 0; i < 2; ++i) {
        const auto& s = model.patches[sides[c][i].first].surface;
        const auto uv = qmp::bspline::side_parameters(s, sides[c][i].second, pieces[c][i], k * edges / 16, edges);
        const auto d = s.evaluate(uv[0], uv[1], 1);
        n[i] = d.du.cross(d.dv);
      }
      if (n[0].norm() > 0 && n[1].norm() > 0)
        a.push_back(std::atan2(n[0].cross(n[1]).norm(), n[0].dot(n[1])) * 57.295779513082321);
    }
    if (a.empty()) continue;
    std::vector<double> sorted = a;
    std::nth_element(sorted.begin(), sorted.begin() + (sorted.size() - 1) / 2, sorted.end());
    if (sorted[(sorted.size() - 1) / 2] > 20) {
      ++e.feature;
      continue;
    }
    ++e.smooth;
    for (double x : a) {
      e.max = std::max(e.max, x);
      sum += x;
      ++count;
    }
  }
  if (count > 0) e.mean = sum / count;
  return e;
}

// Reads the joins of `file` back (`measure_STEP_joins`) and compares them with the model's own.
void check_joins_read_back(const qmp::bspline::Watertight_model& model, const std::string& file) {
  const qmp::bspline::Step_joins_report r = qmp::bspline::measure_STEP_joins(file);
  const Expected_joins e = expected_joins(model);
  EXPECT_EQ(r.faces, model.patches.size());
  EXPECT_EQ(r.smooth_joins, e.smooth);
  EXPECT_EQ(r.feature_joins, e.feature);
  EXPECT_NEAR(r.max, e.max, 1e-6);
  EXPECT_NEAR(r.mean, e.mean, 1e-6);
  EXPECT_LE(r.p99, r.max);
  // The multiple-knot lines inside the faces: the same lines (their jumps, sampled through
  // `LocalD1`, are not compared: they differ from the model's own evaluation).
  EXPECT_EQ(r.crease_lines, qmp::bspline::measure_face_creases(model.patches).lines);
}

Read_back read_iges(const std::string& file) {
  IGESControl_Reader reader;
  if (reader.ReadFile(file.c_str()) != IFSelect_RetDone) return {};
  reader.TransferRoots();
  return analyse(reader.OneShape());
}
#endif

void check_model_file_round_trip(const Mesh& m, const qmp::bspline::Watertight_model& model, bool closed,
                                 const std::string& name, bool iges) {
#ifdef QMP_WITH_OCCT
  std::size_t border = 0;
  for (const auto& c : model.chains) border += c.on_border() ? c.vertices.size() - 1 : 0;
  std::size_t border_chains = 0;
  for (const auto& c : model.chains) border_chains += c.on_border() ? 1 : 0;
  std::size_t border_edges = 0;
  for (Mesh::Edge_index e : edges(m)) border_edges += is_border(e, m) ? 1 : 0;
  EXPECT_EQ(border, border_edges);
  Scratch s(name);
  const qmp::bspline::Brep_summary written = qmp::bspline::write_STEP(s("model.step"), model);
  EXPECT_TRUE(written.valid);
  EXPECT_EQ(written.free_edges, border_chains);
  const Read_back r = read_step(s("model.step"));
  EXPECT_TRUE(r.valid) << "BRepCheck_Analyzer on the STEP file read back";
  check_joins_read_back(model, s("model.step"));
  // The product and the faces are named after the model (the file's stem) and the patches.
  const std::string text = slurp(s("model.step"));
  EXPECT_NE(text.find("PRODUCT('model'"), std::string::npos);
  for (const auto& p : model.patches)
    EXPECT_NE(text.find("ADVANCED_FACE('model patch " + std::to_string(p.patch) + "'"), std::string::npos);
  EXPECT_EQ(r.faces, model.patches.size());
  EXPECT_EQ(r.free_edges, border_chains) << "free edges only on the mesh border";
  if (closed) {
    EXPECT_EQ(r.free_edges, 0u);
    EXPECT_GE(r.solids, 1u);
    EXPECT_EQ(r.solids, r.shells);
  } else {
    EXPECT_GT(r.free_edges, 0u);
  }
  if (iges) {
    const qmp::bspline::Brep_summary wi = qmp::bspline::write_IGES(s("model.igs"), model);
    EXPECT_TRUE(wi.valid);
    const Read_back ri = read_iges(s("model.igs"));
    EXPECT_TRUE(ri.valid) << "BRepCheck_Analyzer on the IGES file read back";
    EXPECT_EQ(ri.faces, model.patches.size());
    EXPECT_EQ(ri.free_edges, border_chains);
  }
#else
  (void)m, (void)model, (void)closed, (void)name, (void)iges;
#endif
}

}  // namespace

TEST(CadCurves, CompleteSplineInterpolatesWithEndTangents) {
  std::vector<Point_3> pts = {Point_3(0, 0, 0), Point_3(1, 0.5, 0), Point_3(2, 0, 1), Point_3(3, 1, 1)};
  const Point_3 d0(1, 1, 0), d1(1, 0, -1);
  const qmp::bspline::Bspline_curve c = qmp::bspline::interpolate_curve(pts, d0, d1);
  EXPECT_EQ(c.poles().size(), 6u);
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_LT((c.evaluate(static_cast<double>(i)) - pts[i]).norm(), 1e-13);
  EXPECT_LT((c.evaluate(0, 1) - d0).norm(), 1e-12);
  EXPECT_LT((c.evaluate(3, 1, true) - d1).norm(), 1e-12);
  // C2 at the inner knots: the second derivative from both sides.
  EXPECT_LT((c.evaluate(1, 2, true) - c.evaluate(1, 2, false)).norm(), 1e-11);
  // Two points: the cubic Hermite segment.
  const auto h =
      qmp::bspline::interpolate_curve({Point_3(0, 0, 0), Point_3(1, 0, 0)}, Point_3(1, 0, 0), Point_3(1, 0, 0));
  EXPECT_LT((h.evaluate(0.5) - Point_3(0.5, 0, 0)).norm(), 1e-14);
}

TEST(CadCurves, BreakJunctionKeepsTheTwoPiecesApart) {
  // Knots 0 0 0 0 1 2 2 2 3 3 3 3: a break at 2 with different tangents on its two sides.
  const qmp::bspline::internal::Spline_system sys(3, {2}, {true});
  EXPECT_EQ(sys.size(), 8);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(8, 3);
  for (int i = 0; i <= 3; ++i) rhs.row(i) << i, (i == 2 ? 1.0 : 0.0), 0;
  rhs.row(4) << 1, 0, 0;
  rhs.row(5) << 1, 0, 0;
  rhs.row(6) << 1, 1, 0;   // from the left at 2
  rhs.row(7) << 1, -1, 0;  // from the right at 2
  const Eigen::MatrixXd c = sys.solve(rhs);
  std::vector<Point_3> poles;
  for (int r = 0; r < 8; ++r) poles.push_back(c.row(r).transpose());
  const qmp::bspline::Bspline_curve curve(sys.knots(), poles);
  EXPECT_LT((curve.evaluate(2, 1, true) - Point_3(1, 1, 0)).norm(), 1e-12);
  EXPECT_LT((curve.evaluate(2, 1, false) - Point_3(1, -1, 0)).norm(), 1e-12);
  // The piece after the break is the complete spline of its own data, computed alone.
  const auto alone =
      qmp::bspline::interpolate_curve({Point_3(2, 1, 0), Point_3(3, 0, 0)}, Point_3(1, -1, 0), Point_3(1, 0, 0));
  for (double t = 0; t <= 1; t += 0.125) EXPECT_LT((curve.evaluate(2 + t) - alone.evaluate(t)).norm(), 1e-12);
}

TEST(CadLayout, BracketLayoutAndObj) {
  Mesh m;
  qmp::make_bracket(m);
  const std::vector<int> labels = partition(m, true);
  const auto layout = qmp::compute_partition_layout(m, patch_map(m, labels));
  check_layout(m, labels, layout);
  std::size_t t_junctions = 0;
  for (const auto& p : layout.patches) t_junctions += p.polygon.size() - 4;
  EXPECT_GT(t_junctions, 0u) << "the bracket's layout has T-junctions on patch sides";
  std::ostringstream out;
  qmp::IO::write_layout_OBJ(out, m, layout);
  std::istringstream in(out.str());
  std::size_t v = 0, f = 0, corners = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) ++v;
    if (line.rfind("f ", 0) == 0) {
      ++f;
      std::istringstream l(line.substr(2));
      for (std::size_t i; l >> i;) {
        EXPECT_GE(i, 1u);
        EXPECT_LE(i, v);
        ++corners;
      }
    }
  }
  EXPECT_EQ(f, layout.patches.size());
  EXPECT_EQ(v, static_cast<std::size_t>(std::count(layout.is_junction.begin(), layout.is_junction.end(), true)));
  EXPECT_EQ(corners, 4 * layout.patches.size() + t_junctions);
}

TEST(CadWatertight, BracketIsWatertightAndTheUniformSurfacesAreNot) {
  Mesh m;
  qmp::make_bracket(m);
  const std::vector<int> labels = partition(m, true);
  const auto model = qmp::bspline::fit_watertight(m, patch_map(m, labels));
  const auto r = check_watertight(m, labels, model);
  EXPECT_GT(r.feature_chains, 0u);
  EXPECT_GT(r.smooth_chains + r.feature_chains, 0u);
  // The paper's surfaces, each fitted alone, on the same partition: gaps between grid points.
  const auto uniform = qmp::bspline::fit_patches(m, patch_map(m, labels));
  const auto topology = qmp::bspline::model_topology(m, patch_map(m, labels));
  const auto u = qmp::bspline::measure_continuity(
      topology, [&](std::size_t p) -> const qmp::bspline::Uniform_bicubic_surface& { return uniform[p].surface; },
      diagonal(m));
  EXPECT_GT(u.max_gap_relative, 1e-6);
  check_model_file_round_trip(m, model, true, "bracket", true);
}

TEST(CadWatertight, OpenCylinderKeepsItsBorderFree) {
  Mesh m;
  qmp::make_cylinder(m, 24, 8);
  const std::vector<int> labels = partition(m, false);
  const auto model = qmp::bspline::fit_watertight(m, patch_map(m, labels));
  check_watertight(m, labels, model);
  check_model_file_round_trip(m, model, false, "cylinder", true);
}

class CadSharedMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(CadSharedMesh, WatertightModelReadsBackValid) {
  const fs::path dir = shared_meshes();
  if (dir.empty()) GTEST_SKIP() << "no shared meshes";
  const fs::path file = dir / GetParam();
  Mesh m;
  qmp::IO::read_quad_mesh(file.string(), m);
  bool closed = true;
  for (Mesh::Edge_index e : edges(m)) closed = closed && !is_border(e, m);
  for (bool fc : {true, false}) {
    SCOPED_TRACE(fc ? "fc with flat path removal" : "mcg");
    const std::vector<int> labels = partition(m, fc);
    const auto layout = qmp::compute_partition_layout(m, patch_map(m, labels));
    check_layout(m, labels, layout);
    const auto model = qmp::bspline::fit_watertight(m, patch_map(m, labels));
    check_watertight(m, labels, model);
    check_model_file_round_trip(m, model, closed, fc ? "fc" : "mcg", fc);
  }
}

INSTANTIATE_TEST_SUITE_P(Meshes, CadSharedMesh,
                         ::testing::Values("paper/fandisk.off", "paper/rockerarm.obj", "cad/part_qf.obj",
                                           "cad/spool_qf.obj", "cad/rotor_qf.obj", "boundary/mech_holes_qf.obj"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param.substr(0, info.param.find('.'));
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// The STEP data section is formatted by blocks of entities in parallel: the file is the same, byte
// for byte but for the time stamp in its header, whatever the number of threads. The rockerarm's
// model has some 46,000 entities, so several blocks.
TEST(CadWatertight, StepFileIsTheSameWhateverTheThreadCount) {
#ifdef QMP_WITH_OCCT
  const fs::path dir = shared_meshes();
  if (dir.empty()) GTEST_SKIP() << "no shared meshes";
  Mesh m;
  qmp::IO::read_quad_mesh((dir / "paper/rockerarm.obj").string(), m);
  const auto model = qmp::bspline::fit_watertight(m, patch_map(m, partition(m, true)));
  Scratch s("threads");
  auto written_with = [&](int threads) {
    const std::string file = s("rockerarm_" + std::to_string(threads) + ".step");
    tbb::task_arena(threads).execute([&] { qmp::bspline::write_STEP(file, model, "rockerarm"); });
    std::istringstream in(slurp(file));
    std::string text, line;
    while (std::getline(in, line))
      if (line.rfind("FILE_NAME(", 0) != 0) text += line + "\n";  // the time stamp's line
    return text;
  };
  const std::string one = written_with(1);
  std::size_t entities = 0;
  for (std::size_t at = one.find("\n#"); at != std::string::npos; at = one.find("\n#", at + 1)) ++entities;
  EXPECT_GT(entities, 40000u);
  EXPECT_EQ(written_with(2), one);
  EXPECT_EQ(written_with(4), one);
#else
  GTEST_SKIP() << "built without OpenCASCADE";
#endif
}

// The watertight model of the partition of the mesh in `file` by the stages `np`, checked by
// `check_watertight()`, which returns its continuity.
template <typename NamedParameters>
qmp::bspline::Continuity_report watertight_fit_of(const fs::path& file, const NamedParameters& np) {
  Mesh m;
  qmp::IO::read_quad_mesh(file.string(), m);
  qmp::Motorcycle_graph<Mesh> mg(m);
  qmp::run_partition_stages(mg, np);
  std::vector<int> labels;
  mg.patch_labels(labels);
  return check_watertight(m, labels, qmp::bspline::fit_watertight(m, patch_map(m, labels)));
}

// Issue 12: on part_qf, a one-row patch's cross-boundary tangents ran nearly along its side (a
// sheared mesh quad, 175 degrees between the grid edges), and its surface folded over between two
// grid vertices: a 173-degree normal jump across a smooth boundary. Smooth boundaries have a
// dihedral angle below the feature angle (23 degrees) on most of their edges, so the two surfaces'
// normals differ by a few degrees there (mean 0.5 degrees); 45 degrees is far above that and far
// below a fold's 150-180. (Method fc, the issue's; the folds of mcg at flat corner quads are the
// next test's.)
TEST(CadWatertight, NoFoldAcrossTheSmoothBoundariesOfPartQf) {
  const fs::path dir = shared_meshes();
  if (dir.empty()) GTEST_SKIP() << "no shared meshes";
  // The partition the fold was found on: feature curves of at least 15 edges (the default before
  // they were measured in lengths; the current default's partition still has a 50-degree jump at a
  // reflex corner quad, one of the folds benchmark/README.md records as open).
  const auto r = watertight_fit_of(dir / "cad/part_qf.obj",
                                   qmp::parameters::method(qmp::Method::fc).tau(15).remove_flat_paths(true));
  EXPECT_LT(r.max_normal_jump_smooth, 45.0)
      << "chain " << r.worst_smooth_chain << " at parameter " << r.worst_smooth_parameter;
}

// Issue 12, flat corner quads: a patch corner whose quad has an angle near 180 degrees at the
// side's second vertex (on spool_qf sc its angles are 13, 179, 25 and 144 degrees), so that the
// side's first edge runs a few degrees from the adjacent side. The cross-boundary derivative stayed
// along the adjacent side over that edge while the side's curve turned across it: a normal jump of
// 178 degrees (part_qf mcg) and 167 degrees (spool_qf sc) inside the edge, 32 and 41 degrees now
// that such cells get knots and their cross derivative follows the curve
// (`internal::unfold_sides()`). `check_watertight()` checks that the interpolation, the shared
// curves and G1 at the vertices are kept.
TEST(CadWatertight, NoFoldAtTheFlatCornerQuadsOfPartQfAndSpoolQf) {
  const fs::path dir = shared_meshes();
  if (dir.empty()) GTEST_SKIP() << "no shared meshes";
  const std::pair<const char*, qmp::Method> cases[] = {{"cad/part_qf.obj", qmp::Method::mcg},
                                                       {"cad/spool_qf.obj", qmp::Method::sc}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.first);
    const auto r = watertight_fit_of(dir / c.first, qmp::parameters::method(c.second));
    EXPECT_LT(r.max_normal_jump_smooth, 60.0)
        << "chain " << r.worst_smooth_chain << " at parameter " << r.worst_smooth_parameter;
  }
}

// Both fits of a partition: the paper's surfaces with the continuity measure, and the watertight
// model, checked like the others.
void fit_both_ways(const Mesh& m, const std::vector<int>& labels) {
  ASSERT_TRUE(qmp::check_structured_partition(m, patch_map(m, labels)).valid);
  const auto layout = qmp::compute_partition_layout(m, patch_map(m, labels));
  check_layout(m, labels, layout);
  const auto uniform = qmp::bspline::fit_patches(m, patch_map(m, labels));
  const auto topology = qmp::bspline::model_topology(m, patch_map(m, labels));
  const auto u = qmp::bspline::measure_continuity(
      topology, [&](std::size_t p) -> const qmp::bspline::Uniform_bicubic_surface& { return uniform[p].surface; },
      diagonal(m));
  EXPECT_GT(u.samples, 0u);
  const auto model = qmp::bspline::fit_watertight(m, patch_map(m, labels));
  check_watertight(m, labels, model);
}

// A boundary that branches where no patch has a corner: a 4 x 4 grid with a slit from its centre
// to its right side, the top half one patch, the bottom half another. The centre is a border vertex
// with four faces, two of each patch; each patch's side runs straight through it, from the edge
// between the patches onto its own side of the slit. The layout took the two sides for one chain
// (found from its first edge), with both patches on its border edges: fitting crashed.
TEST(CadWatertight, BoundaryBranchingAtASlitEnd) {
  Mesh m;
  std::map<std::pair<int, int>, Mesh::Vertex_index> below;  // the vertices of the slit's lower side
  std::vector<Mesh::Vertex_index> v(25);
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) v[j * 5 + i] = m.add_vertex(Point(i, j, 0.1 * i * j));
  for (int i = 3; i <= 4; ++i) below[{i, 2}] = m.add_vertex(Point(i, 1.7, 0.17 * i));
  std::vector<int> labels;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      auto at = [&](int a, int b) { return j < 2 && b == 2 && a >= 3 ? below[{a, b}] : v[b * 5 + a]; };
      ASSERT_NE(m.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)), Mesh::null_face());
      labels.push_back(j < 2 ? 0 : 1);
    }
  ASSERT_TRUE(is_border(v[2 * 5 + 2], m));
  fit_both_ways(m, labels);
  const auto layout = qmp::compute_partition_layout(m, patch_map(m, labels));
  EXPECT_TRUE(layout.is_junction[v[2 * 5 + 2]]) << "the branching vertex ends the chains";
  EXPECT_EQ(layout.chains.size(), 9u);  // the inner chain, one on each side of the slit, three per patch
}

// The casting (shared CAD mesh), method fc with flat path removal without the smoothness
// criterion: a patch's side ran from an inner boundary onto the border through a border vertex of
// four faces, where another patch's did the same (the configuration above): the layout's chain
// went on along the other patch's side, and both fits crashed.
TEST(CadWatertight, CastingWithoutTheSmoothnessCriterion) {
  const fs::path dir = shared_meshes();
  if (dir.empty()) GTEST_SKIP() << "no shared meshes";
  Mesh m;
  qmp::IO::read_quad_mesh((dir / "cad/casting.obj").string(), m);
  std::vector<int> labels(num_faces(m));
  qmp::partition_quad_mesh(m, boost::make_iterator_property_map(labels.begin(), get(CGAL::face_index, m)),
                           qmp::parameters::method(qmp::Method::fc).remove_flat_paths(true).smoothness(false));
  fit_both_ways(m, labels);
}

TEST(CadCli, LayoutOptionAndReportFieldsAndFitSurfaceKind) {
  Scratch s("cli");
  const std::string qmp = QMP_CLI;
  ASSERT_EQ(std::system((qmp + " example bracket -o " + s("b.off") + " > /dev/null").c_str()), 0);
  ASSERT_EQ(std::system((qmp + " partition " + s("b.off") + " --method fc --remove-flat --layout " + s("l.obj") +
                         " --report " + s("r.json") + " --quiet")
                            .c_str()),
            0);
  std::ifstream in(s("r.json"));
  const nlohmann::json r = nlohmann::json::parse(in);
  ASSERT_TRUE(r.contains("layout"));
  EXPECT_EQ(r["layout"]["patches"].size(), r["patches"].get<std::size_t>());
  for (const auto& p : r["layout"]["patches"]) {
    EXPECT_EQ(p["grid"].size(), 2u);
    EXPECT_GE(p["grid"][0].get<int>(), 1);
    EXPECT_EQ(p["corners"].size(), 4u);
  }
  std::ifstream obj(s("l.obj"));
  std::size_t faces = 0;
  for (std::string line; std::getline(obj, line);) faces += line.rfind("f ", 0) == 0 ? 1 : 0;
  EXPECT_EQ(faces, r["patches"].get<std::size_t>());
  // A failing run leaves no layout behind; a bad --surface is a usage error.
  EXPECT_NE(
      std::system((qmp + " partition " + s("missing.off") + " --layout " + s("x.obj") + " > /dev/null 2>&1").c_str()),
      0);
  EXPECT_FALSE(fs::exists(s("x.obj")));
  const int status = std::system((qmp + " fit " + s("b.off") + " --surface nurbs > /dev/null 2>&1").c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2);
  ASSERT_EQ(
      std::system(
          (qmp + " fit " + s("b.off") + " --method fc --remove-flat --report " + s("f.json") + " --quiet").c_str()),
      0);
  std::ifstream fin(s("f.json"));
  const nlohmann::json f = nlohmann::json::parse(fin);
  EXPECT_LT(f["continuity"]["max_gap_relative"].get<double>(), 1e-12);
  ASSERT_EQ(
      std::system((qmp + " fit " + s("b.off") + " --surface uniform --report " + s("u.json") + " --quiet").c_str()), 0);
  std::ifstream uin(s("u.json"));
  const nlohmann::json u = nlohmann::json::parse(uin);
  EXPECT_GT(u["continuity"]["max_gap_relative"].get<double>(), 1e-6);
}

// Inverted quads: none on a generated mesh; on anchor_qf (a QuadriFlow remesh that folds quads at
// thin features) every face found points against all its neighbours, checked here in doubles.
TEST(CadInvertedQuads, FoundExactlyWhereANormalOpposesAllNeighbours) {
  Mesh bracket;
  qmp::make_bracket(bracket);
  EXPECT_TRUE(qmp::find_inverted_quads(bracket).empty());
  const fs::path dir = shared_meshes();
  if (dir.empty()) GTEST_SKIP() << "no shared meshes";
  Mesh m;
  qmp::IO::read_quad_mesh((dir / "cad/anchor_qf.obj").string(), m);
  auto normal = [&m](Mesh::Face_index f) {
    std::vector<Point_3> p;
    for (Mesh::Vertex_index v : vertices_around_face(m.halfedge(f), m)) p.push_back(at(m, v));
    return Point_3((p[2] - p[0]).cross(p[3] - p[1]));
  };
  const auto inverted = qmp::find_inverted_quads(m);
  EXPECT_GT(inverted.size(), 0u);
  std::size_t expected = 0;
  for (Mesh::Face_index f : faces(m)) {
    bool against_all = true;
    for (Mesh::Halfedge_index h : halfedges_around_face(m.halfedge(f), m))
      against_all = against_all && normal(f).dot(normal(m.face(m.opposite(h)))) < 0;
    expected += against_all;
  }
  EXPECT_EQ(inverted.size(), expected);
  for (Mesh::Face_index f : inverted)
    for (Mesh::Halfedge_index h : halfedges_around_face(m.halfedge(f), m))
      EXPECT_LT(normal(f).dot(normal(m.face(m.opposite(h)))), 0) << "face " << f;
}
