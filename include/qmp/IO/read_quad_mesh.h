// Reading quad meshes from OFF, OBJ and PLY files, with errors that say where the file is wrong.
//
// CGAL's soup readers answer a malformed file with `false` and nothing more; a user with a
// 50,000-face file needs to know which line and which element. So the three formats are parsed
// here: OFF and OBJ with line numbers, PLY (ASCII or binary, either byte order) with its header
// lines and record numbers (why not through `CGAL::IO::read_PLY`: see `read_ply()`). Whatever the
// format, the soup is then checked by `validate_quad_soup()` and only a valid soup becomes a mesh,
// with vertices and faces in the file's order.
//
// Speed: the text is read in blocks and split into lines and tokens in place (no stream, no string
// per line), the faces go into one flat array (no vector per face), and a `CGAL::Surface_mesh` is
// built directly from the opposite sides the validation found, with the very halfedge, edge and
// vertex indices `polygon_soup_to_polygon_mesh()` gives (other meshes go through that function).
#ifndef QMP_IO_READ_QUAD_MESH_H
#define QMP_IO_READ_QUAD_MESH_H

#include <qmp/validate_quad_mesh.h>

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
#include <iterator>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_set>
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
// ends; `bounded_reserve` keeps its allocation within what the file can hold.)
inline void check_off_counts(const std::string& file, std::size_t line, long long nv, long long nf,
                             unsigned long long file_size) {
  if (static_cast<unsigned long long>(nv) <= file_size && static_cast<unsigned long long>(nf) <= file_size) return;
  std::ostringstream out;
  out << "the header announces " << nv << " vertices and " << nf << " faces, more than a file of " << file_size
      << " bytes can hold";
  throw file_error(file, line, out.str());
}

// What to reserve for `count` items of at least `bytes` bytes each in a file of `file_size` bytes.
inline std::size_t bounded_reserve(long long count, unsigned long long bytes, unsigned long long file_size) {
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

}  // namespace internal

