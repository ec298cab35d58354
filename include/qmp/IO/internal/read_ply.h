// PLY, read here in all its formats (ascii, binary_little_endian, binary_big_endian) and layouts:
// elements in any order, the ones other than "vertex" and "face" skipped, scalars and lists of any
// type, the face's list "vertex_indices" (or "vertex_index") of any integer type. CGAL 5.5's reader,
// which this replaces, trusted the file: a property before any element, integer coordinates, a
// negative list count or a huge one crashed it or made it allocate what the count said, and a
// header line it did not know was skipped, the records after it misread. Here the header is checked
// line by line, a list count no file could hold is an error naming the record before anything is
// allocated, and every other error gives the record, and in ASCII the line, where the file is wrong.
// The result is what `CGAL::IO::read_PLY()` gives for a file both read (tests compare the two).
#ifndef QMP_IO_INTERNAL_READ_PLY_H
#define QMP_IO_INTERNAL_READ_PLY_H

#include <qmp/IO/internal/Flat_polygons.h>
#include <qmp/IO/internal/Mesh_file.h>
#include <qmp/IO/internal/Ply_header.h>
#include <qmp/IO/internal/Text_lines.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace qmp {
namespace IO {
namespace internal {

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

}  // namespace internal
}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_INTERNAL_READ_PLY_H
