// The OBJ reader: vertices and faces (1-based, relative and "v/vt/vn" references), the other
// statements skipped; errors give the line.
#ifndef QMP_IO_INTERNAL_READ_OBJ_H
#define QMP_IO_INTERNAL_READ_OBJ_H

#include <qmp/IO/internal/Flat_polygons.h>
#include <qmp/IO/internal/Mesh_file.h>
#include <qmp/IO/internal/Text_lines.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace qmp {
namespace IO {
namespace internal {

// An OBJ file has no counts: the arrays are reserved from the file's size, for file_size / 64
// vertices and as many quads (a quad mesh has about as many of each, their lines of about 45 bytes
// each with double coordinates: room for both with a margin). Reserving takes address space, not
// memory (the pages left unused are never touched); a file of shorter lines grows them as before.
template <typename Point>
void read_obj(Text_lines& in, const std::string& file, unsigned long long file_size, std::vector<Point>& points,
              Flat_polygons& polygons) {
  points.clear();
  polygons.clear();
  const std::size_t lines = static_cast<std::size_t>(file_size / 64);
  points.reserve(lines);
  polygons.ends.reserve(lines);
  polygons.indices.reserve(4 * lines);
  std::vector<Token>& t = in.tokens;
  const std::size_t& line_number = in.line_number;
  while (in.next_with_tokens()) {
    if (t[0] == "v") {
      double x, y, z;
      if (t.size() < 4 || !parse_double(t[1], x) || !parse_double(t[2], y) || !parse_double(t[3], z)) {
        std::ostringstream out;
        out << "vertex " << points.size() << ": expected 'v x y z', found '" << in.line() << "'";
        throw file_error(file, line_number, out.str());
      }
      points.emplace_back(x, y, z);
    } else if (t[0] == "f") {
      for (std::size_t j = 1; j < t.size(); ++j) {
        long long index = 0;
        if (!parse_index(t[j], index) || index == 0) {
          std::ostringstream out;
          out << "face " << polygons.size() << ": '" << t[j].str() << "' is not a vertex reference";
          throw file_error(file, line_number, out.str());
        }
        // OBJ counts from 1; negative references count back from the last vertex read so far.
        const long long absolute = index > 0 ? index - 1 : static_cast<long long>(points.size()) + index;
        if (absolute < 0) {
          std::ostringstream out;
          out << "face " << polygons.size() << ": relative vertex reference " << index
              << " points before the first vertex";
          throw file_error(file, line_number, out.str());
        }
        polygons.push_back(static_cast<std::size_t>(absolute));
      }
      polygons.end_polygon();
    } else if (t[0].size() > 16 ||
               !std::all_of(t[0].begin, t[0].end, [](unsigned char c) { return std::isalnum(c) || c == '_'; })) {
      throw file_error(file, line_number, "not an OBJ statement: '" + in.line() + "'");
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, ...: carry no connectivity qmp uses.
  }
  if (points.empty() && polygons.size() == 0) throw file_error(file, 0, "the file holds no vertex and no face");
}

}  // namespace internal
}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_INTERNAL_READ_OBJ_H
