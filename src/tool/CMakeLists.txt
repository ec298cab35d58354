find_package(nlohmann_json 3.10 REQUIRED)
add_executable(qmp_cli qmp.cpp cli_partition.cpp)
set_target_properties(qmp_cli PROPERTIES OUTPUT_NAME qmp)
target_link_libraries(qmp_cli PRIVATE qmp::qmp nlohmann_json::nlohmann_json)
target_compile_definitions(qmp_cli PRIVATE QMP_VERSION="${PROJECT_VERSION}")
# The `fit` subcommand, when the B-spline fitting module is built.
if(TARGET qmp::bspline AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fit_command.cpp)
  target_sources(qmp_cli PRIVATE fit_command.cpp)
  target_link_libraries(qmp_cli PRIVATE qmp::bspline)
  target_compile_definitions(qmp_cli PRIVATE QMP_WITH_BSPLINE)
  # --step/--iges, when the OpenCASCADE exporter is built (it defines QMP_WITH_OCCT).
  if(TARGET qmp::bspline_occt)
    target_link_libraries(qmp_cli PRIVATE qmp::bspline_occt)
  endif()
endif()
# the installed tool finds the installed libqmp_bspline_occt beside it
set_target_properties(qmp_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS qmp_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
