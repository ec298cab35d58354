// Running a suite: every case in a child process (fork), up to `--jobs` at once, the results in
// the suite's order. No CGAL: the case itself is run_case.cpp.
#ifndef QMP_BENCH_SUITE_H
#define QMP_BENCH_SUITE_H

#include "options.h"
#include "run_case.h"

#include <vector>

namespace qmp_bench {

/// The JSON object of every case, in the order of `cases`.
std::vector<Json> run_suite(const std::vector<Case>& cases, const Options& o);

}  // namespace qmp_bench

#endif  // QMP_BENCH_SUITE_H
