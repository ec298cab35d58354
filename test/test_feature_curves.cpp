// Feature curves (types 1, 2, 3, closed) and flat path removal (paper, sections 4.3 and 5).
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/generators.h>
#include <qmp/partition_quad_mesh.h>

using namespace qmp_test;

namespace {

// Runs FC = feature curves + SC + cuts + PF on `m`.
template <typename MG, typename NamedParameters = qmp::parameters::Default_named_parameters>
std::vector<typename MG::Feature_curve> run_fc(MG& mg, const NamedParameters& o = qmp::parameters::default_values()) {
  mg.add_extraordinary_seeds();
  auto curves = mg.add_feature_curves(o);
  mg.trace(qmp::Dihedral_speed());
  mg.cut_non_disk_regions();
  mg.flip_paths();
  return curves;
}

// Every edge of every curve is a patch boundary (on a path) after the pipeline.
template <typename MG>
::testing::AssertionResult curves_on_boundaries(const MG& mg) {
  for (const auto& c : mg.feature_curve_records())
    for (std::size_t k = 1; k < c.vertices.size(); ++k) {
      const int h = mg.topology().halfedge(c.vertices[k - 1], c.vertices[k]);
      if (mg.tracing_state().edge_path[h >> 1] == -1)
        return ::testing::AssertionFailure()
               << "curve edge (" << c.vertices[k - 1] << ", " << c.vertices[k] << ") is on no path";
    }
  return ::testing::AssertionSuccess();
}

// A torus whose cross-section is a square of s x s quads per side: four sharp closed loops, no
// extraordinary vertex.
Mesh square_torus(int around, int s) {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> quads;
  const int profile = 4 * s;
  auto corner = [&](int j) {  // the square profile, counter-clockwise in (radius, z)
    const int side = j / s, t = j % s;
    const double f = double(t) / s;
    switch (side) {
      case 0:
        return std::make_pair(2.0 + f, -0.5);
      case 1:
        return std::make_pair(3.0, -0.5 + f);
      case 2:
        return std::make_pair(3.0 - f, 0.5);
      default:
        return std::make_pair(2.0, 0.5 - f);
    }
  };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < profile; ++j) {
      const double a = 6.283185307179586 * i / around;
      const auto [r, z] = corner(j);
      points.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  auto id = [&](int i, int j) {
    return static_cast<std::size_t>(((i + around) % around) * profile + (j + profile) % profile);
  };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < profile; ++j) quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  Mesh m;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, quads, m);
  return m;
}

}  // namespace

TEST(FeatureCurves, CubeEdgesAreTwelveTypeOneCurves) {
  const int k = 8;
  Mesh m;
  qmp::make_polycube(m, {{0, 0, 0}}, k);
  qmp::Motorcycle_graph<Mesh> mg(m);
  const auto curves = run_fc(mg, qmp::parameters::tau(4));
  ASSERT_EQ(curves.size(), 12u);
  for (const auto& c : curves) {
    EXPECT_EQ(c.type, qmp::Feature_curve_type::type1);
    EXPECT_EQ(c.vertices.size(), static_cast<std::size_t>(k + 1));
    EXPECT_TRUE(mg.is_extraordinary(c.vertices.front()));
    EXPECT_TRUE(mg.is_extraordinary(c.vertices.back()));
  }
  EXPECT_TRUE(is_valid(mg, m));
  EXPECT_TRUE(curves_on_boundaries(mg));
  EXPECT_EQ(mg.statistics().patches, 6u);
  EXPECT_DOUBLE_EQ(mg.feature_coverage(qmp::parameters::rho(0.4)).covered, 1.0);
  // shorter than tau: discarded
  qmp::Motorcycle_graph<Mesh> none(m);
  EXPECT_TRUE(run_fc(none, qmp::parameters::tau(static_cast<std::size_t>(k + 1))).empty());
}

