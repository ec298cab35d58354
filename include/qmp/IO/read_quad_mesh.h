// Reading quad meshes from OFF, OBJ and PLY files, with errors that say where the file is wrong.
//
// CGAL's soup readers answer a malformed file with `false` and nothing more; a user with a
// 50,000-face file needs to know which line and which element. So OFF and OBJ, the two text formats
// our meshes come in, are parsed here with line numbers, and PLY (often binary) goes through
// `CGAL::IO::read_PLY`. Whatever the format, the soup is then checked by `validate_quad_soup()`
// and only a valid soup becomes a mesh, with vertices and faces in the file's order.
//
// Speed: the text is read in blocks and split into lines and tokens in place (no stream, no string
// per line), the faces go into one flat array (no vector per face), and a `CGAL::Surface_mesh` is
// built directly from the opposite sides the validation found, with the very halfedge, edge and
// vertex indices `polygon_soup_to_polygon_mesh()` gives (other meshes go through that function).
#ifndef QMP_IO_READ_QUAD_MESH_H
#define QMP_IO_READ_QUAD_MESH_H

#include <qmp/validate_quad_mesh.h>

#include <CGAL/IO/PLY.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <stdexcept>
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

// The tokens of [p, end): whitespace-separated, up to a token starting with '#'.
inline void split_tokens(const char* p, const char* const end, std::vector<Token>& result) {
  result.clear();
  for (;;) {
    while (p != end && is_space(*p)) ++p;
    if (p == end || *p == '#') return;
    const char* b = p;
    while (p != end && !is_space(*p)) ++p;
    result.push_back(Token{b, p});
  }
}

// The tokens of `line`.
inline void split_tokens(const std::string& line, std::vector<Token>& result) {
  split_tokens(line.data(), line.data() + line.size(), result);
}

