// Where the tests find the repository and the built executables. The absolute paths are compiled
// into test_paths.cpp alone, so that the heavy test translation units do not depend on where the
// tree was checked out or built (ccache then serves them to every checkout of the same sources).
#ifndef QMP_TEST_PATHS_H
#define QMP_TEST_PATHS_H

namespace qmp_test {
extern const char* const source_dir;  ///< the repository root
extern const char* const cli;         ///< the built `qmp` tool
extern const char* const bench;       ///< the built `qmp_bench` ("" when the benchmarks are not built)
}  // namespace qmp_test

#define QMP_SOURCE_DIR ::qmp_test::source_dir
#define QMP_CLI ::qmp_test::cli
#define QMP_BENCH ::qmp_test::bench

#endif  // QMP_TEST_PATHS_H