namespace internal {

struct File_closer {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// PLY, read here in all its formats (ascii, binary_little_endian, binary_big_endian) and layouts:
// elements in any order, the ones other than "vertex" and "face" skipped, scalars and lists of any
// type, the face's list "vertex_indices" (or "vertex_index") of any integer type. CGAL 5.5's reader,
// which this replaces, trusted the file: a property before any element, integer coordinates, a
// negative list count or a huge one crashed it or made it allocate what the count said, and a
// header line it did not know was skipped, the records after it misread. Here the header is checked
// line by line, a list count no file could hold is an error naming the record before anything is
// allocated, and every other error gives the record, and in ASCII the line, where the file is wrong.
// The result is what `CGAL::IO::read_PLY()` gives for a file both read (tests compare the two).
struct Ply_property {
  std::string name;
  int bytes = 0;       // of the scalar, or of the list's count
  char kind = 0;       // 'i' signed, 'u' unsigned, 'f' float
  int item_bytes = 0;  // a list: of each item (0: a scalar)
  char item_kind = 0;
  bool is_list() const { return item_bytes != 0; }
};

struct Ply_element {
  std::string name;
  unsigned long long count = 0;
  std::vector<Ply_property> properties;
};

inline bool ply_type(const std::string& type, int& bytes, char& kind) {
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

// Text of the file as a message shows it: at most `limit` bytes, unprintable ones as '?'.
inline std::string printable(const std::string& text, std::size_t limit = 32) {
  std::string shown;
  for (unsigned char c : text.substr(0, limit)) shown += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  return shown;
}

// The header of a PLY file, read through `in` up to its "end_header" line included. The element
// counts are checked against the file's size (every record takes at least one byte), so that a
// header announcing more than the file holds is an error naming the element, not an allocation.
inline std::vector<Ply_element> read_ply_header(Text_lines& in, const std::string& file, unsigned long long file_size,
                                                char& format) {
  std::vector<Token>& t = in.tokens;
  if (!in.next() || (split_tokens(in.begin(), in.end(), t), t.empty()) || t[0] != "ply")
    throw file_error(file, 1, "not a PLY file: its first line should be 'ply'");
  std::vector<Ply_element> elements;
  // the names met so far (sets: a header may hold as many lines as the file has bytes to spare)
  std::unordered_set<std::string> element_names, property_names;
  format = 0;
  for (;;) {
    if (!in.next()) throw file_error(file, in.line_number, "the PLY header has no 'end_header'");
    split_tokens(in.begin(), in.end(), t);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    const std::size_t line = in.line_number;
    if (t[0] == "end_header") break;
    if (t[0] == "format") {
      if (t.size() < 2 || format != 0) throw file_error(file, line, "PLY header: a second or empty 'format' line");
      if (t[1] == "ascii")
        format = 'a';
      else if (t[1] == "binary_little_endian")
        format = 'l';
      else if (t[1] == "binary_big_endian")
        format = 'b';
      else
        throw file_error(file, line, "PLY header: unknown format '" + printable(t[1].str()) + "'");
    } else if (t[0] == "element") {
      long long count = -1;
      if (t.size() < 3 || !parse_index(t[2], count) || count < 0)
        throw file_error(file, line, "PLY element without a count: '" + printable(in.line(), 80) + "'");
      const std::string name = t[1].str();
      if (!element_names.insert(name).second)
        throw file_error(file, line, "PLY header: a second element '" + printable(name) + "'");
      property_names.clear();
      if (static_cast<unsigned long long>(count) > file_size)
        throw file_error(file, line,
                         "PLY element '" + printable(name) + "' announces " + std::to_string(count) +
                             " items, more than a file of " + std::to_string(file_size) + " bytes can hold");
      elements.push_back({name, static_cast<unsigned long long>(count), {}});
    } else if (t[0] == "property") {
      if (elements.empty()) throw file_error(file, line, "PLY header: a property before any element");
      Ply_property p;
      const bool list = t.size() > 1 && t[1] == "list";
      if (t.size() < (list ? 5u : 3u))
        throw file_error(file, line, "PLY header: an incomplete property: '" + printable(in.line(), 80) + "'");
      const std::string type = t[1].str();  // "list" for a list
      p.name = t[list ? 4 : 2].str();
      if (list) {
        if (!ply_type(t[2].str(), p.bytes, p.kind) || p.kind == 'f')
          throw file_error(file, line,
                           "PLY header: list count type '" + printable(t[2].str()) + "' is not an integer type");
        if (!ply_type(t[3].str(), p.item_bytes, p.item_kind))
          throw file_error(file, line, "PLY header: unknown type '" + printable(t[3].str()) + "'");
      } else if (!ply_type(type, p.bytes, p.kind)) {
        throw file_error(file, line, "PLY header: unknown type '" + printable(type) + "'");
      }
      Ply_element& e = elements.back();
      if (!property_names.insert(p.name).second)
        throw file_error(
            file, line,
            "PLY header: a second property '" + printable(p.name) + "' in element '" + printable(e.name) + "'");
      if (e.name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z") && (list || p.kind != 'f'))
        throw file_error(file, line,
                         "PLY header: vertex coordinate '" + p.name + "' of type '" + printable(type) +
                             "'; qmp reads float and double");
      if (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index") && (!list || p.item_kind == 'f'))
        throw file_error(file, line,
                         "PLY header: face property '" + p.name + "' should be a list of integers, it is '" +
                             printable(in.line(), 80) + "'");
      e.properties.push_back(p);
    } else {
      // CGAL's reader skipped a line it did not know, so that a damaged keyword ("prope?ty") would
      // silently drop a property and misread every record after it
      throw file_error(file, line, "PLY header: '" + printable(t[0].str()) + "' is not a header keyword");
    }
  }
  if (format == 0) throw file_error(file, in.line_number, "the PLY header has no 'format' line");
  return elements;
}

// A scalar of a binary PLY, of `bytes` bytes and `kind` 'i', 'u' or 'f', its bytes reversed when
// the file's byte order is not the machine's.
template <typename T>
T ply_load(const unsigned char* p, bool reversed) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (reversed) std::reverse(b, b + sizeof(T));
  T t;
  std::memcpy(&t, b, sizeof(T));
  return t;
}

inline double ply_real(const unsigned char* p, int bytes, bool reversed) {
  return bytes == 8 ? ply_load<double>(p, reversed) : static_cast<double>(ply_load<float>(p, reversed));
}

inline long long ply_integer(const unsigned char* p, int bytes, char kind, bool reversed) {
  // each branch its own conversion: `kind == 'u' ? uint32 : int32` would be unsigned, -1 read as 2^32 - 1
  if (kind == 'u') {
    if (bytes == 1) return ply_load<std::uint8_t>(p, reversed);
    if (bytes == 2) return ply_load<std::uint16_t>(p, reversed);
    return ply_load<std::uint32_t>(p, reversed);
  }
  if (bytes == 1) return ply_load<std::int8_t>(p, reversed);
  if (bytes == 2) return ply_load<std::int16_t>(p, reversed);
  return ply_load<std::int32_t>(p, reversed);
}

inline bool machine_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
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

// What a reader of PLY records does with each property: a coordinate, the face's indices, or
// nothing.
struct Ply_roles {
  std::vector<int> coordinate;  // per vertex property: 0, 1, 2 for x, y, z, else -1
  std::size_t index_list = 0;   // the face property that holds the indices
};

inline Invalid_mesh_error ply_record_error(const std::string& file, std::size_t line, const Ply_element& e,
                                           unsigned long long i, const std::string& what) {
  return file_error(file, line, "PLY " + printable(e.name) + " " + std::to_string(i) + ": " + what);
}

inline std::string ply_negative_count(const Ply_property& p, long long n) {
  return "its list '" + printable(p.name) + "' has a negative count (" + std::to_string(n) + ")";
}

inline std::string ply_not_an_index(long long index) { return "'" + std::to_string(index) + "' is not a vertex index"; }

inline std::string ply_ends_early(const Ply_element& e) {
  return "the file ends in the middle of it (the header announces " + std::to_string(e.count) +
         " of them); it is truncated or malformed";
}

template <typename Point>
void read_ply_binary(std::FILE* f, long data_start, const std::string& file, unsigned long long file_size,
                     bool reversed, const std::vector<Ply_element>& elements, const Ply_roles& roles,
                     std::vector<Point>& points, Flat_polygons& polygons) {
  if (std::fseek(f, data_start, SEEK_SET) != 0) throw file_error(file, 0, "cannot seek to the PLY data");
  const unsigned long long data_bytes = file_size > static_cast<unsigned long long>(data_start)
                                            ? file_size - static_cast<unsigned long long>(data_start)
                                            : 0;
  Binary_blocks in(f, data_bytes);
  for (const Ply_element& e : elements) {
    const bool vertex = e.name == "vertex", face = e.name == "face";
    std::size_t fixed = 0;  // the record's size when it has no list
    bool has_list = false;
    for (const Ply_property& p : e.properties) {
      fixed += static_cast<std::size_t>(p.bytes);
      has_list = has_list || p.is_list();
    }
    if (!has_list && fixed == 0) continue;  // records of no bytes
    const std::size_t most =
        bounded_reserve(static_cast<long long>(e.count), std::max<std::size_t>(fixed, 1), data_bytes);
    if (vertex) points.reserve(most);
    if (face) {
      polygons.ends.reserve(most);
      polygons.indices.reserve(4 * most);
    }
    double xyz[3] = {0, 0, 0};
    for (unsigned long long i = 0; i < e.count; ++i) {
      if (!has_list) {  // one read of the whole record
        if (!in.want(fixed)) throw ply_record_error(file, 0, e, i, ply_ends_early(e));
        if (vertex) {
          const unsigned char* p = in.data();
          for (std::size_t k = 0; k < e.properties.size(); ++k) {
            if (roles.coordinate[k] >= 0) xyz[roles.coordinate[k]] = ply_real(p, e.properties[k].bytes, reversed);
            p += e.properties[k].bytes;
          }
          points.emplace_back(xyz[0], xyz[1], xyz[2]);
        }
        in.skip(fixed);
        continue;
      }
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Ply_property& p = e.properties[k];
        const std::size_t bytes = static_cast<std::size_t>(p.bytes);
        if (!in.want(bytes)) throw ply_record_error(file, 0, e, i, ply_ends_early(e));
        if (!p.is_list()) {
          if (vertex && roles.coordinate[k] >= 0) xyz[roles.coordinate[k]] = ply_real(in.data(), p.bytes, reversed);
          in.skip(bytes);
          continue;
        }
        const bool indices = face && k == roles.index_list;
        const long long n = ply_integer(in.data(), p.bytes, p.kind, reversed);
        // Counts no file can hold are errors before anything is sized by them
        if (n < 0) throw ply_record_error(file, 0, e, i, ply_negative_count(p, n));
        if (static_cast<unsigned long long>(n) > data_bytes / static_cast<unsigned long long>(p.item_bytes))
          throw ply_record_error(file, 0, e, i,
                                 "its list '" + printable(p.name) + "' announces " + std::to_string(n) +
                                     (indices ? " indices" : " items") + ", more than the file's " +
                                     std::to_string(data_bytes) + " bytes of data can hold");
        in.skip(bytes);
        const std::size_t items = static_cast<std::size_t>(n) * static_cast<std::size_t>(p.item_bytes);
        if (!in.want(items)) throw ply_record_error(file, 0, e, i, ply_ends_early(e));
        if (indices) {
          const unsigned char* q = in.data();
          for (long long j = 0; j < n; ++j, q += p.item_bytes) {
            const long long index = ply_integer(q, p.item_bytes, p.item_kind, reversed);
            if (index < 0) throw ply_record_error(file, 0, e, i, ply_not_an_index(index));
            polygons.push_back(static_cast<std::size_t>(index));
          }
          polygons.end_polygon();
        }
        in.skip(items);
      }
      if (vertex) points.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
  }
}

template <typename Point>
void read_ply_ascii(Text_lines& in, const std::string& file, unsigned long long file_size,
                    const std::vector<Ply_element>& elements, const Ply_roles& roles, std::vector<Point>& points,
                    Flat_polygons& polygons) {
  // A record starts on a new line and may go on over the next ones; values left on its last line
  // mean the records and the header disagree.
  std::vector<Token>& t = in.tokens;
  std::size_t next = 0;  // in `t`
  t.clear();
  for (const Ply_element& e : elements) {
    const bool vertex = e.name == "vertex", face = e.name == "face";
    // every value takes at least two bytes ("0 ")
    const std::size_t most =
        bounded_reserve(static_cast<long long>(e.count), 2 * std::max<std::size_t>(e.properties.size(), 1), file_size);
    if (vertex) points.reserve(most);
    if (face) {
      polygons.ends.reserve(most);
      polygons.indices.reserve(4 * most);
    }
    for (unsigned long long i = 0; i < e.count; ++i) {
      auto value = [&]() -> const Token& {
        while (next == t.size()) {
          if (!in.next_with_tokens()) throw ply_record_error(file, in.line_number, e, i, ply_ends_early(e));
          next = 0;
        }
        return t[next++];
      };
      auto integer = [&](const Ply_property& p, const char* what) {
        const Token& v = value();
        long long n = 0;
        if (!parse_index(v, n) || v.end != std::find(v.begin, v.end, '/'))
          throw ply_record_error(file, in.line_number, e, i,
                                 std::string(what) + " of '" + printable(p.name) + "' should be an integer, it is '" +
                                     printable(v.str()) + "'");
        return n;
      };
      double xyz[3] = {0, 0, 0};
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Ply_property& p = e.properties[k];
        if (!p.is_list()) {
          const Token& v = value();
          if (vertex && roles.coordinate[k] >= 0 && !parse_double(v, xyz[roles.coordinate[k]]))
            throw ply_record_error(
                file, in.line_number, e, i,
                "coordinate '" + p.name + "' should be a number, it is '" + printable(v.str()) + "'");
          continue;
        }
        const bool indices = face && k == roles.index_list;
        const long long n = integer(p, "the count");
        if (n < 0) throw ply_record_error(file, in.line_number, e, i, ply_negative_count(p, n));
        for (long long j = 0; j < n; ++j) {
          if (!indices) {
            value();
            continue;
          }
          const long long index = integer(p, "an index");
          if (index < 0) throw ply_record_error(file, in.line_number, e, i, ply_not_an_index(index));
          polygons.push_back(static_cast<std::size_t>(index));
        }
        if (indices) polygons.end_polygon();
      }
      if (vertex) points.emplace_back(xyz[0], xyz[1], xyz[2]);
      if (next != t.size())
        throw ply_record_error(file, in.line_number, e, i,
                               "the line holds more values than the header's " + std::to_string(e.properties.size()) +
                                   " properties of '" + printable(e.name) + "'");
    }
  }
}

// A PLY file into a soup. \throws Invalid_mesh_error naming the header line or the record.
template <typename Point>
void read_ply(const std::string& file, unsigned long long file_size, std::vector<Point>& points,
              Flat_polygons& polygons) {
  const std::unique_ptr<std::FILE, File_closer> f(std::fopen(file.c_str(), "rb"));
  if (!f) throw file_error(file, 0, "cannot open the file for reading");
  Text_lines in(f.get());
  char format = 0;
  const std::vector<Ply_element> elements = read_ply_header(in, file, file_size, format);
  Ply_roles roles;
  const Ply_element* vertex = nullptr;
  const Ply_element* face = nullptr;
  for (const Ply_element& e : elements) {
    if (e.name == "vertex") vertex = &e;
    if (e.name == "face") face = &e;
  }
  if (vertex == nullptr) throw file_error(file, 0, "the PLY header has no element 'vertex'");
  if (face == nullptr) throw file_error(file, 0, "the PLY header has no element 'face'");
  bool seen[3] = {false, false, false};
  for (const Ply_property& p : vertex->properties) {
    const int c = p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z' ? p.name[0] - 'x' : -1;
    roles.coordinate.push_back(c);
    if (c >= 0) seen[c] = true;
  }
  for (int c = 0; c < 3; ++c)
    if (!seen[c])
      throw file_error(file, 0, std::string("the PLY element 'vertex' has no property '") + char('x' + c) + "'");
  roles.index_list = face->properties.size();
  for (std::size_t k = 0; k < face->properties.size(); ++k)
    if (face->properties[k].name == "vertex_indices" || face->properties[k].name == "vertex_index")
      roles.index_list = k;
  if (roles.index_list == face->properties.size())
    throw file_error(file, 0, "the PLY element 'face' has no list 'vertex_indices'");
  points.clear();
  polygons.clear();
  if (format == 'a')
    read_ply_ascii(in, file, file_size, elements, roles, points, polygons);
  else
    read_ply_binary(f.get(), in.consumed(), file, file_size, (format == 'l') != machine_is_little_endian(), elements,
                    roles, points, polygons);
}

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
