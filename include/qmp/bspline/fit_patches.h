/// \file fit_patches.h
/// \ingroup PkgQmpBspline
/// One uniform bicubic B-spline surface per patch of a structured partition, as in section 5
/// ("B-spline Surface Fitting") of Gunpinar et al., Feature-aware partitions from motorcycle
/// graph (CAD 2014).
///
/// The quads of a field-aligned quad mesh have nearly equal edge lengths, so the paper gives the
/// grid points of a patch uniform parameters (point (i, j) at (u, v) = (i, j)) and interpolates them
/// (see Uniform_bicubic_surface.h). Interpolation rather than least squares: every patch, however
/// thin, gets a surface through its own grid, so the surfaces of neighbouring patches meet at the
/// shared grid points; strips one quad wide, frequent in motorcycle graphs, are fitted like any
/// other patch.
#ifndef QMP_BSPLINE_FIT_PATCHES_H
#define QMP_BSPLINE_FIT_PATCHES_H

#include <qmp/bspline/Uniform_bicubic_surface.h>
#include <qmp/bspline/parameters.h>
#include <qmp/patch_grids.h>

#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <vector>

namespace qmp {
namespace bspline {

/// Fits a uniform bicubic B-spline surface to each patch of the structured partition
/// `face_patch` of the quad mesh `g`: the surface of an m x n patch has (m+3) x (n+3) control
/// points and interpolates the patch's (m+1) x (n+1) grid, S(i, j) = `grid.vertex(i, j)`, with the
/// grid oriented as `qmp::extract_patch_grids()` orients it (vertex (0, 0) at the patch corner of
/// smallest index, u along the first row, the normal S_u x S_v on the side of the faces' normal).
///
/// \tparam FaceGraph a model of `FaceListGraph` (a pure quad mesh)
/// \tparam FacePatchMap a readable face property map with an integer value type, e.g. the output of
///   `qmp::partition_quad_mesh()`
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map} the points of `g` (default: `get(CGAL::vertex_point, g)`);
///     any point type with `x()`, `y()`, `z()` convertible by `CGAL::to_double()` \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns one surface per patch, ordered by patch id.
/// \throws Partition_failure if a patch is not an m x n grid of quads.
template <typename FaceGraph, typename FacePatchMap,
          typename NamedParameters = qmp::parameters::Default_named_parameters>
std::vector<Patch_surface> fit_patches(const FaceGraph& g, FacePatchMap face_patch,
                                       const NamedParameters& np = qmp::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));

  const std::vector<Patch_grid<FaceGraph>> grids = extract_patch_grids(g, face_patch);
  internal::Free_end_solver solver;  // shared: patches of equal width reuse one factorisation
  std::vector<Patch_surface> result;
  result.reserve(grids.size());
  std::vector<Point_3> points;
  for (const Patch_grid<FaceGraph>& grid : grids) {
    points.clear();
    for (int j = 0; j <= grid.rows; ++j)
      for (int i = 0; i <= grid.cols; ++i) {
        const auto& p = get(vpm, grid.vertex(i, j));
        points.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
      }
    result.push_back({grid.patch, interpolate_grid(grid.cols, grid.rows, points, solver)});
  }
  return result;
}

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_FIT_PATCHES_H
