// What every reader of a mesh file needs of the file as a whole: errors that name it (and the
// line), its format, its size and the checks that give a missing file or a folder their own
// message, and allocations bounded by that size.
#ifndef QMP_IO_INTERNAL_MESH_FILE_H
#define QMP_IO_INTERNAL_MESH_FILE_H

#include <qmp/exceptions.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>

namespace qmp {
namespace IO {
namespace internal {

// The error of a file: "file:line: what", or "file: what" for line 0 (the file as a whole, or a
// binary record that has no line).
inline Invalid_mesh_error file_error(const std::string& file, std::size_t line, const std::string& what) {
  std::ostringstream out;
  out << file;
  if (line > 0) out << ":" << line;
  out << ": " << what;
  return Invalid_mesh_error(out.str(), Invalid_mesh_error::Element::file, line);
}

// What to reserve for `count` items of at least `bytes` bytes each in a file of `file_size` bytes.
inline std::size_t bounded_reserve(long long count, unsigned long long bytes, unsigned long long file_size) {
  return static_cast<std::size_t>(
      std::min<unsigned long long>(static_cast<unsigned long long>(count), file_size / bytes + 1));
}

// Closes a file held by a `std::unique_ptr`, on every path out of a reader.
struct File_closer {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// The extension of `file` in lower case, which chooses the reader ("" when there is none).
inline std::string lowercase_extension(const std::string& file) {
  const std::size_t dot = file.find_last_of('.');
  if (dot == std::string::npos || (file.find_last_of('/') != std::string::npos && dot < file.find_last_of('/')))
    return std::string();
  std::string ext = file.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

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
}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_INTERNAL_MESH_FILE_H
