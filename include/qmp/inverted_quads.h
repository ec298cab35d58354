/// \file inverted_quads.h
/// \ingroup validation
/// Inverted (folded) quads: a face whose normal points against the normals of all its
/// edge-neighbours, as remeshers leave where a thin feature folds the quad over (`cad/anchor_qf.obj`
/// has nine). The mesh is valid (consistently oriented, manifold), but any surface that interpolates
/// such a quad's vertices folds over it: a fitter must know them, and the user should be told.
///
/// The normal of a quad is the cross product of its diagonals (as in dihedral_angles.h). The decision
/// is the sign of the dot product of two such normals, a polynomial of degree four in the
/// coordinates, taken exactly: evaluated with interval arithmetic, and with exact rationals where
/// the interval contains zero (two normals at right angles, a degenerate quad). A face with a
/// zero product with some neighbour (a degenerate face, or one at right angles) is not inverted.
#ifndef QMP_INVERTED_QUADS_H
#define QMP_INVERTED_QUADS_H

#include <qmp/parameters.h>

#include <CGAL/Exact_rational.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <array>
#include <vector>

namespace qmp {
namespace internal {

// The dot product of the diagonal cross products of the quads a and b (four points each, as
// coordinates), in the number type NT.
template <typename NT>
NT quad_normals_dot(const std::array<std::array<double, 3>, 4>& a, const std::array<std::array<double, 3>, 4>& b) {
  auto normal = [](const std::array<std::array<double, 3>, 4>& q) {
    std::array<NT, 3> d1, d2;
    for (int k = 0; k < 3; ++k) {
      d1[k] = NT(q[2][k]) - NT(q[0][k]);
      d2[k] = NT(q[3][k]) - NT(q[1][k]);
    }
    return std::array<NT, 3>{d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2],
                             d1[0] * d2[1] - d1[1] * d2[0]};
  };
  const std::array<NT, 3> na = normal(a), nb = normal(b);
  return na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2];
}

// The exact sign of `quad_normals_dot`.
inline CGAL::Sign quad_normals_dot_sign(const std::array<std::array<double, 3>, 4>& a,
                                        const std::array<std::array<double, 3>, 4>& b) {
  {
    CGAL::Protect_FPU_rounding<true> protect;
    const CGAL::Interval_nt<false> d = quad_normals_dot<CGAL::Interval_nt<false>>(a, b);
    if (d.inf() > 0) return CGAL::POSITIVE;
    if (d.sup() < 0) return CGAL::NEGATIVE;
  }
  return CGAL::sign(quad_normals_dot<CGAL::Exact_rational>(a, b));
}

}  // namespace internal

/// The inverted quads of the quad mesh `g`: the faces with at least one edge-neighbour whose
/// normals point against those of all their edge-neighbours (negative dot product of the diagonal
/// cross products, decided exactly on the coordinates as doubles). In face order.
/// Named parameter: `vertex_point_map`.
template <typename FaceGraph, typename NamedParameters = qmp::parameters::Default_named_parameters>
std::vector<typename boost::graph_traits<FaceGraph>::face_descriptor> find_inverted_quads(
    const FaceGraph& g, const NamedParameters& np = qmp::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using face_descriptor = typename boost::graph_traits<FaceGraph>::face_descriptor;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  auto corners = [&](face_descriptor f) {
    std::array<std::array<double, 3>, 4> q{};
    int i = 0;
    for (auto v : CGAL::vertices_around_face(halfedge(f, g), g)) {
      if (i == 4) break;
      const auto& p = get(vpm, v);
      q[i++] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    }
    return q;
  };
  std::vector<face_descriptor> inverted;
  for (face_descriptor f : faces(g)) {
    const auto qf = corners(f);
    bool against_all = true, any = false;
    for (auto h : CGAL::halfedges_around_face(halfedge(f, g), g)) {
      const face_descriptor n = face(opposite(h, g), g);
      if (n == boost::graph_traits<FaceGraph>::null_face()) continue;
      any = true;
      if (internal::quad_normals_dot_sign(qf, corners(n)) != CGAL::NEGATIVE) {
        against_all = false;
        break;
      }
    }
    if (any && against_all) inverted.push_back(f);
  }
  return inverted;
}

}  // namespace qmp

#endif  // QMP_INVERTED_QUADS_H
