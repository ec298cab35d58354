// libFuzzer target: bytes to the OFF, OBJ and PLY readers, and every accepted mesh through every
// method and the checker (see fuzz_partition.h). Any failure aborts, so libFuzzer keeps the input.
//   build-fuzz/bin/qmp_fuzz_readers -timeout=10 -rss_limit_mb=4096 -dict=test/fuzz/readers.dict CORPUS_DIR
#include "fuzz_partition.h"

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const qmp_fuzz::Outcome outcome = qmp_fuzz::run_input(data, size);
  if (!outcome.failure.empty()) {
    std::fprintf(stderr, "qmp fuzz finding: %s\n", outcome.failure.c_str());
    std::abort();
  }
  return 0;
}
