// The partitioned mesh written to a file (`qmp partition -o`): PLY, OFF, OBJ and VTU, with the
// patch of every face, through one buffer.
#include "cli_common.h"

#include <boost/endian/conversion.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace qmp_cli {

Mesh_format mesh_format(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".ply") return Mesh_format::ply;
  if (ext == ".off") return Mesh_format::off;
  if (ext == ".obj") return Mesh_format::obj;
  if (ext == ".vtu") return Mesh_format::vtu;
  throw Usage_error("output " + file + ": unknown mesh format '" + ext + "' (qmp writes .off, .obj, .ply and .vtu)");
}

namespace {

// The mesh files are written through a buffer of about a megabyte, numbers with std::to_chars:
// the shortest decimal form that reads back to the same double (exact, and 5-10x faster than a
// stream with precision 17, which was most of `qmp partition`'s time at a million quads).
class Buffered_output {
 public:
  explicit Buffered_output(std::ostream& out) : out_(out) { buffer_.reserve(capacity + 256); }
  ~Buffered_output() { flush(); }
  void text(const char* s, std::size_t n) {
    buffer_.append(s, n);
    if (buffer_.size() >= capacity) flush();
  }
  void text(const std::string& s) { text(s.data(), s.size()); }
  void character(char c) {
    buffer_.push_back(c);
    if (buffer_.size() >= capacity) flush();
  }
  template <typename Number>
  void number(Number x) {
    char digits[40];
    const std::to_chars_result r = std::to_chars(digits, digits + sizeof digits, x);
    text(digits, static_cast<std::size_t>(r.ptr - digits));
  }
  // The bytes of `x` as they are in memory (binary PLY in the machine's byte order).
  template <typename T>
  void binary(const T& x) {
    text(reinterpret_cast<const char*>(&x), sizeof x);
  }
  void flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

 private:
  static constexpr std::size_t capacity = std::size_t(1) << 20;
  std::ostream& out_;
  std::string buffer_;
};

constexpr bool little_endian() { return boost::endian::order::native == boost::endian::order::little; }

// Base64 (RFC 4648), as VTK's XML files hold binary data inline.
class Base64_output {
 public:
  explicit Base64_output(Buffered_output& out) : out_(out) {}
  ~Base64_output() { finish(); }
  template <typename T>
  void binary(const T& x) {
    const unsigned char* bytes = reinterpret_cast<const unsigned char*>(&x);
    for (std::size_t k = 0; k < sizeof x; ++k) byte(bytes[k]);
  }
  // the last group, padded with '='
  void finish() {
    if (held_ == 0) return;
    const unsigned v = group_ << (8 * (3 - held_));
    for (int k = 0; k < 4; ++k) out_.character(k <= held_ ? digit(v >> (18 - 6 * k)) : '=');
    held_ = 0;
    group_ = 0;
  }

 private:
  static char digit(unsigned six) {
    return "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/"[six & 63];
  }
  void byte(unsigned char b) {
    group_ = (group_ << 8) | b;
    if (++held_ == 3) {
      for (int k = 0; k < 4; ++k) out_.character(digit(group_ >> (18 - 6 * k)));
      held_ = 0;
      group_ = 0;
    }
  }
  Buffered_output& out_;
  unsigned group_ = 0;
  int held_ = 0;
};

// One VTK XML DataArray of `count` values of the type named `type`, base64 of an 8-byte byte count
// then the values, each written by `value(i, base64)`. One component is VTK's default, unsaid, so
// that readers (meshio) give a flat array.
template <typename Value>
void vtk_data_array(Buffered_output& out, const char* type, const char* name, int components, std::size_t count,
                    std::size_t bytes_per_value, Value value) {
  out.text(std::string("<DataArray type=\"") + type + "\" Name=\"" + name + "\"" +
           (components > 1 ? " NumberOfComponents=\"" + std::to_string(components) + "\"" : std::string()) +
           " format=\"binary\">\n");
  {
    Base64_output base64(out);
    base64.binary(static_cast<std::uint64_t>(count * bytes_per_value));
    for (std::size_t i = 0; i < count; ++i) value(i, base64);
  }
  out.text("\n</DataArray>\n");
}

void write_point(Buffered_output& out, const Mesh::Point& p) {
  out.number(p.x());
  out.character(' ');
  out.number(p.y());
  out.character(' ');
  out.number(p.z());
  out.character('\n');
}

}  // namespace

