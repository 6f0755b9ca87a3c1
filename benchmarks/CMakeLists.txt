# Speed targets are measured here, not in the tests (docs/performance.md reports the figures).
add_executable(tetherplan_benchmarks perf_benchmarks.cpp)
target_link_libraries(tetherplan_benchmarks PRIVATE tetherplan_cli_core benchmark::benchmark)
tetherplan_warnings(tetherplan_benchmarks)
