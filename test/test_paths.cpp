// The build's paths (test_paths.h), given by test/CMakeLists.txt to this file only.
#include "test_paths.h"

namespace qmp_test {
const char* const source_dir = QMP_TEST_SOURCE_DIR;
const char* const cli = QMP_TEST_CLI;
#ifdef QMP_TEST_BENCH
const char* const bench = QMP_TEST_BENCH;
#else
const char* const bench = "";
#endif
}  // namespace qmp_test
