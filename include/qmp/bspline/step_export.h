/// \file step_export.h
/// \ingroup PkgQmpBspline
/// Export of fitted surfaces to STEP and IGES, for CAD tools, through OpenCASCADE.
///
/// An optional, compiled component (CMake target `qmp::bspline_occt`, built when OpenCASCADE is
/// found; it defines `QMP_WITH_OCCT` for its users). This header does not include OpenCASCADE:
/// OpenCASCADE is a private dependency of the component's shared library, so that neither the
/// users' code nor qmp's CMake package need its headers or its CMake configuration.
///
/// Two inputs. The surfaces of `fit_patches()` (the paper's, each fitted alone): each becomes one
/// face, bounded by the surface's natural bounds, of a compound; faces
/// come in the order of `surfaces`. OpenCASCADE's `Geom_BSplineSurface` and the STEP/IGES entities
/// are written in the usual clamped form: the uniform, unclamped surface of
/// `Uniform_bicubic_surface` (knots -3 .. m+3) is restricted to its domain [0, m] x [0, n] by knot
/// insertion (`Geom_BSplineSurface::Segment`), which changes the representation, not the surface:
/// the exported surface has knots 0 (multiplicity 4), 1, ..., m-1, m (multiplicity 4), the same
/// (m+3) x (n+3) control-point count and the same parameters, so S(u, v) is the same point in
/// qmp and in the CAD tool (test/test_bspline.cpp reads the files back and checks it).
/// Coordinates are written unscaled, in millimetres (the mesh's units are unknown).
///
/// The watertight model of `fit_watertight()`: what a CAD user imports, one B-rep whose faces share
/// their edges (see `write_STEP(file, model)` below). Faces are the patches' surfaces, with the
/// patch boundary as outer wire and a pcurve per edge (a straight line in the face's (u, v):
/// the chains lie on iso-parameter lines). The edge's 3D curve is the chain curve, and the face's
/// surface along that line is the same curve (same knots, control points equal up to rounding), so
/// the edge tolerance stays at OpenCASCADE's confusion tolerance (1e-7) or 1e-10 of the model's
/// size if larger; no sewing, no ShapeFix: nothing is approximate that needs repairing.
#ifndef QMP_BSPLINE_STEP_EXPORT_H
#define QMP_BSPLINE_STEP_EXPORT_H

#include <qmp/bspline/Uniform_bicubic_surface.h>
#include <qmp/bspline/Watertight_model.h>

#include <string>
#include <vector>

namespace qmp {
namespace bspline {

/// Writes `surfaces` as B-spline surfaces (one face each) to the STEP file `file` (AP214). The
/// product is named `name` (the file's stem if empty) and each face "<name> patch <id>", so that a
/// CAD system lists the model and its patches by name, not by the translator's default.
/// \throws std::runtime_error if OpenCASCADE cannot build or write them.
void write_STEP(const std::string& file, const std::vector<Patch_surface>& surfaces, const std::string& name = "");

/// Writes `surfaces` as B-spline surfaces (one trimmed-surface face each, IGES entity 128 under
/// 144) to the IGES file `file`.
/// \throws std::runtime_error if OpenCASCADE cannot build or write them.
void write_IGES(const std::string& file, const std::vector<Patch_surface>& surfaces);

/// What the B-rep of a watertight model is made of, as written.
struct Brep_summary {
  std::size_t solids = 0, shells = 0, faces = 0, edges = 0, vertices = 0;
  bool valid = false;             ///< `BRepCheck_Analyzer` finds the shape valid
  std::size_t free_edges = 0;     ///< edges of one face only (`ShapeAnalysis_FreeBounds`)
  std::size_t border_chains = 0;  ///< the model's chains on the mesh border: the expected free edges
};

/// Writes the watertight model `model` (fit_watertight.h) as one B-rep to the STEP file `file`
/// (AP214): one shell per connected component of patches, made of one face per patch (its
/// B-spline surface, trimmed by its boundary chains) whose edges are the chains' B-spline curves,
/// each edge and vertex shared by the faces it bounds (built with OpenCASCADE's topology, not
/// sewn); a component without border becomes a closed shell and a solid, oriented outwards.
/// The product and the faces are named as by `write_STEP(file, surfaces, name)`.
/// \returns the shape's summary (validity and free edges checked before writing).
/// \throws std::runtime_error if OpenCASCADE cannot build, check or write it.
Brep_summary write_STEP(const std::string& file, const Watertight_model& model, const std::string& name = "");

/// The joins of a B-rep as a CAD system sees them, read back from the STEP file `file` with
/// OpenCASCADE (`STEPControl_Reader`): for every edge shared by two faces, the angle between the
/// two faces' normals (oriented as in the shell; `GeomLProp_SLProps` at the edge's pcurves) at
/// `samples_per_edge` points along it, ends included. An edge whose median angle exceeds
/// `feature_median_degrees` is a feature join (meant to be sharp), every other one a smooth join.
/// Inside the faces, every isoparametric line of a B-spline face at an interior knot of
/// multiplicity two or more is sampled on both sides (`Geom_BSplineSurface::LocalD1`).
struct Step_joins_report {
  std::size_t faces = 0, shared_edges = 0, smooth_joins = 0, feature_joins = 0;
  /// Smooth joins with a normal jump over 1 degree, and over 20 degrees, somewhere along them.
  std::size_t smooth_joins_over_one_degree = 0, smooth_joins_over_twenty_degrees = 0;
  /// Over all samples of the smooth joins, degrees; the share of samples under 0.1 degree.
  double max = 0, p90 = 0, p99 = 0, mean = 0, share_under_tenth_degree = 0;
  std::size_t samples = 0;
  /// Multiple-knot lines inside the faces: how many, how many with a jump over 1 degree, the largest.
  std::size_t crease_lines = 0, crease_lines_over_one_degree = 0;
  double max_crease = 0;
};

/// Measures the joins of the STEP file `file` (see `Step_joins_report`).
/// \throws std::runtime_error if the file cannot be read as STEP.
Step_joins_report measure_STEP_joins(const std::string& file, int samples_per_edge = 17,
                                     double feature_median_degrees = 20);

/// The same B-rep written to the IGES file `file` as IGES 5.3 B-rep solids and shells (entities
/// 186, 514, 510, 508, 504, 502).
Brep_summary write_IGES(const std::string& file, const Watertight_model& model);

}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_STEP_EXPORT_H
