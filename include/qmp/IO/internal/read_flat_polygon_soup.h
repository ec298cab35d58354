// A mesh file into a flat polygon soup, by the reader of its format (chosen by the extension).
#ifndef QMP_IO_INTERNAL_READ_FLAT_POLYGON_SOUP_H
#define QMP_IO_INTERNAL_READ_FLAT_POLYGON_SOUP_H

#include <qmp/IO/internal/Flat_polygons.h>
#include <qmp/IO/internal/Mesh_file.h>
#include <qmp/IO/internal/Text_lines.h>
#include <qmp/IO/internal/read_obj.h>
#include <qmp/IO/internal/read_off.h>
#include <qmp/IO/internal/read_ply.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace qmp {
namespace IO {
namespace internal {

// `read_polygon_soup()` into a flat soup.
template <typename Point>
void read_flat_polygon_soup(const std::string& file, std::vector<Point>& points, Flat_polygons& polygons) {
  check_not_directory(file);
  const std::string ext = lowercase_extension(file);
  if (ext != "off" && ext != "obj" && ext != "ply")
    throw file_error(file, 0, "unknown format '" + ext + "': qmp reads .off, .obj and .ply files");
  const unsigned long long size = checked_file_size(file);
  if (ext == "ply") {
    read_ply(file, size, points, polygons);
    return;
  }
  const std::unique_ptr<std::FILE, File_closer> f(std::fopen(file.c_str(), "rb"));
  if (!f) throw file_error(file, 0, "cannot open the file for reading");
  Text_lines in(f.get());
  if (ext == "off")
    read_off(in, file, size, points, polygons);
  else
    read_obj(in, file, size, points, polygons);
}

}  // namespace internal
}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_INTERNAL_READ_FLAT_POLYGON_SOUP_H
