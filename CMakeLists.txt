cmake_minimum_required(VERSION 3.22)
project(tetherplan VERSION 0.1.0 DESCRIPTION "Planning and execution of paths for tethered UAVs"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TETHERPLAN_BUILD_TESTS "Build the test suite" ON)
option(TETHERPLAN_BUILD_BENCHMARKS "Build the performance benchmarks" ON)
option(TETHERPLAN_WERROR "Treat warnings as errors" OFF)
option(TETHERPLAN_BUILD_PYTHON "Build the Python module (when pybind11 is found)" ON)

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Module.cmake)

# Data flow: model -> control -> planner -> mission, campaign, viewer -> cli.  Each folder is one target and one
# namespace.
add_subdirectory(model)
add_subdirectory(control)
add_subdirectory(planner)
add_subdirectory(mission)
add_subdirectory(campaign)
add_subdirectory(viewer)

# The version header, generated from project(): the one place the version is written.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/tetherplan/version.hpp @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/tetherplan/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tetherplan)

# The umbrella target tetherplan::tetherplan (the executable owns the plain name "tetherplan").
add_library(tetherplan_all INTERFACE)
add_library(tetherplan::tetherplan ALIAS tetherplan_all)
set_target_properties(tetherplan_all PROPERTIES EXPORT_NAME tetherplan)
target_link_libraries(tetherplan_all INTERFACE tetherplan_model tetherplan_control tetherplan_planner
  tetherplan_mission tetherplan_campaign tetherplan_viewer)
target_include_directories(tetherplan_all INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

add_subdirectory(cli)


if(TETHERPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TETHERPLAN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
add_subdirectory(examples)

# The Python module: Debian's pybind11 against Debian's python3 (where python3-numpy and
# python3-pytest are), not whatever python3 is first on PATH.
if(TETHERPLAN_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "pybind11 not found: the Python module is not built")
  endif()
endif()

include(cmake/Install.cmake)