// The lines of a file as std::getline gives them (split at '\n', the last one possibly without),
// read in blocks of a few megabytes: `next()` makes [begin(), end()) the next line, whose tokens
// are `tokens`. A '\0' follows the buffered text, so that strtod stops there at the latest.
class Text_lines {
 public:
  // The buffer starts small and doubles while a block of a megabyte does not fit (refill): a small
  // file costs no megabytes of zeroed memory (the fuzzer reads thousands of them a second).
  explicit Text_lines(std::FILE* file) : file_(file), buffer_(std::size_t(1) << 16) {}
  /// The next line with at least one token, false at the end of the file.
  bool next_with_tokens() {
    while (next()) {
      split_tokens(begin_, end_, tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  }
  /// The next line, false at the end of the file.
  bool next() {
    for (;;) {
      const char* const p = buffer_.data() + position_;
      const char* const newline = static_cast<const char*>(std::memchr(p, '\n', filled_ - position_));
      if (newline != nullptr) {
        begin_ = p;
        end_ = newline;
        position_ = static_cast<std::size_t>(newline - buffer_.data()) + 1;
        ++line_number;
        return true;
      }
      if (at_end_) {
        if (position_ == filled_) return false;
        begin_ = p;
        end_ = buffer_.data() + filled_;
        position_ = filled_;
        ++line_number;
        return true;
      }
      refill();
    }
  }
  const char* begin() const { return begin_; }
  const char* end() const { return end_; }
  /// The bytes of the file up to the end of the last line read, its '\n' included.
  long consumed() const { return static_cast<long>(read_ - (filled_ - position_)); }
  std::string line() const { return std::string(begin_, end_); }

  std::size_t line_number = 0;
  std::vector<Token> tokens;

 private:
  void refill() {  // keeps the partial line, makes room, reads a block
    const std::size_t rest = filled_ - position_;
    if (position_ > 0) std::memmove(buffer_.data(), buffer_.data() + position_, rest);
    position_ = 0;
    filled_ = rest;
    if (buffer_.size() - filled_ < (std::size_t(1) << 20) + 1) buffer_.resize(2 * buffer_.size());
    const std::size_t room = buffer_.size() - filled_ - 1;
    const std::size_t got = std::fread(buffer_.data() + filled_, 1, room, file_);
    filled_ += got;
    read_ += got;
    buffer_[filled_] = '\0';
    if (got < room) at_end_ = true;  // end of file or a read error: what std::getline would stop at too
  }

  std::FILE* file_;
  std::vector<char> buffer_;
  std::size_t position_ = 0, filled_ = 0, read_ = 0;
  bool at_end_ = false;
  const char* begin_ = nullptr;
  const char* end_ = nullptr;
};

// A polygon soup with its faces in one flat array: face f is indices[ends[f-1] .. ends[f]). The
// indices are 32-bit; one that is not (an index far out of range, which the validation reports) is
// kept in `large`, by position, its slot holding `large_index`. A range of polygons, each with
// size() and operator[], as `validate_quad_soup()` reads them.
struct Flat_polygons {
  static constexpr std::uint32_t large_index = 0xffffffffu;
  std::vector<std::uint32_t> indices;
  std::vector<std::size_t> ends;
  std::vector<std::pair<std::size_t, std::size_t>> large;  // (position, index), by position

  void push_back(std::size_t index) {
    if (index >= large_index) {
      large.emplace_back(indices.size(), index);
      indices.push_back(large_index);
    } else {
      indices.push_back(static_cast<std::uint32_t>(index));
    }
  }
  std::size_t index(std::size_t position) const {
    const std::uint32_t i = indices[position];
    if (i != large_index) return i;
    return std::lower_bound(large.begin(), large.end(), std::make_pair(position, std::size_t(0)))->second;
  }

  struct Polygon {
    const Flat_polygons* soup;
    std::size_t first, n;
    std::size_t size() const { return n; }
    std::size_t operator[](std::size_t i) const { return soup->index(first + i); }
  };
  class const_iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = Polygon;
    using difference_type = std::ptrdiff_t;
    using pointer = const Polygon*;
    using reference = Polygon;
    const_iterator(const Flat_polygons* s, std::size_t f) : s_(s), f_(f) {}
    Polygon operator*() const { return (*s_)[f_]; }
    const_iterator& operator++() {
      ++f_;
      return *this;
    }
    bool operator==(const const_iterator& o) const { return f_ == o.f_; }
    bool operator!=(const const_iterator& o) const { return f_ != o.f_; }

   private:
    const Flat_polygons* s_;
    std::size_t f_;
  };

  std::size_t size() const { return ends.size(); }
  Polygon operator[](std::size_t f) const {
    const std::size_t b = f == 0 ? 0 : ends[f - 1];
    return Polygon{this, b, ends[f] - b};
  }
  const_iterator begin() const { return const_iterator(this, 0); }
  const_iterator end() const { return const_iterator(this, size()); }
  void clear() {
    indices.clear();
    ends.clear();
    large.clear();
  }
  void end_polygon() { ends.push_back(indices.size()); }
};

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
  points.reserve(off_reserve(nv, 5, file_size));  // "0 0 0"
  polygons.ends.reserve(off_reserve(nf, 1, file_size));
  polygons.indices.reserve(4 * off_reserve(nf, 8, file_size));  // "4 0 1 2 3"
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
    // CGAL's reader skips a line it does not know, so that a damaged keyword ("prope?ty") would
    // silently drop a property and misread every record after it
    if (!keyword.empty() && keyword != "ply" && keyword != "format" && keyword != "comment" && keyword != "obj_info" &&
        keyword != "element" && keyword != "property" && keyword != "end_header") {
      std::string shown;
      for (unsigned char c : keyword.substr(0, 32)) shown += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
      throw file_error(file, line_number, "PLY header: '" + shown + "' is not a header keyword");
    }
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
  bool negative_count = false;
  try {
    ok = CGAL::IO::read_PLY(in, points, polygons);
  } catch (const std::length_error&) {
    // CGAL 5.5 sizes a list by its count, converted to std::size_t: a negative count of a signed
    // type asks for more than a vector can hold
    negative_count = true;
  } catch (...) {
    std::cerr.rdbuf(cerr);
    throw;
  }
  std::cerr.rdbuf(cerr);
  if (ok) return;
  std::string announced;
  for (const Ply_element& e : elements)
    announced += (announced.empty() ? "" : ", ") + e.name + " " + std::to_string(e.count);
  std::string why = negative_count ? std::string("a list has a negative count") : cgal_messages.str();
  why = why.substr(0, why.find('\n'));
  throw file_error(file, 0,
                   "cannot read the PLY elements (" + announced + ")" + (why.empty() ? "" : ": " + why) +
                       "; the file is truncated or malformed");
}

}  // namespace internal

