// The header of a PLY file: its format, its elements and their properties, checked line by line
// (read_ply.h says why).
#ifndef QMP_IO_INTERNAL_PLY_HEADER_H
#define QMP_IO_INTERNAL_PLY_HEADER_H

#include <qmp/IO/internal/Mesh_file.h>
#include <qmp/IO/internal/Text_lines.h>

#include <string>
#include <unordered_set>
#include <vector>

namespace qmp {
namespace IO {
namespace internal {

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

}  // namespace internal
}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_INTERNAL_PLY_HEADER_H
