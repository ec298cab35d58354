/// \file write_layout.h
/// \ingroup IO
/// Writes the coarse layout of a partition (qmp/partition_layout.h) as a Wavefront OBJ: one polygon
/// per patch through its corners and the T-junctions on its sides, in the mesh's coordinates and
/// the mesh's orientation, so that MeshLab, Blender or a quad-layout tool opens it as a coarse
/// polygon mesh. Only junction vertices are written (renumbered from 1 in order of vertex index);
/// a comment before each face gives the patch id and its grid size, and each face is its own
/// group `patch_<id>`.
#ifndef QMP_IO_WRITE_LAYOUT_H
#define QMP_IO_WRITE_LAYOUT_H

#include <qmp/partition_layout.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <limits>
#include <ostream>
#include <vector>

namespace qmp {
namespace IO {

/// \ingroup IO
/// Writes `layout`, computed from `g`, to `out` as OBJ.
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map} the points of `g` (default: `get(CGAL::vertex_point, g)`) \cgalParamNEnd
/// \cgalNamedParamsEnd
/// \returns `out` (check its state for write errors).
template <typename FaceGraph, typename NamedParameters = CGAL::parameters::Default_named_parameters>
std::ostream& write_layout_OBJ(std::ostream& out, const FaceGraph& g, const Partition_layout<FaceGraph>& layout,
                               const NamedParameters& np = CGAL::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  const auto vim = CGAL::get_initialized_vertex_index_map(g);
  std::vector<std::size_t> number(num_vertices(g), 0);
  out.precision(std::numeric_limits<double>::max_digits10);
  out << "# qmp partition layout: " << layout.patches.size()
      << " patches, one polygon each (corners and T-junctions)\n";
  std::size_t next = 0;
  for (auto v : vertices(g)) {
    const std::size_t i = static_cast<std::size_t>(get(vim, v));
    if (!layout.is_junction[i]) continue;
    number[i] = ++next;
    const auto& p = get(vpm, v);
    out << "v " << CGAL::to_double(p.x()) << ' ' << CGAL::to_double(p.y()) << ' ' << CGAL::to_double(p.z()) << '\n';
  }
  for (const Layout_patch& p : layout.patches) {
    out << "# patch " << p.patch << " grid " << p.cols << " x " << p.rows << "\ng patch_" << p.patch << "\nf";
    for (std::size_t v : p.polygon) out << ' ' << number[v];
    out << '\n';
  }
  return out;
}

}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_WRITE_LAYOUT_H
