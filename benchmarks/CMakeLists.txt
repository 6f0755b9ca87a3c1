# Speed targets are measured here, not in the tests (docs/performance.md reports the figures).
add_executable(tetherplan_benchmarks perf_benchmarks.cpp)
target_link_libraries(tetherplan_benchmarks PRIVATE tetherplan_cli_core benchmark::benchmark)
# The Ipopt solve is benchmarked through the planner's private adapter.
target_include_directories(tetherplan_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
tetherplan_warnings(tetherplan_benchmarks)

add_executable(tetherplan_planner_benchmark planner_benchmark.cpp)
target_include_directories(tetherplan_planner_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
target_compile_definitions(tetherplan_planner_benchmark PRIVATE TETHERPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tetherplan_planner_benchmark PRIVATE tetherplan::planner tetherplan_ompl)
tetherplan_warnings(tetherplan_planner_benchmark)

# The prediction model against flights it was not fitted on (docs/optimizer.md).
add_executable(tetherplan_prediction_fit prediction_fit.cpp)
target_link_libraries(tetherplan_prediction_fit PRIVATE tetherplan_cli_core)
target_include_directories(tetherplan_prediction_fit PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
tetherplan_warnings(tetherplan_prediction_fit)

# How much of a cluttered space the straight tether lets `plan` reach, against a free-flying UAV
# with the same length limit (issue 22's first measurement; docs/planner.md).
add_executable(tetherplan_reachability reachability.cpp)
target_compile_definitions(tetherplan_reachability PRIVATE TETHERPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tetherplan_reachability PRIVATE tetherplan::planner tetherplan_ompl)
tetherplan_warnings(tetherplan_reachability)

# Flights of plans whose tether wraps round obstacle edges: completion, unplanned contacts and the
# paper's metrics per segment, in the default plant and 30 % off it (issue 22; docs/planner.md).
add_executable(tetherplan_contact_flights contact_flights.cpp)
target_compile_definitions(tetherplan_contact_flights PRIVATE TETHERPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tetherplan_contact_flights PRIVATE tetherplan::planner)
tetherplan_warnings(tetherplan_contact_flights)
