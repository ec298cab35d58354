# The B-spline fitting module (include/qmp/bspline, doc/bspline.md): a header-only target of its own,
# qmp::bspline, so that the partitioning library qmp::qmp does not depend on Eigen; and, when
# OpenCASCADE is found, the compiled STEP/IGES exporter qmp::bspline_occt.
# Included from the top CMakeLists.txt when QMP_BUILD_BSPLINE is ON.

find_package(Eigen3 3.3 NO_MODULE)
if(NOT TARGET Eigen3::Eigen)
  message(STATUS "qmp: Eigen 3 not found, the B-spline fitting module is not built")
  return()
endif()

# oneTBB: the deviation measure runs its patches and samples in parallel (Debian: libtbb-dev).
find_package(TBB CONFIG QUIET)
if(NOT TARGET TBB::tbb)
  message(STATUS "qmp: oneTBB not found, the B-spline fitting module is not built")
  return()
endif()

add_library(qmp_bspline INTERFACE)
add_library(qmp::bspline ALIAS qmp_bspline)
set_target_properties(qmp_bspline PROPERTIES EXPORT_NAME bspline)
target_link_libraries(qmp_bspline INTERFACE qmp::qmp Eigen3::Eigen TBB::tbb)
install(TARGETS qmp_bspline EXPORT qmpTargets)
# The headers are installed with the rest of include/qmp by the top CMakeLists.txt.

# --- STEP/IGES export through OpenCASCADE (optional) ---------------------------------------------
option(QMP_WITH_OPENCASCADE "Build the STEP/IGES export of fitted surfaces if OpenCASCADE is found" ON)
if(QMP_WITH_OPENCASCADE)
  find_package(OpenCASCADE CONFIG QUIET)
endif()
if(OpenCASCADE_FOUND AND TARGET TKernel)
  # Debian's OpenCASCADE configuration names libtbb.so (from libtbb-dev) without its -dev package
  # depending on it: check the files it names, so that a missing one disables the export with a
  # message instead of breaking the build at link time.
  get_target_property(_qmp_occt_deps TKernel INTERFACE_LINK_LIBRARIES)
  foreach(_qmp_dep IN LISTS _qmp_occt_deps)
    if(IS_ABSOLUTE "${_qmp_dep}" AND NOT EXISTS "${_qmp_dep}")
      message(STATUS "qmp: OpenCASCADE needs ${_qmp_dep}, which is missing (Debian: libtbb-dev)")
      set(OpenCASCADE_FOUND FALSE)
    endif()
  endforeach()
endif()
if(OpenCASCADE_FOUND)
  message(STATUS "qmp: OpenCASCADE ${OpenCASCADE_VERSION} found, building the STEP/IGES export")
  # The toolkits the exporter calls (the imported targets bring their own dependencies).
  set(QMP_OCCT_LIBRARIES TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKTopAlgo TKShHealing TKXSBase TKSTEP TKIGES)
  # Shared, with OpenCASCADE private: its public header includes no OpenCASCADE header, so users
  # and the exported package (qmpConfig.cmake) need neither OpenCASCADE's headers nor its CMake
  # configuration, only its shared libraries at run time.
  add_library(qmp_bspline_occt SHARED ${PROJECT_SOURCE_DIR}/src/bspline_occt/step_export.cpp)
  add_library(qmp::bspline_occt ALIAS qmp_bspline_occt)
  set_target_properties(qmp_bspline_occt PROPERTIES EXPORT_NAME bspline_occt OUTPUT_NAME qmp_bspline_occt
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  # The exporter uses Uniform_bicubic_surface.h (Eigen only), not CGAL.
  target_include_directories(qmp_bspline_occt PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(qmp_bspline_occt SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(qmp_bspline_occt PUBLIC Eigen3::Eigen PRIVATE TBB::tbb ${QMP_OCCT_LIBRARIES})
  target_compile_definitions(qmp_bspline_occt INTERFACE QMP_WITH_OCCT)
  target_compile_features(qmp_bspline_occt PUBLIC cxx_std_17)
  install(TARGETS qmp_bspline_occt EXPORT qmpTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  # The round-trip tests read the written files back with OpenCASCADE itself: test/CMakeLists.txt
  # links these when qmp::bspline_occt exists.
  set(QMP_OCCT_INCLUDE_DIR ${OpenCASCADE_INCLUDE_DIR})
else()
  message(STATUS "qmp: OpenCASCADE not found, the STEP/IGES export is not built")
endif()
