// The times of one case of qmp_bench, without CGAL: the runs of a method and their medians, the
// raw walk's times and its ratios to the MCG trace, and the progress line.
#ifndef QMP_BENCH_CASE_TIMES_H
#define QMP_BENCH_CASE_TIMES_H

#include "run_case.h"

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace qmp_bench {

/// The raw walk over the MCG's paths (run_case.cpp): its edges and times.
struct Walk_times {
  std::size_t traced_edges = 0;
  std::vector<double> warm_ms, cold_ms;  // one per repeat
};

/// The times of one run of one method.
struct Method_run {  // one run of one method
  std::map<std::string, double> stage_ms;
  double ms = 0, check_ms = 0, reset_ms = 0;
};

/// `result` with the median times of `runs` ("ms", "stages_ms"); unchanged if it is an error.
Json method_medians(const Json& result, const std::vector<Method_run>& runs);

/// The walk's medians and their ratios to the MCG trace of `methods`, into `j`.
void walk_ratios(const Walk_times& walk, const Json& methods, Json& j);

}  // namespace qmp_bench

#endif  // QMP_BENCH_CASE_TIMES_H
