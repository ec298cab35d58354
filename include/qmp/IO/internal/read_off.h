// The OFF reader: its variants (COFF, NOFF, "N OFF", ...), faces spread over several lines, the
// header's counts checked against the file's size; errors give the line.
#ifndef QMP_IO_INTERNAL_READ_OFF_H
#define QMP_IO_INTERNAL_READ_OFF_H

#include <qmp/IO/internal/Flat_polygons.h>
#include <qmp/IO/internal/Mesh_file.h>
#include <qmp/IO/internal/Text_lines.h>

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace qmp {
namespace IO {
namespace internal {

// The counts of an OFF header against the size of the file, before anything is allocated: more
// vertices or faces than the file has bytes is an error of the header's line, not an allocation of
// that size. (A file that is merely truncated passes, and gets the more precise error where it
// ends; `bounded_reserve` keeps its allocation within what the file can hold.)
inline void check_off_counts(const std::string& file, std::size_t line, long long nv, long long nf,
                             unsigned long long file_size) {
  if (static_cast<unsigned long long>(nv) <= file_size && static_cast<unsigned long long>(nf) <= file_size) return;
  std::ostringstream out;
  out << "the header announces " << nv << " vertices and " << nf << " faces, more than a file of " << file_size
      << " bytes can hold";
  throw file_error(file, line, out.str());
}

template <typename Point>
void read_off(Text_lines& in, const std::string& file, unsigned long long file_size, std::vector<Point>& points,
              Flat_polygons& polygons) {
  std::vector<Token>& t = in.tokens;
  const std::size_t& line_number = in.line_number;
  if (!in.next_with_tokens()) throw file_error(file, 0, "the file is empty");
  // Header: OFF and its variants (COFF, NOFF, CNOFF, STOFF, ...), possibly written "N OFF", possibly
  // followed by the counts on the same line.
  std::size_t first = 0;
  std::string header = t[0].str();
  if (header.size() == 1 && t.size() > 1 && t[1] == "OFF") {  // "N OFF" as some tools write it
    header += t[1].str();
    first = 1;
  }
  if (header.size() < 3 || header.compare(header.size() - 3, 3, "OFF") != 0)
    throw file_error(file, line_number, "not an OFF file: the first line should be 'OFF', it is '" + in.line() + "'");
  if (header.find("4") != std::string::npos || header.find("n") == 0)
    throw file_error(file, line_number, "OFF variant '" + header + "' (not 3D) is not supported");
  std::vector<Token> counts(t.begin() + static_cast<std::ptrdiff_t>(first) + 1, t.end());
  if (counts.empty()) {  // the counts on their own line (valid until the next line is read)
    if (!in.next_with_tokens()) throw file_error(file, line_number, "the file ends before the vertex and face counts");
    counts = t;
  }
  long long nv = -1, nf = -1;
  if (counts.size() < 2 || !parse_index(counts[0], nv) || !parse_index(counts[1], nf) || nv < 0 || nf < 0)
    throw file_error(file, line_number, "expected the vertex and face counts, found '" + in.line() + "'");
  check_off_counts(file, line_number, nv, nf, file_size);
  points.clear();
  polygons.clear();
  points.reserve(bounded_reserve(nv, 5, file_size));  // "0 0 0"
  polygons.ends.reserve(bounded_reserve(nf, 1, file_size));
  polygons.indices.reserve(4 * bounded_reserve(nf, 8, file_size));  // "4 0 1 2 3"
  for (long long i = 0; i < nv; ++i) {
    if (!in.next_with_tokens()) {
      std::ostringstream out;
      out << "the file ends after " << i << " of the " << nv << " vertices it announces";
      throw file_error(file, line_number, out.str());
    }
    double x, y, z;
    if (t.size() < 3 || !parse_double(t[0], x) || !parse_double(t[1], y) || !parse_double(t[2], z)) {
      std::ostringstream out;
      out << "vertex " << i << ": expected three coordinates, found '" << in.line() << "'";
      throw file_error(file, line_number, out.str());
    }
    points.emplace_back(x, y, z);
  }
  // A face is its vertex count and that many indices, which some writers spread over several
  // lines; what follows the indices on their last line (a colour) is ignored.
  for (long long i = 0; i < nf; ++i) {
    auto ends = [&]() {
      std::ostringstream out;
      out << "the file ends after " << i << " of the " << nf << " faces it announces";
      return file_error(file, line_number, out.str());
    };
    if (!in.next_with_tokens()) throw ends();
    long long k = -1;
    if (!parse_index(t[0], k) || k < 0) {
      std::ostringstream out;
      out << "face " << i << ": expected a vertex count, found '" << t[0].str() << "'";
      throw file_error(file, line_number, out.str());
    }
    std::size_t next_token = 1;
    for (long long read = 0; read < k; ++read) {
      if (next_token == t.size()) {
        if (!in.next_with_tokens()) throw ends();
        next_token = 0;
      }
      long long index = -1;
      if (!parse_index(t[next_token], index) || index < 0) {
        std::ostringstream out;
        out << "face " << i << ": '" << t[next_token].str() << "' is not a vertex index";
        throw file_error(file, line_number, out.str());
      }
      polygons.push_back(static_cast<std::size_t>(index));
      ++next_token;
    }
    polygons.end_polygon();
  }
}

}  // namespace internal
}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_INTERNAL_READ_OFF_H
