// Reading quad meshes from OFF, OBJ and PLY files, with errors that say where the file is wrong.
//
// CGAL's soup readers answer a malformed file with `false` and nothing more; a user with a
// 50,000-face file needs to know which line and which element. So OFF and OBJ, the two text formats
// our meshes come in, are parsed here with line numbers, and PLY (often binary) goes through
// `CGAL::IO::read_PLY`. Whatever the format, the soup is then checked by `validate_quad_soup()`
// and only a valid soup becomes a mesh, with vertices and faces in the file's order.
#ifndef QMP_IO_READ_QUAD_MESH_H
#define QMP_IO_READ_QUAD_MESH_H

#include <qmp/validate_quad_mesh.h>

#include <CGAL/IO/PLY.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace qmp {
namespace IO {

namespace internal {

inline Invalid_mesh_error file_error(const std::string& file, std::size_t line, const std::string& what) {
  std::ostringstream out;
  out << file;
  if (line > 0) out << ":" << line;
  out << ": " << what;
  return Invalid_mesh_error(out.str(), Invalid_mesh_error::Element::file, line);
}

// The tokenizer splits each line in place: a token is a view into the line (no string, no stream
// per line), numbers are converted with std::from_chars and, when it does not take the whole token
// (a leading '+', hexadecimal, out of range...), with strtod / strtoll. strtod accepts "nan" and
// "inf": such coordinates are read, and rejected by the validation with the vertex's index, which
// says more than a parse error would.
struct Token {
  const char* begin;
  const char* end;
  std::size_t size() const { return static_cast<std::size_t>(end - begin); }
  std::string str() const { return std::string(begin, end); }
  bool operator==(const char* s) const {
    const std::size_t n = std::strlen(s);
    return size() == n && std::memcmp(begin, s, n) == 0;
  }
  bool operator!=(const char* s) const { return !(*this == s); }
};

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; }

// The tokens of `line`: whitespace-separated, up to a token starting with '#'.
inline void split_tokens(const std::string& line, std::vector<Token>& result) {
  result.clear();
  const char* p = line.data();
  const char* const end = p + line.size();
  for (;;) {
    while (p != end && is_space(*p)) ++p;
    if (p == end || *p == '#') return;
    const char* b = p;
    while (p != end && !is_space(*p)) ++p;
    result.push_back(Token{b, p});
  }
}

// `parse_double` on a token of a line: the token is followed by whitespace or the line's end.
inline bool parse_double(const Token& t, double& value) {
  const std::from_chars_result r = std::from_chars(t.begin, t.end, value);
  if (r.ec == std::errc() && r.ptr == t.end) return true;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(t.begin, &end);
  return end != t.begin && end == t.end;
}

inline bool parse_index(const Token& t, long long& value) {
  const std::from_chars_result r = std::from_chars(t.begin, t.end, value);
  if (r.ec == std::errc() && (r.ptr == t.end || *r.ptr == '/')) return true;
  char* end = nullptr;
  errno = 0;
  value = std::strtoll(t.begin, &end, 10);
  return end != t.begin && (end == t.end || *end == '/') && errno == 0;
}

// The counts of an OFF header against the size of the file, before anything is allocated: more
// vertices or faces than the file has bytes is an error of the header's line, not an allocation of
// that size. (A file that is merely truncated passes, and gets the more precise error where it
// ends; `off_reserve` keeps its allocation within what the file can hold.)
inline void check_off_counts(const std::string& file, std::size_t line, long long nv, long long nf,
                             unsigned long long file_size) {
  if (static_cast<unsigned long long>(nv) <= file_size && static_cast<unsigned long long>(nf) <= file_size) return;
  std::ostringstream out;
  out << "the header announces " << nv << " vertices and " << nf << " faces, more than a file of " << file_size
      << " bytes can hold";
  throw file_error(file, line, out.str());
}

// What to reserve for `count` items of at least `bytes` bytes each in a file of `file_size` bytes.
inline std::size_t off_reserve(long long count, unsigned long long bytes, unsigned long long file_size) {
  return static_cast<std::size_t>(
      std::min<unsigned long long>(static_cast<unsigned long long>(count), file_size / bytes + 1));
}

template <typename Point>
void read_off(std::istream& in, const std::string& file, unsigned long long file_size, std::vector<Point>& points,
              std::vector<std::vector<std::size_t>>& polygons) {
  std::string line;
  std::size_t line_number = 0;
  std::vector<Token> t;
  t.reserve(16);
  auto next_line = [&]() {  // next line with content; false at end of file
    while (std::getline(in, line)) {
      ++line_number;
      split_tokens(line, t);
      if (!t.empty()) return true;
    }
    return false;
  };
  if (!next_line()) throw file_error(file, 0, "the file is empty");
  // Header: OFF and its variants (COFF, NOFF, CNOFF, STOFF, ...), possibly written "N OFF", possibly
  // followed by the counts on the same line.
  std::size_t first = 0;
  std::string header = t[0].str();
  if (header.size() == 1 && t.size() > 1 && t[1] == "OFF") {  // "N OFF" as some tools write it
    header += t[1].str();
    first = 1;
  }
  if (header.size() < 3 || header.compare(header.size() - 3, 3, "OFF") != 0)
    throw file_error(file, line_number, "not an OFF file: the first line should be 'OFF', it is '" + line + "'");
  if (header.find("4") != std::string::npos || header.find("n") == 0)
    throw file_error(file, line_number, "OFF variant '" + header + "' (not 3D) is not supported");
  std::vector<Token> counts(t.begin() + static_cast<std::ptrdiff_t>(first) + 1, t.end());
  std::string counts_line;  // the tokens of `counts` point into it when they are on their own line
  if (counts.empty()) {
    if (!next_line()) throw file_error(file, line_number, "the file ends before the vertex and face counts");
    counts_line = line;
    split_tokens(counts_line, counts);
  }
  long long nv = -1, nf = -1;
  if (counts.size() < 2 || !parse_index(counts[0], nv) || !parse_index(counts[1], nf) || nv < 0 || nf < 0)
    throw file_error(file, line_number, "expected the vertex and face counts, found '" + line + "'");
  check_off_counts(file, line_number, nv, nf, file_size);
  points.clear();
  polygons.clear();
  points.reserve(off_reserve(nv, 5, file_size));  // "0 0 0"
  polygons.reserve(off_reserve(nf, 1, file_size));
  for (long long i = 0; i < nv; ++i) {
    if (!next_line()) {
      std::ostringstream out;
      out << "the file ends after " << i << " of the " << nv << " vertices it announces";
      throw file_error(file, line_number, out.str());
    }
    double x, y, z;
    if (t.size() < 3 || !parse_double(t[0], x) || !parse_double(t[1], y) || !parse_double(t[2], z)) {
      std::ostringstream out;
      out << "vertex " << i << ": expected three coordinates, found '" << line << "'";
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
    if (!next_line()) throw ends();
    long long k = -1;
    if (!parse_index(t[0], k) || k < 0) {
      std::ostringstream out;
      out << "face " << i << ": expected a vertex count, found '" << t[0].str() << "'";
      throw file_error(file, line_number, out.str());
    }
    std::vector<std::size_t> polygon;
    polygon.reserve(static_cast<std::size_t>(std::min<long long>(k, 64)));
    std::size_t next_token = 1;
    while (static_cast<long long>(polygon.size()) < k) {
      if (next_token == t.size()) {
        if (!next_line()) throw ends();
        next_token = 0;
      }
      long long index = -1;
      if (!parse_index(t[next_token], index) || index < 0) {
        std::ostringstream out;
        out << "face " << i << ": '" << t[next_token].str() << "' is not a vertex index";
        throw file_error(file, line_number, out.str());
      }
      polygon.push_back(static_cast<std::size_t>(index));
      ++next_token;
    }
    polygons.push_back(std::move(polygon));
  }
}

template <typename Point>
void read_obj(std::istream& in, const std::string& file, std::vector<Point>& points,
              std::vector<std::vector<std::size_t>>& polygons) {
  points.clear();
  polygons.clear();
  std::string line;
  std::size_t line_number = 0;
  std::vector<Token> t;
  t.reserve(16);
  while (std::getline(in, line)) {
    ++line_number;
    split_tokens(line, t);
    if (t.empty()) continue;
    if (t[0] == "v") {
      double x, y, z;
      if (t.size() < 4 || !parse_double(t[1], x) || !parse_double(t[2], y) || !parse_double(t[3], z)) {
        std::ostringstream out;
        out << "vertex " << points.size() << ": expected 'v x y z', found '" << line << "'";
        throw file_error(file, line_number, out.str());
      }
      points.emplace_back(x, y, z);
    } else if (t[0] == "f") {
      std::vector<std::size_t> polygon;
      polygon.reserve(t.size() - 1);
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
        polygon.push_back(static_cast<std::size_t>(absolute));
      }
      polygons.push_back(std::move(polygon));
    } else if (t[0].size() > 16 ||
               !std::all_of(t[0].begin, t[0].end, [](unsigned char c) { return std::isalnum(c) || c == '_'; })) {
      throw file_error(file, line_number, "not an OBJ statement: '" + line + "'");
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, ...: carry no connectivity qmp uses.
  }
  if (points.empty() && polygons.empty()) throw file_error(file, 0, "the file holds no vertex and no face");
}

// CGAL's PLY reader (CGAL 5.5) trusts the header in two ways that crash on a bad file: it adds
// each "property" to the last "element" without checking that there is one (back() on an empty
// vector), and it reads the vertex coordinates x, y, z as float or double without checking their
// type (a null pointer from a dynamic_cast for `property int z`). The header is checked here
// first, and the stream rewound.
inline void check_ply_header(std::istream& in, const std::string& file) {
  std::string line;
  std::size_t line_number = 0;
  std::string element;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string keyword, type, name;
    words >> keyword;
    if (keyword == "element") {
      words >> element;
      if (element.empty()) element = "?";
    }
    if (keyword == "property") {
      if (element.empty()) throw file_error(file, line_number, "PLY header: a property before any element");
      words >> type >> name;
      if (element == "vertex" && (name == "x" || name == "y" || name == "z") && type != "float" && type != "float32" &&
          type != "double" && type != "float64")
        throw file_error(
            file, line_number,
            "PLY header: vertex coordinate '" + name + "' of type '" + type + "'; qmp reads float and double");
    }
    if (keyword == "end_header") break;
  }
  in.clear();
  in.seekg(0);
}

inline std::string lowercase_extension(const std::string& file) {
  const std::size_t dot = file.find_last_of('.');
  if (dot == std::string::npos || (file.find_last_of('/') != std::string::npos && dot < file.find_last_of('/')))
    return std::string();
  std::string ext = file.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace internal

/// The time of each step of `read_quad_mesh()`, in milliseconds.
struct Read_timings {
  double parse_ms = 0;     ///< the file into a polygon soup
  double validate_ms = 0;  ///< `validate_quad_soup()`
  double build_ms = 0;     ///< the soup into the mesh
};

namespace internal {

inline void check_not_directory(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw file_error(file, 0, "is a directory, not a mesh file");
}

// The file's size, after the check that gives a missing file its own message.
inline unsigned long long checked_file_size(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::status(file, ec).type() == std::filesystem::file_type::not_found)
    throw file_error(file, 0, "no such file");
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  return ec ? 0 : static_cast<unsigned long long>(size);
}

// An element of a PLY header: its name and count.
struct Ply_element {
  std::string name;
  unsigned long long count = 0;
};

// The elements of the PLY header of `in` (rewound after). Checked against the file's size, so that
// a header announcing more than the file holds gives an error naming the element, not an
// allocation of that size. \throws Invalid_mesh_error for a header without end or count.
inline std::vector<Ply_element> ply_elements(std::istream& in, const std::string& file, unsigned long long file_size) {
  std::vector<Ply_element> elements;
  std::string line;
  std::size_t line_number = 0;
  std::vector<Token> t;
  bool ended = false;
  while (!ended && std::getline(in, line)) {
    ++line_number;
    split_tokens(line, t);
    if (t.empty()) continue;
    ended = t[0] == "end_header";
    if (t[0] != "element") continue;
    long long count = -1;
    if (t.size() < 3 || !parse_index(t[2], count) || count < 0)
      throw file_error(file, line_number, "PLY element without a count: '" + line + "'");
    elements.push_back({t[1].str(), static_cast<unsigned long long>(count)});
    if (elements.back().count > file_size)  // every element takes at least one byte
      throw file_error(file, line_number,
                       "PLY element '" + elements.back().name + "' announces " + std::to_string(count) +
                           " items, more than a file of " + std::to_string(file_size) + " bytes can hold");
  }
  if (!ended) throw file_error(file, line_number, "the PLY header has no 'end_header'");
  in.clear();
  in.seekg(0);
  return elements;
}

// CGAL's PLY reader, its messages on std::cerr kept from the terminal: a failure is one line that
// names the elements the header announces.
template <typename Point>
void read_ply(std::istream& in, const std::string& file, unsigned long long file_size, std::vector<Point>& points,
              std::vector<std::vector<std::size_t>>& polygons) {
  check_ply_header(in, file);  // what CGAL 5.5's reader would crash on
  const std::vector<Ply_element> elements = ply_elements(in, file, file_size);
  auto has = [&](const char* name) {
    return std::any_of(elements.begin(), elements.end(), [&](const Ply_element& e) { return e.name == name; });
  };
  if (!has("vertex")) throw file_error(file, 0, "the PLY header has no element 'vertex'");
  if (!has("face")) throw file_error(file, 0, "the PLY header has no element 'face'");
  points.clear();
  polygons.clear();
  std::ostringstream cgal_messages;
  std::streambuf* const cerr = std::cerr.rdbuf(cgal_messages.rdbuf());
  bool ok = false;
  try {
    ok = CGAL::IO::read_PLY(in, points, polygons);
  } catch (...) {
    std::cerr.rdbuf(cerr);
    throw;
  }
  std::cerr.rdbuf(cerr);
  if (ok) return;
  std::string announced;
  for (const Ply_element& e : elements)
    announced += (announced.empty() ? "" : ", ") + e.name + " " + std::to_string(e.count);
  std::string why = cgal_messages.str();
  why = why.substr(0, why.find('\n'));
  throw file_error(file, 0,
                   "cannot read the PLY elements (" + announced + ")" + (why.empty() ? "" : ": " + why) +
                       "; the file is truncated or malformed");
}

}  // namespace internal

/// Reads an OFF, OBJ or PLY file (chosen by the extension) into a polygon soup, without checking
/// it. \throws Invalid_mesh_error (element `file`) when the file cannot be opened or parsed; the
/// message gives the file, the line and what was expected.
template <typename Point>
void read_polygon_soup(const std::string& file, std::vector<Point>& points,
                       std::vector<std::vector<std::size_t>>& polygons) {
  internal::check_not_directory(file);
  const std::string ext = internal::lowercase_extension(file);
  if (ext != "off" && ext != "obj" && ext != "ply")
    throw internal::file_error(file, 0, "unknown format '" + ext + "': qmp reads .off, .obj and .ply files");
  const unsigned long long size = internal::checked_file_size(file);
  std::ifstream in(file, ext == "ply" ? std::ios::binary : std::ios::in);
  if (!in) throw internal::file_error(file, 0, "cannot open the file for reading");
  if (ext == "off")
    internal::read_off(in, file, size, points, polygons);
  else if (ext == "obj")
    internal::read_obj(in, file, points, polygons);
  else
    internal::read_ply(in, file, size, points, polygons);
}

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
  std::vector<std::vector<std::size_t>> polygons;
  clear(mesh);
  read_polygon_soup(file, points, polygons);
  const double parse_ms = lap();
  try {
    validate_quad_soup(points, polygons);
  } catch (const Invalid_mesh_error& e) {
    throw Invalid_mesh_error(file + ": " + e.what(), e.element(), e.index());
  }
  const double validate_ms = lap();
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  if (timings != nullptr) *timings = Read_timings{parse_ms, validate_ms, lap()};
}

}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_READ_QUAD_MESH_H
