// The logic of the fuzz target, shared by the libFuzzer target (fuzz_readers.cpp) and the replay
// test of the regular build (test_fuzz_replay.cpp), so that an input that once failed keeps being
// run even without clang.
//
// The bytes are given to each reader (OFF, OBJ, PLY) through the public `qmp::IO::read_quad_mesh()`.
// An input a reader rejects must be rejected with `qmp::Invalid_mesh_error` and nothing else (no
// other exception, no crash, no leak). An input a reader accepts is partitioned by every method
// (mcg, sc, pf, fc, and fc with flat path removal), each through the one-call function and through
// the staged class, and every result must pass `qmp::check_structured_partition()` (with the paths
// for the staged class), and both ways must give the same patches.
#ifndef QMP_TEST_FUZZ_PARTITION_H
#define QMP_TEST_FUZZ_PARTITION_H

#include <qmp/IO/read_quad_mesh.h>
#include <qmp/Motorcycle_graph.h>
#include <qmp/exceptions.h>
#include <qmp/is_structured_partition.h>
#include <qmp/partition_quad_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace qmp_fuzz {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

/// What one input did: `failure` is empty when every property held.
struct Outcome {
  int accepted = 0;     ///< how many of the three readers accepted the bytes
  std::string failure;  ///< the first property that failed, with the format and method
};

namespace internal {

struct Method_case {
  const char* name;
  qmp::Method method;
  bool remove_flat;
};

inline const Method_case (&method_cases())[5] {
  static const Method_case cases[5] = {{"mcg", qmp::Method::mcg, false},
                                       {"sc", qmp::Method::sc, false},
                                       {"pf", qmp::Method::pf, false},
                                       {"fc", qmp::Method::fc, false},
                                       {"fc --remove-flat", qmp::Method::fc, true}};
  return cases;
}

// The staged class, stage by stage as README.md shows it, for `c`; labels by face index.
inline qmp::Partition_check staged(Mesh& mesh, const Method_case& c, std::vector<std::size_t>& labels) {
  qmp::Motorcycle_graph<Mesh> mg(mesh);
  mg.add_extraordinary_seeds();
  if (c.method == qmp::Method::fc) mg.add_feature_curves();
  if (c.method == qmp::Method::mcg)
    mg.trace();
  else
    mg.trace(qmp::Dihedral_speed());
  mg.cut_non_disk_regions();
  if (c.method == qmp::Method::pf || c.method == qmp::Method::fc) mg.flip_paths();
  if (c.remove_flat) mg.remove_flat_paths();
  auto patch = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:fuzz_staged", 0).first;
  mg.output_partition(patch);
  labels.clear();
  for (Mesh::Face_index f : mesh.faces()) labels.push_back(patch[f]);
  const qmp::Partition_check check = qmp::check_structured_partition(mesh, patch, mg.paths());
  mesh.remove_property_map(patch);
  return check;
}

// Runs every method on an accepted mesh; the first failure, or an empty string.
inline std::string partition_all(Mesh& mesh) {
  for (const Method_case& c : method_cases()) {
    auto patch = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:fuzz_patch", 0).first;
    qmp::partition_quad_mesh(mesh, patch, qmp::parameters::method(c.method).remove_flat_paths(c.remove_flat));
    const qmp::Partition_check one_call = qmp::check_structured_partition(mesh, patch);
    std::vector<std::size_t> labels;
    for (Mesh::Face_index f : mesh.faces()) labels.push_back(patch[f]);
    mesh.remove_property_map(patch);
    if (!one_call.valid) return std::string(c.name) + ": the one-call partition is not structured: " + one_call.message;
    std::vector<std::size_t> staged_labels;
    const qmp::Partition_check s = staged(mesh, c, staged_labels);
    if (!s.valid) return std::string(c.name) + ": the staged partition is not structured: " + s.message;
    if (staged_labels != labels)
      return std::string(c.name) + ": the one-call function and the staged class give different patches";
  }
  return std::string();
}

/// A file of this process for the bytes, with the extension the reader is chosen by.
inline std::filesystem::path scratch_file(const char* extension) {
  std::error_code ec;
  std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
  if (ec) dir = ".";
  return dir / ("qmp_fuzz_" + std::to_string(static_cast<long long>(::getpid())) + "." + extension);
}

}  // namespace internal

/// Runs the bytes through the three readers and, where one accepts them, through every method.
/// Crashes, hangs and sanitizer reports surface on their own; every other failure is returned.
inline Outcome run_input(const std::uint8_t* data, std::size_t size) {
  Outcome outcome;
  for (const char* extension : {"off", "obj", "ply"}) {
    const std::filesystem::path file = internal::scratch_file(extension);
    {
      std::ofstream out(file, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
      if (!out) {
        outcome.failure = "cannot write the scratch file " + file.string();
        return outcome;
      }
    }
    Mesh mesh;
    bool accepted = false;
    try {
      qmp::IO::read_quad_mesh(file.string(), mesh);
      accepted = true;
    } catch (const qmp::Invalid_mesh_error& e) {
      if (num_vertices(mesh) != 0 || num_faces(mesh) != 0)
        outcome.failure = std::string(extension) + ": the reader rejected the input but left the mesh non-empty";
      else if (std::string(e.what()).empty())
        outcome.failure = std::string(extension) + ": the reader rejected the input without a message";
    } catch (const std::exception& e) {
      outcome.failure =
          std::string(extension) + ": the reader threw something else than Invalid_mesh_error: " + e.what();
    } catch (...) {
      outcome.failure = std::string(extension) + ": the reader threw a non-standard exception";
    }
    std::remove(file.string().c_str());
    if (!outcome.failure.empty()) return outcome;
    if (!accepted) continue;
    ++outcome.accepted;
    try {
      const std::string f = internal::partition_all(mesh);
      if (!f.empty()) outcome.failure = std::string(extension) + ": " + f;
    } catch (const std::exception& e) {
      outcome.failure = std::string(extension) + ": an accepted mesh made the partition throw: " + e.what();
    } catch (...) {
      outcome.failure = std::string(extension) + ": an accepted mesh made the partition throw a non-standard exception";
    }
    if (!outcome.failure.empty()) return outcome;
  }
  return outcome;
}

}  // namespace qmp_fuzz

#endif  // QMP_TEST_FUZZ_PARTITION_H
