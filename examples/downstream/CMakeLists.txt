# A CGAL application that uses an installed qmp: find_package(qmp) and link qmp::qmp.
cmake_minimum_required(VERSION 3.16)
project(qmp_downstream LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(qmp 0.1 REQUIRED)
add_executable(partition_example partition_example.cpp)
target_link_libraries(partition_example PRIVATE qmp::qmp)
