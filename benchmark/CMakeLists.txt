# Benchmarks (QMP_BUILD_BENCHMARKS=ON, the default).
#   qmp_bench        the benchmark executable over mesh suites (README.md in this folder)
#   qmp_micro_bench  Google Benchmark micro-benchmarks of the tracing engine and path flipping
# One CGAL translation unit per executable (each costs ~30 s and ~1 GB to compile): qmp_bench's
# other units (options, suite, measuring, tables) do not include CGAL.
find_package(nlohmann_json 3.10 REQUIRED)

add_executable(qmp_bench qmp_bench.cpp options.cpp suite.cpp run_case.cpp case_times.cpp measure.cpp tables.cpp
               table_format.cpp sweep_tables.cpp)
target_link_libraries(qmp_bench PRIVATE qmp::qmp qmp_common nlohmann_json::nlohmann_json)
set_source_files_properties(options.cpp PROPERTIES COMPILE_DEFINITIONS QMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Fitting deviation per method, when the B-spline fitting module is built.
if(TARGET qmp::bspline)
  target_link_libraries(qmp_bench PRIVATE qmp::bspline)
  target_compile_definitions(qmp_bench PRIVATE QMP_WITH_BSPLINE)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12's false positive on std::vector's copy assignment, as for the tool (src/tool/CMakeLists.txt)
    set_source_files_properties(run_case.cpp PROPERTIES COMPILE_OPTIONS -Wno-nonnull)
  endif()
endif()

# The viewer's pages (--html-dir), when the tool and its viewer are built (src/tool).
if(TARGET qmp_html_view)
  target_link_libraries(qmp_bench PRIVATE qmp_html_view)
  target_compile_definitions(qmp_bench PRIVATE QMP_WITH_HTML_VIEW)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(qmp_micro_bench micro_bench.cpp measure.cpp)  # measure.cpp: the cache eviction
  target_link_libraries(qmp_micro_bench PRIVATE qmp::qmp benchmark::benchmark)
  target_compile_definitions(qmp_micro_bench PRIVATE QMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "qmp: Google Benchmark not found (Debian: libbenchmark-dev), qmp_micro_bench is not built")
endif()