TEST(FeatureCurves, SquareTorusHasFourClosedCurves) {
  const Mesh m = square_torus(24, 3);
  qmp::Motorcycle_graph<Mesh> mg(m);
  const auto curves = run_fc(mg, qmp::parameters::tau(10));
  ASSERT_EQ(curves.size(), 4u);
  for (const auto& c : curves) {
    EXPECT_EQ(c.type, qmp::Feature_curve_type::closed);
    EXPECT_EQ(c.vertices.size(), 25u);
    EXPECT_EQ(c.vertices.front(), c.vertices.back());
  }
  EXPECT_TRUE(is_valid(mg, m)) << "the four annuli between the loops are cut";
  EXPECT_TRUE(curves_on_boundaries(mg));
  EXPECT_DOUBLE_EQ(mg.feature_coverage(qmp::parameters::rho(0.4)).covered, 1.0);
  // without feature curves, no path follows the loops
  qmp::Motorcycle_graph<Mesh> mcg(m);
  mcg.add_extraordinary_seeds();
  mcg.trace();
  mcg.cut_non_disk_regions();
  EXPECT_TRUE(is_valid(mcg, m));
  EXPECT_LT(mcg.feature_coverage(qmp::parameters::rho(0.4)).covered, 1.0);
}

TEST(FeatureCurves, CreaseFromAnExtraordinaryVertexToTheBorderIsTypeTwo) {
  // the staircase of cells folded along y = 1: the crease runs from the reentrant corner (2,1), a
  // border vertex of valence 4, to the border at (0,1)
  const int k = 4;
  Mesh m;
  make_planar_cells(m, {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {0, 2}}, k);
  for (Mesh::Vertex_index v : m.vertices()) {
    const Point p = m.point(v);
    if (p.y() > 1) m.point(v) = Point(p.x(), 1 + (p.y() - 1) * std::cos(1.0), (p.y() - 1) * std::sin(1.0));
  }
  qmp::Motorcycle_graph<Mesh> mg(m);
  const auto curves = run_fc(mg, qmp::parameters::tau(4));
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].type, qmp::Feature_curve_type::type2);
  EXPECT_EQ(m.point(curves[0].vertices.front()), Point(2, 1, 0)) << "the extraordinary end first";
  EXPECT_EQ(m.point(curves[0].vertices.back()), Point(0, 1, 0));
  EXPECT_EQ(curves[0].vertices.size(), static_cast<std::size_t>(2 * k + 1));
  EXPECT_TRUE(is_valid(mg, m));
  EXPECT_TRUE(curves_on_boundaries(mg));
}

TEST(FeatureCurves, FadingCreaseIsTypeThreeAndContinuesBothWays) {
  // A 40 x 12 plate creased along y = 6, the crease growing from nothing at x = 5 to full at
  // x = 15 and fading again from x = 25 to x = 35: the sharp part ends at ordinary interior
  // vertices, and particles continue from both ends to the border.
  std::vector<std::array<int, 2>> cells;
  for (int x = 0; x < 40; ++x)
    for (int y = 0; y < 12; ++y) cells.push_back({x, y});
  Mesh m;
  make_planar_cells(m, cells, 1);
  for (Mesh::Vertex_index v : m.vertices()) {
    const Point p = m.point(v);
    const double g = std::clamp(std::min(p.x() - 5, 35 - p.x()) / 10, 0.0, 1.0);
    m.point(v) = Point(p.x(), p.y(), 0.8 * g * std::abs(p.y() - 6));
  }
  qmp::Motorcycle_graph<Mesh> mg(m);
  const auto curves = run_fc(mg, qmp::parameters::tau(8));
  ASSERT_EQ(curves.size(), 1u);
  const auto& c = curves[0];
  EXPECT_EQ(c.type, qmp::Feature_curve_type::type3);
  for (auto v : {c.vertices.front(), c.vertices.back()}) {
    EXPECT_EQ(m.point(v).y(), 6);
    EXPECT_GT(m.point(v).x(), 5);
    EXPECT_LT(m.point(v).x(), 35);
  }
  EXPECT_TRUE(is_valid(mg, m));
  EXPECT_TRUE(curves_on_boundaries(mg));
  // the line y = 6 is traced from border to border: two particles continued the curve
  std::size_t on_line = 0;
  for (const auto& p : mg.tracing_state().paths) {
    if (p.kind != qmp::Path_kind::feature_type3) continue;
    for (int v : p.vertices) on_line += mg.point(v).y() == 6;
  }
  EXPECT_EQ(on_line, 41u + 1u) << "41 vertices on the line, the seed of the second particle counted twice";
  EXPECT_EQ(mg.statistics().patches, 2u);
}

