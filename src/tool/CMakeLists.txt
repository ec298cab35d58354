find_package(nlohmann_json 3.10 REQUIRED)

# The offline HTML viewer (html_view.h, doc/viewer.md). Its page inlines three.js r111, OrbitControls
# and the fat lines of three.js's examples, embedded into the tool at build time, so that neither the
# tool nor the page needs them installed. They come from Debian's libjs-three, which ships
# OrbitControls and the lines as plain scripts (examples/js/...) beside the UMD build: a distribution
# package, kept up to date by Debian, needs no vendored copy in this repository. Another copy of the
# same release can be given with -DQMP_THREE_JS=... -DQMP_ORBIT_CONTROLS_JS=... -DQMP_THREE_LINES_DIR=...
find_file(QMP_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH
          DOC "three.js r111 (UMD build, three.min.js), embedded into the HTML viewer")
find_file(QMP_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH
          DOC "three.js OrbitControls (examples/js/controls/OrbitControls.js), embedded into the HTML viewer")
set(QMP_THREE_LINES_DIR /usr/share/javascript/three/examples/js/lines CACHE PATH
    "three.js fat lines (examples/js/lines: LineSegmentsGeometry.js, LineMaterial.js, LineSegments2.js), embedded into the HTML viewer")
if(NOT QMP_THREE_JS OR NOT QMP_ORBIT_CONTROLS_JS OR NOT EXISTS ${QMP_THREE_LINES_DIR}/LineSegments2.js)
  message(FATAL_ERROR "qmp: the HTML viewer embeds three.js and its OrbitControls: install Debian's libjs-three "
                      "(apt-get install libjs-three), or give -DQMP_THREE_JS=.../three.min.js and "
                      "-DQMP_ORBIT_CONTROLS_JS=.../OrbitControls.js -DQMP_THREE_LINES_DIR=.../examples/js/lines")
endif()
set(QMP_VIEWER_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
add_custom_command(
  OUTPUT ${QMP_VIEWER_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${QMP_VIEWER_ASSETS}
          "-DASSETS=viewer_template=${CMAKE_CURRENT_SOURCE_DIR}/viewer_template.html|three_js=${QMP_THREE_JS}|orbit_controls_js=${QMP_ORBIT_CONTROLS_JS}|line_segments_geometry_js=${QMP_THREE_LINES_DIR}/LineSegmentsGeometry.js|line_material_js=${QMP_THREE_LINES_DIR}/LineMaterial.js|line_segments2_js=${QMP_THREE_LINES_DIR}/LineSegments2.js"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer_template.html ${QMP_THREE_JS} ${QMP_ORBIT_CONTROLS_JS}
          ${QMP_THREE_LINES_DIR}/LineSegmentsGeometry.js ${QMP_THREE_LINES_DIR}/LineMaterial.js ${QMP_THREE_LINES_DIR}/LineSegments2.js
          ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the HTML viewer's page and three.js"
  VERBATIM)
# A library, so that other executables (the benchmark) can write the same pages.
add_library(qmp_html_view STATIC html_view.cpp staged_file.cpp ${QMP_VIEWER_ASSETS})
target_include_directories(qmp_html_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qmp_html_view PUBLIC qmp::qmp nlohmann_json::nlohmann_json)

add_executable(qmp_cli qmp.cpp cli_partition.cpp write_patch_mesh.cpp)
set_target_properties(qmp_cli PROPERTIES OUTPUT_NAME qmp)
target_link_libraries(qmp_cli PRIVATE qmp::qmp nlohmann_json::nlohmann_json qmp_html_view)
target_compile_definitions(qmp_cli PRIVATE QMP_VERSION="${PROJECT_VERSION}")
# The `fit` subcommand, when the B-spline fitting module is built.
if(TARGET qmp::bspline AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fit_command.cpp)
  target_sources(qmp_cli PRIVATE fit_command.cpp cli_tolerance.cpp)  # the only ones that compile the fitting
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12's false positive in std::vector's inlined copy assignment (see test/CMakeLists.txt)
    set_source_files_properties(fit_command.cpp cli_tolerance.cpp PROPERTIES COMPILE_OPTIONS -Wno-nonnull)
  endif()
  target_link_libraries(qmp_cli PRIVATE qmp::bspline)
  target_compile_definitions(qmp_cli PRIVATE QMP_WITH_BSPLINE)
  target_link_libraries(qmp_html_view PUBLIC qmp::bspline)  # the deviation view
  target_compile_definitions(qmp_html_view PUBLIC QMP_WITH_BSPLINE)
  # --step/--iges, when the OpenCASCADE exporter is built (it defines QMP_WITH_OCCT).
  if(TARGET qmp::bspline_occt)
    target_link_libraries(qmp_cli PRIVATE qmp::bspline_occt)
  endif()
endif()
# the installed tool finds the installed libqmp_bspline_occt beside it
set_target_properties(qmp_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS qmp_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