namespace internal {

struct File_closer {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// Binary little-endian PLY with the layout mesh writers use (CGAL, Blender, MeshLab, ...): one
// element "vertex" of scalar properties among which x, y and z (float or double), then one
// element "face" of scalar properties and one list "vertex_indices" or "vertex_index" of int or
// uint, nothing else. Such a file is read here directly, into what `CGAL::IO::read_PLY()` would
// give (the same points, the same indices); any other file, or a file that ends early, is left to
// `CGAL::IO::read_PLY()` (false), for its own result and its error message. A face whose list count
// is negative or larger than the file's data could hold is an error here, naming the face.
struct Ply_binary_property {
  std::string name;
  int bytes = 0;        // of the scalar, or of the list's count
  char kind = 0;        // 'i' signed, 'u' unsigned, 'f' float
  int index_bytes = 0;  // a list: of each index (0: a scalar)
  char index_kind = 0;
};

inline bool ply_binary_type(const std::string& type, int& bytes, char& kind) {
  static const struct {
    const char *a, *b;
    int bytes;
    char kind;
  } types[] = {{"char", "int8", 1, 'i'},     {"uchar", "uint8", 1, 'u'},   {"short", "int16", 2, 'i'},
               {"ushort", "uint16", 2, 'u'}, {"int", "int32", 4, 'i'},     {"uint", "uint32", 4, 'u'},
               {"float", "float32", 4, 'f'}, {"double", "float64", 8, 'f'}};
  for (const auto& t : types)
    if (type == t.a || type == t.b) {
      bytes = t.bytes;
      kind = t.kind;
      return true;
    }
  return false;
}

inline bool all_digits(const Token& t) {
  return t.size() > 0 && std::all_of(t.begin, t.end, [](char c) { return c >= '0' && c <= '9'; });
}

// Blocks of a binary file, at least `n` bytes of them at `data()` after `want(n)`.
class Binary_blocks {
 public:
  Binary_blocks(std::FILE* file, unsigned long long bytes)
      : file_(file), bytes_(bytes), buffer_(static_cast<std::size_t>(std::min(bytes, 1ull << 22)) + 1) {}
  bool want(std::size_t n) {
    if (filled_ - position_ >= n) return true;
    if (n > bytes_) return false;  // more than the file holds: no buffer of that size
    const std::size_t rest = filled_ - position_;
    std::memmove(buffer_.data(), buffer_.data() + position_, rest);
    position_ = 0;
    filled_ = rest;
    if (buffer_.size() < n) buffer_.resize(n);
    filled_ += std::fread(buffer_.data() + filled_, 1, buffer_.size() - filled_, file_);
    return filled_ >= n;
  }
  const unsigned char* data() const { return buffer_.data() + position_; }
  void skip(std::size_t n) { position_ += n; }