TEST(FeatureCurves, TaggingJudgesAParallelLineAsAWhole) {
  // A 40 x 12 plate folded across its width: a crease of 1 radian at row 6, and beside it, one quad
  // away on either side, two parallel sharp lines whose sharpness wavers along x. The line at row 7
  // is 0.68 to 0.92 times as sharp as the crease (0.8 on average): a character line of its own,
  // which tagging edge by edge would break into pieces of about five edges, each too short to be
  // kept. The line at row 5 is 0.43 to 0.83 times as sharp (0.63 on average): a shoulder of the crease
  // in spite of its sharper stretches.
  const int width = 40, rows = 12;
  std::vector<std::array<int, 2>> cells;
  for (int x = 0; x < width; ++x)
    for (int y = 0; y < rows; ++y) cells.push_back({x, y});
  Mesh m;
  make_planar_cells(m, cells, 1);
  const double pi = 3.141592653589793;
  for (Mesh::Vertex_index v : m.vertices()) {
    const Point p = m.point(v);
    const int row = static_cast<int>(std::lround(p.y()));
    const double wave = std::sin(2 * pi * p.x() / 8);
    const double shoulder = 0.63 + 0.2 * wave, crease = 1.0, beside = 0.8 + 0.12 * wave;
    // the direction of the profile's segment from row k to row k + 1
    auto direction = [&](int k) { return k <= 4 ? -shoulder : k == 5 ? 0.0 : k == 6 ? crease : crease + beside; };
    double y = 0, z = 0;  // the profile, from row 6
    for (int k = 6; k < row; ++k) y += std::cos(direction(k)), z += std::sin(direction(k));
    for (int k = 5; k >= row; --k) y -= std::cos(direction(k)), z -= std::sin(direction(k));
    m.point(v) = Point(p.x(), y, z);
  }
  auto row_of = [](const Mesh& mesh, Mesh::Vertex_index v) {
    // rows 5, 6 and 7 are where the profile bends; z tells them apart
    const double z = mesh.point(v).z(), y = mesh.point(v).y();
    if (std::abs(y) < 1e-9 && std::abs(z) < 1e-9) return 6;
    if (std::abs(y + 1) < 1e-9 && std::abs(z) < 1e-9) return 5;
    if (std::abs(y - std::cos(1.0)) < 1e-9 && std::abs(z - std::sin(1.0)) < 1e-9) return 7;
    return -1;
  };
  qmp::Motorcycle_graph<Mesh> mg(m);
  const auto curves =
      run_fc(mg, qmp::parameters::feature_length(0.2).tagging_distance(0.05));  // 0.2 of the diagonal: 9 edges
  ASSERT_EQ(curves.size(), 2u);
  std::vector<int> rows_of_curves;
  for (const auto& c : curves) {
    EXPECT_EQ(c.vertices.size(), static_cast<std::size_t>(width + 1));
    const int r = row_of(m, c.vertices.front());
    for (auto v : c.vertices) EXPECT_EQ(row_of(m, v), r);
    rows_of_curves.push_back(r);
  }
  EXPECT_EQ(rows_of_curves, (std::vector<int>{6, 7}));
  EXPECT_TRUE(is_valid(mg, m));
  EXPECT_TRUE(curves_on_boundaries(mg));
}

TEST(FlatPathRemoval, SmoothnessCriterionKeepsBoundariesWhereAKinkWouldAppear) {
  // The flat staircase, sheared into a chevron: every line across x = 1 bends by 62 degrees there,
  // the border y = 0 and the line y = 2 included. The path down x = 1 from the reentrant corner
  // (1,2) to the border at (1,0) separates patches whose merged sides would bend there.
  const int k = 3;
  Mesh m;
  make_planar_cells(m, {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {0, 2}}, k);
  for (Mesh::Vertex_index v : m.vertices()) {
    const Point p = m.point(v);
    m.point(v) = Point(p.x(), p.y() + 0.6 * std::abs(p.x() - 1), 0);
  }
  std::set<std::pair<Point, Point>> result[2];
  bool down_x1_kept[2] = {false, false};
  for (bool smooth : {false, true}) {
    qmp::Motorcycle_graph<Mesh> mg(m);
    run_fc(mg);
    const std::size_t before = mg.statistics().patches;
    const qmp::Removal_statistics s = mg.remove_flat_paths(qmp::parameters::smoothness(smooth));
    EXPECT_TRUE(is_valid(mg, m)) << "no concave corner, no dangling path";
    EXPECT_LT(s.cost_after, s.cost_before);
    EXPECT_NEAR(s.cost_after, mg.cost(), 1e-9);
    EXPECT_GT(s.removed, 0u);
    EXPECT_LT(mg.statistics().patches, before);
    if (smooth) {
      EXPECT_GT(s.rejected_kink, 0u);
    }
    result[smooth] = traced_edges(mg);
    for (const auto& p : mg.tracing_state().paths)
      if (mg.point(p.seed()) == Point(1, 2, 0) && mg.point(p.last()) == Point(1, 0, 0)) down_x1_kept[smooth] = true;
  }
  EXPECT_NE(result[0], result[1]);
  EXPECT_FALSE(down_x1_kept[0]) << "removed without the criterion";
  EXPECT_TRUE(down_x1_kept[1]) << "the criterion keeps the boundary through the kink";
}

