// Running one case of qmp_bench: read (or generate, or refine) the mesh, run every method through
// `qmp::run_partition_stages()` with a `qmp::Partition_recorder`, and return what was measured as
// one JSON object (an element of "meshes" in the --format json output). The only CGAL translation
// unit of the benchmark.
#ifndef QMP_BENCH_RUN_CASE_H
#define QMP_BENCH_RUN_CASE_H

#include "options.h"

#include <nlohmann/json.hpp>

#include <string>

namespace qmp_bench {

using Json = nlohmann::ordered_json;

/// A progress line on standard error ("mesh k of n: name: what"), when it is a terminal.
class Progress {
 public:
  Progress(bool on, std::size_t k, std::size_t n, std::string name);
  void operator()(const std::string& what) const;

 private:
  bool on_;
  std::size_t k_, n_;
  std::string name_;
};

/// Runs case `c`; errors of the mesh (unreadable, invalid) are reported in the object ("error").
Json run_case(const Case& c, const Options& o, const Progress& progress);

}  // namespace qmp_bench

#endif  // QMP_BENCH_RUN_CASE_H
