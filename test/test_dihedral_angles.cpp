// Dihedral angles and path costs: one implementation (dihedral_angles.h, path_cost.h), the same
// through the FaceGraph interface and in the stages; degenerate faces decided explicitly; the same
// angles at any scale.
#include "test_support.h"

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/dihedral_angles.h>
#include <qmp/generators.h>
#include <qmp/path_cost.h>

#include <boost/math/constants/constants.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace qmp_test;

namespace {

constexpr double pi = boost::math::constants::pi<double>();

// Two quads sharing the edge (0,0,0)-(0,1,0): the first in the plane z = 0, the second given by
// its two far corners.
Mesh two_quads(const Point& far_low, const Point& far_high, double scale = 1.0) {
  Mesh m;
  auto p = [&](double x, double y, double z) { return m.add_vertex(Point(x * scale, y * scale, z * scale)); };
  const auto a = p(0, 0, 0), b = p(0, 1, 0), c = p(-1, 1, 0), d = p(-1, 0, 0);
  const auto e = m.add_vertex(Point(far_low.x() * scale, far_low.y() * scale, far_low.z() * scale));
  const auto f = m.add_vertex(Point(far_high.x() * scale, far_high.y() * scale, far_high.z() * scale));
  m.add_face(a, b, c, d);
  m.add_face(b, a, e, f);
  return m;
}

// theta of the shared edge, through compute_dihedral_angles().
double shared_edge_angle(Mesh m) {
  auto theta = m.add_property_map<Mesh::Edge_index, double>("e:theta", -1).first;
  qmp::compute_dihedral_angles(m, theta);
  for (Mesh::Edge_index e : edges(m))
    if (!is_border(e, m)) return theta[e];
  return -1;
}

}  // namespace

TEST(DihedralAngles, CubeEdgesAreRightAnglesAndFlatEdgesZero) {
  Mesh m;
  qmp::make_polycube(m, {{0, 0, 0}}, 3);
  auto theta = m.add_property_map<Mesh::Edge_index, double>("e:theta", -1).first;
  qmp::compute_dihedral_angles(m, theta);
  int right = 0, flat = 0;
  for (Mesh::Edge_index e : edges(m)) {
    if (std::fabs(theta[e] - pi / 2) < 1e-12) ++right;
    if (theta[e] == 0) ++flat;
  }
  EXPECT_EQ(right, 12 * 3);
  EXPECT_EQ(right + flat, static_cast<int>(num_edges(m)));
}

TEST(DihedralAngles, TheFaceGraphFunctionGivesWhatTheStagesUse) {
  std::vector<Mesh> meshes(2);
  qmp::make_bracket(meshes[0]);
  qmp::make_torus(meshes[1], 24, 8);
  if (!shared_meshes().empty()) {
    meshes.emplace_back();
    qmp::IO::read_quad_mesh((shared_meshes() / "cad" / "anchor_qf.obj").string(), meshes.back());
  }
  for (const Mesh& m : meshes) {
    auto theta = const_cast<Mesh&>(m).add_property_map<Mesh::Edge_index, double>("e:theta", -1).first;
    qmp::compute_dihedral_angles(m, theta);
    qmp::Motorcycle_graph<Mesh> mg(m);
    const std::vector<double>& staged = mg.dihedral_angles();
    const qmp::internal::Quad_topology& t = mg.topology();
    for (int e = 0; e < t.number_of_edges(); ++e) {
      const Mesh::Vertex_index a(t.target[2 * e + 1]), b(t.target[2 * e]);
      const Mesh::Edge_index fe = edge(halfedge(a, b, m).first, m);
      ASSERT_EQ(theta[fe], staged[e]) << "edge " << e;
    }
  }
}

