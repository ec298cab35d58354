// The fuzz target's logic (fuzz/fuzz_partition.h) on every input of test/fuzz/regressions (inputs
// that once failed) and test/fuzz/corpus (the seeds), in the regular build: fixed findings stay
// fixed without clang or libFuzzer.
#include "fuzz/fuzz_partition.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

std::vector<std::filesystem::path> inputs(const char* folder) {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path dir = std::filesystem::path(QMP_SOURCE_DIR) / "test" / "fuzz" / folder;
  if (std::filesystem::is_directory(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

void replay(const char* folder, std::size_t at_least) {
  const std::vector<std::filesystem::path> files = inputs(folder);
  EXPECT_GE(files.size(), at_least) << "test/fuzz/" << folder;
  for (const std::filesystem::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const qmp_fuzz::Outcome o = qmp_fuzz::run_input(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    EXPECT_EQ(o.failure, "") << file;
  }
}

}  // namespace

TEST(FuzzReplay, Regressions) { replay("regressions", 1); }

TEST(FuzzReplay, SeedCorpus) { replay("corpus", 20); }

// The oracle itself: a valid mesh is accepted by exactly its reader and partitioned; bytes that
// are no mesh are rejected by all three.
TEST(FuzzReplay, OracleAcceptsAMeshAndRejectsNoise) {
  const std::string off = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  qmp_fuzz::Outcome o = qmp_fuzz::run_input(reinterpret_cast<const std::uint8_t*>(off.data()), off.size());
  EXPECT_EQ(o.failure, "");
  EXPECT_EQ(o.accepted, 1);
  const std::string noise = "\x01\x02garbage\n";
  o = qmp_fuzz::run_input(reinterpret_cast<const std::uint8_t*>(noise.data()), noise.size());
  EXPECT_EQ(o.failure, "");
  EXPECT_EQ(o.accepted, 0);
}
