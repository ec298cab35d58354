/// \file face_creases.h
/// \ingroup PkgQmpBspline
/// Creases inside the faces of a watertight model: a bicubic B-spline is only C0 along the
/// isoparametric line of a knot of multiplicity three (the junction knots of fit_watertight.h), so
/// its normal may jump there although no patch boundary runs there. This measure samples every
/// such line (every interior knot of multiplicity two or more, along u and along v) and compares
/// the normals of its two sides, evaluated as one-sided limits. Eigen only.
#ifndef QMP_BSPLINE_FACE_CREASES_H
#define QMP_BSPLINE_FACE_CREASES_H

#include <qmp/bspline/Watertight_model.h>

#include <boost/math/constants/constants.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace qmp {
namespace bspline {

/// The normal jumps across the multiple-knot isoparametric lines inside the faces.
struct Face_crease_report {
  std::size_t lines = 0;  ///< isoparametric lines at knots of multiplicity >= 2
  std::size_t lines_over_half_degree = 0, lines_over_one_degree = 0;
  double max_normal_jump = 0;  ///< degrees, over all samples of all lines
  long long worst_patch = -1;  ///< the patch id of the largest jump (-1: no line)
  std::size_t samples = 0;
};

namespace internal {

// The interior knots of `knots` (a clamped cubic's) with multiplicity two or more.
inline std::vector<double> multiple_interior_knots(const std::vector<double>& knots) {
  std::vector<double> out;
  for (std::size_t i = 4; i + 4 < knots.size();) {
    std::size_t j = i;
    while (j + 4 < knots.size() && knots[j] == knots[i]) ++j;
    if (j - i >= 2) out.push_back(knots[i]);
    i = j;
  }
  return out;
}

// The largest normal jump across the line u = t (`along_u`: a u knot) or v = t of `s`, sampled
// `per_span` times per unit of the other parameter.
inline double crease_across_line(const Bspline_surface& s, double t, bool along_u, int per_span, std::size_t& samples) {
  const int other = along_u ? s.spans_v() : s.spans_u();
  const double degrees = 180 / boost::math::constants::pi<double>();
  double worst = 0;
  for (int k = 0; k <= per_span * other; ++k) {
    const double w = static_cast<double>(k) / per_span;
    const double u = along_u ? t : w, v = along_u ? w : t;
    const auto below = s.evaluate(u, v, 1, along_u, !along_u), above = s.evaluate(u, v, 1, false, false);
    const Point_3 n0 = below.du.cross(below.dv), n1 = above.du.cross(above.dv);
    ++samples;
    if (!(n0.norm() > 0 && n1.norm() > 0)) continue;  // a degenerate point (a collapsed corner)
    worst = std::max(worst, std::atan2(n0.cross(n1).norm(), n0.dot(n1)) * degrees);
  }
  return worst;
}

}  // namespace internal

/// Samples every multiple-knot line inside every face of `patches` `samples_per_span` times per
/// span of the other parameter (ends included).
inline Face_crease_report measure_face_creases(const std::vector<Model_patch>& patches, int samples_per_span = 8) {
  Face_crease_report r;
  for (const Model_patch& p : patches)
    for (bool along_u : {true, false})
      for (double t : internal::multiple_interior_knots(along_u ? p.surface.knots_u() : p.surface.knots_v())) {
        const double jump =
            internal::crease_across_line(p.surface, t, along_u, std::max(samples_per_span, 1), r.samples);
        ++r.lines;
        r.lines_over_half_degree += jump > 0.5;
        r.lines_over_one_degree += jump > 1;
        if (r.worst_patch < 0 || jump > r.max_normal_jump) {
          r.max_normal_jump = jump;
          r.worst_patch = p.patch;
        }
      }
  return r;
}

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_FACE_CREASES_H