void write_patch_mesh(const std::string& path, const std::string& target, Mesh_format format, const Mesh& mesh,
                      const std::vector<int>& face_patch) {
  std::ofstream stream(path, std::ios::binary);
  if (!stream) throw Output_error("cannot write " + target + ": " + std::strerror(errno));
  // the palette once: patch ids are 0 .. patches - 1
  const int patches = face_patch.empty() ? 0 : *std::max_element(face_patch.begin(), face_patch.end()) + 1;
  std::vector<CGAL::IO::Color> colour(static_cast<std::size_t>(std::max(patches, 0)));
  for (int p = 0; p < patches; ++p) colour[static_cast<std::size_t>(p)] = patch_colour(static_cast<std::size_t>(p));
  {
    Buffered_output out(stream);
    if (format == Mesh_format::ply) {
      // Binary PLY (smaller, exact, what MeshLab, Blender and CGAL read), with the face properties
      // `patch` and the colour that CGAL::IO::read_PLY reads into "f:patch" and "f:color".
      out.text("ply\nformat " + std::string(little_endian() ? "binary_little_endian" : "binary_big_endian") +
               " 1.0\ncomment qmp partition: the face property patch is the patch id\nelement vertex " +
               std::to_string(num_vertices(mesh)) +
               "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
               std::to_string(num_faces(mesh)) +
               "\nproperty list uchar int vertex_indices\nproperty int patch\nproperty uchar red\n"
               "property uchar green\nproperty uchar blue\nproperty uchar alpha\nend_header\n");
      // one record per element, appended whole (the same bytes as field after field)
      for (Mesh::Vertex_index v : vertices(mesh)) {
        const auto& p = mesh.point(v);
        const double xyz[3] = {static_cast<double>(p.x()), static_cast<double>(p.y()), static_cast<double>(p.z())};
        out.binary(xyz);
      }
      std::vector<std::int32_t> corners;
      for (Mesh::Face_index f : faces(mesh)) {
        corners.clear();
        for (Mesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh))
          corners.push_back(static_cast<std::int32_t>(static_cast<std::size_t>(v)));
        out.binary(static_cast<unsigned char>(corners.size()));  // degree(f, mesh)
        out.text(reinterpret_cast<const char*>(corners.data()), corners.size() * sizeof(std::int32_t));
        const int patch = face_patch[f];
        const CGAL::IO::Color& c = colour[static_cast<std::size_t>(patch)];
        out.binary(static_cast<std::int32_t>(patch));
        const unsigned char rgba[4] = {c.r(), c.g(), c.b(), static_cast<unsigned char>(255)};
        out.binary(rgba);
      }
    } else if (format == Mesh_format::off) {
      // OFF has no named face properties: the patch is the face's colour (0..255 per channel)
      out.text("OFF\n" + std::to_string(num_vertices(mesh)) + " " + std::to_string(num_faces(mesh)) + " 0\n");
      for (Mesh::Vertex_index v : vertices(mesh)) write_point(out, mesh.point(v));
      for (Mesh::Face_index f : faces(mesh)) {
        out.number(static_cast<unsigned>(degree(f, mesh)));
        for (Mesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh)) {
          out.character(' ');
          out.number(static_cast<std::size_t>(v));
        }
        const CGAL::IO::Color& c = colour[static_cast<std::size_t>(face_patch[f])];
        for (unsigned char channel : {c.r(), c.g(), c.b()}) {
          out.character(' ');
          out.number(static_cast<unsigned>(channel));
        }
        out.character('\n');
      }
    } else if (format == Mesh_format::obj) {
      // OBJ: one group per patch, its faces together (in the file's order within the patch)
      out.text("# qmp partition: the faces of patch N are in group patch_N\n");
      for (Mesh::Vertex_index v : vertices(mesh)) {
        out.text("v ", 2);
        write_point(out, mesh.point(v));
      }
      std::vector<std::vector<Mesh::Face_index>> faces_of(colour.size());
      for (Mesh::Face_index f : faces(mesh)) faces_of[static_cast<std::size_t>(face_patch[f])].push_back(f);
      for (std::size_t p = 0; p < faces_of.size(); ++p) {
        if (faces_of[p].empty()) continue;
        out.text("g patch_", 8);
        out.number(p);
        out.character('\n');
        for (Mesh::Face_index f : faces_of[p]) {
          out.character('f');
          for (Mesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh)) {
            out.character(' ');
            out.number(static_cast<std::size_t>(v) + 1);
          }
          out.character('\n');
        }
      }
    } else {
      // VTK XML UnstructuredGrid (ParaView, meshio): the quads as VTK_QUAD cells, the patch as the
      // cell data `patch`, every array base64 binary in the machine's byte order, points exact
      std::vector<Mesh::Vertex_index> corner;
      for (Mesh::Face_index f : faces(mesh))
        for (Mesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh)) corner.push_back(v);
      const std::vector<Mesh::Face_index> cells(faces(mesh).begin(), faces(mesh).end());
      out.text(std::string("<?xml version=\"1.0\"?>\n<!-- qmp partition: the cell data patch is the patch id -->\n"
                           "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"") +
               (little_endian() ? "LittleEndian" : "BigEndian") +
               "\" header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"" +
               std::to_string(num_vertices(mesh)) + "\" NumberOfCells=\"" + std::to_string(cells.size()) +
               "\">\n<Points>\n");
      const std::vector<Mesh::Vertex_index> points(vertices(mesh).begin(), vertices(mesh).end());
      vtk_data_array(out, "Float64", "Points", 3, points.size(), 24, [&](std::size_t i, Base64_output& b) {
        const auto& p = mesh.point(points[i]);
        for (double x : {static_cast<double>(p.x()), static_cast<double>(p.y()), static_cast<double>(p.z())})
          b.binary(x);
      });
      out.text("</Points>\n<Cells>\n");
      vtk_data_array(out, "Int64", "connectivity", 1, corner.size(), 8, [&](std::size_t i, Base64_output& b) {
        b.binary(static_cast<std::int64_t>(static_cast<std::size_t>(corner[i])));
      });
      std::vector<std::int64_t> offset;  // the end of each cell's corners
      for (Mesh::Face_index f : cells)
        offset.push_back((offset.empty() ? 0 : offset.back()) + static_cast<std::int64_t>(degree(f, mesh)));
      vtk_data_array(out, "Int64", "offsets", 1, offset.size(), 8,
                     [&](std::size_t i, Base64_output& b) { b.binary(offset[i]); });
      const unsigned char vtk_quad = 9;
      vtk_data_array(out, "UInt8", "types", 1, cells.size(), 1,
                     [&](std::size_t, Base64_output& b) { b.binary(vtk_quad); });
      out.text("</Cells>\n<CellData Scalars=\"patch\">\n");
      vtk_data_array(out, "Int32", "patch", 1, cells.size(), 4, [&](std::size_t i, Base64_output& b) {
        b.binary(static_cast<std::int32_t>(face_patch[cells[i]]));
      });
      out.text("</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    }
  }
  stream.flush();
  if (!stream) throw Output_error("cannot write " + target + ": " + std::strerror(errno));
}

CGAL::IO::Color patch_colour(std::size_t patch) {
  // golden-ratio steps of hue
  const double h = std::fmod(0.1 + 0.618033988749895 * static_cast<double>(patch), 1.0) * 6.0;
  const double s = 0.55, v = 0.95, c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  auto byte = [&](double t) { return static_cast<unsigned char>(std::lround(255 * (t + m))); };
  return CGAL::IO::Color(byte(r), byte(g), byte(b));
}

}  // namespace qmp_cli
