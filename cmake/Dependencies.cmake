# Every third-party dependency, from Debian 12's packages (see ../shared/docs/dependencies.md).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Ipopt 3.11 ships no CMake config, only pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# The C++ build of NLopt (the C build lacks StoGO and AGS); it lives off the default search path.
find_package(NLopt CONFIG REQUIRED
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)

# OMPL 1.5 exports variables, not targets; its pkg-config file forces -std=c++14, so it is not used.
find_package(ompl REQUIRED)
if(NOT TARGET tetherplan_ompl)
  add_library(tetherplan_ompl INTERFACE)
  set_target_properties(tetherplan_ompl PROPERTIES EXPORT_NAME ompl)
  target_include_directories(tetherplan_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(tetherplan_ompl INTERFACE ${OMPL_LIBRARIES})
endif()

# GeographicLib 2.1 ships a Find module outside CMake's path and no config: find it directly.
find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
if(NOT TARGET tetherplan_geographiclib)
  add_library(tetherplan_geographiclib INTERFACE)
  set_target_properties(tetherplan_geographiclib PROPERTIES EXPORT_NAME geographiclib)
  target_include_directories(tetherplan_geographiclib SYSTEM INTERFACE ${GEOGRAPHICLIB_INCLUDE_DIR})
  target_link_libraries(tetherplan_geographiclib INTERFACE ${GEOGRAPHICLIB_LIBRARY})
endif()

if(TETHERPLAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(TETHERPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
