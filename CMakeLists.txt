cmake_minimum_required(VERSION 3.16)
project(qmp VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Feature-aware partitions of quad meshes from the motorcycle graph")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # CGAL warns (and is slow) in Debug; Release is what users measure.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Every executable (the tool, the tests, the benchmarks) in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(QMP_BUILD_CLI "Build the qmp command-line tool" ON)
option(QMP_BUILD_TESTS "Build the test suite" ON)
option(QMP_BUILD_BENCHMARKS "Build the benchmark executables" ON)
option(QMP_BUILD_BSPLINE "Build the B-spline fitting module (needs Eigen)" ON)
option(QMP_BUILD_PYTHON "Build the Python package qmp (python/, needs pybind11) and its tests" OFF)

# --- sanitizers and fuzzing (CMakePresets.json: presets asan and fuzz) ---------
# QMP_SANITIZE: a -fsanitize= list for every target of qmp (e.g. address,undefined), errors fatal.
set(QMP_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
option(QMP_BUILD_FUZZERS "Build the libFuzzer target test/fuzz (clang only)" OFF)
if(QMP_SANITIZE)
  add_compile_options(-fsanitize=${QMP_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${QMP_SANITIZE})
  add_compile_definitions(QMP_SANITIZED=1)  # the tests run fewer random cases, and no address-space limit
endif()

# Warnings of qmp's own targets (not of users' code: the library is header-only).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra)
endif()

find_program(QMP_CCACHE ccache)
if(QMP_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${QMP_CCACHE})
endif()

find_package(CGAL 5.5 REQUIRED)
find_package(Boost 1.74 REQUIRED)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# --- the header-only library -------------------------------------------------
add_library(qmp INTERFACE)
add_library(qmp::qmp ALIAS qmp)
target_include_directories(qmp INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(qmp INTERFACE CGAL::CGAL Boost::boost)
target_compile_features(qmp INTERFACE cxx_std_17)

install(TARGETS qmp EXPORT qmpTargets)
install(DIRECTORY include/qmp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT qmpTargets NAMESPACE qmp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/qmp)
configure_package_config_file(cmake/qmpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/qmpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/qmp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/qmpConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/qmpConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/qmpConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/qmp)

# --- the B-spline fitting module (optional; the partitioning library does not depend on it) ---
if(QMP_BUILD_BSPLINE)
  include(cmake/qmp_bspline.cmake OPTIONAL)
endif()

# --- command-line tool ---------------------------------------------------------
# Header-only helpers shared by the tool and the benchmark (option parsing), not installed.
add_library(qmp_common INTERFACE)
target_include_directories(qmp_common INTERFACE ${PROJECT_SOURCE_DIR}/src/common)

if(QMP_BUILD_CLI)
  add_subdirectory(src/tool)
  target_link_libraries(qmp_cli PRIVATE qmp_common)
  target_link_libraries(qmp_html_view PUBLIC qmp_common)  # it includes the tool's cli_common.h
endif()

# --- tests ---------------------------------------------------------------------
if(QMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

if(QMP_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()

if(QMP_BUILD_FUZZERS)
  add_subdirectory(test/fuzz)
endif()

# --- the Python package (python/, doc/python.md; `pip install .` builds it too) ----------------
if(QMP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# --- reference manual (Doxygen; `cmake --build build --target doc`) ----------------------------
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(QMP_DOC_OUTPUT ${PROJECT_BINARY_DIR}/doc)
  configure_file(doc/reference/Doxyfile.in ${PROJECT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(doc
    COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/Doxyfile
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "Reference manual: ${QMP_DOC_OUTPUT}/html/index.html"
    VERBATIM)
else()
  message(STATUS "qmp: Doxygen not found (Debian: doxygen), the reference manual target `doc` is not available")
endif()
