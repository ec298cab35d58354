/// \file exceptions.h
/// \ingroup PkgQmpTypes
/// The exceptions of qmp.
#ifndef QMP_EXCEPTIONS_H
#define QMP_EXCEPTIONS_H

#include <cstddef>
#include <stdexcept>
#include <string>

namespace qmp {

/// Thrown for input that qmp cannot partition. `what()` is a one-line message naming the first
/// offending element; `element()` and `index()` give it in machine-readable form.
class Invalid_mesh_error : public std::runtime_error {
 public:
  enum class Element { mesh, vertex, face, edge, file };

  Invalid_mesh_error(const std::string& message, Element element = Element::mesh, std::size_t index = 0)
      : std::runtime_error(message), element_(element), index_(index) {}

  Element element() const { return element_; }
  std::size_t index() const { return index_; }

 private:
  Element element_;
  std::size_t index_;
};

/// Thrown when an algorithm cannot reach a valid partition (it never returns an invalid one).
class Partition_failure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace qmp

#endif  // QMP_EXCEPTIONS_H
