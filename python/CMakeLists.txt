# The Python package qmp (QMP_BUILD_PYTHON=ON; doc/python.md): the compiled core _qmp (pybind11, from
# Debian's pybind11-dev) beside the pure-Python layer python/qmp, assembled in build/python/qmp, and
# the package's pytest suite as a test of ctest. `pip install .` (setup.py) builds the same target.
# Debian's python3-* packages (numpy, pybind11, pytest, ...) are those of /usr/bin/python3; another
# python3 first on PATH (pyenv, conda) does not see them. -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the package is built for")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
if(NOT TARGET qmp_html_view)
  message(FATAL_ERROR "qmp: the Python package needs the viewer library of the tool (QMP_BUILD_CLI=ON)")
endif()

set(QMP_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/qmp)
pybind11_add_module(qmp_python src/_qmp.cpp)
set_target_properties(qmp_python PROPERTIES OUTPUT_NAME _qmp LIBRARY_OUTPUT_DIRECTORY ${QMP_PYTHON_PACKAGE_DIR})
# the viewer library is static and goes into a shared module
set_target_properties(qmp_html_view PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(qmp_python PRIVATE qmp::qmp qmp_html_view)  # it brings nlohmann_json
if(TARGET qmp::bspline)
  target_link_libraries(qmp_python PRIVATE qmp::bspline)
  target_compile_definitions(qmp_python PRIVATE QMP_WITH_BSPLINE)
endif()
if(TARGET qmp::bspline_occt)
  target_link_libraries(qmp_python PRIVATE qmp::bspline_occt)
  # installed by setup.py beside the module
  set_target_properties(qmp_python PROPERTIES INSTALL_RPATH "$ORIGIN" BUILD_RPATH "$ORIGIN;$<TARGET_FILE_DIR:qmp::bspline_occt>")
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12's false positive in std::vector's inlined copy assignment (see test/CMakeLists.txt)
  target_compile_options(qmp_python PRIVATE -Wno-nonnull)
endif()
# The pure-Python layer beside the module, refreshed at every build (a custom target is always out
# of date: an edited .py file is copied even when the module is not relinked).
add_custom_target(qmp_python_package ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/qmp ${QMP_PYTHON_PACKAGE_DIR}
  COMMENT "Assembling the Python package in ${QMP_PYTHON_PACKAGE_DIR}")
add_dependencies(qmp_python_package qmp_python)

if(QMP_BUILD_TESTS)
  # pytest exits 5 when it collects nothing: that fails the test like any other non-zero status.
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;QMP_BUILD_DIR=${PROJECT_BINARY_DIR};QMP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 900)
endif()
