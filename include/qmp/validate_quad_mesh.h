/// \file validate_quad_mesh.h
/// \ingroup validation
/// Input validation, used by every entry point of qmp.
///
/// The algorithms of qmp need a non-empty, pure quad, edge- and vertex-manifold, consistently
/// oriented mesh with finite coordinates. Meshes with borders, several connected components and
/// isolated vertices are valid. A violation throws `qmp::Invalid_mesh_error`, whose message names
/// the first offending element with its index (the file's order, 0-based, for polygon soups; the
/// index maps' order for a `FaceGraph`).
///
/// Two levels: `validate_quad_soup()` checks an indexed face set as read from a file; it is the
/// only place where non-manifold edges and inconsistent orientation can be seen, since a halfedge
/// data structure cannot represent them. `validate_quad_mesh()` checks a `FaceGraph`.

/// \defgroup validation Input validation
/// What qmp accepts as input, and the checks that say which element of a mesh or a polygon soup
/// is wrong.

#ifndef QMP_VALIDATE_QUAD_MESH_H
#define QMP_VALIDATE_QUAD_MESH_H

#include <qmp/exceptions.h>
#include <qmp/internal/Quad_soup_validation.h>
#include <qmp/parameters.h>

#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <iterator>
#include <limits>
#include <sstream>
#include <vector>

namespace qmp {

/// \ingroup validation
/// Checks the indexed face set `polygons` over `points` (indices into `points`): faces, then
/// coordinates, edges, orientation and vertices (the checks of `internal/Quad_soup_validation.h`).
/// \throws Invalid_mesh_error naming the first offending face, vertex or edge.
template <typename PointRange, typename PolygonRange>
void validate_quad_soup(const PointRange& points, const PolygonRange& polygons) {
  std::vector<std::array<std::uint32_t, 4>> faces;
  std::vector<std::uint32_t> opposite;
  internal::validate_quad_soup(points, polygons, faces, opposite);
}

/// \ingroup validation
/// Checks that `g` is a valid input of qmp: non-empty, every face a quad with four distinct
/// vertices, every vertex manifold, every coordinate finite.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map} the points of `g` (default: `get(CGAL::vertex_point, g)`) \cgalParamNEnd
///   \cgalParamNBegin{vertex_index_map} numbering used in messages (default: an initialised index map) \cgalParamNEnd
///   \cgalParamNBegin{face_index_map} numbering used in messages (default: an initialised index map) \cgalParamNEnd
/// \cgalNamedParamsEnd
/// \throws Invalid_mesh_error naming the first offending element.
template <typename FaceGraph, typename NamedParameters = parameters::Default_named_parameters>
void validate_quad_mesh(const FaceGraph& g, const NamedParameters& np = parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using GT = boost::graph_traits<FaceGraph>;
  using E = Invalid_mesh_error::Element;

  if (faces(g).empty()) throw Invalid_mesh_error("the mesh is empty: it has no faces");
  const auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, g));
  const auto vim = CGAL::get_initialized_vertex_index_map(g, np);
  const auto fim = CGAL::get_initialized_face_index_map(g, np);

  for (typename GT::face_descriptor f : faces(g)) {
    std::vector<typename GT::vertex_descriptor> corners;
    for (typename GT::halfedge_descriptor h : CGAL::halfedges_around_face(halfedge(f, g), g)) {
      const typename GT::vertex_descriptor v = target(h, g);
      if (std::find(corners.begin(), corners.end(), v) != corners.end()) {
        std::ostringstream out;
        out << "face " << get(fim, f) << " uses vertex " << get(vim, v) << " twice";
        throw Invalid_mesh_error(out.str(), E::face, get(fim, f));
      }
      corners.push_back(v);
    }
    if (corners.size() != 4) {
      std::ostringstream out;
      out << "face " << get(fim, f) << " has " << corners.size() << " vertices; qmp needs a pure quad mesh";
      throw Invalid_mesh_error(out.str(), E::face, get(fim, f));
    }
  }
  for (typename GT::vertex_descriptor v : vertices(g)) {
    if (!internal::has_finite_coordinates(get(vpm, v))) {
      std::ostringstream out;
      out << "vertex " << get(vim, v) << " has a coordinate that is not a finite number (" << get(vpm, v) << ")";
      throw Invalid_mesh_error(out.str(), E::vertex, get(vim, v));
    }
  }
  // Non-manifold vertices, all at once (the per-vertex test of CGAL is linear in the mesh size).
  std::vector<typename GT::halfedge_descriptor> umbrellas;  // one halfedge per extra fan
  CGAL::Polygon_mesh_processing::non_manifold_vertices(g, std::back_inserter(umbrellas));
  if (!umbrellas.empty()) {
    std::size_t first = std::numeric_limits<std::size_t>::max();
    for (typename GT::halfedge_descriptor h : umbrellas)
      first = (std::min)(first, static_cast<std::size_t>(get(vim, target(h, g))));
    std::ostringstream out;
    out << "vertex " << first << " is non-manifold: its faces form more than one fan";
    throw Invalid_mesh_error(out.str(), E::vertex, first);
  }
}

}  // namespace qmp

#endif  // QMP_VALIDATE_QUAD_MESH_H
