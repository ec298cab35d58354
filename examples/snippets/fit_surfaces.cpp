// examples/snippets/fit_surfaces.cpp (doc/bspline.md; compiled and run by test/test_docs.cpp)
#include <qmp/bspline/deviation.h>     // qmp::bspline::measure_deviation
#include <qmp/bspline/fit_patches.h>   // qmp::bspline::fit_patches
#include <qmp/partition_quad_mesh.h>   // qmp::partition_quad_mesh
#ifdef QMP_WITH_OCCT
#include <qmp/bspline/step_export.h>   // qmp::bspline::write_STEP / write_IGES (qmp::bspline_occt)
#endif

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <string>
#include <vector>

using Mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3>;

// Partitions, fits, measures; writes the surfaces to `step_file` when built with OpenCASCADE.
double fit_surfaces(const Mesh& mesh, const std::string& step_file) {
  std::vector<int> patch(num_faces(mesh));
  auto face_patch = boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, mesh));
  qmp::partition_quad_mesh(mesh, face_patch);

  std::vector<qmp::bspline::Patch_surface> surfaces = qmp::bspline::fit_patches(mesh, face_patch);
  namespace bp = qmp::bspline::parameters;
  qmp::bspline::Deviation_report d =
      qmp::bspline::measure_deviation(mesh, surfaces, bp::samples_per_quad(8, bp::keep_samples(true)));
#ifdef QMP_WITH_OCCT
  qmp::bspline::write_STEP(step_file, surfaces);
#endif
  return d.max_relative;
}
