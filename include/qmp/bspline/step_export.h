// Export of fitted surfaces to STEP and IGES, for CAD tools, through OpenCASCADE.
//
// An optional, compiled component (CMake target `qmp::bspline_occt`, built when OpenCASCADE is
// found; it defines `QMP_WITH_OCCT` for its users). This header does not include OpenCASCADE:
// OpenCASCADE is a private dependency of the component's shared library, so that neither the
// users' code nor qmp's CMake package need its headers or its CMake configuration.
//
// Each surface becomes one face, bounded by the surface's natural bounds, of a compound; faces
// come in the order of `surfaces`. OpenCASCADE's `Geom_BSplineSurface` and the STEP/IGES entities
// are written in the usual clamped form: the uniform, unclamped surface of
// `Uniform_bicubic_surface` (knots -3 .. m+3) is restricted to its domain [0, m] x [0, n] by knot
// insertion (`Geom_BSplineSurface::Segment`), which changes the representation, not the surface:
// the exported surface has knots 0 (multiplicity 4), 1, ..., m-1, m (multiplicity 4), the same
// (m+3) x (n+3) control-point count and the same parameters, so S(u, v) is the same point in
// qmp and in the CAD tool (test/test_bspline.cpp reads the files back and checks it).
// Coordinates are written unscaled, in millimetres (the mesh's units are unknown).
#ifndef QMP_BSPLINE_STEP_EXPORT_H
#define QMP_BSPLINE_STEP_EXPORT_H

#include <qmp/bspline/Uniform_bicubic_surface.h>

#include <string>
#include <vector>

namespace qmp {
namespace bspline {

/// Writes `surfaces` as B-spline surfaces (one face each) to the STEP file `file` (AP214).
/// \throws std::runtime_error if OpenCASCADE cannot build or write them.
void write_STEP(const std::string& file, const std::vector<Patch_surface>& surfaces);

/// Writes `surfaces` as B-spline surfaces (one trimmed-surface face each, IGES entity 128 under
/// 144) to the IGES file `file`.
/// \throws std::runtime_error if OpenCASCADE cannot build or write them.
void write_IGES(const std::string& file, const std::vector<Patch_surface>& surfaces);

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_STEP_EXPORT_H