 private:
  std::FILE* file_;
  unsigned long long bytes_;
  std::vector<unsigned char> buffer_;
  std::size_t position_ = 0, filled_ = 0;
};

template <typename T>
T ply_load(const unsigned char* p) {
  T t;
  std::memcpy(&t, p, sizeof(T));
  return t;
}

inline double ply_coordinate(const unsigned char* p, int bytes) {
  return bytes == 8 ? ply_load<double>(p) : static_cast<double>(ply_load<float>(p));
}

// An unsigned count, or -1 for a negative one.
inline long long ply_count(const unsigned char* p, int bytes, char kind) {
  switch (bytes) {
    case 1:
      return kind == 'u' ? ply_load<std::uint8_t>(p) : ply_load<std::int8_t>(p);
    case 2:
      return kind == 'u' ? ply_load<std::uint16_t>(p) : ply_load<std::int16_t>(p);
    default:
      return kind == 'u' ? ply_load<std::uint32_t>(p) : ply_load<std::int32_t>(p);
  }
}

template <typename Point>
bool read_binary_ply(const std::string& file, unsigned long long file_size, std::vector<Point>& points,
                     Flat_polygons& polygons) {
  const std::unique_ptr<std::FILE, File_closer> f(std::fopen(file.c_str(), "rb"));
  if (!f) return false;
  Text_lines header(f.get());
  std::vector<Token>& t = header.tokens;
  if (!header.next()) return false;
  split_tokens(header.begin(), header.end(), t);
  if (t.empty() || t[0] != "ply") return false;
  if (!header.next()) return false;
  split_tokens(header.begin(), header.end(), t);
  if (t.size() < 3 || t[0] != "format" || t[1] != "binary_little_endian") return false;
  std::vector<std::string> elements;
  std::vector<unsigned long long> counts;
  std::vector<std::vector<Ply_binary_property>> properties;
  for (;;) {
    if (!header.next()) return false;
    split_tokens(header.begin(), header.end(), t);
    if (t.empty()) return false;
    if (t[0] == "end_header") break;
    if (t[0] == "element") {
      if (t.size() < 3 || !all_digits(t[2]) || t[2].size() > 18) return false;
      elements.push_back(t[1].str());
      counts.push_back(std::stoull(t[2].str()));
      properties.emplace_back();
    } else if (t[0] == "property") {
      if (elements.empty() || t.size() < 3) return false;
      Ply_binary_property p;
      if (t[1] == "list") {
        if (t.size() < 5 || !ply_binary_type(t[2].str(), p.bytes, p.kind) || p.kind == 'f' ||
            !ply_binary_type(t[3].str(), p.index_bytes, p.index_kind) || p.index_bytes != 4 || p.index_kind == 'f')
          return false;
        p.name = t[4].str();
      } else {
        if (!ply_binary_type(t[1].str(), p.bytes, p.kind)) return false;
        p.name = t[2].str();
      }
      for (const Ply_binary_property& q : properties.back())
        if (q.name == p.name) return false;
      properties.back().push_back(p);
    } else if (t[0] != "comment" && t[0] != "obj_info") {
      return false;
    }
  }
  if (elements.size() != 2 || elements[0] != "vertex" || elements[1] != "face") return false;
  // The vertex: its record size and where x, y, z are.
  int record = 0, offset[3] = {-1, -1, -1}, bytes[3] = {0, 0, 0};
  for (const Ply_binary_property& p : properties[0]) {
    if (p.index_bytes != 0) return false;
    for (int c = 0; c < 3; ++c)
      if (p.name == std::string(1, char('x' + c))) {
        if (p.kind != 'f') return false;
        offset[c] = record;
        bytes[c] = p.bytes;
      }
    record += p.bytes;
  }
  if (offset[0] < 0 || offset[1] < 0 || offset[2] < 0) return false;
  // The face: scalars before and after one list of indices.
  int before = 0, after = 0;
  const Ply_binary_property* list = nullptr;
  for (const Ply_binary_property& p : properties[1]) {
    if (p.index_bytes != 0) {
      if (list != nullptr || (p.name != "vertex_indices" && p.name != "vertex_index")) return false;
      list = &p;
    } else {
      (list == nullptr ? before : after) += p.bytes;
    }
  }
  if (list == nullptr) return false;
  // The data starts after the header's last line, which `header` read through its buffer.
  const long data_start = header.consumed();
  if (std::fseek(f.get(), data_start, SEEK_SET) != 0) return false;
  const unsigned long long data_bytes = file_size > static_cast<unsigned long long>(data_start)
                                            ? file_size - static_cast<unsigned long long>(data_start)
                                            : 0;
  if (counts[0] > data_bytes / static_cast<unsigned long long>(record) ||
      counts[1] > data_bytes / static_cast<unsigned long long>(before + list->bytes + after))
    return false;  // a file that ends early
  Binary_blocks in(f.get(), data_bytes);
  points.clear();
  polygons.clear();
  points.reserve(static_cast<std::size_t>(counts[0]));
  for (unsigned long long v = 0; v < counts[0]; ++v) {
    if (!in.want(static_cast<std::size_t>(record))) return false;
    const unsigned char* p = in.data();
    points.emplace_back(ply_coordinate(p + offset[0], bytes[0]), ply_coordinate(p + offset[1], bytes[1]),
                        ply_coordinate(p + offset[2], bytes[2]));
    in.skip(static_cast<std::size_t>(record));
  }
  polygons.ends.reserve(static_cast<std::size_t>(counts[1]));
  polygons.indices.reserve(4 * static_cast<std::size_t>(counts[1]));
  const std::size_t head = static_cast<std::size_t>(before + list->bytes);
  for (unsigned long long i = 0; i < counts[1]; ++i) {
    if (!in.want(head)) return false;
    const long long k = ply_count(in.data() + before, list->bytes, list->kind);
    // Counts no file can hold are errors here: CGAL's reader would size its list by them (a
    // negative one throws std::length_error there, a huge one allocates that much).
    if (k < 0)
      throw file_error(file, 0,
                       "PLY face " + std::to_string(i) + ": its list '" + list->name + "' has a negative count (" +
                           std::to_string(k) + ")");
    if (static_cast<unsigned long long>(k) > data_bytes / 4)
      throw file_error(file, 0,
                       "PLY face " + std::to_string(i) + ": its list '" + list->name + "' announces " +
                           std::to_string(k) + " indices, more than the file's " + std::to_string(data_bytes) +
                           " bytes of data can hold");
    in.skip(head);
    const std::size_t n = static_cast<std::size_t>(k);
    if (!in.want(4 * n + static_cast<std::size_t>(after))) return false;
    const unsigned char* p = in.data();
    for (std::size_t j = 0; j < n; ++j)
      polygons.push_back(list->index_kind == 'u' ? static_cast<std::size_t>(ply_load<std::uint32_t>(p + 4 * j))
                                                 : static_cast<std::size_t>(ply_load<std::int32_t>(p + 4 * j)));
    polygons.end_polygon();
    in.skip(4 * n + static_cast<std::size_t>(after));
  }
  return true;
}

// `read_polygon_soup()` into a flat soup. PLY goes through CGAL's soup of vectors first.
template <typename Point>
void read_flat_polygon_soup(const std::string& file, std::vector<Point>& points, Flat_polygons& polygons) {
  check_not_directory(file);
  const std::string ext = lowercase_extension(file);
  if (ext != "off" && ext != "obj" && ext != "ply")
    throw file_error(file, 0, "unknown format '" + ext + "': qmp reads .off, .obj and .ply files");
  const unsigned long long size = checked_file_size(file);
  if (ext == "ply") {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw file_error(file, 0, "cannot open the file for reading");
    check_ply_header(in, file);
    ply_elements(in, file, size);
    if (read_binary_ply(file, size, points, polygons)) return;
    std::vector<std::vector<std::size_t>> soup;
    read_ply(in, file, size, points, soup);
    polygons.clear();
    std::size_t n = 0;
    for (const std::vector<std::size_t>& p : soup) n += p.size();
    polygons.indices.reserve(n);
    polygons.ends.reserve(soup.size());
    for (const std::vector<std::size_t>& p : soup) {
      for (const std::size_t i : p) polygons.push_back(i);
      polygons.end_polygon();
    }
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

// The mesh of a validated soup: `polygon_soup_to_polygon_mesh()` for any mesh type, ...
template <typename Point, typename PolygonMesh>
void build_quad_mesh(const std::vector<Point>& points, const std::vector<std::array<std::uint32_t, 4>>& faces,
                     std::vector<std::uint32_t>&, PolygonMesh& mesh) {
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, mesh);
}

// ... and directly for a `Surface_mesh`, from the opposite sides the validation paired, with the
// indices `polygon_soup_to_polygon_mesh()` (that is, `CGAL::Euler::add_face()` face after face)
// gives: the edges numbered as the faces first meet them, the even halfedge of an edge in the face
// that met it first, a face's halfedge its side from corner 3 to corner 0, a vertex's halfedge its
// incoming border halfedge on a border and otherwise the incoming side in the last face around it,
// the border halfedges linked around each hole (one fan per vertex: the link is unique).
// `opposite` is overwritten (with the mesh's halfedge of each side).
template <typename Point>
void build_quad_mesh(const std::vector<Point>& points, const std::vector<std::array<std::uint32_t, 4>>& faces,
                     std::vector<std::uint32_t>& opposite, CGAL::Surface_mesh<Point>& mesh) {
  using SM = CGAL::Surface_mesh<Point>;
  using V = typename SM::Vertex_index;
  using H = typename SM::Halfedge_index;
  using F = typename SM::Face_index;
  using size_type = typename SM::size_type;
  constexpr std::uint32_t border = qmp::internal::Soup_edges::border;
  const std::size_t nv = points.size(), nf = faces.size(), ns = 4 * nf;
  if (mesh.number_of_vertices() != 0 || mesh.number_of_removed_vertices() != 0 || mesh.number_of_halfedges() != 0 ||
      mesh.number_of_removed_halfedges() != 0 || mesh.number_of_faces() != 0 || mesh.number_of_removed_faces() != 0) {
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, mesh);
    return;
  }
  std::vector<bool> on_border(ns);
  std::vector<std::uint32_t>& he = opposite;  // the mesh's halfedge of each side, in place
  std::size_t ne = 0;
  for (std::size_t h = 0; h < ns; ++h) {
    const std::uint32_t o = opposite[h];
    on_border[h] = o == border;
    he[h] = o != border && o < h ? he[o] ^ 1u : static_cast<std::uint32_t>(2 * ne++);
  }
  // What add_vertex(), add_edge() and add_face() would append one at a time: default elements.
  mesh.resize(static_cast<size_type>(nv), static_cast<size_type>(ne), static_cast<size_type>(nf));
  for (std::size_t v = 0; v < nv; ++v) mesh.point(V(static_cast<size_type>(v))) = points[v];
  std::vector<std::uint32_t> vertex_halfedge(nv, border), border_out(nv, border);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::array<std::uint32_t, 4>& q = faces[f];
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t h = 4 * f + i;
      const H hh(static_cast<size_type>(he[h]));
      mesh.set_target(hh, V(static_cast<size_type>(q[(i + 1) & 3])));
      mesh.set_face(hh, F(static_cast<size_type>(f)));
      mesh.set_next(hh, H(static_cast<size_type>(he[4 * f + ((i + 1) & 3)])));
      vertex_halfedge[q[(i + 1) & 3]] = he[h];
      if (on_border[h]) {
        const H b(static_cast<size_type>(he[h] ^ 1u));  // q[i+1] -> q[i]
        mesh.set_target(b, V(static_cast<size_type>(q[i])));
        border_out[q[(i + 1) & 3]] = he[h] ^ 1u;
      }
    }
    mesh.set_halfedge(F(static_cast<size_type>(f)), H(static_cast<size_type>(he[4 * f + 3])));
  }
  for (std::size_t h = 0; h < ns; ++h) {
    if (!on_border[h]) continue;
    const std::uint32_t v = faces[h >> 2][h & 3];  // the target of the border halfedge
    mesh.set_next(H(static_cast<size_type>(he[h] ^ 1u)), H(static_cast<size_type>(border_out[v])));
    vertex_halfedge[v] = he[h] ^ 1u;
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (vertex_halfedge[v] != border)
      mesh.set_halfedge(V(static_cast<size_type>(v)), H(static_cast<size_type>(vertex_halfedge[v])));
}

}  // namespace internal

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

}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_READ_QUAD_MESH_H
