# The tetherplan command.  Everything but main() is a library so the tests can call it.
add_library(tetherplan_cli_core STATIC
  output.cpp
  trajectory_csv.cpp
  paper_suite.cpp
  svg_figures.cpp
  plan_command.cpp
  simulate_command.cpp
  bench_command.cpp
  optimizer_suite.cpp
  optimizer_bench.cpp
  safety_suite.cpp
  safety_bench.cpp
  tune_command.cpp
  export_command.cpp)
target_include_directories(tetherplan_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tetherplan_cli_core PUBLIC tetherplan_all Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
tetherplan_warnings(tetherplan_cli_core)

add_executable(tetherplan_cli main.cpp)
set_target_properties(tetherplan_cli PROPERTIES OUTPUT_NAME tetherplan RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(tetherplan_cli PRIVATE tetherplan_cli_core CLI11::CLI11)
tetherplan_warnings(tetherplan_cli)
