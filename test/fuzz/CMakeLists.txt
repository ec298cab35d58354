# The libFuzzer target and the seed generator (clang only: -fsanitize=fuzzer).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "QMP_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ or the preset fuzz")
endif()
add_executable(qmp_fuzz_readers fuzz_readers.cpp)
target_link_libraries(qmp_fuzz_readers PRIVATE qmp::qmp)
target_compile_options(qmp_fuzz_readers PRIVATE -fsanitize=fuzzer)
target_link_options(qmp_fuzz_readers PRIVATE -fsanitize=fuzzer)

# Writes the generated seeds (test/fuzz/corpus holds their output, committed).
find_package(Boost 1.74 REQUIRED)
add_executable(qmp_fuzz_seeds make_seeds.cpp)
target_link_libraries(qmp_fuzz_seeds PRIVATE qmp::qmp)