TEST(FlatPathRemoval, NeverLeavesAnInvalidPartition) {
  std::vector<Mesh> meshes(3);
  qmp::make_bracket(meshes[0]);
  qmp::make_polycube(meshes[1], {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 4);
  meshes[2] = square_torus(16, 2);
  if (!shared_meshes().empty())
    for (const char* f :
         {"paper/fandisk.off", "paper/drillhole.off", "cad/part_qf.obj", "boundary/mech_holes_qf.obj"}) {
      meshes.emplace_back();
      qmp::IO::read_quad_mesh((shared_meshes() / f).string(), meshes.back());
    }
  for (const Mesh& m : meshes)
    for (bool smooth : {false, true}) {
      qmp::Motorcycle_graph<Mesh> mg(m);
      run_fc(mg, qmp::parameters::tau(8));
      const std::size_t fixed_before = [&] {
        std::size_t n = 0;
        for (const auto& p : mg.tracing_state().paths) n += p.fixed_edges;
        return n;
      }();
      mg.remove_flat_paths(qmp::parameters::smoothness(smooth));
      EXPECT_TRUE(is_valid(mg, m)) << num_faces(m) << " faces";
      EXPECT_TRUE(curves_on_boundaries(mg)) << "feature-curve edges are never removed";
      std::size_t fixed_after = 0;
      for (const auto& p : mg.tracing_state().paths) fixed_after += p.fixed_edges;
      EXPECT_EQ(fixed_after, fixed_before);
    }
}

TEST(FeatureCurves, OneCallFunction) {
  Mesh m;
  qmp::make_bracket(m);
  auto patch = m.add_property_map<Mesh::Face_index, int>("f:patch", 0).first;
  const qmp::Partition_statistics fc =
      qmp::partition_quad_mesh(m, patch, qmp::parameters::method(qmp::Method::fc).tau(4).remove_flat_paths(true));
  EXPECT_TRUE(qmp::is_structured_partition(m, patch));
  const qmp::Partition_statistics mcg = qmp::partition_quad_mesh(m, patch);
  EXPECT_GT(fc.patches, 0u);
  EXPECT_GT(mcg.patches, 0u);
}

// ---------------------------------------------------------------------------------------------
// Resolution independence: a mesh and its midpoint refinement give the same layout.

namespace {

// `base` with every quad split into four (new vertices at the edge midpoints and the face
// centroids), with the face of `base` that every new face lies in: the four children of face f are
// faces 4f to 4f + 3.
Mesh midpoint_refinement(const Mesh& base, std::vector<std::size_t>& parent) {
  Mesh fine;
  std::vector<Mesh::Vertex_index> corner, middle(num_edges(base)), centre;
  for (auto v : vertices(base)) corner.push_back(fine.add_vertex(base.point(v)));
  for (auto e : edges(base)) {
    const auto h = halfedge(e, base);
    middle[e.idx()] = fine.add_vertex(CGAL::midpoint(base.point(source(h, base)), base.point(target(h, base))));
  }
  parent.clear();
  for (auto f : faces(base)) {
    std::vector<Mesh::Halfedge_index> sides;
    for (auto h : CGAL::halfedges_around_face(halfedge(f, base), base)) sides.push_back(h);
    const auto p = [&](int k) { return base.point(target(sides[k], base)); };
    const auto c = fine.add_vertex(CGAL::centroid(p(0), p(1), p(2), p(3)));
    for (int k = 0; k < 4; ++k) {
      const auto in = sides[k], out = sides[(k + 1) % 4];  // in ends at the corner, out starts there
      fine.add_face(middle[edge(in, base).idx()], corner[target(in, base).idx()], middle[edge(out, base).idx()], c);
      parent.push_back(f.idx());
    }
  }
  return fine;
}

struct Layout {
  std::size_t patches = 0, t_junctions = 0;
  std::vector<int> face_patch;
};

template <typename NamedParameters>
Layout partition_layout_of(const Mesh& m, const NamedParameters& np) {
  qmp::Motorcycle_graph<Mesh> mg(m);
  const qmp::Partition_statistics s = qmp::run_partition_stages(mg, np);
  Layout l{s.patches, s.t_junctions, {}};
  mg.patch_labels(l.face_patch);
  EXPECT_TRUE(is_valid(mg, m));
  return l;
}

// Whether the refined layout is the coarse one: the same counts, and the children of every coarse
// face in one patch, the patches in one-to-one correspondence.
::testing::AssertionResult same_layout(const Layout& coarse, const Layout& fine,
                                       const std::vector<std::size_t>& parent) {
  if (coarse.patches != fine.patches || coarse.t_junctions != fine.t_junctions)
    return ::testing::AssertionFailure() << coarse.patches << " patches and " << coarse.t_junctions
                                         << " T-junctions, refined " << fine.patches << " and " << fine.t_junctions;
  std::map<int, int> fine_of, coarse_of;
  for (std::size_t f = 0; f < fine.face_patch.size(); ++f) {
    const int c = coarse.face_patch[parent[f]], p = fine.face_patch[f];
    if (fine_of.emplace(c, p).first->second != p || coarse_of.emplace(p, c).first->second != c)
      return ::testing::AssertionFailure()
             << "refined face " << f << " (of coarse face " << parent[f] << ") is not in the patch of its coarse face";
  }
  return ::testing::AssertionSuccess();
}

std::vector<std::pair<std::string, Mesh>> resolution_meshes() {
  std::vector<std::pair<std::string, Mesh>> meshes(3);
  meshes[0].first = "bracket";
  qmp::make_bracket(meshes[0].second);
  meshes[1].first = "L-shaped polycube";
  qmp::make_polycube(meshes[1].second, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 3);
  // No extraordinary vertex: the cut rule places both paths (a line across, then its parallel
  // farthest from it). Not on a torus: its first cut, a loop, leaves an annulus whose cuts are the
  // greedy candidates, tried in the order of the faces.
  meshes[2].first = "open cylinder";
  qmp::make_cylinder(meshes[2].second, 15, 5);
  return meshes;
}

}  // namespace

TEST(ResolutionIndependence, EveryMethodGivesTheSameLayoutOnTheRefinedMesh) {
  for (const auto& [name, m] : resolution_meshes()) {
    std::vector<std::size_t> parent;
    const Mesh fine = midpoint_refinement(m, parent);
    for (qmp::Method method : {qmp::Method::mcg, qmp::Method::sc, qmp::Method::pf, qmp::Method::fc}) {
      const auto np = qmp::parameters::method(method).remove_flat_paths(method == qmp::Method::fc);
      EXPECT_TRUE(same_layout(partition_layout_of(m, np), partition_layout_of(fine, np), parent))
          << name << ", method " << qmp::to_string(method);
    }
  }
}

TEST(ResolutionIndependence, CountingEdgesAsThePaperDoesDependsOnTheResolution) {
  // The bracket's sharp chains have 4, 12, 16, 20 or 24 edges: with tau = 6 the refinement, which
  // doubles them, keeps the 4-edge ones the coarse mesh drops.
  Mesh m;
  qmp::make_bracket(m);
  std::vector<std::size_t> parent;
  const Mesh fine = midpoint_refinement(m, parent);
  const auto np = qmp::parameters::method(qmp::Method::fc).tau(6);
  qmp::Motorcycle_graph<Mesh> coarse_mg(m), fine_mg(fine);
  qmp::run_partition_stages(coarse_mg, np);
  qmp::run_partition_stages(fine_mg, np);
  EXPECT_LT(coarse_mg.feature_curve_records().size(), fine_mg.feature_curve_records().size());
  // measured as lengths, the same curves at both resolutions
  const auto by_length = qmp::parameters::method(qmp::Method::fc);
  qmp::run_partition_stages(coarse_mg, by_length);
  qmp::run_partition_stages(fine_mg, by_length);
  EXPECT_EQ(coarse_mg.feature_curve_records().size(), fine_mg.feature_curve_records().size());
}

TEST(ResolutionIndependence, SharedMeshesKeepTheirLayoutWhenRefined) {
  if (shared_meshes().empty()) GTEST_SKIP() << "../shared/meshes is not there";
  // Refinement keeps every quad's corners but not the normals of non-planar quads: the four
  // children of a bent quad tilt apart, so edges near the sharpness threshold rho can change
  // sides. Exact on joint; within 10% of the patches on every paper and CAD mesh below (counting
  // edges, as the paper does, gives 24% more on rockerarm and 33% on casting).
  const std::set<std::string> exact{"cad/joint.obj"};
  for (const char* f :
       {"paper/fandisk.off", "paper/drillhole.off", "paper/rockerarm.obj", "paper/botijo.obj", "cad/joint.obj",
        "cad/part_qf.obj", "cad/rotor_qf.obj", "cad/spool_qf.obj", "cad/anchor_qf.obj"}) {
    Mesh m;
    qmp::IO::read_quad_mesh((shared_meshes() / f).string(), m);
    std::vector<std::size_t> parent;
    const Mesh fine = midpoint_refinement(m, parent);
    const auto np = qmp::parameters::method(qmp::Method::fc).remove_flat_paths(true);
    const Layout coarse = partition_layout_of(m, np), refined = partition_layout_of(fine, np);
    if (exact.count(f)) {
      EXPECT_TRUE(same_layout(coarse, refined, parent)) << f;
    }
    EXPECT_LE(std::abs(double(refined.patches) - double(coarse.patches)), 0.1 * coarse.patches)
        << f << ": " << coarse.patches << " patches, refined " << refined.patches;
  }
}

TEST(ResolutionIndependence, TheRefinementChangesOnlyTheDihedralAngles) {
  if (shared_meshes().empty()) GTEST_SKIP() << "../shared/meshes is not there";
  // What makes sc, pf and fc differ on the refinements of the shared meshes (the test above) is
  // theta: the children of a quad that is not planar tilt apart, so the halves of a coarse edge get
  // other dihedral angles than the edge. Everything else is kept: the motorcycle graph, which does
  // not look at theta, is the same on all of them, and speed control, given the coarse edges'
  // speeds on their halves, gives the same layout too.
  for (const char* f : {"paper/fandisk.off", "paper/drillhole.off", "paper/rockerarm.obj", "paper/botijo.obj",
                        "cad/anchor_qf.obj", "cad/bolt.obj", "cad/casting.obj", "cad/cubespikes.obj", "cad/joint.obj",
                        "cad/part_qf.obj", "cad/rotor_qf.obj", "cad/spool_qf.obj"}) {
    Mesh m;
    qmp::IO::read_quad_mesh((shared_meshes() / f).string(), m);
    std::vector<std::size_t> parent;
    const Mesh fine = midpoint_refinement(m, parent);
    const auto mcg = qmp::parameters::method(qmp::Method::mcg);
    EXPECT_TRUE(same_layout(partition_layout_of(m, mcg), partition_layout_of(fine, mcg), parent)) << f << ", mcg";

    // The speeds of the paper's speed control on the coarse mesh, each coarse edge's on its halves
    // (midpoint_refinement adds the midpoints after the corners, in edge order).
    qmp::Motorcycle_graph<Mesh> coarse_graph(m);
    const std::vector<double>& theta = coarse_graph.dihedral_angles();
    auto coarse_speed = m.add_property_map<Mesh::Edge_index, double>("e:speed", 1.0).first;
    Mesh refined = fine;
    auto fine_speed = refined.add_property_map<Mesh::Edge_index, double>("e:speed", 1.0).first;
    for (auto e : edges(m)) {
      const double speed = std::max(theta[e.idx()], qmp::defaults::min_speed);
      coarse_speed[e] = speed;
      const auto middle = Mesh::Vertex_index(static_cast<Mesh::size_type>(num_vertices(m) + e.idx()));
      for (auto end : {source(halfedge(e, m), m), target(halfedge(e, m), m)}) {
        const auto half = halfedge(Mesh::Vertex_index(end.idx()), middle, refined);
        ASSERT_TRUE(half.second) << f << ": edge " << e.idx() << " is not split at its midpoint";
        fine_speed[edge(half.first, refined)] = speed;
      }
    }
    const auto sc_coarse = qmp::parameters::method(qmp::Method::sc).speed_map(coarse_speed);
    const auto sc_fine = qmp::parameters::method(qmp::Method::sc).speed_map(fine_speed);
    EXPECT_TRUE(same_layout(partition_layout_of(m, sc_coarse), partition_layout_of(refined, sc_fine), parent))
        << f << ", sc with the coarse speeds";
  }
}