TEST(DihedralAngles, DegenerateFacesHaveNoNormalAndTheirEdgesAreFlat) {
  // zero-area quad: its corners on two points
  EXPECT_EQ(shared_edge_angle(two_quads(Point(0, 1, 0), Point(0, 0, 0))), 0.0);
  {
    // two opposite corners at one point, as in a face of cad/anchor_qf.obj: the diagonal b -> e is null
    Mesh m;
    const auto a = m.add_vertex(Point(0, 0, 0)), b = m.add_vertex(Point(0, 1, 0)), c = m.add_vertex(Point(-1, 1, 0)),
               d = m.add_vertex(Point(-1, 0, 0)), e = m.add_vertex(Point(0, 1, 0)), f = m.add_vertex(Point(1, 2, -0.5));
    m.add_face(a, b, c, d);
    m.add_face(b, a, e, f);
    EXPECT_EQ(shared_edge_angle(m), 0.0) << "never pi from the sign of a zero";
    qmp::Motorcycle_graph<Mesh> mg(m);
    for (int k = 0; k < mg.topology().number_of_edges(); ++k) EXPECT_FALSE(mg.is_feature_edge(k, 0.0));
  }
  // a bow tie: diagonals parallel, zero vector area
  EXPECT_EQ(shared_edge_angle(two_quads(Point(1, 1, 0), Point(1, 0, 0))), 0.0);
  // a needle quad (width 1e-9) folded at a right angle still has its normal
  EXPECT_NEAR(shared_edge_angle(two_quads(Point(0, 0, 1e-9), Point(0, 1, 1e-9))), pi / 2, 1e-6);
  // a folded quad: the second quad turned back onto the first
  EXPECT_NEAR(shared_edge_angle(two_quads(Point(-1, 0, 1e-12), Point(-1, 1, 1e-12))), pi, 1e-9);
}

TEST(DihedralAngles, AnglesDoNotDependOnTheScale) {
  const double angle = 1e-3;  // nearly flat
  const Point low(std::cos(angle), 0, std::sin(angle)), high(std::cos(angle), 1, std::sin(angle));
  const double unit = shared_edge_angle(two_quads(low, high));
  EXPECT_NEAR(unit, angle, 1e-12);
  for (double scale : {1e-300, 1e-150, 1e-12, 1e12, 1e150, 1e300}) {
    const double scaled = shared_edge_angle(two_quads(low, high, scale));
    EXPECT_NEAR(scaled, unit, 1e-12 + 1e-6 * unit) << "scale " << scale;
  }
  // and the feature decision with it
  for (double scale : {1e-300, 1.0, 1e300}) {
    const Mesh m = two_quads(Point(0, 0, 1), Point(0, 1, 1), scale);
    qmp::Motorcycle_graph<Mesh> mg(m);
    int sharp = 0;
    for (int e = 0; e < mg.topology().number_of_edges(); ++e) sharp += mg.is_feature_edge(e, 0.4);
    EXPECT_EQ(sharp, 1) << "scale " << scale;
  }
}

TEST(DihedralAngles, ZeroAreaFaceOfTheAnchorGivesAFlatEdge) {
  if (shared_meshes().empty()) GTEST_SKIP() << "../shared/meshes not present";
  Mesh m;
  qmp::IO::read_quad_mesh((shared_meshes() / "cad" / "anchor_qf.obj").string(), m);
  const Mesh::Vertex_index a(1153), b(2814);
  const auto h = halfedge(a, b, m);
  ASSERT_TRUE(h.second);
  auto theta = m.add_property_map<Mesh::Edge_index, double>("e:theta", -1).first;
  qmp::compute_dihedral_angles(m, theta);
  EXPECT_EQ(theta[edge(h.first, m)], 0.0);
  const double one_edge[] = {theta[edge(h.first, m)]};
  EXPECT_NEAR(qmp::path_cost(one_edge, one_edge + 1), 0.4, 1e-12) << "a flat edge costs alpha";
}

TEST(PathCost, IsMinusTheAnglesPlusAlphaPerFlatEdge) {
  const std::vector<double> angles{0.1, 1.5, 0.9, 2.0};
  EXPECT_NEAR(qmp::path_cost(angles.begin(), angles.end()), -(0.1 + 1.5 + 0.9 + 2.0) + 0.4 * 2, 1e-12);
  EXPECT_NEAR(qmp::path_cost(angles.begin(), angles.end(), qmp::parameters::alpha(1.0).epsilon(1.6)),
              -(0.1 + 1.5 + 0.9 + 2.0) + 1.0 * 3, 1e-12);
  EXPECT_EQ(qmp::path_cost(angles.begin(), angles.begin()), 0.0);
}
