find_package(GTest REQUIRED)
# One test executable: every test file is a heavy CGAL translation unit, and each costs ~30 s.
file(GLOB QMP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(NOT TARGET qmp::bspline)
  list(FILTER QMP_TEST_SOURCES EXCLUDE REGEX "test_bspline|test_cad_")
endif()
if(NOT QMP_BUILD_BENCHMARKS)  # the benchmark's test runs qmp_bench
  list(FILTER QMP_TEST_SOURCES EXCLUDE REGEX "test_bench")
endif()
add_executable(qmp_tests ${QMP_TEST_SOURCES})
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 warns of a null argument to memmove inside std::vector's copy assignment, inlined at -O2
  # (a known false positive of its flow analysis, not code of ours).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/test_cad_watertight.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test_bench.cpp
                              PROPERTIES COMPILE_OPTIONS -Wno-nonnull)
endif()
find_package(Threads REQUIRED)  # the reentrancy test
target_link_libraries(qmp_tests PRIVATE qmp::qmp GTest::gtest GTest::gtest_main Threads::Threads)
if(TARGET qmp::bspline)
  target_link_libraries(qmp_tests PRIVATE qmp::bspline)
endif()
if(TARGET qmp::bspline_occt)  # the STEP/IGES round trips read the files back with OpenCASCADE
  target_link_libraries(qmp_tests PRIVATE qmp::bspline_occt ${QMP_OCCT_LIBRARIES})
  target_include_directories(qmp_tests SYSTEM PRIVATE ${QMP_OCCT_INCLUDE_DIR})
endif()
# The absolute paths go to test_paths.cpp alone (test_paths.h says why).
set(QMP_TEST_PATH_DEFINITIONS QMP_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" QMP_TEST_CLI="$<TARGET_FILE:qmp_cli>")
# The benchmark's test runs the built qmp_bench (benchmarks are built by default; the target is
# defined after this folder, which generator expressions and add_dependencies allow).
if(QMP_BUILD_BENCHMARKS)
  list(APPEND QMP_TEST_PATH_DEFINITIONS QMP_TEST_BENCH="$<TARGET_FILE:qmp_bench>")
  add_dependencies(qmp_tests qmp_bench)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/test_paths.cpp PROPERTIES COMPILE_DEFINITIONS "${QMP_TEST_PATH_DEFINITIONS}")
include(GoogleTest)
gtest_discover_tests(qmp_tests DISCOVERY_TIMEOUT 120)

# The installed package, used by a downstream CGAL application.
add_test(NAME Install.DownstreamApplication
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream.cmake)
set_tests_properties(Install.DownstreamApplication PROPERTIES TIMEOUT 600)
