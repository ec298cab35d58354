/// \file read_quad_mesh.h
/// \ingroup IO
/// Reading quad meshes from OFF, OBJ and PLY files, with errors that say where the file is wrong.
///
/// CGAL's soup readers answer a malformed file with `false` and nothing more; a user with a
/// 50,000-face file needs to know which line and which element. So the three formats are parsed
/// by qmp's own readers, one per format in `IO/internal/`: OFF and OBJ with line numbers, PLY
/// (ASCII or binary, either byte order) with its header lines and record numbers (why not through
/// `CGAL::IO::read_PLY`: see `IO/internal/read_ply.h`). Whatever the format, the soup is then
/// checked by `validate_quad_soup()` and only a valid soup becomes a mesh, with vertices and faces
/// in the file's order.
///
/// Speed: the text is read in blocks and split into lines and tokens in place (no stream, no string
/// per line), the faces go into one flat array (no vector per face), and a `CGAL::Surface_mesh` is
/// built directly from the opposite sides the validation found, with the very halfedge, edge and
/// vertex indices `polygon_soup_to_polygon_mesh()` gives (other meshes go through that function).

/// \defgroup IO Reading and writing files
/// Meshes read from OFF, OBJ and PLY files with located errors, and the coarse layout of a
/// partition written as OBJ.

#ifndef QMP_IO_READ_QUAD_MESH_H
#define QMP_IO_READ_QUAD_MESH_H

#include <qmp/IO/internal/Flat_polygons.h>
#include <qmp/IO/internal/build_quad_mesh.h>
#include <qmp/IO/internal/read_flat_polygon_soup.h>
#include <qmp/exceptions.h>
#include <qmp/internal/Quad_soup_validation.h>
#include <qmp/validate_quad_mesh.h>

#include <CGAL/boost/graph/helpers.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace qmp {
namespace IO {

/// \ingroup IO
/// The time of each step of `read_quad_mesh()`, in milliseconds.
struct Read_timings {
  double parse_ms = 0;     ///< the file into a polygon soup
  double validate_ms = 0;  ///< `validate_quad_soup()`
  double build_ms = 0;     ///< the soup into the mesh
};

/// \ingroup IO
/// Reads an OFF, OBJ or PLY file (chosen by the extension) into a polygon soup, without checking
/// it. \throws Invalid_mesh_error (element `file`) when the file cannot be opened or parsed; the
/// message gives the file, the line and what was expected.
template <typename Point>
void read_polygon_soup(const std::string& file, std::vector<Point>& points,
                       std::vector<std::vector<std::size_t>>& polygons) {
  internal::Flat_polygons flat;
  internal::read_flat_polygon_soup(file, points, flat);
  polygons.clear();
  polygons.reserve(flat.size());
  for (const internal::Flat_polygons::Polygon p : flat) {
    polygons.emplace_back(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) polygons.back()[i] = p[i];
  }
}

/// \ingroup IO
/// Reads `file`, checks it with `validate_quad_soup()` and builds `mesh` from it (cleared first).
/// Vertices and faces of `mesh` come in the file's order, isolated vertices included, so that the
/// indices of a `CGAL::Surface_mesh` are those of the file. With `timings`, the time of each step
/// is written there.
/// \throws Invalid_mesh_error for an unreadable file or an invalid mesh; `mesh` is then left empty.
template <typename PolygonMesh>
void read_quad_mesh(const std::string& file, PolygonMesh& mesh, Read_timings* timings = nullptr) {
  using Point = typename boost::property_traits<
      typename boost::property_map<PolygonMesh, CGAL::vertex_point_t>::type>::value_type;
  using Clock = std::chrono::steady_clock;
  auto lap = [t = Clock::now()]() mutable {
    const Clock::time_point now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
    return ms;
  };
  std::vector<Point> points;
  std::vector<std::array<std::uint32_t, 4>> faces;
  std::vector<std::uint32_t> opposite;
  clear(mesh);
  double parse_ms = 0;
  {
    internal::Flat_polygons polygons;
    internal::read_flat_polygon_soup(file, points, polygons);
    parse_ms = lap();
    try {
      qmp::internal::validate_quad_soup(points, polygons, faces, opposite);
    } catch (const Invalid_mesh_error& e) {
      throw Invalid_mesh_error(file + ": " + e.what(), e.element(), e.index());
    }
  }
  const double validate_ms = lap();
  internal::build_quad_mesh(points, faces, opposite, mesh);
  if (timings != nullptr) *timings = Read_timings{parse_ms, validate_ms, lap()};
}

/// \ingroup IO
/// Checks the polygon soup `points`, `polygons` with `validate_quad_soup()` and builds `mesh` from
/// it (cleared first), vertices and faces in the soup's order, as `read_quad_mesh()` does with a
/// file's soup: for meshes that arrive as arrays (the Python package's `V`, `F`).
/// \tparam PointRange a random-access range of the mesh's points
/// \tparam PolygonRange a random-access range of ranges of vertex indices
/// \throws Invalid_mesh_error naming the first offending element; `mesh` is then left empty.
template <typename PointRange, typename PolygonRange, typename PolygonMesh>
void quad_soup_to_mesh(const PointRange& points, const PolygonRange& polygons, PolygonMesh& mesh) {
  std::vector<std::array<std::uint32_t, 4>> faces;
  std::vector<std::uint32_t> opposite;
  clear(mesh);
  qmp::internal::validate_quad_soup(points, polygons, faces, opposite);
  internal::build_quad_mesh(points, faces, opposite, mesh);
}

}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_READ_QUAD_MESH_H
