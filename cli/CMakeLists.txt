# The tetherplan command.  Everything but main() is a library so the tests can call it.
add_library(tetherplan_cli_core STATIC
  output.cpp
  plan_command.cpp
  simulate_command.cpp
  bench_command.cpp
  tune_command.cpp
  export_command.cpp
  campaign_command.cpp
  view_command.cpp
  calibrate_command.cpp)
target_include_directories(tetherplan_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tetherplan_cli_core PUBLIC tetherplan_all CLI11::CLI11 Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
tetherplan_warnings(tetherplan_cli_core)

add_executable(tetherplan_cli main.cpp)
set_target_properties(tetherplan_cli PROPERTIES OUTPUT_NAME tetherplan RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(tetherplan_cli PRIVATE tetherplan_cli_core CLI11::CLI11)
tetherplan_warnings(tetherplan_cli)

# tetherplan-mpi: the same bench across MPI ranks, built where Open MPI is found
# (libopenmpi-dev; Ipopt's MUMPS already pulls it in).
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_executable(tetherplan_mpi mpi_main.cpp)
  set_target_properties(tetherplan_mpi PROPERTIES OUTPUT_NAME tetherplan-mpi RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  # Open MPI first: Debian's sequential MUMPS (under Ipopt) exports stand-in MPI_Init, MPI_Comm_size
  # ... of its own, and whichever library the loader meets first serves every MPI_* call of the
  # process.  With libmpi first, tetherplan-mpi's calls reach Open MPI; MUMPS calls its Fortran
  # stand-ins (mpi_*_), which libmpi does not define.  Checked by the 2-rank test.
  target_link_libraries(tetherplan_mpi PRIVATE MPI::MPI_CXX tetherplan_cli_core CLI11::CLI11)
  tetherplan_warnings(tetherplan_mpi)
  install(TARGETS tetherplan_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "Open MPI not found: tetherplan-mpi is not built")
endif()
